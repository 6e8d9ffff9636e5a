#include "render/warp/warp_view.h"

#include "core/clock.h"
#include "core/error.h"

#include <stdlib.h>
#include <string.h>

/* Anti-aliased silhouette pixels are blends of the object and what lies behind, composited from
 * the A-buffer, while the G-buffer holds background there: warped at the background's
 * disparity they would leave a ghost outline of every object. So a background pixel next to
 * (4-neighbours) a surface takes the nearest neighbour's w and moves with the object — unless
 * its fragments are ray cast (then its opaque layer is the background); FXAA-blended edges of
 * frames without an A-buffer still need it. */
static void dilate_silhouettes(const float *depth, int width, int height, const uint32_t *fragment_first,
                               float *w)
{
    static const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const size_t i = (size_t)y * (size_t)width + (size_t)x;
            if (depth[i] > 0 || (fragment_first && fragment_first[i] < fragment_first[i + 1]))
                continue;
            float best = 0;
            for (int k = 0; k < 4; ++k) {
                const int qx = x + dx[k], qy = y + dy[k];
                const size_t q = (size_t)qy * (size_t)width + (size_t)qx;
                if (qx >= 0 && qy >= 0 && qx < width && qy < height && depth[q] > 0 && 1.0f / depth[q] > best)
                    best = 1.0f / depth[q];
            }
            w[i] = best;
        }
}

sc_status sc_warp_prepare(const uint8_t *rgba, const float *depth, int width, int height,
                          const sc_warp_setup *setup, sc_warp_quadtree_gpu *gpu, sc_warp_prepared *out,
                          sc_error *err)
{
    memset(out, 0, sizeof *out);
    out->width = width, out->height = height, out->rgba = rgba;
    const size_t n = (size_t)width * (size_t)height;
    out->w = malloc(n * sizeof(float));
    if (!out->w || sc_warp_pyramid_init(&out->tree, width, height))
        return sc_warp_prepared_free(out),
               sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a %dx%d warp", width, height);
    for (size_t i = 0; i < n; ++i)
        out->w[i] = depth[i] > 0 ? 1.0f / depth[i] : 0.0f;
    dilate_silhouettes(depth, width, height, setup->fragment_first, out->w);
    const double t0 = sc_clock_now();
    if (gpu) {
        sc_status st = sc_warp_quadtree_gpu_build(gpu, out->w, &setup->params, setup->reduction, err);
        if (st == SC_OK)
            st = sc_warp_quadtree_gpu_read(gpu, err);
        if (st != SC_OK)
            return sc_warp_prepared_free(out), st;
        memcpy(out->tree.nodes, gpu->layout.nodes, sizeof(sc_warp_node) * out->tree.count);
    } else
        sc_warp_build_quadtree(out->w, &setup->params, setup->reduction, &out->tree);
    out->quadtree_ms = 1e3 * (sc_clock_now() - t0);
    if (gpu && setup->grid_gpu && !setup->options.rubber_sheets) {
        sc_status st = sc_warp_grid_gpu_build(setup->grid_gpu, gpu, setup->reduction, setup->irregular,
                                              &setup->params, setup->tolerance, err);
        if (st == SC_OK)
            st = sc_warp_grid_gpu_read(setup->grid_gpu, &out->grid, err);
        if (st != SC_OK)
            sc_warp_prepared_free(out);
        return st;
    }
    if (setup->options.rubber_sheets ? sc_warp_grid_pixels(width, height, &out->grid)
                                     : sc_warp_grid_build(&out->tree, setup->reduction, setup->irregular,
                                                          &setup->params, setup->tolerance, &out->grid))
        return sc_warp_prepared_free(out),
               sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory building the %dx%d warp grid",
                            width, height);
    return SC_OK;
}

void sc_warp_prepared_free(sc_warp_prepared *p)
{
    if (!p)
        return;
    free(p->w);
    sc_warp_pyramid_free(&p->tree);
    sc_warp_grid_free(&p->grid);
    memset(p, 0, sizeof *p);
}
