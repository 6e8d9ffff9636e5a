/* bench oit, lights (thesis §5.5.3–5.5.4): the glass gallery of src/render/mesh/stress_scene.c
 * (opaque room, 8 rows of windows at opacity 0.5: G-buffer and A-buffer fragments in every
 * pixel) lit by n coloured point lights placed at random (fixed seed) in the room, range 1.2 of
 * its 4 x 3 x 8 — shaded with PBR through the light grid of the probe's rasterisation mode, and
 * with "off" (every light shades every fragment). Whole-frame GPU ms (every enabled pass: the
 * light-culling pass included), median of the frames after a warm-up frame. */
#include "bench/bench_oit_lights.h"

#include "bench/bench_emit.h"
#include "bench/bench_median.h"
#include "core/error.h"
#include "render/frame.h"
#include "render/mesh/stress_scene.h"

#include <stdlib.h>
#include <string.h>

typedef struct lights_times {
    double frame, lights, composite; /* ms, medians */
} lights_times;

/* n point lights in the room (world x in [-2, 2], y in [0, 3], z in [-8, 0]), in eye space. */
static void room_lights(const sc_camera *camera, int n, sc_light *out)
{
    double view[16];
    sc_camera_view_matrix(camera, view);
    unsigned long long s = 0x2545f4914f6cdd1dull;
    for (int i = 0; i < n; ++i) {
        double u[6];
        for (int k = 0; k < 6; ++k) {
            s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
            u[k] = (double)((s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
        }
        const double p[3] = {-2 + 4 * u[0], 3 * u[1], -8 * u[2]};
        sc_vec3 e;
        double *dst[3] = {&e.x, &e.y, &e.z};
        for (int r = 0; r < 3; ++r)
            *dst[r] = view[4 * r] * p[0] + view[4 * r + 1] * p[1] + view[4 * r + 2] * p[2] + view[4 * r + 3];
        out[i] = (sc_light){.type = SC_LIGHT_POINT,
                            .position = e,
                            .radiance = sc_v3(0.2 + 0.8 * u[3], 0.2 + 0.8 * u[4], 0.2 + 0.8 * u[5]),
                            .range = 1.2};
    }
}

static sc_status measure(sc_gpu_context *gpu, sc_stress_scene *s, sc_light_raster mode,
                         const sc_light *lights, int n, int size, int frames, lights_times *out,
                         sc_error *err)
{
    sc_frame *frame = NULL;
    const sc_frame_desc fd = {.width = size,
                              .height = size,
                              .no_fxaa = true,
                              .max_restarts = 4,
                              .light_raster = mode,
                              .background = {0.1f, 0.1f, 0.1f}};
    double *t[3];
    for (int k = 0; k < 3; ++k)
        t[k] = calloc((size_t)frames, sizeof(double));
    sc_status st = t[0] && t[1] && t[2] ? sc_frame_create(gpu, &fd, &frame, err)
                                        : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        st = sc_stress_scene_attach(s, frame, err);
    if (st == SC_OK)
        st = sc_frame_set_lights(frame, &(sc_light_rig){lights, n, 0.02}, err);
    if (st == SC_OK)
        st = sc_frame_render(frame, err);
    for (int f = 0; st == SC_OK && f < frames; ++f) {
        st = sc_frame_render(frame, err);
        sc_pipeline *pl = sc_frame_pipeline(frame);
        for (int i = 0; i < sc_pipeline_pass_count(pl); ++i) {
            if (!sc_pipeline_pass_enabled(pl, i))
                continue;
            const double ms = sc_pipeline_pass_ms(pl, i);
            t[0][f] += ms;
            if (!strcmp(sc_pipeline_pass_name(pl, i), "lights"))
                t[1][f] = ms;
            if (!strcmp(sc_pipeline_pass_name(pl, i), "composite"))
                t[2][f] = ms;
        }
    }
    if (st == SC_OK)
        *out = (lights_times){sc_bench_median(t[0], frames), sc_bench_median(t[1], frames),
                              sc_bench_median(t[2], frames)};
    for (int k = 0; k < 3; ++k)
        free(t[k]);
    sc_stress_scene_detach(s);
    sc_frame_destroy(frame);
    if (st != SC_OK)
        sc_error_prefix(err, "bench oit, lights, %d %s: ", n, sc_light_raster_name(mode));
    return st;
}

sc_status sc_bench_oit_lights(sc_gpu_context *gpu, int size, int frames, FILE *out, FILE *log, sc_error *err)
{
    enum { ROWS = 4, MAX_LIGHTS = 1024 };
    static const int counts[ROWS] = {1, 32, 256, MAX_LIGHTS};
    const sc_light_raster culled = sc_gpu_context_caps(gpu)->light_raster;
    sc_stress_scene s = {0};
    sc_light *lights = malloc(MAX_LIGHTS * sizeof *lights);
    sc_status st = lights ? sc_stress_gallery(&s, 8, 0.5f, size, size, err)
                          : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK) {
        room_lights(&s.camera, MAX_LIGHTS, lights);
        sc_bench_emit(out, log,
                      "\nLights (§5.5.3–5.5.4): gallery, point lights of range 1.2 in the room, PBR, whole "
                      "frame GPU ms (median of %d), light grid of %d px tiles (%s) against no culling\n\n| "
                      "lights | culled: lights pass | culled: composite | culled: frame | not culled: "
                      "composite | not culled: frame | frame speed-up |\n|---|---|---|---|---|---|---|\n",
                      frames, SC_LIGHT_TILE, sc_light_raster_name(culled));
    }
    for (int r = 0; st == SC_OK && r < ROWS; ++r) {
        lights_times on = {0}, off = {0};
        st = measure(gpu, &s, culled, lights, counts[r], size, frames, &on, err);
        if (st == SC_OK)
            st = measure(gpu, &s, SC_LIGHT_RASTER_OFF, lights, counts[r], size, frames, &off, err);
        if (st == SC_OK)
            sc_bench_emit(out, log, "| %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.2fx |\n", counts[r],
                          on.lights, on.composite, on.frame, off.composite, off.frame,
                          on.frame > 0 ? off.frame / on.frame : 0);
    }
    sc_stress_scene_free(&s);
    free(lights);
    return st;
}
