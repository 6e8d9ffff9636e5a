/* A-buffer ray casting on the GPU (thesis §6.5.2, §6.6.3): shaders/warp/raycast.comp.glsl builds
 * the min-max quadtree of the fragments (one dispatch for the pixels, one per level) and ray
 * casts every pixel of a warped target; the C reference is minmax_tree.c / abuffer_raycast.c.
 * The context must be current. */
#ifndef SC_RENDER_WARP_RAYCAST_GPU_H
#define SC_RENDER_WARP_RAYCAST_GPU_H

#include "gpu/buffer.h"
#include "render/warp/abuffer_raycast.h"

typedef struct sc_raycast_gpu {
    GLuint program;
    sc_minmax_tree layout; /* sizes and offsets; its range receives sc_raycast_gpu_read_tree */
    const sc_warp_fragments *frags;
    sc_gpu_buffer first, frags_buf, range, target_rgba, target_w;
    float front;
} sc_raycast_gpu;

/* Uploads f (kept by pointer until destroy) and builds its min-max quadtree on the GPU. */
sc_status sc_raycast_gpu_create(sc_raycast_gpu *g, const sc_warp_fragments *f, sc_error *err);
void sc_raycast_gpu_destroy(sc_raycast_gpu *g);
/* Uploads the fragments' rgb again (after sc_warp_fragments_view changed them). */
sc_status sc_raycast_gpu_upload_colours(sc_raycast_gpu *g, sc_error *err);
/* Copies the GPU tree into g->layout.range (for the tests). */
sc_status sc_raycast_gpu_read_tree(sc_raycast_gpu *g, sc_error *err);
/* sc_abuffer_raycast of dst on the GPU: uploads dst, ray casts, reads dst->rgba back. */
sc_status sc_raycast_gpu_run(sc_raycast_gpu *g, const float inv[16], sc_warp_target *dst, sc_error *err);

#endif
