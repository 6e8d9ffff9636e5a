/* The pre-tessellation of the estimation pass (thesis §3.6.1, Fig. 3.9): in a close-up whose
 * patches need tessellation levels far above GL_MAX_TESS_GEN_LEVEL (64 on llvmpipe), the
 * three-pass pipeline splits them into sub-patches and stays pixel-precise, while the single-pass
 * mode (levels clamped at the limit) draws visibly coarser triangles.
 *
 * Deviation per covered pixel, in screen space: the G-buffer's position at a pixel lies on the
 * pixel's ray (depth + ray), so its image is the pixel centre; the exact surface point at the
 * G-buffer's (u,v) (Cox–de Boor, sc_nurbs_surface_eval) is projected with the camera, and the
 * distance to the pixel centre is the deviation — the flat triangle's sagitta and the error of
 * linearly interpolated (u,v) together. Pixels whose 3x3 neighbourhood has background are
 * skipped (none in this view: the surface fills it).
 *
 * Found by this test: on llvmpipe one indirect draw of some 60 large sub-patches lost the near
 * patch and put the rest tens of pixels off (deviation 20-35 px); the renderer now draws the list
 * in batches there (surface_renderer.c, draw_batch). */
#include "support/surface_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "splinecast/sc_model.h"

#include <math.h>
#include <stdlib.h>

enum { SIZE = 128 };
/* 16 px per segment: llvmpipe tessellates every off-screen sub-patch too, and 4 px would cost
 * 16x the sub-patches (~20000, minutes); the claim is about the level limit, not the target. */
static const double PIXELS_PER_SEGMENT = 16, FOV_DEG = 0.3;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct deviation {
    double max, p95;
    int pixels;
    unsigned subpatches;
} deviation;

static deviation measure(const sc_model *m, const sc_test_scene *s)
{
    const int w = s->width, h = s->height;
    double *dev = malloc(sizeof *dev * (size_t)w * (size_t)h);
    int n = 0;
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            int i = y * w + x, edge = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    edge |= s->face[i + dy * w + dx] < 0;
            if (edge)
                continue;
            double p[3], px, py, z;
            sc_nurbs_surface_eval(&m->faces[s->face[i]].surface, s->uv[2 * i], s->uv[2 * i + 1], p);
            if (!sc_camera_project(&s->camera, sc_v3(p[0], p[1], p[2]), &px, &py, &z))
                continue;
            dev[n++] = hypot(px - (x + 0.5), py - (y + 0.5));
        }
    qsort(dev, (size_t)n, sizeof *dev, cmp_double);
    deviation d = {n ? dev[n - 1] : 0, n ? dev[(int)floor(0.95 * (n - 1))] : 0, n, s->stats.subpatches};
    free(dev);
    return d;
}

/* A telephoto close-up of the vase's side, slightly oblique: eye 60 mm away, fov 0.3°, so one
 * pixel is about 2.5 µm and a patch spans some 10^4 pixels — levels of several hundred at 16 px
 * per segment (the three-pass run splits the 5 visible patches into ~575 sub-patches of <= 64
 * levels), clamped to 64 in single-pass mode. The eye stays outside every patch's bounding box:
 * for a box that straddles the eye plane the estimation pass takes the viewport area as the
 * patch's size (estimate.c), which under-tessellates real walk-through close-ups; that is a
 * separate limitation, not what this test is about. */
static sc_camera close_up(const sc_model *m)
{
    const sc_nurbs_surface *sf = &m->faces[0].surface;
    double u0, u1, v0, v1, p[3], a[3], b[3];
    sc_nurbs_surface_domain(sf, &u0, &u1, &v0, &v1);
    double u = u0 + 0.13 * (u1 - u0), v = v0 + 0.55 * (v1 - v0), h = 1e-6;
    sc_nurbs_surface_eval(sf, u, v, p);
    sc_nurbs_surface_eval(sf, u + h * (u1 - u0), v, a);
    sc_nurbs_surface_eval(sf, u, v + h * (v1 - v0), b);
    sc_vec3 P = sc_v3(p[0], p[1], p[2]);
    sc_vec3 su = sc_v3_sub(sc_v3(a[0], a[1], a[2]), P), sv = sc_v3_sub(sc_v3(b[0], b[1], b[2]), P);
    sc_vec3 n = sc_v3_norm(sc_v3_cross(su, sv));
    sc_model_stats st;
    sc_model_compute_stats(m, &st);
    sc_vec3 c = sc_v3_scale(sc_v3_add(st.bounds.min, st.bounds.max), 0.5);
    if (sc_v3_dot(n, sc_v3_sub(P, c)) < 0) /* outward: away from the box centre (the axis) */
        n = sc_v3_scale(n, -1);
    sc_vec3 view = sc_v3_norm(sc_v3_add(n, sc_v3_scale(sc_v3_norm(su), 0.4)));
    const double dist = 60;
    return (sc_camera){.eye = sc_v3_add(P, sc_v3_scale(view, dist)),
                       .target = P,
                       .up = sc_v3_norm(sv),
                       .fov_y_deg = FOV_DEG,
                       .near_plane = 0.2 * dist,
                       .far_plane = 5 * dist,
                       .width = SIZE,
                       .height = SIZE};
}

static void test_close_up_needs_pretessellation(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_model *m = NULL;
    if (sc_model_load("samples/vase.igs", NULL, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_camera cam = close_up(m);
    deviation d[2];
    for (int single = 0; single < 2; ++single) {
        sc_test_scene s;
        sc_surface_renderer_desc desc = {
            .aa = SC_AA_NONE, .single_pass = single, .pixels_per_segment = PIXELS_PER_SEGMENT};
        if (sc_test_scene_render(gpu, m, &desc, &cam, &s, &err) != SC_OK)
            fail_msg("render: %s:%d: %s", err.file, err.line, err.message);
        assert_int_equal(s.covered, SIZE * SIZE); /* the surface fills the view */
        d[single] = measure(m, &s);
        sc_test_scene_free(&s);
    }
    print_message("vase close-up %dx%d: three-pass %u sub-patches, deviation max %.4f px, p95 %.4f px "
                  "(%d px)\n",
                  SIZE, SIZE, d[0].subpatches, d[0].max, d[0].p95, d[0].pixels);
    print_message("                    single-pass %u sub-patches, deviation max %.4f px, p95 %.4f px "
                  "(%d px)\n",
                  d[1].subpatches, d[1].max, d[1].p95, d[1].pixels);
    assert_true(d[0].pixels > SIZE * SIZE / 2 && d[1].pixels > SIZE * SIZE / 2);
    assert_true(d[0].subpatches > d[1].subpatches); /* the split happened */
    assert_true(d[0].max <= 0.5);
    assert_true(d[1].max > d[0].max);
    assert_true(d[1].p95 > d[0].p95);
    sc_model_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_close_up_needs_pretessellation),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
