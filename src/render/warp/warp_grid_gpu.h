/* The adaptive warp grid built on the GPU (thesis §6.5.1.4: iterative refinement of the tiles,
 * one compute dispatch per level, shaders/warp/grid.comp.glsl) from the quadtree the GLSL pass
 * left in its node buffer (quadtree_gpu.h), with no read-back between the iterations; the C
 * reference is sc_warp_grid_build (warp_grid.c): the same cells, in another order. The context
 * must be current. */
#ifndef SC_RENDER_WARP_GRID_GPU_H
#define SC_RENDER_WARP_GRID_GPU_H

#include "render/warp/quadtree_gpu.h"
#include "render/warp/warp_grid.h"

typedef struct sc_warp_grid_gpu {
    GLuint program;
    int width, height;
    sc_gpu_buffer list, counts, cells; /* work lists (pyramid layout), counters, cells (x, y, w, h) */
} sc_warp_grid_gpu;

/* For quadtrees of q's size. */
sc_status sc_warp_grid_gpu_create(sc_warp_grid_gpu *g, const sc_warp_quadtree_gpu *q, sc_error *err);
void sc_warp_grid_gpu_destroy(sc_warp_grid_gpu *g);
/* Refines the grid from q's nodes (after sc_warp_quadtree_gpu_build with the same reduction),
 * with sc_warp_grid_build's parameters, and waits for the GPU. */
sc_status sc_warp_grid_gpu_build(sc_warp_grid_gpu *g, const sc_warp_quadtree_gpu *q,
                                 sc_warp_reduction reduction, bool irregular, const sc_warp_params *params,
                                 float tolerance, sc_error *err);
/* Reads the cells back into grid (its previous cells are replaced). */
sc_status sc_warp_grid_gpu_read(const sc_warp_grid_gpu *g, sc_warp_grid *grid, sc_error *err);

#endif
