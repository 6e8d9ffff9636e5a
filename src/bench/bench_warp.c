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

enum { N_GRIDS = 4, N_FILLS = 3, N_TRANSPARENCY = 4, MAX_PARTS = 8 };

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

/* One scene's rows of the three tables. */
static sc_status measure(bench_scene *s, sc_stereo_render_fn fn, void *user, double sep, FILE *out, FILE *log,
                         char *rows[4], size_t len[4], sc_error *err)
{
    FILE *t[4];
    for (int k = 0; k < 4; ++k)
        t[k] = open_memstream(&rows[k], &len[k]);
    const double dx = s->camera.target.x - s->camera.eye.x, dy = s->camera.target.y - s->camera.eye.y,
                 dz = s->camera.target.z - s->camera.eye.z;
    const double conv = sqrt(dx * dx + dy * dy + dz * dz);
    sc_stereo_desc base = {.eye_separation = sep * conv, .warp = SC_STEREO_WARP_NONE};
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
            fprintf(log, "bench warp: %s, %s: GLSL grid %zu cells, C grid %zu\n", s->name, grid_names[g],
                    pair.stats.cells, c.cells);
        const double tris = (double)c.triangles / 2;
        if (g == 0)
            didyk_tris = tris;
        fprintf(t[0], "| %s | %s | %.0f | %.3f | %.1f | %.1f | %.1f | %.1f | %.2f | %.4f |\n", s->name,
                grid_names[g], tris, didyk_tris > 0 ? tris / didyk_tris : 0, c.quadtree_ms,
                pair.stats.quadtree_ms, c.preprocess_ms - c.quadtree_ms, c.warp_ms / 2, p, q);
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
    for (int k = 0; k < 4; ++k)
        fclose(t[k]);
    sc_stereo_pair_free(&truth);
    free(la), free(lb);
    if (st != SC_OK)
        sc_error_prefix(err, "bench warp, %s", s->name);
    return st;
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
    char *rows[3][4] = {{0}};
    size_t lens[3][4] = {{0}};
    if (st == SC_OK)
        sc_bench_emit(
            out, log,
            "GL renderer: %s; %dx%d per eye, eye separation %.4g of the convergence distance, cyclops warp; "
            "times are wall-clock ms of the CPU warp (C) and of the GLSL quadtree pass with read-back\n\n",
            sc_gpu_context_caps(gpu)->renderer, w, h, sep);
    for (int k = 0; st == SC_OK && k < 3; ++k)
        st = measure(&scenes[k], k ? sc_stereo_render_stress : sc_stereo_render_public,
                     k ? (void *)&scenes[k].stress_renderer : &scenes[k].pub, sep, out, log, rows[k], lens[k],
                     err);
    if (st == SC_OK) {
        static const char *const headers[4] = {
            "\nTable 6.1 / Fig. 6.13 — warp grids (pyramid hole filling; quadtree C | GLSL, grid and warp ms "
            "per eye)\n\n| scene | reduction | triangles/eye | / Didyk | quadtree C ms | quadtree GLSL ms | "
            "grid ms "
            "| warp ms | PSNR dB | SSIM |\n|---|---|---|---|---|---|---|---|---|---|\n",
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
        };
        for (int t = 0; t < 4; ++t) {
            sc_bench_emit(out, log, "%s", headers[t]);
            for (int k = 0; k < 3; ++k)
                sc_bench_emit(out, log, "%s", rows[k][t]);
        }
    }
    for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 4; ++j)
            free(rows[k][j]);
        sc_renderer_destroy(scenes[k].renderer);
        sc_scene_destroy(scenes[k].scene);
        sc_stress_scene_free(&scenes[k].stress);
    }
    sc_gpu_context_destroy(gpu);
    fclose(log);
    if (st == SC_OK && d->output.append)
        st = sc_bench_append(d->output.append,
                             "bench warp (thesis Tables 6.1, 6.2, Fig. 6.7: A-buffer ray casting)", buf,
                             d->output.argc, d->output.argv, err);
    free(buf);
    return st;
}
