#include "render/warp/stereo_pipeline.h"

#include "core/clock.h"
#include "core/error.h"
#include "render/warp/raycast_gpu.h"
#include "render/warp/stereo_camera.h"
#include "render/warp/warp_fragments_view.h"
#include "render/warp/warp_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

sc_status sc_stereo_read_frame(const sc_frame *frame, uint8_t *rgba, float *depth, sc_warp_fragments *frags,
                               sc_error *err)
{
    int w = 0, h = 0;
    sc_frame_size(frame, &w, &h);
    const size_t n = (size_t)w * (size_t)h;
    sc_status st = sc_frame_read_rgba8(frame, rgba, 4 * n, err);
    if (st == SC_OK && depth)
        st = sc_frame_read_channel(frame, SC_CHANNEL_DEPTH, depth, n, err);
    if (st == SC_OK && frags)
        st = sc_warp_fragments_read(frame, frags, err);
    return st;
}

/* Renders a view (wider, then cropped: stereo_camera.h) into rgba and, when depth is not NULL,
 * its eye depth, when frags is not NULL its A-buffer; all view.camera.width x height. */
static sc_status render_view(sc_stereo_render_fn render, void *user, const sc_stereo_view *view,
                             uint8_t *rgba, float *depth, sc_warp_fragments *frags, sc_error *err)
{
    sc_camera wide;
    int crop = 0;
    sc_stereo_wide_camera(view, &wide, &crop);
    const size_t n = (size_t)wide.width * (size_t)wide.height;
    uint8_t *img = malloc(4 * n);
    float *dep = depth ? malloc(sizeof(float) * n) : NULL;
    sc_status st = SC_OK;
    if (!img || (depth && !dep))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading back a %dx%d eye",
                          wide.width, wide.height);
    if (st == SC_OK)
        st = render(user, &wide, img, dep, frags, err);
    if (st == SC_OK && frags && sc_warp_fragments_crop(frags, crop, view->camera.width))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory cropping the A-buffer");
    const int w = view->camera.width;
    for (int y = 0; st == SC_OK && y < view->camera.height; ++y) {
        memcpy(rgba + 4 * (size_t)y * (size_t)w, img + 4 * ((size_t)y * (size_t)wide.width + (size_t)crop),
               4 * (size_t)w);
        if (depth)
            memcpy(depth + (size_t)y * (size_t)w, dep + (size_t)y * (size_t)wide.width + (size_t)crop,
                   sizeof(float) * (size_t)w);
    }
    free(img), free(dep);
    return st;
}

/* Warps the rendered source (rgba, depth, its A-buffer frags) of view `from` to the eyes in `to`
 * (n of them). rgba and depth are the caller's scratch: they become the layer the grid warps. */
static sc_status warp_views(const sc_stereo_desc *desc, const sc_stereo_view *from, uint8_t *rgba,
                            float *depth, sc_warp_fragments *frags, const sc_stereo_view *to, uint8_t **out,
                            int n, sc_stereo_stats *stats, sc_error *err)
{
    const bool raycast = desc->transparency == SC_STEREO_TRANSPARENCY_RAYCAST;
    double t0 = sc_clock_now();
    sc_minmax_tree tree = {0};
    sc_raycast_gpu rgpu = {0};
    if (raycast) {
        sc_warp_fragments_opaque_layer(frags, depth, rgba);
        if (desc->gpu_raycast) {
            const sc_status s0 = sc_raycast_gpu_create(&rgpu, frags, err);
            if (s0 != SC_OK)
                return s0;
        } else if (sc_minmax_tree_build(frags, &tree))
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the min-max quadtree");
    } else if (desc->transparency == SC_STEREO_TRANSPARENCY_NEAREST_DEPTH) {
        sc_warp_fragments_nearest_depth(frags, depth);
    }
    stats->fragments = frags->count;
    const double layer_ms = 1e3 * (sc_clock_now() - t0);
    const int w = from->camera.width, h = from->camera.height;
    double M[2][16], dir[2][2], k = 0;
    for (int i = 0; i < n; ++i) {
        sc_stereo_warp_matrix(from, &to[i], M[i]);
        k = fmax(k, sc_stereo_disparity_scale(M[i], 0.5 * w, 0.5 * h, dir[i]));
    }
    static const sc_warp_reduction reductions[] = {SC_WARP_REDUCTION_PARTIAL_CROSS,
                                                   SC_WARP_REDUCTION_PARTIAL_CROSS, SC_WARP_REDUCTION_CROSS,
                                                   SC_WARP_REDUCTION_DIDYK};
    static const sc_hole_fill fills[] = {SC_HOLE_FILL_PYRAMID, SC_HOLE_FILL_STRETCH, SC_HOLE_FILL_STRETCH,
                                         SC_HOLE_FILL_NONE};
    sc_warp_quadtree_gpu gpu = {0};
    sc_warp_grid_gpu grid_gpu = {0};
    const sc_warp_setup setup = {
        .reduction = reductions[desc->grid],
        .params = {.k = (float)fmax(k, 1e-12), .epsilon = desc->epsilon, .didyk_range = desc->didyk_range},
        .tolerance = desc->tolerance,
        .irregular = desc->grid == SC_STEREO_GRID_IRREGULAR,
        .fill = fills[desc->fill],
        .options = {.rubber_sheets = desc->fill == SC_STEREO_FILL_RUBBER_SHEETS},
        .fragment_first = raycast ? frags->first : NULL,
        .grid_gpu = desc->gpu_quadtree ? &grid_gpu : NULL};
    sc_warp_prepared prep;
    sc_status st = desc->gpu_quadtree ? sc_warp_quadtree_gpu_create(&gpu, w, h, err) : SC_OK;
    if (st == SC_OK && desc->gpu_quadtree)
        st = sc_warp_grid_gpu_create(&grid_gpu, &gpu, err);
    t0 = sc_clock_now(); /* after the shader compilation, which is not preprocessing */
    if (st == SC_OK)
        st = sc_warp_prepare(rgba, depth, w, h, &setup, desc->gpu_quadtree ? &gpu : NULL, &prep, err);
    sc_warp_grid_gpu_destroy(&grid_gpu);
    sc_warp_quadtree_gpu_destroy(&gpu);
    if (st != SC_OK)
        return sc_minmax_tree_free(&tree), sc_raycast_gpu_destroy(&rgpu), st;
    stats->preprocess_ms += 1e3 * (sc_clock_now() - t0) + layer_ms;
    stats->quadtree_ms += prep.quadtree_ms;
    stats->cells = prep.grid.count;
    /* ray casting shades the layer and the fragments again in each eye (warp_fragments_view.h) */
    const bool reshade = raycast && !desc->source_shading && frags->surface;
    size_t kinds[SC_WARP_CELL_KINDS];
    sc_warp_grid_classify(&prep.grid, prep.w, w, kinds);
    stats->tile_cells = kinds[SC_WARP_CELL_TILE], stats->background_cells = kinds[SC_WARP_CELL_BACKGROUND];
    stats->pixel_cells = kinds[SC_WARP_CELL_PIXELS];
    sc_warp_target t = {w, h, NULL, malloc(sizeof(float) * (size_t)w * (size_t)h)};
    uint8_t *layer = reshade ? malloc(4 * (size_t)w * (size_t)h) : NULL;
    st = t.w && (layer || !reshade)
             ? SC_OK
             : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the warp target");
    for (int i = 0; st == SC_OK && i < n; ++i) {
        t.rgba = out[i];
        t0 = sc_clock_now();
        if (reshade) {
            sc_warp_fragments_view(frags, from, &to[i], NULL, prep.rgba, layer);
            if (desc->gpu_raycast)
                st = sc_raycast_gpu_upload_colours(&rgpu, err);
            stats->shade_ms += 1e3 * (sc_clock_now() - t0);
            t0 = sc_clock_now();
            if (st != SC_OK)
                break;
        }
        const sc_warp_source src = {w, h, reshade ? layer : prep.rgba, prep.w, &prep.tree};
        const size_t tris = sc_warp_grid_render(&src, &prep.grid, M[i], &setup.options, &t);
        const double t1 = sc_clock_now();
        const long holes = sc_hole_fill_run(&t, setup.fill, dir[i]);
        const double t2 = sc_clock_now();
        stats->warp_ms += 1e3 * (t1 - t0), stats->fill_ms += 1e3 * (t2 - t1);
        if (holes < 0)
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory filling holes");
        float inv[16];
        if (st == SC_OK && raycast && sc_raycast_inverse(M[i], inv))
            st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "stereo: the warp matrix is singular");
        if (st == SC_OK && raycast && desc->gpu_raycast)
            st = sc_raycast_gpu_run(&rgpu, inv, &t, err);
        else if (st == SC_OK && raycast) {
            sc_raycast_stats rs = {0};
            sc_abuffer_raycast(frags, &tree, inv, &t, &rs);
            stats->raycast_steps += rs.steps;
        }
        stats->raycast_ms += raycast ? 1e3 * (sc_clock_now() - t2) : 0;
        stats->holes += holes > 0 ? holes : 0, stats->triangles += tris;
    }
    free(t.w), free(layer);
    sc_warp_prepared_free(&prep);
    sc_minmax_tree_free(&tree);
    sc_raycast_gpu_destroy(&rgpu);
    return st;
}

sc_status sc_stereo_run(const sc_camera *camera, const sc_stereo_desc *desc, sc_stereo_render_fn render,
                        void *user, sc_stereo_pair *out, sc_error *err)
{
    static const sc_stereo_desc defaults = {0};
    const sc_stereo_desc *d = desc ? desc : &defaults;
    memset(out, 0, sizeof *out);
    if (camera->projection != SC_PROJECTION_PERSPECTIVE)
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1, "stereo needs a perspective camera");
    if ((unsigned)d->warp > SC_STEREO_WARP_ALTERNATE || (unsigned)d->grid > SC_STEREO_GRID_DIDYK ||
        (unsigned)d->fill > SC_STEREO_FILL_NONE ||
        (unsigned)d->transparency > SC_STEREO_TRANSPARENCY_NEAREST_DEPTH)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "stereo: unknown warp, grid, fill or transparency");
    const double dx = camera->target.x - camera->eye.x, dy = camera->target.y - camera->eye.y,
                 dz = camera->target.z - camera->eye.z;
    const double conv = d->convergence > 0 ? d->convergence : sqrt(dx * dx + dy * dy + dz * dz);
    const double sep = d->eye_separation != 0 ? d->eye_separation : conv / 30;
    if (!(conv > 0) || !(sep > 0) || !(sep < conv))
        return sc_error_set(
            err, SC_ERR_INVALID, NULL, 0, -1,
            "stereo: eye separation %g must be positive and below the convergence distance %g", sep, conv);
    const int w = camera->width, h = camera->height;
    const size_t n = (size_t)w * (size_t)h;
    sc_stereo_view eyes[2], centre = {*camera, 0};
    sc_stereo_eye_view(camera, -0.5 * sep, conv, &eyes[0]);
    sc_stereo_eye_view(camera, 0.5 * sep, conv, &eyes[1]);
    out->width = w, out->height = h;
    out->stats.shift_px[0] = (int)eyes[0].shift, out->stats.shift_px[1] = (int)eyes[1].shift;
    out->left = malloc(4 * n), out->right = malloc(4 * n);
    uint8_t *src = d->warp != SC_STEREO_WARP_NONE ? malloc(4 * n) : NULL;
    float *depth = d->warp != SC_STEREO_WARP_NONE ? malloc(sizeof(float) * n) : NULL;
    sc_status st = SC_OK;
    if (!out->left || !out->right || (d->warp != SC_STEREO_WARP_NONE && (!src || !depth)))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a %dx%d stereo pair", w, h);
    uint8_t *images[2] = {out->left, out->right};
    sc_warp_fragments frags = {0};
    const double t0 = sc_clock_now();
    if (st == SC_OK && d->warp == SC_STEREO_WARP_NONE) {
        for (int e = 0; e < 2 && st == SC_OK; ++e)
            st = render_view(render, user, &eyes[e], images[e], NULL, NULL, err);
        out->stats.render_ms = 1e3 * (sc_clock_now() - t0);
    } else if (st == SC_OK && d->warp == SC_STEREO_WARP_CYCLOPS) {
        st = render_view(render, user, &centre, src, depth, &frags, err);
        out->stats.render_ms = 1e3 * (sc_clock_now() - t0);
        if (st == SC_OK)
            st = warp_views(d, &centre, src, depth, &frags, eyes, images, 2, &out->stats, err);
    } else if (st == SC_OK) {
        st = render_view(render, user, &eyes[0], out->left, depth, &frags, err);
        out->stats.render_ms = 1e3 * (sc_clock_now() - t0);
        if (st == SC_OK)
            memcpy(src, out->left, 4 * n);
        if (st == SC_OK)
            st = warp_views(d, &eyes[0], src, depth, &frags, &eyes[1], &images[1], 1, &out->stats, err);
    }
    free(src), free(depth);
    sc_warp_fragments_free(&frags);
    if (st != SC_OK)
        sc_stereo_pair_free(out);
    return st;
}
