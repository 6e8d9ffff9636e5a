/* splinecast bench warp — thesis §6.7: Table 6.1 / Fig. 6.12-6.13 (per reduction: warp-grid
 * triangles, quadtree time in C and GLSL, warp time, PSNR and SSIM of the warped eyes against the
 * rendered ones), Table 6.2 (hole filling: rubber sheets, stretch inpainting, ours) and warp vs
 * render time of one eye, all measured in one run on the same scenes. Cyclops strategy: the centre
 * view warped to both eyes. Scenes: a CAD assembly of corpus IGES parts (bundled samples when
 * ../shared/data is absent), the hairball tube tangle and the glass-window gallery of
 * src/render/mesh/stress_scene.c — the hairball opaque like the thesis's (Fig. 6.11b: the grid's worst
 * case is the G-buffer's depth discontinuities), the gallery furnished (furnish_gallery); Fig. 6.7
 * (transparent fragments: opaque-only warp, warp with the transparent depth, A-buffer ray casting). */
#include "bench/bench_emit.h"
#include "bench/svg_bars.h"
#include "core/clock.h"
#include "core/error.h"
#include "render/frame.h"
#include "render/image_metrics.h"
#include "render/mesh/stress_scene.h"
#include "render/warp/stereo_stress.h"

#include "splinecast/sc_bench.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { N_GRIDS = 4, N_FILLS = 3, N_TRANSPARENCY = 4, MAX_PARTS = 8, N_TABLES = 7, N_SIZES = 4 };

/* The corpus parts of the CAD scene (those present are used) and the bundled fallback. */
static const char *const k_corpus_parts[] = {"BIGES.igs",
                                             "hammer.iges",
                                             "OCC26138_Torus.igs",
                                             "PRO20359-L1.igs",
                                             "Disc.igs",
                                             "OCC8842_cylinder_CATIA.igs",
                                             NULL};
static const char *const k_sample_parts[] = {"samples/bracket.igs", "samples/vase.igs", "samples/torus.igs",
                                             "samples/trimtest.igs", NULL};

/* A scene the pipeline can render: the public renderer (CAD) or an internal frame (stress). */
typedef struct bench_scene {
    char name[32];
    sc_camera camera;
    /* public */
    sc_renderer *renderer;
    sc_renderer_desc rdesc;
    sc_scene *scene;
    sc_stereo_public_renderer pub; /* the three above, as the pipeline's callback takes them */
    /* stress */
    sc_gpu_context *gpu;
    sc_stress_scene stress;
    sc_stereo_stress_renderer stress_renderer;
} bench_scene;

/* The gallery room as the thesis's Sponza galleries: opaque mullions between the panes of every
 * window row and pedestals on the floor between the rows, seen through the glass (they occlude
 * what is behind them, so the warps uncover background inside the image, not only at its border). */
static sc_status furnish_gallery(sc_stress_scene *s, sc_error *err)
{
    const sc_constant_material wood = {{0.45f, 0.3f, 0.2f}, 1.0f, 0.7f, 0.0f},
                               stone = {{0.6f, 0.6f, 0.62f}, 1.0f, 0.9f, 0.0f};
    enum { ROWS = 8 };
    sc_status st = SC_OK;
    for (int r = 0; st == SC_OK && r < ROWS; ++r) {
        /* the row's z and tilt as sc_stress_gallery places them; the gaps between its 3 windows */
        const double zc = -1.0 - 6.5 * (r + 1) / (ROWS + 1), tilt = 0.12 * ((r % 3) - 1);
        for (int g = 0; st == SC_OK && g < 2; ++g) {
            const double x0 = -0.75 + 1.25 * g, z = zc + tilt * (x0 + 0.075);
            st = sc_stress_scene_add_box(s, sc_v3(x0, 0.0, z - 0.04), sc_v3(x0 + 0.15, 2.8, z + 0.04), wood,
                                         err);
        }
    }
    static const double pedestals[4][3] = {
        {-1.2, 0.9, -2.6}, {1.1, 0.6, -3.4}, {-0.3, 1.1, -4.9}, {0.9, 0.8, -6.1}};
    for (int i = 0; st == SC_OK && i < 4; ++i) {
        const double *p = pedestals[i];
        st = sc_stress_scene_add_box(s, sc_v3(p[0] - 0.25, 0.0, p[2] - 0.25),
                                     sc_v3(p[0] + 0.25, p[1], p[2] + 0.25), stone, err);
    }
    return st;
}

/* The CAD assembly: each part scaled to a unit bounding sphere, placed along a diagonal row
 * that recedes from the iso view so that parts occlude each other. */
static sc_status cad_scene(bench_scene *s, const sc_bench_warp_desc *d, int w, int h, FILE *log,
                           sc_error *err)
{
    sc_status st = sc_scene_create(NULL, &s->scene, err);
    const char *data = getenv("SC_DATA_DIR") ? getenv("SC_DATA_DIR") : "../shared/data";
    int parts = 0;
    char path[1024];
    for (int pass = 0; st == SC_OK && pass < 2 && !parts; ++pass)
        for (int i = 0; st == SC_OK && parts < MAX_PARTS; ++i) {
            const char *file = d->n_files  ? (i < d->n_files ? d->files[i] : NULL)
                               : pass == 0 ? k_corpus_parts[i]
                                           : k_sample_parts[i];
            if (!file)
                break;
            if (!d->n_files && pass == 0)
                snprintf(path, sizeof path, "%s/iges/%s", data, file);
            else
                snprintf(path, sizeof path, "%s", file);
            sc_error e = {0};
            sc_object_id id = 0;
            sc_object_info info;
            if (sc_scene_add(s->scene, &(sc_object_desc){.file = path}, &id, &e) != SC_OK ||
                sc_scene_object_info(s->scene, id, &info, &e) != SC_OK) {
                fprintf(log, "bench warp: %s skipped: %s\n", path, e.message);
                if (id)
                    sc_scene_remove(s->scene, id, NULL);
                continue;
            }
            const sc_vec3 lo = info.bounds.min, hi = info.bounds.max;
            const double r = 0.5 * sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) +
                                        (hi.z - lo.z) * (hi.z - lo.z));
            const double k = r > 0 ? 1.0 / r : 1.0;
            const double cx = 0.5 * (lo.x + hi.x), cy = 0.5 * (lo.y + hi.y), cz = 0.5 * (lo.z + hi.z);
            const double px = 1.1 * (parts % 3) - 1.1, py = 1.3 * (parts / 3) - 0.6 * (parts % 3), pz = 0.0;
            sc_object_desc od = {.file = path};
            const double t[16] = {k, 0, 0, px - k * cx, 0, k, 0, py - k * cy,
                                  0, 0, k, pz - k * cz, 0, 0, 0, 1};
            memcpy(od.transform, t, sizeof t);
            if (sc_scene_update(s->scene, id, &od, &e) != SC_OK) {
                fprintf(log, "bench warp: %s skipped: %s\n", path, e.message);
                sc_scene_remove(s->scene, id, NULL);
                continue;
            }
            ++parts;
        }
    if (st == SC_OK && !parts)
        return sc_error_set(err, SC_ERR_IO, NULL, 0, -1, "bench warp: no CAD part could be imported");
    snprintf(s->name, sizeof s->name, "CAD (%d parts)", parts);
    sc_box3 box;
    if (st == SC_OK)
        st = sc_scene_bounds(s->scene, &box, err);
    if (st == SC_OK)
        st = sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, w, h, &s->camera, err);
    if (st == SC_OK)
        sc_camera_fit_bounds(&s->camera, box);
    s->rdesc = (sc_renderer_desc){.width = w, .height = h};
    if (st == SC_OK)
        st = sc_renderer_create(s->gpu, &s->rdesc, &s->renderer, err);
    s->pub = (sc_stereo_public_renderer){s->renderer, &s->rdesc, s->scene};
    return st;
}

/* The view a warp starts from, rendered once and handed to every warp of it: the bench's runs of
 * one scene differ only in the warp (grid, fill, transparency), and a CAD render costs seconds on
 * llvmpipe at 1080p. Keyed by the camera; the eye renders of the ground truth (no depth asked)
 * pass through. */
typedef struct render_cache {
    sc_stereo_render_fn fn;
    void *user;
    sc_camera camera;
    int valid;
    uint8_t *rgba;
    float *depth;
    sc_warp_fragments frags;
} render_cache;

static void cache_clear(render_cache *c)
{
    free(c->rgba), free(c->depth);
    sc_warp_fragments_free(&c->frags);
    c->rgba = NULL, c->depth = NULL, c->valid = 0;
}

static int same_vec(sc_vec3 a, sc_vec3 b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

static int same_camera(const sc_camera *a, const sc_camera *b)
{
    return same_vec(a->eye, b->eye) && same_vec(a->target, b->target) && same_vec(a->up, b->up) &&
           a->fov_y_deg == b->fov_y_deg && a->near_plane == b->near_plane && a->far_plane == b->far_plane &&
           a->width == b->width && a->height == b->height && a->projection == b->projection &&
           a->ortho_height == b->ortho_height;
}

/* A deep copy of a's arrays into b (b's own are not freed). Returns 0, or -1 out of memory. */
static sc_status cached_render(void *user, const sc_camera *camera, uint8_t *rgba, float *depth,
                               sc_warp_fragments *frags, sc_error *err)
{
    render_cache *c = user;
    if (!depth || !frags)
        return c->fn(c->user, camera, rgba, depth, frags, err);
    const size_t n = (size_t)camera->width * (size_t)camera->height;
    if (c->valid && same_camera(&c->camera, camera)) {
        memcpy(rgba, c->rgba, 4 * n), memcpy(depth, c->depth, sizeof(float) * n);
        return sc_warp_fragments_copy(&c->frags, frags)
                   ? sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory")
                   : SC_OK;
    }
    cache_clear(c);
    sc_status st = c->fn(c->user, camera, rgba, depth, frags, err);
    if (st != SC_OK)
        return st;
    c->rgba = malloc(4 * n), c->depth = malloc(sizeof(float) * n);
    if (!c->rgba || !c->depth || sc_warp_fragments_copy(frags, &c->frags))
        return cache_clear(c), sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    memcpy(c->rgba, rgba, 4 * n), memcpy(c->depth, depth, sizeof(float) * n);
    c->camera = *camera, c->valid = 1;
    return SC_OK;
}

static double psnr_pair(const sc_stereo_pair *a, const sc_stereo_pair *b)
{
    const size_t n = (size_t)a->width * (size_t)a->height;
    return 0.5 * (sc_image_psnr(sc_image_rmse_rgba8(a->left, b->left, n)) +
                  sc_image_psnr(sc_image_rmse_rgba8(a->right, b->right, n)));
}

static double ssim_pair(const sc_stereo_pair *a, const sc_stereo_pair *b, float *la, float *lb)
{
    const size_t n = (size_t)a->width * (size_t)a->height;
    double s = 0;
    for (int e = 0; e < 2; ++e) {
        sc_image_luma_rgba8(e ? a->right : a->left, n, la);
        sc_image_luma_rgba8(e ? b->right : b->left, n, lb);
        s += 0.5 * sc_image_ssim(la, lb, a->width, a->height);
    }
    return s;
}

/* Both eyes rendered, sep times the convergence distance (the camera's target distance) apart. */
static sc_stereo_desc truth_desc(const sc_camera *c, double sep)
{
    const double dx = c->target.x - c->eye.x, dy = c->target.y - c->eye.y, dz = c->target.z - c->eye.z;
    return (sc_stereo_desc){.eye_separation = sep * sqrt(dx * dx + dy * dy + dz * dz),
                            .warp = SC_STEREO_WARP_NONE};
}

/* Per scene and reduction, what the Fig. 6.12/6.13 plot shows. */
typedef struct grid_figure {
    double triangles[N_GRIDS], ms[N_GRIDS][3]; /* quadtree C, grid, warp ms per eye */
} grid_figure;

/* The sweeps of the matched-quality tables: Didyk's disparity threshold and the irregular grid's
 * bending tolerance, both in disparity pixels (the defaults are 1 and 0.25). */
static const float k_didyk_ranges[] = {0.5f, 1, 2, 4, 8}, k_tolerances[] = {0.125f, 0.25f, 0.5f, 1, 2, 4};
enum {
    N_RANGES = sizeof k_didyk_ranges / sizeof k_didyk_ranges[0],
    N_TOLERANCES = sizeof k_tolerances / sizeof k_tolerances[0]
};

/* Didyk's grid over its thresholds and the irregular grid over its tolerances against the
 * ground truth (table 4), and per Didyk threshold the fewest irregular triangles whose PSNR is
 * within 0.1 dB of it or better (table 5). */
static sc_status matched_quality(bench_scene *s, render_cache *cache, const sc_stereo_desc *base,
                                 const sc_stereo_pair *truth, float *la, float *lb, FILE *out, FILE *log,
                                 FILE *sweep, FILE *matched, sc_error *err)
{
    double tris[2][N_TOLERANCES], psnr[2][N_TOLERANCES];
    sc_status st = SC_OK;
    for (int g = 0; st == SC_OK && g < 2; ++g)
        for (int i = 0; st == SC_OK && i < (g ? N_TOLERANCES : N_RANGES); ++i) {
            sc_stereo_desc d = *base;
            d.warp = SC_STEREO_WARP_CYCLOPS;
            d.grid = g ? SC_STEREO_GRID_IRREGULAR : SC_STEREO_GRID_DIDYK;
            if (g)
                d.tolerance = k_tolerances[i];
            else
                d.didyk_range = k_didyk_ranges[i];
            sc_stereo_pair pair;
            st = sc_stereo_run(&s->camera, &d, cached_render, cache, &pair, err);
            if (st != SC_OK)
                break;
            tris[g][i] = (double)pair.stats.triangles / 2, psnr[g][i] = psnr_pair(&pair, truth);
            const double q = ssim_pair(&pair, truth, la, lb);
            fprintf(sweep, "| %s | %s | %.3g | %.0f | %.2f | %.4f |\n", s->name,
                    g ? "irregular grid, bending tolerance" : "Didyk min/max, disparity threshold",
                    g ? k_tolerances[i] : k_didyk_ranges[i], tris[g][i], psnr[g][i], q);
            sc_bench_emit(out, log, "%s, %s %.3g px: %.0f triangles per eye, PSNR %.2f dB\n", s->name,
                          g ? "irregular grid, tolerance" : "Didyk, threshold",
                          g ? k_tolerances[i] : k_didyk_ranges[i], tris[g][i], psnr[g][i]);
            sc_stereo_pair_free(&pair);
        }
    for (int i = 0; st == SC_OK && i < N_RANGES; ++i) {
        int best = -1;
        for (int j = 0; j < N_TOLERANCES; ++j)
            if (psnr[1][j] >= psnr[0][i] - 0.1 && (best < 0 || tris[1][j] < tris[1][best]))
                best = j;
        if (best < 0)
            fprintf(matched, "| %s | %.3g | %.0f | %.2f | none within 0.1 dB | | | |\n", s->name,
                    k_didyk_ranges[i], tris[0][i], psnr[0][i]);
        else
            fprintf(matched, "| %s | %.3g | %.0f | %.2f | %.3g | %.0f | %.2f | %.3f |\n", s->name,
                    k_didyk_ranges[i], tris[0][i], psnr[0][i], k_tolerances[best], tris[1][best],
                    psnr[1][best], tris[1][best] / tris[0][i]);
    }
    return st;
}

/* One scene's rows of the tables. */
static sc_status measure(bench_scene *s, render_cache *cache, double sep, FILE *out, FILE *log,
                         char *rows[N_TABLES], size_t len[N_TABLES], grid_figure *fig, sc_error *err)
{
    const sc_stereo_render_fn fn = cached_render;
    void *const user = cache;
    FILE *t[N_TABLES];
    for (int k = 0; k < N_TABLES; ++k)
        t[k] = open_memstream(&rows[k], &len[k]);
    const sc_stereo_desc base = truth_desc(&s->camera, sep);
    sc_stereo_pair truth = {0}, pair = {0};
    const size_t n = (size_t)s->camera.width * (size_t)s->camera.height;
    float *la = malloc(sizeof(float) * n), *lb = malloc(sizeof(float) * n);
    sc_status st = la && lb ? sc_stereo_run(&s->camera, &base, fn, user, &truth, err)
                            : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    const double render_eye = truth.stats.render_ms / 2;
    static const char *const grid_names[N_GRIDS] = {"Didyk min/max", "cross kernel", "partial cross kernel",
                                                    "irregular grid"};
    static const sc_stereo_grid grids[N_GRIDS] = {SC_STEREO_GRID_DIDYK, SC_STEREO_GRID_CROSS,
                                                  SC_STEREO_GRID_PARTIAL_CROSS, SC_STEREO_GRID_IRREGULAR};
    double warp_eye = 0, layer_eye = 0, didyk_tris = 0;
    for (int g = 0; st == SC_OK && g < N_GRIDS; ++g) {
        sc_stereo_desc d = base;
        d.warp = SC_STEREO_WARP_CYCLOPS, d.grid = grids[g];
        st = sc_stereo_run(&s->camera, &d, fn, user, &pair, err);
        if (st != SC_OK)
            break;
        const sc_stereo_stats c = pair.stats;
        const double p = psnr_pair(&pair, &truth), q = ssim_pair(&pair, &truth, la, lb);
        sc_stereo_pair_free(&pair);
        d.gpu_quadtree = true;
        st = sc_stereo_run(&s->camera, &d, fn, user, &pair, err);
        if (st != SC_OK)
            break;
        if (pair.stats.cells != c.cells)
            sc_bench_emit(out, log, "bench warp: %s, %s: GLSL grid %zu cells, C grid %zu\n", s->name,
                          grid_names[g], pair.stats.cells, c.cells);
        const double tris = (double)c.triangles / 2;
        if (g == 0)
            didyk_tris = tris;
        fprintf(t[6], "| %s | %s | %zu | %zu | %zu | %zu | %zu |\n", s->name, grid_names[g], c.cells,
                c.tile_cells, c.background_cells, c.pixel_cells,
                c.cells - c.tile_cells - c.background_cells - c.pixel_cells);
        fig->triangles[g] = tris, fig->ms[g][0] = c.quadtree_ms,
        fig->ms[g][1] = c.preprocess_ms - c.quadtree_ms;
        fig->ms[g][2] = c.warp_ms / 2;
        fprintf(t[0], "| %s | %s | %.0f | %.3f | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %.4f |\n", s->name,
                grid_names[g], tris, didyk_tris > 0 ? tris / didyk_tris : 0, c.quadtree_ms,
                pair.stats.quadtree_ms, c.preprocess_ms - c.quadtree_ms,
                pair.stats.preprocess_ms - pair.stats.quadtree_ms, c.warp_ms / 2, p, q);
        sc_bench_emit(out, log, "%s, %s: %.0f triangles per eye, PSNR %.2f dB, SSIM %.4f\n", s->name,
                      grid_names[g], tris, p, q);
        if (g == N_GRIDS - 1)
            warp_eye = (c.preprocess_ms + c.warp_ms + c.fill_ms) / 2,
            layer_eye = (c.shade_ms + c.raycast_ms) / 2;
        sc_stereo_pair_free(&pair);
    }
    static const char *const fill_names[N_FILLS] = {"rubber sheets", "stretch inpainting",
                                                    "depth-aware pyramid"};
    static const sc_stereo_fill fills[N_FILLS] = {SC_STEREO_FILL_RUBBER_SHEETS, SC_STEREO_FILL_STRETCH,
                                                  SC_STEREO_FILL_PYRAMID};
    for (int f = 0; st == SC_OK && f < N_FILLS; ++f) {
        sc_stereo_desc d = base;
        d.warp = SC_STEREO_WARP_CYCLOPS, d.fill = fills[f];
        st = sc_stereo_run(&s->camera, &d, fn, user, &pair, err);
        if (st != SC_OK)
            break;
        const double p = psnr_pair(&pair, &truth), q = ssim_pair(&pair, &truth, la, lb);
        fprintf(t[1], "| %s | %s | %ld | %.2f | %.4f | %.1f |\n", s->name, fill_names[f],
                pair.stats.holes / 2, p, q, pair.stats.fill_ms / 2);
        sc_bench_emit(out, log, "%s, %s: PSNR %.2f dB, SSIM %.4f\n", s->name, fill_names[f], p, q);
        sc_stereo_pair_free(&pair);
    }
    static const char *const transparency_names[N_TRANSPARENCY] = {
        "opaque-only warp (Fig. 6.7c)", "warp with transparent depth (6.7d)",
        "A-buffer ray casting, source-view colours", "A-buffer ray casting (6.7e)"};
    static const sc_stereo_transparency transparencies[N_TRANSPARENCY] = {
        SC_STEREO_TRANSPARENCY_OPAQUE_DEPTH, SC_STEREO_TRANSPARENCY_NEAREST_DEPTH,
        SC_STEREO_TRANSPARENCY_RAYCAST, SC_STEREO_TRANSPARENCY_RAYCAST};
    for (int m = 0; st == SC_OK && m < N_TRANSPARENCY; ++m) {
        sc_stereo_desc d = base;
        d.warp = SC_STEREO_WARP_CYCLOPS, d.transparency = transparencies[m], d.source_shading = m == 2;
        st = sc_stereo_run(&s->camera, &d, fn, user, &pair, err);
        if (st != SC_OK)
            break;
        const double p = psnr_pair(&pair, &truth), q = ssim_pair(&pair, &truth, la, lb);
        const sc_stereo_stats c = pair.stats;
        double glsl_ms = 0;
        if (d.transparency == SC_STEREO_TRANSPARENCY_RAYCAST) {
            sc_stereo_pair_free(&pair);
            d.gpu_raycast = true;
            st = sc_stereo_run(&s->camera, &d, fn, user, &pair, err);
            if (st != SC_OK)
                break;
            glsl_ms = pair.stats.raycast_ms / 2;
        }
        fprintf(t[3], "| %s | %s | %zu | %.2f | %.4f | %.1f | %.1f | %.1f | %.1f |\n", s->name,
                transparency_names[m], c.fragments, p, q, c.shade_ms / 2, c.raycast_ms / 2, glsl_ms,
                c.raycast_steps > 0 ? (double)c.raycast_steps / (2.0 * (double)n) : 0.0);
        sc_bench_emit(out, log, "%s, %s: PSNR %.2f dB, SSIM %.4f\n", s->name, transparency_names[m], p, q);
        sc_stereo_pair_free(&pair);
    }
    if (st == SC_OK)
        fprintf(t[2], "| %s | %.1f | %.1f | %.1f | %.1f | %.3f |\n", s->name, render_eye, warp_eye, layer_eye,
                warp_eye + layer_eye, render_eye > 0 ? (warp_eye + layer_eye) / render_eye : 0);
    if (st == SC_OK)
        st = matched_quality(s, cache, &base, &truth, la, lb, out, log, t[4], t[5], err);
    for (int k = 0; k < N_TABLES; ++k)
        fclose(t[k]);
    sc_stereo_pair_free(&truth);
    free(la), free(lb);
    if (st != SC_OK)
        sc_error_prefix(err, "bench warp, %s", s->name);
    return st;
}

/* Fig. 6.15: the resolutions and the per-eye stage times of one size. */
static const int k_sizes[N_SIZES][2] = {{1280, 720}, {1920, 1080}, {2560, 1440}, {3840, 2160}};
static const char *const k_stages[5] = {"quadtree", "grid", "warp", "hole filling", "ray casting"};
typedef struct scaling_figure {
    double ms[N_SIZES][5];        /* irregular grid, ms per eye of each stage (k_stages) */
    double triangles[N_SIZES][2]; /* Didyk, irregular */
} scaling_figure;

/* The scene at each size of Fig. 6.15 (the same view, more pixels): Didyk and the irregular grid,
 * triangles per eye and ms per eye of each warp stage (quadtree and grid once per source view,
 * halved: the cyclops warp serves two eyes). */
static sc_status scaling(bench_scene *s, sc_stereo_render_fn fn, void *user, double sep, FILE *out, FILE *log,
                         FILE *rows, scaling_figure *fig, sc_error *err)
{
    sc_status st = SC_OK;
    for (int z = 0; st == SC_OK && z < N_SIZES; ++z) {
        render_cache cache = {.fn = fn, .user = user};
        sc_camera cam = s->camera;
        cam.width = k_sizes[z][0], cam.height = k_sizes[z][1];
        for (int g = 0; st == SC_OK && g < 2; ++g) {
            sc_stereo_desc d = truth_desc(&cam, sep);
            d.warp = SC_STEREO_WARP_CYCLOPS, d.grid = g ? SC_STEREO_GRID_IRREGULAR : SC_STEREO_GRID_DIDYK;
            sc_stereo_pair pair;
            sc_error e = {0};
            st = sc_stereo_run(&cam, &d, cached_render, &cache, &pair, &e);
            if (st == SC_ERR_BUDGET) { /* as in sc_bench_warp_run: the A-buffer outgrew one SSBO */
                fprintf(rows, "| %s | %dx%d | skipped: %s |\n", s->name, cam.width, cam.height, e.message);
                st = SC_OK;
                break;
            }
            if (st != SC_OK && err)
                *err = e;
            if (st != SC_OK)
                break;
            const sc_stereo_stats c = pair.stats;
            const double ms[5] = {c.quadtree_ms / 2, (c.preprocess_ms - c.quadtree_ms) / 2, c.warp_ms / 2,
                                  c.fill_ms / 2, c.raycast_ms / 2};
            const double tris = (double)c.triangles / 2;
            fig->triangles[z][g] = tris;
            if (g)
                memcpy(fig->ms[z], ms, sizeof ms);
            fprintf(rows, "| %s | %dx%d | %s | %.0f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", s->name,
                    cam.width, cam.height, g ? "irregular grid" : "Didyk min/max", tris, ms[0], ms[1], ms[2],
                    ms[3], ms[4], ms[0] + ms[1] + ms[2] + ms[3] + ms[4]);
            sc_bench_emit(out, log, "%s, %dx%d, %s: %.0f triangles per eye\n", s->name, cam.width, cam.height,
                          g ? "irregular grid" : "Didyk min/max", tris);
            sc_stereo_pair_free(&pair);
        }
        cache_clear(&cache);
    }
    if (st != SC_OK)
        sc_error_prefix(err, "bench warp, scaling, %s", s->name);
    return st;
}

static void write_grid_svg(const char *path, const bench_scene *scenes, const grid_figure *figs, int w, int h,
                           FILE *log)
{
    FILE *f = sc_svg_open(path, 860, 320, log);
    if (!f)
        return;
    static const char *const grids[N_GRIDS] = {"Didyk", "cross", "partial cross", "irregular"};
    const char *names[3];
    double tris[3 * N_GRIDS], ms[3 * N_GRIDS];
    for (int k = 0; k < 3; ++k) {
        names[k] = scenes[k].name;
        for (int g = 0; g < N_GRIDS; ++g)
            tris[k * N_GRIDS + g] = figs[k].triangles[g],
                               ms[k * N_GRIDS + g] = figs[k].ms[g][0] + figs[k].ms[g][1] + figs[k].ms[g][2];
    }
    char t1[96], t2[96];
    snprintf(t1, sizeof t1, "Fig. 6.13: warp-grid triangles per eye, %dx%d", w, h);
    snprintf(t2, sizeof t2, "Fig. 6.12: quadtree + grid + warp ms per eye (C), %dx%d", w, h);
    sc_svg_bars_panel(f, 0, 0, 430, 320,
                      &(sc_svg_bars){t1, "triangles per eye", 3, N_GRIDS, names, grids, tris, NULL, 0});
    sc_svg_bars_panel(f, 430, 0, 430, 320,
                      &(sc_svg_bars){t2, "ms per eye", 3, N_GRIDS, names, grids, ms, NULL, 0});
    sc_svg_close(f);
}

static void write_scaling_svg(const char *path, const bench_scene *scenes, const scaling_figure *figs,
                              FILE *log)
{
    FILE *f = sc_svg_open(path, 860, 340, log);
    if (!f)
        return;
    static const char *const sizes[N_SIZES] = {"720p", "1080p", "1440p", "4K"};
    for (int k = 0; k < 2; ++k) {
        char title[96], notes[N_SIZES][32];
        const char *note_ptr[N_SIZES];
        for (int z = 0; z < N_SIZES; ++z)
            snprintf(notes[z], sizeof notes[z], "%.0f tris", figs[k].triangles[z][1]), note_ptr[z] = notes[z];
        snprintf(title, sizeof title, "Fig. 6.15: %s, irregular grid, ms per eye", scenes[k].name);
        sc_svg_bars_panel(f, 430 * k, 0, 430, 340,
                          &(sc_svg_bars){title, "ms per eye (C)", N_SIZES, 5, sizes, k_stages,
                                         &figs[k].ms[0][0], note_ptr, 1});
    }
    sc_svg_close(f);
}

sc_status sc_bench_warp_run(const sc_bench_warp_desc *desc, sc_error *err)
{
    const sc_bench_warp_desc zero = {0};
    const sc_bench_warp_desc *d = desc ? desc : &zero;
    const int w = d->width > 0 ? d->width : 512, h = d->height > 0 ? d->height : 288;
    const double sep = d->separation > 0 ? d->separation : 1.0 / 30;
    const int tubes = d->tubes > 0 ? d->tubes : 600;
    FILE *out = d->output.out ? d->output.out : stdout, *note = d->output.log ? d->output.log : stderr;
    char *buf = NULL;
    size_t len = 0;
    FILE *log = open_memstream(&buf, &len);
    if (!log)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    sc_gpu_context *gpu = NULL;
    sc_status st = sc_gpu_context_create(&(sc_gpu_desc){0}, &gpu, err);
    bench_scene scenes[3];
    memset(scenes, 0, sizeof scenes);
    for (int k = 0; k < 3; ++k)
        scenes[k].gpu = gpu;
    if (st == SC_OK)
        st = cad_scene(&scenes[0], d, w, h, note, err);
    if (st == SC_OK)
        st = sc_stress_hairball(&scenes[1].stress, tubes, 1.0f, 1, w, h, err);
    if (st == SC_OK)
        st = sc_stress_gallery(&scenes[2].stress, 8, 0.5f, w, h, err);
    if (st == SC_OK)
        st = furnish_gallery(&scenes[2].stress, err);
    for (int k = 1; st == SC_OK && k < 3; ++k) {
        scenes[k].camera = scenes[k].stress.camera;
        scenes[k].stress_renderer =
            (sc_stereo_stress_renderer){gpu, &scenes[k].stress, {.background = SC_FRAME_BACKGROUND}};
        snprintf(scenes[k].name, sizeof scenes[k].name, "%s", k == 1 ? "hairball (opaque)" : "gallery");
    }
    char *rows[3][N_TABLES] = {{0}}, *scale_rows = NULL;
    size_t lens[3][N_TABLES] = {{0}}, scale_len = 0;
    render_cache caches[3];
    grid_figure figs[3];
    scaling_figure scale_figs[2];
    memset(caches, 0, sizeof caches), memset(figs, 0, sizeof figs), memset(scale_figs, 0, sizeof scale_figs);
    for (int k = 0; k < 3; ++k)
        caches[k].fn = k ? sc_stereo_render_stress : sc_stereo_render_public;
    caches[0].user = &scenes[0].pub, caches[1].user = &scenes[1].stress_renderer;
    caches[2].user = &scenes[2].stress_renderer;
    if (st == SC_OK)
        sc_bench_emit(
            out, log,
            "GL renderer: %s; %dx%d per eye, eye separation %.4g of the convergence distance, cyclops warp; "
            "times are wall-clock ms of the CPU warp (C) and of the GLSL quadtree and grid passes with "
            "read-back\n\n",
            sc_gpu_context_caps(gpu)->renderer, w, h, sep);
    for (int k = 0; st == SC_OK && k < 3; ++k) {
        sc_error e = {0};
        st = measure(&scenes[k], &caches[k], sep, out, log, rows[k], lens[k], &figs[k], &e);
        cache_clear(&caches[k]);
        if (st == SC_ERR_BUDGET) { /* llvmpipe's largest SSBO caps the A-buffer: the gallery at 1080p */
            sc_bench_emit(out, log, "%s skipped: %s\n", scenes[k].name, e.message);
            for (int j = 0; j < N_TABLES; ++j)
                free(rows[k][j]), rows[k][j] = NULL;
            memset(&figs[k], 0, sizeof figs[k]);
            st = SC_OK;
        } else if (st != SC_OK && err)
            *err = e;
    }
    FILE *scale = d->scaling && st == SC_OK ? open_memstream(&scale_rows, &scale_len) : NULL;
    for (int k = 0; scale && st == SC_OK && k < 2; ++k)
        st = scaling(&scenes[k], caches[k].fn, caches[k].user, sep, out, log, scale, &scale_figs[k], err);
    if (scale)
        fclose(scale);
    if (st == SC_OK) {
        static const char *const headers[N_TABLES] = {
            "\nTable 6.1 / Fig. 6.12-6.13 — warp grids (pyramid hole filling; quadtree and grid C | GLSL "
            "with "
            "read-back, once per source view; grid ms include the opaque layer and min-max tree; warp ms per "
            "eye)\n\n| scene | reduction | triangles/eye | / Didyk | quadtree C ms | quadtree GLSL ms | grid "
            "C "
            "ms | grid GLSL ms | warp ms | PSNR dB | SSIM |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
            "\nTable 6.2 — hole filling (irregular grid)\n\n| scene | method | holes/eye | PSNR "
            "dB | "
            "SSIM | fill ms/eye |\n|---|---|---|---|---|---|\n",
            "\nWarp vs render, one eye (render: symmetric wider frustum + read-back; warp: quadtree + grid + "
            "warp + fill; layer: shading in the eye + A-buffer ray casting; all C, half the cyclops cost)\n\n"
            "| scene | render ms | warp ms | layer ms | warp + layer ms | (warp + layer) / render |\n"
            "|---|---|---|---|---|---|\n",
            "\nFig. 6.7 — transparent fragments (irregular grid, pyramid fill; ray casting ms per eye, C and "
            "GLSL "
            "with upload and read-back; steps: min-max quadtree traversal steps per pixel, C)\n\n| scene | "
            "method | "
            "A-buffer fragments | PSNR dB | SSIM | shading in the eye ms/eye | ray cast C ms/eye | ray cast "
            "GLSL "
            "ms/eye | steps/pixel |\n"
            "|---|---|---|---|---|---|---|---|---|\n",
            "\nWarp grids at matched quality — sweeps (pyramid fill; thresholds in disparity pixels; Didyk's "
            "default 1, the irregular grid's 0.25)\n\n| scene | grid, parameter | px | triangles/eye | PSNR "
            "dB | "
            "SSIM |\n|---|---|---|---|---|---|\n",
            "\nWarp grids at matched quality — per Didyk threshold, the irregular grid with the fewest "
            "triangles "
            "whose PSNR is at most 0.1 dB below Didyk's\n\n| scene | Didyk threshold px | Didyk triangles | "
            "Didyk PSNR dB | irregular tolerance px | irregular triangles | irregular PSNR dB | irregular / "
            "Didyk |\n|---|---|---|---|---|---|---|---|\n",
            "\nWarp grids — what the cells are (whole 32x32 tiles; other cells over background only; cells "
            "of 1-2 "
            "pixels on a surface: silhouettes and creases; the rest)\n\n| scene | reduction | cells | whole "
            "tiles | "
            "background only | 1-2 px on surfaces | other |\n|---|---|---|---|---|---|---|\n",
        };
        static const int order[N_TABLES] = {0, 6, 4, 5, 1, 2, 3}; /* the grid tables together */
        for (int i = 0; i < N_TABLES; ++i) {
            const int t = order[i];
            sc_bench_emit(out, log, "%s", headers[t]);
            for (int k = 0; k < 3; ++k)
                if (rows[k][t])
                    sc_bench_emit(out, log, "%s", rows[k][t]);
        }
    }
    if (st == SC_OK && scale_rows)
        sc_bench_emit(out, log,
                      "\nFig. 6.15 — resolution scaling (cyclops, pyramid fill, ray casting; ms per eye, C; "
                      "quadtree and grid are once per source view, halved)\n\n| scene | size | grid | "
                      "triangles/eye | quadtree ms | grid ms | warp ms | fill ms | ray cast ms | total ms |\n"
                      "|---|---|---|---|---|---|---|---|---|---|\n%s",
                      scale_rows);
    if (st == SC_OK && d->svg) {
        char path[1024];
        snprintf(path, sizeof path, "%s-grids.svg", d->svg);
        write_grid_svg(path, scenes, figs, w, h, note);
        sc_bench_emit(out, log, "\nPlot: %s\n", path);
        if (d->scaling) {
            snprintf(path, sizeof path, "%s-scaling.svg", d->svg);
            write_scaling_svg(path, scenes, scale_figs, note);
            sc_bench_emit(out, log, "Plot: %s\n", path);
        }
    }
    free(scale_rows);
    for (int k = 0; k < 3; ++k) {
        cache_clear(&caches[k]);
        for (int j = 0; j < N_TABLES; ++j)
            free(rows[k][j]);
        sc_renderer_destroy(scenes[k].renderer);
        sc_scene_destroy(scenes[k].scene);
        sc_stress_scene_free(&scenes[k].stress);
    }
    sc_gpu_context_destroy(gpu);
    fclose(log);
    if (st == SC_OK && d->output.append)
        st = sc_bench_append(
            d->output.append,
            d->scaling
                ? "bench warp (thesis Tables 6.1, 6.2, Figs. 6.7, 6.12-6.13, 6.15; grids at matched quality)"
                : "bench warp (thesis Tables 6.1, 6.2, Figs. 6.7, 6.12-6.13; grids at matched quality)",
            buf, d->output.argc, d->output.argv, err);
    free(buf);
    return st;
}
