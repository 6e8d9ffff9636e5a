/* The GPU isosurface ray caster (passes 1-3, thesis §4.5-4.7) against the independent CPU
 * reference sc_volume_iso_reference (a dense march with its own inversion, sharing nothing with
 * pass 3 but Horner evaluation), along the very camera rays of the pixels (sc_camera_ray):
 *  - a 2-patch warped volume with a smooth field, and the beam_stress sample (field von_mises):
 *    the G-buffer depth of the first opaque isosurface agrees with the reference depth to 1e-3 of
 *    the model diagonal on >= 99.5 % of the compared pixels (every second one in x and y at
 *    64 x 64; hit/miss must agree too); ids name a cell whose field range holds the isovalue, uv
 *    lie in [0,1]^2;
 *  - an interval-list budget of one page grows (pass 1 re-runs) and gives the identical image;
 *  - a semi-transparent isosurface in front of an opaque one: one A-buffer record per reference
 *    crossing in front of the opaque layer; an opaque boundary: depth of the first model entry.
 * Tolerance: the reference marches at diag/4000 and bisects to rounding; pass 3 refines to a
 * hundredth of a pixel; depth is stored as float (1e-7 relative). 1e-3 x diag is ~1/15 pixel in
 * these views. The 0.5 % allowance covers silhouette pixels where the isosurface grazes the ray: the
 * two methods may then legitimately disagree on a hit within one march step.
 * Orthographic cameras: the 2-patch comparison again, and the plane x = 0.3 of the field f = x in
 * the unit box against its closed-form depth.
 * Every test but the interval-list one runs twice: with the GPU backend (pass 3 in GLSL) and
 * with the C backend (iso_cpu.c: the C reference on all cores, written by iso_cpu_write). */
#include "support/iso_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"
#include "support/volume_gen.h"

#include "io/gismo_xml.h"
#include "volume/iso_reference.h"
#include "volume/ray_intervals.h"

#define _POSIX_C_SOURCE 200809L /* setenv */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 64, H = 64 };

/* The backend the tests below render with (the *_cpu wrappers switch it). */
static sc_iso_backend g_backend = SC_ISO_BACKEND_GPU;

static void warp(const double p[3], double out[3], void *ud)
{
    const double a = *(const double *)ud;
    out[0] = p[0] + a * sin(2.1 * p[1] + 0.3) * cos(1.3 * p[2]);
    out[1] = p[1] + a * sin(1.7 * p[2] + 1.1) * cos(0.9 * p[0]);
    out[2] = p[2] + a * sin(1.9 * p[0] + 0.7) * cos(1.2 * p[1]);
}

static double smooth_field(const double x[3], void *ud)
{
    (void)ud;
    return sin(1.7 * x[0] + 0.4) * cos(1.3 * x[1]) + 0.6 * x[2];
}

/* Two warped quadratic boxes glued at x = 1, the second with u reversed (interface through a flip). */
static void two_patch_scene(iso_scene *s)
{
    const int deg[3] = {2, 2, 2}, spans[3] = {2, 2, 2};
    const double lo0[3] = {0, 0, 0}, hi0[3] = {1, 1, 1}, lo1[3] = {1, 0, 0}, hi1[3] = {2, 1, 1}, amp = 0.06;
    sc_nurbs_volume g[2], f[2];
    assert_true(gen_box_volume(&g[0], deg, spans, lo0, hi0, 0, warp, (void *)&amp));
    assert_true(gen_box_volume(&g[1], deg, spans, lo1, hi1, 1, warp, (void *)&amp));
    for (int p = 0; p < 2; ++p)
        assert_true(gen_field_at_ctrl(&g[p], smooth_field, NULL, &f[p]));
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    if (sc_volume_cells_build(g, f, 2, &cs, &err) != SC_OK)
        fail_msg("cells: %s", err.message);
    for (int p = 0; p < 2; ++p)
        sc_nurbs_volume_free(&g[p]), sc_nurbs_volume_free(&f[p]);
    if (iso_scene_init(s, cs, &err) != SC_OK)
        fail_msg("scene: %s", err.message);
}

static void beam_scene(iso_scene *s)
{
    sc_volume_model *m = NULL;
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    if (sc_gismo_xml_read("samples/beam_stress.xml", &m, &err) != SC_OK)
        fail_msg("beam: %s", err.message);
    if (sc_volume_cells_from_model(m, "von_mises", SC_VOLUME_REDUCE_MAGNITUDE, &cs, &err) != SC_OK)
        fail_msg("beam cells: %s", err.message);
    sc_volume_model_destroy(m);
    if (iso_scene_init(s, cs, &err) != SC_OK)
        fail_msg("scene: %s", err.message);
}

static void render(void **state, const iso_scene *s, const sc_iso_renderer_desc *d, const sc_camera *cam,
                   iso_image *im)
{
    sc_error err = {0};
    sc_gpu_context *gpu = sc_test_gpu(state);
    if (iso_scene_render(gpu, s, d, cam, im, &err) != SC_OK)
        fail_msg("render: %s (%s:%d)", err.message, err.file, err.line);
    sc_test_gpu_assert_clean(gpu);
}

/* Compares every pixel's G-buffer depth with the reference along the pixel's camera ray. */
static void compare_with_reference(const iso_scene *s, const sc_camera *cam, const iso_image *im, double iso,
                                   const char *name)
{
    const double tol = 1e-3 * s->diag;
    int agree = 0, total = 0, hits = 0, bad_ids = 0;
    double worst = 0;
    sc_vec3 r, u, b;
    {
        double v[16];
        sc_camera_view_matrix(cam, v);
        r = sc_v3(v[0], v[1], v[2]), u = sc_v3(v[4], v[5], v[6]), b = sc_v3(v[8], v[9], v[10]);
    }
    (void)r, (void)u;
    /* Every second pixel in x and y: the reference march is the test's main cost. */
    for (int y = 0; y < im->h; y += 2)
        for (int x = 0; x < im->w; x += 2) {
            sc_vec3 o, d;
            sc_camera_ray(cam, x + 0.5, im->h - (y + 0.5), &o, &d); /* GL rows are bottom-up */
            const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
            double t;
            int cell;
            const int ref = sc_volume_iso_reference(s->cells, oo, dd, iso, NULL, &t, &cell);
            const float g = im->depth[y * im->w + x];
            ++total;
            if (ref)
                ++hits;
            if (!ref && !(g > 0)) {
                ++agree;
                continue;
            }
            if (ref && g > 0) {
                const double dref = t * -sc_v3_dot(d, b), e = fabs(dref - g);
                worst = fmax(worst, e);
                if (e <= tol)
                    ++agree;
                const int c = im->ids[2 * (y * im->w + x) + 1];
                const float *uv = &im->uv[2 * (y * im->w + x)];
                if (c < 0 || c >= s->cells->n_cells || iso < s->cells->cells[c].attr_min ||
                    iso > s->cells->cells[c].attr_max ||
                    !(uv[0] >= 0 && uv[0] <= 1 && uv[1] >= 0 && uv[1] <= 1))
                    ++bad_ids;
            }
        }
    const double frac = (double)agree / total;
    print_message("%s: %d of %d pixels agree (%.4f), %d reference hits, worst depth error on common hits "
                  "%.3g = %.3g x diag\n",
                  name, agree, total, frac, hits, worst, worst / s->diag);
    assert_true(hits > total / 20); /* the view actually shows the isosurface */
    assert_true(frac >= 0.995);
    assert_int_equal(bad_ids, 0);
}

static void test_two_patch_vs_reference(void **state)
{
    iso_scene s;
    two_patch_scene(&s);
    const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max);
    const sc_iso_renderer_desc d = {.values = &iso, .n_values = 1, .object_id = 7, .backend = g_backend};
    const sc_camera cam = iso_scene_camera(&s, "iso", W, H);
    iso_image im;
    render(state, &s, &d, &cam, &im);
    compare_with_reference(&s, &cam, &im, iso, "2-patch");
    for (int i = 0; i < W * H; ++i)
        if (im.depth[i] > 0)
            assert_int_equal(im.ids[2 * i], 7);
    iso_image_free(&im);
    iso_scene_free(&s);
}

static void test_beam_vs_reference(void **state)
{
    iso_scene s;
    beam_scene(&s);
    const double iso = s.cells->attr_min + 0.2 * (s.cells->attr_max - s.cells->attr_min);
    const sc_iso_renderer_desc d = {.values = &iso, .n_values = 1, .backend = g_backend};
    const sc_camera cam = iso_scene_camera(&s, "iso", W, H);
    iso_image im;
    render(state, &s, &d, &cam, &im);
    compare_with_reference(&s, &cam, &im, iso, "beam_stress von_mises");
    iso_image_free(&im);
    iso_scene_free(&s);
}

/* The two-patch volume seen by an orthographic camera (parallel rays from the eye plane): the same
 * agreement with the reference along sc_camera_ray's orthographic rays. */
static void test_two_patch_ortho_vs_reference(void **state)
{
    iso_scene s;
    two_patch_scene(&s);
    const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max);
    const sc_iso_renderer_desc d = {.values = &iso, .n_values = 1, .backend = g_backend};
    sc_camera cam = iso_scene_camera(&s, "iso", W, H);
    sc_error err = {0};
    assert_int_equal(sc_camera_set_orthographic(&cam, 0, &err), SC_OK);
    iso_image im;
    render(state, &s, &d, &cam, &im);
    compare_with_reference(&s, &cam, &im, iso, "2-patch orthographic");
    iso_image_free(&im);
    iso_scene_free(&s);
}

static double coord_x(const double x[3], void *ud)
{
    (void)ud;
    return x[0];
}

/* Exact case: the unit box with field f = x (linear precision: the isosurface is exactly the plane
 * x = 0.3), seen orthographically from an oblique direction. Every pixel whose ray crosses the plane
 * inside the box (by more than 1e-6) shows it at the closed-form depth t = (0.3 - o.x) / d.x; every
 * pixel whose ray misses the square by more than a hundredth of a pixel is background. */
static void test_plane_ortho_exact(void **state)
{
    const int deg[3] = {2, 2, 2}, spans[3] = {2, 2, 2};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, iso = 0.3;
    sc_nurbs_volume g, f;
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, NULL, NULL));
    assert_true(gen_field_at_ctrl(&g, coord_x, NULL, &f));
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    if (sc_volume_cells_build(&g, &f, 1, &cs, &err) != SC_OK)
        fail_msg("cells: %s", err.message);
    sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&f);
    iso_scene s;
    if (iso_scene_init(&s, cs, &err) != SC_OK)
        fail_msg("scene: %s", err.message);
    sc_camera cam = iso_scene_camera(&s, "right", W, H);
    sc_camera_orbit(&cam, 25, 15);
    assert_int_equal(sc_camera_set_orthographic(&cam, 0, &err), SC_OK);
    const sc_iso_renderer_desc d = {.values = &iso, .n_values = 1, .backend = g_backend};
    iso_image im;
    render(state, &s, &d, &cam, &im);
    const double pixel_world = cam.ortho_height / H;
    int inside = 0, outside = 0;
    double worst = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            sc_vec3 o, dir;
            sc_camera_ray(&cam, x + 0.5, H - (y + 0.5), &o, &dir);
            const double t = (iso - o.x) / dir.x, py = o.y + t * dir.y, pz = o.z + t * dir.z;
            const double margin = fmin(fmin(py, 1 - py), fmin(pz, 1 - pz)); /* > 0: inside the square */
            const float got = im.depth[y * W + x];
            if (margin > 1e-6) {
                ++inside;
                if (!(got > 0))
                    fail_msg("pixel %d %d: the plane is missing (margin %g)", x, y, margin);
                worst = fmax(worst, fabs(got - t));
            } else if (margin < -0.01 * pixel_world) {
                ++outside;
                if (got > 0)
                    fail_msg("pixel %d %d: a hit at depth %g outside the square", x, y, got);
            }
        }
    print_message("plane x = 0.3, orthographic: %d pixels on it, %d off it, worst depth error %.3g x diag\n",
                  inside, outside, worst / s.diag);
    assert_true(inside > W * H / 10 && outside > W * H / 10);
    assert_true(worst <= 1e-5 * s.diag);
    iso_image_free(&im);
    iso_scene_free(&s);
}

/* A one-page interval-list budget overflows; pass 1 grows it, re-runs, and the image is the
 * same, byte for byte, as with a budget that never overflows. */
static void test_overflow_identical(void **state)
{
    iso_scene s;
    two_patch_scene(&s);
    const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max);
    sc_iso_renderer_desc d = {
        .values = &iso, .n_values = 1, .ilist_budget_pages = 1u << 16, .backend = SC_ISO_BACKEND_GPU};
    const sc_camera cam = iso_scene_camera(&s, "top", 32, 32);
    iso_image a, b;
    render(state, &s, &d, &cam, &a);
    d.ilist_budget_pages = 1;
    render(state, &s, &d, &cam, &b);
    print_message("large budget: %u pages, %d re-runs; tiny budget grew to %u pages with %d re-runs\n",
                  a.stats.budget, a.stats.reruns, b.stats.budget, b.stats.reruns);
    assert_int_equal(a.stats.reruns, 0);
    assert_true(b.stats.reruns >= 1);
    assert_memory_equal(a.depth, b.depth, sizeof(float) * 32 * 32);
    assert_memory_equal(a.ids, b.ids, sizeof(int) * 2 * 32 * 32);
    iso_image_free(&a), iso_image_free(&b);
    iso_scene_free(&s);
}

/* Semi-transparent layer in front of an opaque one: the G-buffer holds the opaque isosurface
 * (reference depth as above) and the A-buffer one record per crossing of the transparent value in
 * front of it, which the reference counts with sc_volume_iso_reference_all (all pixels). */
static void test_transparent_layers(void **state)
{
    iso_scene s;
    two_patch_scene(&s);
    const double lo = s.cells->attr_min, hi = s.cells->attr_max;
    const double values[2] = {lo + 0.3 * (hi - lo), lo + 0.6 * (hi - lo)};
    const float alphas[2] = {0.5f, 1.0f};
    const sc_iso_renderer_desc d = {.values = values, .alphas = alphas, .n_values = 2, .backend = g_backend};
    const int w = 32, h = 32;
    const sc_camera cam = iso_scene_camera(&s, "iso", w, h);
    iso_image im;
    render(state, &s, &d, &cam, &im);
    compare_with_reference(&s, &cam, &im, values[1], "opaque layer behind a transparent one");
    double b[16];
    sc_camera_view_matrix(&cam, b);
    long expected = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            sc_vec3 o, dir;
            sc_camera_ray(&cam, x + 0.5, h - (y + 0.5), &o, &dir);
            const double oo[3] = {o.x, o.y, o.z}, dd[3] = {dir.x, dir.y, dir.z};
            double t_op, ts[16];
            int c, cs[16];
            const double t_front =
                sc_volume_iso_reference(s.cells, oo, dd, values[1], NULL, &t_op, &c) ? t_op : INFINITY;
            const int n = sc_volume_iso_reference_all(s.cells, oo, dd, values[0], NULL, ts, cs, 16);
            for (int k = 0; k < n; ++k)
                expected += ts[k] < t_front;
        }
    print_message("A-buffer records %u, reference transparent crossings in front of the opaque layer %ld\n",
                  im.abuffer_nodes, expected);
    assert_true(expected > 0);
    assert_true(fabs((double)im.abuffer_nodes - (double)expected) <= 0.01 * (double)expected + 1);
    iso_image_free(&im);
    iso_scene_free(&s);
}

/* Opaque boundary: the G-buffer holds the first entry into the model, i.e. the first hull
 * crossing of the ray with the model's outer faces; the reference is the whole-ray C reference's
 * boundary_t (sc_volume_raycast_cpu) along the same camera ray; ids name an outer face. */
static void test_boundary_opaque(void **state)
{
    iso_scene s;
    two_patch_scene(&s);
    const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max);
    const sc_iso_renderer_desc d = {
        .values = &iso, .n_values = 1, .boundary = SC_ISO_BOUNDARY_OPAQUE, .backend = g_backend};
    const int w = 32, h = 32;
    const sc_camera cam = iso_scene_camera(&s, "front", w, h);
    iso_image im;
    render(state, &s, &d, &cam, &im);
    double v[16];
    sc_camera_view_matrix(&cam, v);
    const sc_vec3 back = sc_v3(v[8], v[9], v[10]);
    const double pixel = sc_iso_renderer_pixel(&cam, s.cells->aabb), tol = 1e-3 * s.diag;
    int agree = 0, covered = 0;
    double worst = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            sc_vec3 o, dir;
            sc_camera_ray(&cam, x + 0.5, h - (y + 0.5), &o, &dir);
            const double oo[3] = {o.x, o.y, o.z}, dd[3] = {dir.x, dir.y, dir.z};
            sc_ray_frame fr;
            sc_volume_ray_frame(oo, dd, &fr);
            sc_face_interval iv[256];
            const int n = sc_volume_ray_intervals(s.cells, s.faces, s.hulls, &fr, &iso, 1, iv, 256, NULL);
            const sc_iso_layer layer = {.value = iso, .opaque = 1};
            const sc_raycast_desc rd = {.pixel = pixel, .layers = &layer, .n_layers = 1};
            sc_raycast_result res;
            sc_volume_raycast_cpu(s.cells, s.faces, &fr, iv, n, &rd, &res);
            const float g = im.depth[y * w + x];
            const int ref = res.boundary_t < INFINITY;
            covered += ref;
            if (!ref) {
                agree += !(g > 0);
                continue;
            }
            const double e = fabs(res.boundary_t * -sc_v3_dot(dir, back) - g);
            worst = fmax(worst, e);
            const int face = im.ids[2 * (y * w + x) + 1];
            agree += g > 0 && e <= tol && face >= 0 && face < s.faces->n_faces &&
                     s.faces->faces[face].neighbor < 0;
        }
    print_message("boundary: %d of %d pixels agree, %d covered, worst depth error %.3g x diag\n", agree,
                  w * h, covered, worst / s.diag);
    assert_true(covered > w * h / 10);
    assert_true(agree >= 0.995 * w * h);
    iso_image_free(&im);
    iso_scene_free(&s);
}

/* The same checks with the C backend. */
#define CPU_VARIANT(name)                                                                                    \
    static void name##_cpu(void **state)                                                                     \
    {                                                                                                        \
        g_backend = SC_ISO_BACKEND_CPU;                                                                      \
        name(state);                                                                                         \
        g_backend = SC_ISO_BACKEND_GPU;                                                                      \
    }
CPU_VARIANT(test_two_patch_vs_reference)
CPU_VARIANT(test_beam_vs_reference)
CPU_VARIANT(test_transparent_layers)
CPU_VARIANT(test_boundary_opaque)
CPU_VARIANT(test_two_patch_ortho_vs_reference)
CPU_VARIANT(test_plane_ortho_exact)

int main(void)
{
    /* llvmpipe's LLVM optimisation of the pass-3 shader (double precision, everything inlined)
     * takes minutes; unoptimised it compiles in about a second (see iso_renderer.h). */
    setenv("GALLIVM_PERF", "nopt", 0);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_patch_vs_reference),
        cmocka_unit_test(test_beam_vs_reference),
        cmocka_unit_test(test_overflow_identical),
        cmocka_unit_test(test_transparent_layers),
        cmocka_unit_test(test_boundary_opaque),
        cmocka_unit_test(test_two_patch_vs_reference_cpu),
        cmocka_unit_test(test_beam_vs_reference_cpu),
        cmocka_unit_test(test_transparent_layers_cpu),
        cmocka_unit_test(test_boundary_opaque_cpu),
        cmocka_unit_test(test_two_patch_ortho_vs_reference),
        cmocka_unit_test(test_plane_ortho_exact),
        cmocka_unit_test(test_two_patch_ortho_vs_reference_cpu),
        cmocka_unit_test(test_plane_ortho_exact_cpu),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
