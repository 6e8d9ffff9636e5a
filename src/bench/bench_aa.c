/* splinecast bench aa — thesis Table 3.4 extended to silhouettes (issue #12 §1, #13 §2): image
 * quality and frame time of each anti-aliasing mode (none / fxaa / ss:2 / ss:4 / ssaa:2 / ssaa:4 /
 * coverage) on
 * four scenes: the top-view close-up of trimtest.igs (trim edges, the thesis's scene), the
 * sphere and torus samples and a corpus part (hammer.iges, skipped when ../shared/data is absent)
 * in the iso view (silhouettes). Every scene is compared with a K x K supersampled render of the
 * WHOLE image (default 16 x 16): the scene drawn at K times the size without AA and box-filtered
 * in linear light (image_metrics.h) — silhouettes, shading and trim edges alike. ss:k
 * supersamples only the trim classification (§3.5.4's "MSAA" baseline, Table 3.4), not
 * silhouettes; ssaa:k is whole-image supersampling (the frame at k x the size, box-filtered on the
 * GPU by render/downsample.h), the baseline for silhouettes.
 *   RMSE  over the R, G, B values of the final 8-bit image scaled to [0,1];
 *   PSNR  20 log10(1 / RMSE) dB;
 *   SSIM  Wang et al. 2004 on luma (src/render/image_metrics.c has window and constants);
 *   ms    GPU time of the frame's passes after the clear (geometry = estimation + tessellation
 *         with trimming, A-buffer resolve, composite, and FXAA or the SSAA downsample), median of
 *         `frames` frames after one warm-up frame; "x none" is that median over none's.
 * Crack filling is off: it is the same for every mode and would only add noise to the times.
 * The machine's 1-minute load average at the start and the end is printed with the tables: the
 * ms columns are only comparable within a run, and a loaded run says so.
 * `splinecast bench aa` (apps/splinecast/cmd_bench_aa.c) parses its arguments into the descriptor. */
#define _DEFAULT_SOURCE /* getloadavg */
#include "splinecast/sc_bench.h"

#include "bench/bench_median.h"
#include "core/error.h"
#include "io/png_write.h"
#include "model/model.h"
#include "render/frame.h"
#include "render/image_metrics.h"
#include "render/surface/surface_renderer.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_model.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct aa_mode {
    const char *name;
    sc_aa_mode aa;
    int samples;
    int supersample; /* the frame's whole-image supersampling (ssaa:k), 0 = off */
} aa_mode;

static const aa_mode k_modes[] = {
    {"none", SC_AA_NONE, 0, 0},         {"fxaa", SC_AA_FXAA, 0, 0},   {"ss:2", SC_AA_SUPERSAMPLE, 2, 0},
    {"ss:4", SC_AA_SUPERSAMPLE, 4, 0},  {"ssaa:2", SC_AA_NONE, 0, 2}, {"ssaa:4", SC_AA_NONE, 0, 4},
    {"coverage", SC_AA_COVERAGE, 0, 0},
};

/* The scenes: a model, its view and zoom; the first is the thesis's trim-edge close-up. */
typedef struct aa_scene {
    const char *name, *model, *view;
    double zoom;
} aa_scene;
enum { N_MODES = sizeof k_modes / sizeof k_modes[0] };

typedef struct aa_row {
    double rmse, psnr, ssim, ms;
} aa_row;

/* Renders one mode: the final RGBA8 image into rgba and the median frame time. */
static sc_status render_mode(sc_gpu_context *gpu, const sc_model *model, const sc_camera *cam,
                             const aa_mode *m, int frames, uint8_t *rgba, double *ms, sc_error *err)
{
    sc_frame *frame = NULL;
    sc_surface_renderer *surface = NULL;
    sc_frame_desc fd = {.width = cam->width,
                        .height = cam->height,
                        .no_fxaa = m->aa != SC_AA_FXAA,
                        .supersample = m->supersample,
                        .background = {0.92f, 0.93f, 0.95f},
                        /* without AA nothing is partial: the supersampled reference needs no pool
                         * of 4 fragments per pixel (it grows on overflow anyway) */
                        .abuffer_budget = m->aa == SC_AA_NONE ? 4096 : 0};
    sc_surface_renderer_desc sd = {.trim = SC_TRIM_KD, .aa = m->aa, .aa_samples = m->samples};
    double *t = calloc((size_t)(frames > 0 ? frames : 1), sizeof *t);
    sc_status st = t ? sc_frame_create(gpu, &fd, &frame, err)
                     : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        st = sc_surface_renderer_create(frame, model, &sd, &surface, err);
    if (st == SC_OK)
        st = sc_frame_add_geometry(frame, sc_surface_renderer_draw, surface, err);
    if (st == SC_OK) {
        sc_frame_set_camera(frame, cam);
        st = sc_frame_render(frame, err); /* warm-up: shader compilation, buffer growth */
    }
    for (int f = 0; st == SC_OK && f < frames; ++f) {
        st = sc_frame_render(frame, err);
        sc_pipeline *pl = sc_frame_pipeline(frame);
        for (int i = 0; st == SC_OK && i < sc_pipeline_pass_count(pl); ++i)
            if (sc_pipeline_pass_enabled(pl, i) && strcmp(sc_pipeline_pass_name(pl, i), "clear"))
                t[f] += sc_pipeline_pass_ms(pl, i);
    }
    if (st == SC_OK)
        st = sc_frame_read_color(frame, rgba, (size_t)cam->width * (size_t)cam->height * 4, err);
    if (st == SC_OK && frames > 0) {
        *ms = sc_bench_median(t, frames);
    }
    free(t);
    sc_surface_renderer_destroy(surface);
    sc_frame_destroy(frame);
    return st;
}

static aa_row compare(const uint8_t *img, const uint8_t *ref, int w, int h, double ms, float *la, float *lb)
{
    size_t n = (size_t)w * (size_t)h;
    aa_row r = {.ms = ms};
    r.rmse = sc_image_rmse_rgba8(img, ref, n);
    r.psnr = sc_image_psnr(r.rmse);
    sc_image_luma_rgba8(img, n, la);
    sc_image_luma_rgba8(ref, n, lb);
    r.ssim = sc_image_ssim(la, lb, w, h);
    return r;
}

static int mode_index(const char *name)
{
    int m = 0;
    while (m < N_MODES - 1 && strcmp(k_modes[m].name, name))
        ++m;
    return m;
}

static void print_table(FILE *f, const sc_bench_aa_desc *a, const aa_scene *sc, const aa_row *rows,
                        double ref_ms)
{
    fprintf(f,
            "| AA (%s, %s view, zoom %g, %dx%d) | RMSE | PSNR dB | SSIM | ms | x none |\n"
            "|---|---|---|---|---|---|\n",
            sc->name, sc->view, sc->zoom, a->size, a->size);
    for (int m = 0; m < N_MODES; ++m)
        fprintf(f, "| %s | %.6f | %.4f | %.5f | %.2f | %.2f |\n", k_modes[m].name, rows[m].rmse, rows[m].psnr,
                rows[m].ssim, rows[m].ms, rows[0].ms > 0 ? rows[m].ms / rows[0].ms : 0.0);
    fprintf(f, "| %dx%d supersampled (reference) | 0 | inf | 1 | %.2f | |\n\n", a->reference, a->reference,
            ref_ms);
    const aa_row *cov = &rows[mode_index("coverage")], *ss4 = &rows[mode_index("ssaa:4")];
    fprintf(f, "coverage against ssaa:4: %+.2f dB PSNR, %.2f x the time (target: >= 0 dB at < 0.5 x)\n\n",
            cov->psnr - ss4->psnr, ss4->ms > 0 ? cov->ms / ss4->ms : 0.0);
}

/* --dump: the mode's image and its error image beside it, DIR/<scene>-<mode>.png and
 * DIR/<scene>-<mode>-err.png: per pixel the largest channel difference to the reference times
 * 8, red where the image is brighter, blue where darker (to find where a mode loses PSNR). */
static sc_status dump_mode(const char *dir, const char *scene, const char *mode, const uint8_t *img,
                           const uint8_t *ref, int n, sc_error *err)
{
    char slug[64], path[1024];
    size_t k = 0;
    for (const char *c = strrchr(scene, ' ') ? strrchr(scene, ' ') + 1 : scene;
         *c && *c != '.' && k + 1 < sizeof slug; ++c)
        slug[k++] = *c;
    slug[k] = 0;
    snprintf(path, sizeof path, "%s/%s-%s.png", dir, slug, mode);
    sc_status st = sc_png_write(path, n, n, 4, img, true, err);
    size_t px = (size_t)n * (size_t)n;
    uint8_t *e = st == SC_OK ? malloc(px * 4) : NULL;
    if (st == SC_OK && !e)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    for (size_t i = 0; e && i < px; ++i) {
        int d = 0, sum = 0;
        for (int c = 0; c < 3; ++c) {
            int v = (int)img[4 * i + c] - (int)ref[4 * i + c];
            d = abs(v) > abs(d) ? v : d;
            sum += v;
        }
        int a = abs(d) * 8 > 255 ? 255 : abs(d) * 8;
        e[4 * i] = (uint8_t)(sum > 0 ? a : 0), e[4 * i + 1] = 0, e[4 * i + 2] = (uint8_t)(sum > 0 ? 0 : a);
        e[4 * i + 3] = 255;
    }
    if (e) {
        snprintf(path, sizeof path, "%s/%s-%s-err.png", dir, slug, mode);
        st = sc_png_write(path, n, n, 4, e, true, err);
    }
    free(e);
    return st;
}

/* One scene: the reference, then every mode; prints its table (and adds it to `log`). */
static sc_status run_scene(sc_gpu_context *gpu, const sc_bench_aa_desc *a, const aa_scene *sc, FILE *out,
                           FILE *log, sc_error *err)
{
    sc_model *model = NULL;
    sc_status st = sc_model_load(sc->model, NULL, &model, err);
    if (st != SC_OK)
        return st;
    const int n = a->size, k = a->reference;
    size_t bytes = (size_t)n * (size_t)n * 4;
    uint8_t *big = malloc(bytes * (size_t)k * (size_t)k), *ref = malloc(bytes), *img = malloc(bytes);
    float *la = malloc(bytes), *lb = malloc(bytes);
    if (!big || !ref || !img || !la || !lb)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %dx%d images", n * k, n * k);
    sc_camera cam, cam_big;
    if (st == SC_OK) {
        sc_model_stats ms;
        sc_model_compute_stats(model, &ms);
        sc_vec3 c = sc_v3_scale(sc_v3_add(ms.bounds.min, ms.bounds.max), 0.5);
        double radius = 0.5 * sc_box3_diag(ms.bounds);
        st = sc_camera_view(sc->view, c, radius, n, n, &cam, err);
        if (st == SC_OK)
            st = sc_camera_view(sc->view, c, radius, n * k, n * k, &cam_big, err);
        if (st == SC_OK && sc->zoom > 1)
            sc_camera_zoom(&cam, sc->zoom), sc_camera_zoom(&cam_big, sc->zoom);
    }
    aa_row rows[N_MODES];
    double ref_ms = 0;
    if (st == SC_OK)
        st = render_mode(gpu, model, &cam_big, &k_modes[0], 1, big, &ref_ms, err);
    if (st == SC_OK)
        sc_image_downsample_rgba8(big, n, n, k, ref);
    if (st == SC_OK && a->dump_dir)
        st = dump_mode(a->dump_dir, sc->name, "reference", ref, ref, n, err);
    for (int m = 0; st == SC_OK && m < N_MODES; ++m) {
        double ms = 0;
        st = render_mode(gpu, model, &cam, &k_modes[m], a->frames, img, &ms, err);
        if (st == SC_OK)
            rows[m] = compare(img, ref, n, n, ms, la, lb);
        if (st == SC_OK && a->dump_dir)
            st = dump_mode(a->dump_dir, sc->name, k_modes[m].name, img, ref, n, err);
    }
    if (st == SC_OK) {
        print_table(out, a, sc, rows, ref_ms);
        if (log)
            print_table(log, a, sc, rows, ref_ms);
    }
    free(big), free(ref), free(img), free(la), free(lb);
    sc_model_destroy(model);
    return st;
}

sc_status sc_bench_aa_run(const sc_bench_aa_desc *desc, sc_error *err)
{
    sc_bench_aa_desc a = desc ? *desc : (sc_bench_aa_desc){0};
    a.model = a.model ? a.model : "samples/trimtest.igs";
    a.size = a.size ? a.size : 128;
    a.zoom = a.zoom > 0 ? a.zoom : 2.5;
    a.frames = a.frames ? a.frames : 9;
    a.reference = a.reference ? a.reference : 16;
    FILE *out = a.output.out ? a.output.out : stdout, *log = a.output.log ? a.output.log : stderr;
    if (a.size < 16 || a.size > 4096 || a.frames < 1 || a.frames > 1000 || a.reference < 2 ||
        a.reference > 16 || a.size * a.reference > 8192 || !(a.zoom >= 1 && a.zoom <= 1e6))
        return sc_error_set(
            err, SC_ERR_INVALID, NULL, 0, -1,
            "bench aa: size %d (16..4096), frames %d (1..1000), reference %d (2..16, size x reference <= "
            "8192) or zoom %g (1..1e6) out of range",
            a.size, a.frames, a.reference, a.zoom);
    const char *dir = a.samples_dir ? a.samples_dir : "samples";
    char sphere[1024], torus[1024];
    snprintf(sphere, sizeof sphere, "%s/sphere.igs", dir);
    snprintf(torus, sizeof torus, "%s/torus.igs", dir);
    const char *model_name = strrchr(a.model, '/') ? strrchr(a.model, '/') + 1 : a.model;
    char trim_name[256];
    snprintf(trim_name, sizeof trim_name, "trim edges: %s", model_name);
    const aa_scene scenes[] = {
        {trim_name, a.model, "top", a.zoom},
        {"silhouettes: sphere.igs", sphere, "iso", 1.0},
        {"silhouettes: torus.igs", torus, "iso", 1.0},
        {"silhouettes: corpus hammer.iges", "../shared/data/iges/hammer.iges", "iso", 1.0}};
    const int n_scenes = a.trim_only ? 1 : (int)(sizeof scenes / sizeof scenes[0]);
    sc_gpu_context *gpu = NULL;
    sc_status st = sc_gpu_context_create(&(sc_gpu_desc){0}, &gpu, err);
    char *buf = NULL;
    size_t len = 0;
    FILE *tables = st == SC_OK && a.output.append ? open_memstream(&buf, &len) : NULL;
    if (st == SC_OK && a.output.append && !tables)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    double load_start = -1, load_end = -1;
    getloadavg(&load_start, 1);
    if (tables)
        fprintf(tables,
                "GL renderer: %s (%s), median of %d frames per mode, reference %dx%d supersampled\n\n",
                sc_gpu_context_caps(gpu)->renderer, sc_gpu_context_caps(gpu)->version, a.frames, a.reference,
                a.reference);
    int measured = 0;
    for (int i = 0; st == SC_OK && i < n_scenes; ++i) {
        sc_error e = {0};
        sc_status s = run_scene(gpu, &a, &scenes[i], out, tables, &e);
        if (s == SC_ERR_IO || s == SC_ERR_PARSE || s == SC_ERR_UNSUPPORTED) { /* the model, not the bench */
            fprintf(log, "bench aa: %s skipped: %s\n", scenes[i].model, e.message);
            continue;
        }
        if (s != SC_OK) {
            *err = e;
            st = s;
        }
        measured += s == SC_OK;
    }
    if (tables && getloadavg(&load_end, 1) == 1)
        fprintf(tables, "Load average (1 min) at the start %.2f, at the end %.2f (%s).\n\n", load_start,
                load_end,
                load_start < 1.5 && load_end < 1.5 ? "quiet" : "loaded: compare times within this run only");
    if (st == SC_OK && measured == 0)
        st = sc_error_set(err, SC_ERR_IO, a.model, 0, -1, "bench aa: no scene could be loaded");
    if (tables) {
        fclose(tables);
        if (st == SC_OK)
            st = sc_bench_append(a.output.append, "bench aa (thesis Table 3.4 + silhouettes)", buf,
                                 a.output.argc, a.output.argv, err);
        free(buf);
    }
    sc_gpu_context_destroy(gpu);
    return st;
}
