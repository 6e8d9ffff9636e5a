/* splinecast bench oit — thesis Table 5.1 and Fig. 5.10: the A-buffer strategies of §5.6 on the
 * procedural stress scenes (src/render/mesh/stress_scene.h), unlit so that the times are the
 * A-buffer's, not the shading's:
 *   1st stage  GPU ms of the geometry pass (gathering; for pre-sort also sorting / early
 *              termination), 2nd stage GPU ms of the composite pass (for post-sort also the sort),
 *              median of --frames frames after a warm-up frame (which also grows the pool);
 *   fragments  transparent fragments the scene produces (PostSort stores all of them), and for
 *              each strategy the fragments it stored.
 * Fig. 5.10: geometry-pass ms for n view-filling planes drawn front to back / back to front at
 * opacity 0.3 and 0.6, saturation 0.99, with the default pre-sort strategy (caps.abuffer_insert).
 * `splinecast bench oit` (apps/splinecast/cmd_bench_oit.c) parses its arguments into the
 * descriptor. */
#include "splinecast/sc_bench.h"

#include "bench/bench_emit.h"
#include "bench/bench_median.h"
#include "bench/bench_oit_lights.h"
#include "core/clock.h"
#include "core/error.h"
#include "model/model.h"
#include "render/frame.h"
#include "render/mesh/stress_scene.h"
#include "render/surface/surface_renderer.h"

#include "splinecast/sc_gpu.h"
#include "splinecast/sc_model.h"
#include <epoxy/gl.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct oit_times {
    double first, second;  /* ms: geometry, composite */
    double clear, resolve; /* ms: A-buffer clear (with the G-buffer's), overflow check */
    unsigned stored;       /* nodes the frame needed */
    double total;          /* ms: every pass of the frame (sum of the GPU timers) */
    double wall;           /* ms: CPU wall time of the frame to glFinish */
} oit_times;

/* One timed frame's values: the GPU ms of four passes and of all, wall ms to glFinish, and the
 * process's CPU ms (all threads: llvmpipe rasterises on its own). */
enum { T_CLEAR, T_GEOMETRY, T_RESOLVE, T_COMPOSITE, T_TOTAL, T_WALL, T_CPU, N_T };

static double pass_ms(sc_pipeline *pl, const char *name)
{
    for (int i = 0; i < sc_pipeline_pass_count(pl); ++i)
        if (!strcmp(sc_pipeline_pass_name(pl, i), name))
            return sc_pipeline_pass_ms(pl, i);
    return 0;
}

/* What a bench frame draws: a stress scene of meshes, or (model set) a NURBS model drawn by the
 * surface renderer with the stress scene's `program` as its material — without AA, or with
 * coverage AA (which makes partial fragments wherever an edge is in view); no_twin adds it as
 * plain A-buffer geometry, so that every frame takes the A-buffer path, as coverage AA did before
 * it had opaque twins. */
typedef struct oit_scene {
    sc_stress_scene *stress;
    const sc_model *model;
    sc_camera camera;
    bool coverage, no_twin;
    sc_surface_renderer *surface;
} oit_scene;

static sc_status scene_attach(oit_scene *s, sc_frame *frame, sc_error *err)
{
    if (!s->model)
        return sc_stress_scene_attach(s->stress, frame, err);
    const sc_surface_renderer_desc d = {
        .trim = SC_TRIM_KD, .aa = s->coverage ? SC_AA_COVERAGE : SC_AA_NONE, .program = s->stress->program};
    sc_status st = sc_surface_renderer_create(frame, s->model, &d, &s->surface, err);
    if (st == SC_OK)
        st = s->no_twin ? sc_frame_add_geometry(frame, sc_surface_renderer_draw, s->surface, err)
                        : sc_surface_renderer_add_to_frame(s->surface, frame, err);
    sc_frame_set_camera(frame, &s->camera);
    return st;
}

static void scene_detach(oit_scene *s)
{
    if (!s->model) {
        sc_stress_scene_detach(s->stress); /* its renderers' programs go back to the frame's cache */
        return;
    }
    sc_surface_renderer_destroy(s->surface);
    s->surface = NULL;
}

/* A frame of the scene with one strategy, its warm-up frame drawn (which also grows the pool). */
static sc_status frame_open(sc_gpu_context *gpu, oit_scene *s, sc_abuffer_insert insert, float saturation,
                            int size, sc_frame **out, sc_error *err)
{
    const sc_frame_desc fd = {.width = size,
                              .height = size,
                              .insert = insert,
                              .abuffer_saturation = saturation,
                              .no_fxaa = true,
                              .shading = SC_SHADING_UNLIT,
                              .max_restarts = 4,
                              .background = {0.1f, 0.1f, 0.1f}};
    sc_status st = sc_frame_create(gpu, &fd, out, err);
    if (st == SC_OK)
        st = scene_attach(s, *out, err);
    if (st == SC_OK)
        st = sc_frame_render(*out, err);
    return st;
}

static void frame_close(oit_scene *s, sc_frame *frame)
{
    scene_detach(s);
    sc_frame_destroy(frame);
}

/* Draws one timed frame into t[N_T]. llvmpipe runs a pass's vertex stage when it is issued and
 * rasterises when the scene is flushed, so its timestamps split the work between passes only
 * roughly (the "clear" pass also holds the geometry's vertex processing and binning); the wall
 * time to glFinish is the whole frame's cost, and its CPU time the part a loaded machine does not
 * inflate. */
static sc_status frame_time(sc_frame *frame, double t[N_T], sc_error *err)
{
    static const char *const names[T_TOTAL] = {"clear", "geometry", "abuffer", "composite"};
    glFinish();
    const double t0 = sc_clock_now(), c0 = sc_clock_cpu();
    sc_status st = sc_frame_render(frame, err);
    glFinish();
    t[T_WALL] = 1e3 * (sc_clock_now() - t0);
    t[T_CPU] = 1e3 * (sc_clock_cpu() - c0);
    sc_pipeline *pl = sc_frame_pipeline(frame);
    for (int k = 0; k < T_TOTAL; ++k)
        t[k] = pass_ms(pl, names[k]);
    t[T_TOTAL] = 0;
    for (int i = 0; i < sc_pipeline_pass_count(pl); ++i)
        t[T_TOTAL] += sc_pipeline_pass_enabled(pl, i) ? sc_pipeline_pass_ms(pl, i) : 0;
    return st;
}

/* Renders the scene with one strategy: warm-up, then `frames` timed frames. */
static sc_status measure(sc_gpu_context *gpu, oit_scene *s, sc_abuffer_insert insert, float saturation,
                         int size, int frames, oit_times *out, sc_error *err)
{
    sc_frame *frame = NULL;
    double *t = calloc((size_t)frames * N_T, sizeof *t);
    sc_status st = t ? frame_open(gpu, s, insert, saturation, size, &frame, err)
                     : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    for (int f = 0; st == SC_OK && f < frames; ++f) {
        double v[N_T];
        st = frame_time(frame, v, err);
        for (int k = 0; k < N_T; ++k)
            t[k * frames + f] = v[k];
    }
    if (st == SC_OK)
        *out = (oit_times){.first = sc_bench_median(t + T_GEOMETRY * frames, frames),
                           .second = sc_bench_median(t + T_COMPOSITE * frames, frames),
                           .clear = sc_bench_median(t + T_CLEAR * frames, frames),
                           .resolve = sc_bench_median(t + T_RESOLVE * frames, frames),
                           .stored = sc_frame_abuffer(frame)->last_needed,
                           .total = sc_bench_median(t + T_TOTAL * frames, frames),
                           .wall = sc_bench_median(t + T_WALL * frames, frames)};
    free(t);
    if (frame)
        frame_close(s, frame);
    if (st != SC_OK)
        sc_error_prefix(err, "bench oit, %s, %s", s->stress->name, sc_abuffer_insert_name(insert));
    return st;
}

enum { N_SCENES = 3, MAX_SWEEP = 16 };

typedef struct sweep {
    int n[MAX_SWEEP], count;
    double ms[2][2][MAX_SWEEP]; /* [opacity 0.3, 0.6][back to front, front to back] */
} sweep;

static void write_svg(const char *path, const sweep *sw, const char *strategy, int size, FILE *log)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(log, "bench oit: cannot write %s\n", path);
        return;
    }
    const double W = 360, H = 260, L = 50, B = 40, T = 30, R = 15;
    fprintf(f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" font-family=\"sans-serif\" "
            "font-size=\"11\">\n",
            2 * W, H + 20);
    const char *colour[2] = {"#1f77b4", "#ff7f0e"}, *label[2] = {"back to front", "front to back"};
    for (int o = 0; o < 2; ++o) {
        double ymax = 0, xmax = sw->n[sw->count - 1];
        for (int d = 0; d < 2; ++d)
            for (int i = 0; i < sw->count; ++i)
                ymax = fmax(ymax, sw->ms[o][d][i]);
        ymax = ymax > 0 ? ymax * 1.1 : 1;
        double x0 = o * W + L, pw = W - L - R, ph = H - B - T;
        fprintf(f, "<text x=\"%g\" y=\"18\">(%c) opacity %.1f, saturation 0.99, %s, %dx%d</text>\n", x0,
                'a' + o, o ? 0.6 : 0.3, strategy, size, size);
        fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#444\"/>\n", x0,
                T, pw, ph);
        for (int k = 0; k <= 4; ++k) {
            double y = T + ph - ph * k / 4.0, xv = x0 + pw * k / 4.0;
            fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"end\">%.1f</text>\n", x0 - 4, y + 4,
                    ymax * k / 4.0);
            fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%.0f</text>\n", xv, T + ph + 14,
                    xmax * k / 4.0);
        }
        fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">planes</text>\n", x0 + pw / 2,
                T + ph + 30);
        fprintf(
            f,
            "<text x=\"%g\" y=\"%g\" transform=\"rotate(-90 %g %g)\" text-anchor=\"middle\">geometry pass "
            "ms</text>\n",
            x0 - 36, T + ph / 2, x0 - 36, T + ph / 2);
        for (int d = 0; d < 2; ++d) {
            fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" points=\"", colour[d]);
            for (int i = 0; i < sw->count; ++i)
                fprintf(f, "%.1f,%.1f ", x0 + pw * sw->n[i] / xmax, T + ph - ph * sw->ms[o][d][i] / ymax);
            fprintf(f, "\"/>\n<text x=\"%g\" y=\"%g\" fill=\"%s\">%s</text>\n", x0 + 8, T + 14 + 14 * d,
                    colour[d], label[d]);
        }
    }
    fprintf(f, "</svg>\n");
    fclose(f);
}

/* The overhead's NURBS scenes: samples/bracket.igs seen from the "iso" view, filling the frame
 * (AA off); or (closeup) samples/sphere.igs, one untrimmed face, under coverage AA from 2 radii,
 * its silhouette outside the 30-degree view — a close-up in which no edge is visible. */
static sc_status nurbs_scene(oit_scene *s, bool closeup, sc_model **model, int size, sc_error *err)
{
    snprintf(s->stress->name, sizeof s->stress->name,
             closeup ? "sphere close-up (NURBS)" : "bracket (NURBS)");
    sc_status st = sc_model_load(closeup ? "samples/sphere.igs" : "samples/bracket.igs", NULL, model, err);
    if (st != SC_OK)
        return st;
    sc_model_stats ms;
    sc_model_compute_stats(*model, &ms);
    const sc_vec3 c = sc_v3_scale(sc_v3_add(ms.bounds.min, ms.bounds.max), 0.5);
    s->model = *model, s->coverage = closeup;
    if (!closeup)
        return sc_camera_view("iso", c, 0.5 * sc_v3_len(sc_v3_sub(ms.bounds.max, ms.bounds.min)), size, size,
                              &s->camera, err);
    const double r = 0.5 * (ms.bounds.max.x - ms.bounds.min.x);
    return sc_camera_look_at(sc_v3_add(c, sc_v3(0.3 * r, 0.2 * r, 2 * r)), c, sc_v3(0, 1, 0), size, size,
                             &s->camera, err);
}

/* The overhead's scene `which` (0 gallery, 1 hairball, 2 the NURBS part, 3 the sphere close-up
 * under coverage AA) as two identical copies, one per variant; the NURBS copies share one model
 * (*model). */
static sc_status overhead_scenes(int which, int size, int tubes, sc_stress_scene s[2], oit_scene os[2],
                                 sc_model **model, sc_error *err)
{
    sc_status st = SC_OK;
    for (int k = 0; st == SC_OK && k < 2; ++k) {
        os[k] = (oit_scene){.stress = &s[k]};
        if (which == 0)
            st = sc_stress_gallery(&s[k], 8, 1.0f, size, size, err);
        else if (which == 1)
            st = sc_stress_hairball(&s[k], tubes, 1.0f, 1, size, size, err);
        else if (k == 0)
            st = nurbs_scene(&os[0], which == 3, model, size, err);
        else {
            memcpy(s[1].name, s[0].name, sizeof s[1].name);
            os[1].model = os[0].model, os[1].camera = os[0].camera, os[1].coverage = os[0].coverage;
        }
    }
    return st;
}

/* "+m % (paired +p %, IQR lo .. hi)": the overhead of variant 0 over variant 1 as the ratio of
 * their medians, and the median and quartiles of the frame-by-frame ratios of the interleaved
 * frames (t0[i] against t1[i], drawn one right after the other). */
static void overhead_cell(double *t0, double *t1, int n, char *out, size_t size)
{
    double *r = calloc((size_t)n, sizeof *r);
    if (!r) {
        snprintf(out, size, "?");
        return;
    }
    for (int i = 0; i < n; ++i)
        r[i] = t1[i] > 0 ? 100.0 * (t0[i] / t1[i] - 1.0) : 0.0;
    const double lo = sc_bench_quantile(r, n, 0.25), hi = sc_bench_quantile(r, n, 0.75);
    const double paired = sc_bench_median(r, n);
    const double m0 = sc_bench_median(t0, n), m1 = sc_bench_median(t1, n);
    snprintf(out, size, "%+.1f %% (paired %+.1f %%, IQR %+.1f .. %+.1f)",
             m1 > 0 ? 100.0 * (m0 / m1 - 1.0) : 0.0, paired, lo, hi);
    free(r);
}

/* §5.6's opaque-only overhead: a scene with every surface opaque, drawn (a) with a material that
 * forces alpha to 1.0 — it assigns sc_alpha, so the A-buffer path is compiled in (and its opaque
 * twin speculates) — and (b) with the constant material, whose programs have no A-buffer path and
 * whose frame skips the A-buffer. Both frames live side by side and their timed frames alternate
 * (a b, b a, ...: 3 x `frames` each), so a change in the machine's load falls on both alike; the
 * overhead is given as the ratio of the medians and as the median and quartiles of the per-frame
 * ratios of neighbouring frames. Three scenes: the glass gallery with opaque panes (little
 * geometry: the per-pixel costs show), the hairball with opaque tubes (geometry-bound) and a
 * trimmed NURBS part (samples/bracket.igs, the surface renderer, AA off; its "triangles" column
 * gives its faces). A fourth row measures the coverage-AA twins: the sphere close-up (no edge in
 * view) in the default opaque material, (a) drawn through the A-buffer path every frame, as
 * before coverage AA had twins, against (b) its twin. */
static sc_status opaque_overhead(sc_gpu_context *gpu, const sc_bench_oit_desc *a, FILE *out, FILE *log,
                                 sc_error *err)
{
    enum { ROUNDS = 3 };
    const int n = ROUNDS * a->frames;
    sc_material *forced = NULL;
    sc_status st = sc_material_parse("{\"name\": \"alpha_forced\", \"visibility\": [\"sc_alpha *= 1.0;\"]}",
                                     "bench-oit-forced-alpha", NULL, &forced, err);
    double *t =
        st == SC_OK ? calloc((size_t)2 * N_T * (size_t)n, sizeof *t) : NULL; /* [variant][value][frame] */
    if (st == SC_OK && !t)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        sc_bench_emit(
            out, log,
            "\nOpaque-only overhead (§5.6), PreSortCS, whole frame and per pass (ms, median of %d "
            "frames per variant, the variants' frames interleaved; CPU: the process's CPU time, "
            "all threads; on llvmpipe the \"clear\" timer also holds the geometry's vertex "
            "processing and binning):\n\n| scene | triangles | variant | clear | geometry | abuffer "
            "| composite | GPU sum | wall | CPU |\n|---|---|---|---|---|---|---|---|---|---|\n",
            n);
    for (int scene = 0; st == SC_OK && scene < 4; ++scene) {
        sc_stress_scene s[2];
        oit_scene os[2];
        sc_frame *frame[2] = {NULL, NULL};
        sc_model *model = NULL;
        memset(s, 0, sizeof s);
        st = overhead_scenes(scene, a->size, a->tubes, s, os, &model, err);
        os[0].no_twin = scene == 3; /* the coverage scene: both opaque, A-buffer path vs twin */
        for (int k = 0; st == SC_OK && k < 2; ++k) {
            s[k].program = k == 0 && scene < 3 ? forced : NULL;
            st = frame_open(gpu, &os[k], SC_ABUFFER_INSERT_CRITICAL_SECTION, 0.98f, a->size, &frame[k], err);
        }
        for (int i = 0; st == SC_OK && i < n; ++i)
            for (int j = 0; st == SC_OK && j < 2; ++j) {
                const int k = i % 2 ? 1 - j : j;
                double v[N_T];
                st = frame_time(frame[k], v, err);
                for (int c = 0; c < N_T; ++c)
                    t[((size_t)k * N_T + (size_t)c) * (size_t)n + (size_t)i] = v[c];
            }
        char cell[3][96];
        for (int c = 0; st == SC_OK && c < 3; ++c) { /* GPU sum, wall, CPU; before the medians sort */
            const size_t col = (size_t)(T_TOTAL + c) * (size_t)n;
            overhead_cell(t + col, t + (size_t)N_T * (size_t)n + col, n, cell[c], sizeof cell[c]);
        }
        for (int k = 0; st == SC_OK && k < 2; ++k) {
            double med[N_T];
            for (int c = 0; c < N_T; ++c)
                med[c] = sc_bench_median(t + ((size_t)k * N_T + (size_t)c) * (size_t)n, n);
            sc_bench_emit(
                out, log, "| %s | %zu | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", s[k].name,
                model ? (size_t)model->n_faces : sc_stress_scene_triangles(&s[k]),
                scene == 3 ? (k == 0 ? "coverage AA, A-buffer path every frame" : "coverage AA, opaque twin")
                : k == 0   ? "alpha forced 1.0 (A-buffer path compiled in)"
                           : "compiled out",
                med[T_CLEAR], med[T_GEOMETRY], med[T_RESOLVE], med[T_COMPOSITE], med[T_TOTAL], med[T_WALL],
                med[T_CPU]);
        }
        if (st == SC_OK)
            sc_bench_emit(out, log, "| %s | | overhead of the whole frame | | | | | %s | %s | %s |\n",
                          s[0].name, cell[0], cell[1], cell[2]);
        for (int k = 0; k < 2; ++k) {
            if (frame[k])
                frame_close(&os[k], frame[k]);
            sc_stress_scene_free(&s[k]);
        }
        sc_model_destroy(model);
    }
    free(t);
    sc_material_destroy(forced);
    return st;
}

/* Table 5.1: every available strategy on the three scenes, and the hairball ratio. */
static sc_status table51(sc_gpu_context *gpu, const sc_bench_oit_desc *a, FILE *out, FILE *log, FILE *note,
                         sc_error *err)
{
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    sc_stress_scene scenes[N_SCENES];
    memset(scenes, 0, sizeof scenes);
    sc_status st = sc_stress_planes(&scenes[0], 32, 0.5f, true, a->size, a->size, err);
    if (st == SC_OK)
        st = sc_stress_gallery(&scenes[1], 8, 0.5f, a->size, a->size, err);
    if (st == SC_OK)
        st = sc_stress_hairball(&scenes[2], a->tubes, 0.5f, 1, a->size, a->size, err);
    oit_times t[SC_ABUFFER_INSERT_COUNT][N_SCENES];
    memset(t, 0, sizeof t);
    if (st == SC_OK) {
        sc_bench_emit(
            out, log,
            "Table 5.1 — GPU ms per stage (1st = geometry pass, 2nd = composite pass)\n\n| strategy |");
        for (int k = 0; k < N_SCENES; ++k)
            sc_bench_emit(out, log, " %s 1st | 2nd | total | stored |", scenes[k].name);
        sc_bench_emit(out, log, "\n|---|");
        for (int k = 0; k < N_SCENES; ++k)
            sc_bench_emit(out, log, "---|---|---|---|");
        sc_bench_emit(out, log, "\n");
    }
    for (int v = 0; st == SC_OK && v < SC_ABUFFER_INSERT_COUNT; ++v) {
        if (!sc_abuffer_insert_available(caps, (sc_abuffer_insert)v)) {
            fprintf(note, "bench oit: %s skipped: no 64-bit atomics on %s\n", sc_abuffer_insert_name(v),
                    caps->renderer);
            continue;
        }
        sc_bench_emit(out, log, "| %s |", sc_abuffer_insert_name(v));
        for (int k = 0; st == SC_OK && k < N_SCENES; ++k) {
            st = measure(gpu, &(oit_scene){.stress = &scenes[k]}, (sc_abuffer_insert)v, 0.98f, a->size,
                         a->frames, &t[v][k], err);
            if (st == SC_OK)
                sc_bench_emit(out, log, " %.1f | %.1f | %.1f | %u |", t[v][k].first, t[v][k].second,
                              t[v][k].first + t[v][k].second, t[v][k].stored);
        }
        sc_bench_emit(out, log, "\n");
    }
    if (st == SC_OK) {
        sc_bench_emit(out, log, "| fragments (all, = PostSort stored) |");
        for (int k = 0; k < N_SCENES; ++k)
            sc_bench_emit(out, log, " %u | | | |", t[SC_ABUFFER_INSERT_POST_SORT][k].stored);
        sc_bench_emit(out, log, "\n| triangles |");
        for (int k = 0; k < N_SCENES; ++k)
            sc_bench_emit(out, log, " %zu | | | |", sc_stress_scene_triangles(&scenes[k]));
        const oit_times *post = &t[SC_ABUFFER_INSERT_POST_SORT][2];
        double post_total = post->first + post->second;
        sc_bench_emit(
            out, log,
            "\nHairball, pre-sort with early termination vs PostSort (thesis: PreSortLF* 58.0 ms / PostSort "
            "780.4 ms = 0.074):\n\n| strategy | total ms | / PostSort |\n|---|---|---|\n");
        const sc_abuffer_insert et[] = {SC_ABUFFER_INSERT_LOCK_FREE_ET, SC_ABUFFER_INSERT_LOCK_FREE32_ET,
                                        SC_ABUFFER_INSERT_CRITICAL_SECTION_ET};
        for (int i = 0; i < 3; ++i) {
            if (!sc_abuffer_insert_available(caps, et[i]))
                continue;
            double tot = t[et[i]][2].first + t[et[i]][2].second;
            sc_bench_emit(out, log, "| %s | %.1f | %.3f |\n", sc_abuffer_insert_name(et[i]), tot,
                          post_total > 0 ? tot / post_total : 0);
        }
        sc_bench_emit(out, log, "| PostSort | %.1f | 1 |\n", post_total);
    }
    for (int k = 0; k < N_SCENES; ++k)
        sc_stress_scene_free(&scenes[k]);
    return st;
}

/* Fig. 5.10: geometry-pass ms against the number of planes, both orders, two opacities. */
static sc_status planes_sweep(sc_gpu_context *gpu, const sc_bench_oit_desc *a, FILE *out, FILE *log,
                              FILE *note, sc_error *err)
{
    sc_status st = SC_OK;
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    sweep sw = {0};
    for (int n = 1; sw.count < MAX_SWEEP && n <= a->max_planes; n = n < 8 ? n * 2 : n + (n < 32 ? 8 : 16))
        sw.n[sw.count++] = n;
    if (sw.n[sw.count - 1] != a->max_planes && sw.count < MAX_SWEEP)
        sw.n[sw.count++] = a->max_planes;
    const sc_abuffer_insert presort = caps->abuffer_insert;
    sc_bench_emit(
        out, log,
        "\nFig. 5.10 — geometry pass ms, n view-filling planes, %s, saturation 0.99\n\n| planes | 0.3 "
        "back-to-front | 0.3 front-to-back | 0.6 back-to-front | 0.6 front-to-back "
        "|\n|---|---|---|---|---|\n",
        sc_abuffer_insert_name(presort));
    for (int i = 0; st == SC_OK && i < sw.count; ++i) {
        sc_bench_emit(out, log, "| %d |", sw.n[i]);
        for (int o = 0; st == SC_OK && o < 2; ++o)
            for (int d = 0; st == SC_OK && d < 2; ++d) {
                sc_stress_scene s;
                oit_times r = {0};
                st = sc_stress_planes(&s, sw.n[i], o ? 0.6f : 0.3f, d == 1, a->size, a->size, err);
                if (st == SC_OK)
                    st =
                        measure(gpu, &(oit_scene){.stress = &s}, presort, 0.99f, a->size, a->frames, &r, err);
                sc_stress_scene_free(&s);
                sw.ms[o][d][i] = r.first;
                if (st == SC_OK)
                    sc_bench_emit(out, log, " %.2f |", r.first);
            }
        sc_bench_emit(out, log, "\n");
    }
    if (st == SC_OK && a->svg) {
        write_svg(a->svg, &sw, sc_abuffer_insert_name(presort), a->size, note);
        sc_bench_emit(out, log, "\nPlot: %s\n", a->svg);
    }
    return st;
}

sc_status sc_bench_oit_run(const sc_bench_oit_desc *desc, sc_error *err)
{
    sc_bench_oit_desc a = desc ? *desc : (sc_bench_oit_desc){0};
    a.size = a.size ? a.size : 128;
    a.frames = a.frames ? a.frames : 3;
    a.max_planes = a.max_planes ? a.max_planes : 64;
    a.tubes = a.tubes ? a.tubes : 1500;
    FILE *out = a.output.out ? a.output.out : stdout, *note = a.output.log ? a.output.log : stderr;
    if (a.size < 16 || a.size > 1024 || a.frames < 1 || a.frames > 1000 || a.max_planes < 2 ||
        a.max_planes > 512 || a.tubes < 1 || a.tubes > 100000)
        return sc_error_set(
            err, SC_ERR_INVALID, NULL, 0, -1,
            "bench oit: size %d (16..1024), frames %d (1..1000), planes %d (2..512) or tubes %d "
            "(1..100000) out of range",
            a.size, a.frames, a.max_planes, a.tubes);
    char *buf = NULL;
    size_t len = 0;
    FILE *log = open_memstream(&buf, &len);
    if (!log)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    sc_gpu_context *gpu = NULL;
    sc_status st = sc_gpu_context_create(&(sc_gpu_desc){0}, &gpu, err);
    if (st == SC_OK) {
        const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
        sc_bench_emit(
            out, log,
            "GL renderer: %s (%s); %dx%d, unlit, opacity 0.5, saturation 0.98, median of %d frames\n\n",
            caps->renderer, caps->version, a.size, a.size, a.frames);
    }
    const unsigned sections = a.sections ? a.sections : ~0u;
    if (st == SC_OK && (sections & SC_BENCH_OIT_TABLE))
        st = table51(gpu, &a, out, log, note, err);
    if (st == SC_OK && (sections & SC_BENCH_OIT_OVERHEAD))
        st = opaque_overhead(gpu, &a, out, log, err);
    if (st == SC_OK && (sections & SC_BENCH_OIT_LIGHTS))
        st = sc_bench_oit_lights(gpu, a.size, a.frames, out, log, err);
    if (st == SC_OK && (sections & SC_BENCH_OIT_PLANES))
        st = planes_sweep(gpu, &a, out, log, note, err);
    fclose(log);
    if (st == SC_OK && a.output.append)
        st = sc_bench_append(a.output.append, "bench oit (thesis Table 5.1, Fig. 5.10)", buf, a.output.argc,
                             a.output.argv, err);
    free(buf);
    sc_gpu_context_destroy(gpu);
    return st;
}
