/* The surface-estimation quadtree on the GPU (thesis §6.5.1: bottom-up, one compute dispatch per
 * level into a buffer laid out as the C pyramid), shaders/warp/quadtree.comp.glsl; the C
 * reference is connectedness.c / quadtree_reduce.c. The context must be current. */
#ifndef SC_RENDER_WARP_QUADTREE_GPU_H
#define SC_RENDER_WARP_QUADTREE_GPU_H

#include "gpu/buffer.h"
#include "render/warp/warp_quadtree.h"

typedef struct sc_warp_quadtree_gpu {
    GLuint program;
    sc_warp_pyramid layout; /* sizes and offsets (its nodes receive the read-back) */
    sc_gpu_buffer w, nodes;
} sc_warp_quadtree_gpu;

sc_status sc_warp_quadtree_gpu_create(sc_warp_quadtree_gpu *q, int width, int height, sc_error *err);
void sc_warp_quadtree_gpu_destroy(sc_warp_quadtree_gpu *q);
/* Uploads w (width x height), builds every level and waits for the GPU. */
sc_status sc_warp_quadtree_gpu_build(sc_warp_quadtree_gpu *q, const float *w, const sc_warp_params *params,
                                     sc_warp_reduction reduction, sc_error *err);
/* Copies the nodes back into q->layout.nodes. */
sc_status sc_warp_quadtree_gpu_read(sc_warp_quadtree_gpu *q, sc_error *err);

#endif
