/* One source view warped to target views (thesis §6.4, Fig. 6.3): preprocessing once per
 * source (inverse depth, surface-estimation quadtree, adaptive grid; independent of the warp
 * direction), then per target the grid warp (sc_warp_grid_render) and the hole filling (sc_hole_fill_run). */
#ifndef SC_RENDER_WARP_VIEW_H
#define SC_RENDER_WARP_VIEW_H

#include "render/warp/hole_fill.h"
#include "render/warp/quadtree_gpu.h"
#include "render/warp/warp_grid.h"
#include "render/warp/warp_grid_gpu.h"

typedef struct sc_warp_setup {
    sc_warp_reduction reduction;
    sc_warp_params params; /* params.k: the largest |disparity per unit w| of the warps to come */
    float tolerance;       /* grid bending tolerance (sc_warp_grid_build) */
    bool irregular;        /* 2:1 merges (§6.5.1.3; with the partial cross-kernel tree) */
    sc_hole_fill fill;
    sc_warp_options options;
    /* ray casting: the A-buffer's per-pixel fragment offsets (sc_warp_fragments.first); a pixel
     * with fragments has its silhouette ray cast and is not dilated. NULL: dilate every one. */
    const uint32_t *fragment_first;
    /* with a GPU quadtree: refine the grid on the GPU from its nodes (sized as it); NULL = in C */
    sc_warp_grid_gpu *grid_gpu;
} sc_warp_setup;

typedef struct sc_warp_prepared {
    int width, height;
    const uint8_t *rgba; /* the caller's source image, kept until sc_warp_prepared_free */
    float *w;            /* inverse depth of the source */
    sc_warp_pyramid tree;
    sc_warp_grid grid;
    double quadtree_ms; /* wall-clock time of the quadtree build (GPU: upload, passes, read-back) */
} sc_warp_prepared;

/* depth: eye depth per pixel, 0 = background (SC_CHANNEL_DEPTH). gpu (may be NULL: the C
 * reference) builds the quadtree with the GLSL pass and reads it back; it must be sized
 * width x height. */
sc_status sc_warp_prepare(const uint8_t *rgba, const float *depth, int width, int height,
                          const sc_warp_setup *setup, sc_warp_quadtree_gpu *gpu, sc_warp_prepared *out,
                          sc_error *err);
void sc_warp_prepared_free(sc_warp_prepared *p);

#endif
