/* Pixel accuracy of the surface renderer (thesis §3.6: "pixel-precise projection of the base
 * surfaces and the corresponding domain coordinates", §3.5: exact trimming at the fragment's
 * centre), checked against CPU references that share nothing with the GPU path:
 *  (a) at covered pixels away from silhouettes the G-buffer's (u,v), evaluated on the exact
 *      NURBS surface (Cox–de Boor, sc_nurbs_surface_eval) and projected with the camera, lands
 *      within 0.5 px of the pixel centre, and the brute-force trim reference says "inside";
 *  (b) a CPU ray per pixel against the exact trimmed faces (tests/support/ray_faces.h: Newton on
 *      the Bézier patches, brute-force trim classification) agrees with the G-buffer's face id on
 *      >= 99.5 % of the pixels away from silhouettes.
 * AA is off: with coverage AA, partially covered fragments go to the A-buffer instead of the
 * G-buffer, and the claim under test is the binary classification at the pixel centre.
 *
 * "Away from silhouettes": a pixel is excluded when the CPU hit of the pixel or of one of its 8
 * neighbours grazes the surface (|cos(ray, normal)| < 0.15) — there the image of the flat
 * tessellation and of the exact surface legitimately differ by the tessellation's sagitta — or
 * (for (a)) when its 3x3 neighbourhood in the G-buffer contains background. */
#include "support/ray_faces.h"
#include "support/surface_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "splinecast/sc_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { GRAZING_PERCENT = 15 };

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double percentile(double *v, int n, double p)
{
    if (n == 0)
        return 0;
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return v[(int)fmin(n - 1, floor(p * n))];
}

/* Unit normal of the face's surface at (u,v) by central differences of the exact surface
 * (only its direction matters, for the grazing test). */
static double cos_view(const sc_face *f, double u, double v, sc_vec3 dir)
{
    double u0, u1, v0, v1, a[3], b[3], c[3], d[3];
    sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
    double hu = 1e-6 * (u1 - u0), hv = 1e-6 * (v1 - v0);
    double ua = fmax(u0, u - hu), ub = fmin(u1, u + hu), va = fmax(v0, v - hv), vb = fmin(v1, v + hv);
    sc_nurbs_surface_eval(&f->surface, ua, v, a);
    sc_nurbs_surface_eval(&f->surface, ub, v, b);
    sc_nurbs_surface_eval(&f->surface, u, va, c);
    sc_nurbs_surface_eval(&f->surface, u, vb, d);
    sc_vec3 su = sc_v3(b[0] - a[0], b[1] - a[1], b[2] - a[2]),
            sv = sc_v3(d[0] - c[0], d[1] - c[1], d[2] - c[2]);
    sc_vec3 n = sc_v3_cross(su, sv);
    double ln = sc_v3_len(n);
    return ln > 0 ? fabs(sc_v3_dot(n, dir)) / ln : 0;
}

typedef struct accuracy_case {
    const char *path, *view;
    int size;
    double zoom;
} accuracy_case;

static void check_case(void **state, const accuracy_case *c)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_model *m = NULL;
    if (sc_model_load(c->path, NULL, &m, &err) != SC_OK)
        fail_msg("%s: %s:%d: %s", c->path, err.file, err.line, err.message);
    sc_camera cam = sc_test_scene_camera(m, c->view, c->size, c->size, c->zoom);
    sc_test_scene s;
    if (sc_test_scene_render(gpu, m, &(sc_surface_renderer_desc){.aa = SC_AA_NONE}, &cam, &s, &err) != SC_OK)
        fail_msg("%s: render: %s:%d: %s", c->path, err.file, err.line, err.message);
    sc_test_ray_faces *rf = sc_test_ray_faces_create(m, 16);
    const int w = s.width, h = s.height, n = w * h;

    /* CPU rays through every pixel centre. */
    sc_test_ray_hit *hit = malloc(sizeof *hit * (size_t)n);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            sc_vec3 o, d;
            sc_camera_ray(&cam, x + 0.5, y + 0.5, &o, &d);
            hit[y * w + x] = sc_test_ray_faces_cast(rf, o, d);
        }
    unsigned char *graze = calloc((size_t)n, 1), *bg_near = calloc((size_t)n, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h)
                        continue;
                    const sc_test_ray_hit *q = &hit[yy * w + xx];
                    graze[y * w + x] |= q->face >= 0 && q->cos_view < GRAZING_PERCENT / 100.0;
                    bg_near[y * w + x] |= s.face[yy * w + xx] < 0;
                }

    /* (a) projection of the exact surface at the G-buffer's (u,v), and trim classification. */
    double *dev = malloc(sizeof *dev * (size_t)n);
    int n_dev = 0, trimmed = 0, trimmed_far = 0, excluded_a = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int i = y * w + x, f = s.face[i];
            if (f < 0)
                continue;
            double u = s.uv[2 * i], v = s.uv[2 * i + 1], p[3], px, py, z;
            sc_vec3 o, d;
            sc_camera_ray(&cam, x + 0.5, y + 0.5, &o, &d);
            if (graze[i] || bg_near[i] || cos_view(&m->faces[f], u, v, d) < GRAZING_PERCENT / 100.0) {
                ++excluded_a;
                continue;
            }
            sc_nurbs_surface_eval(&m->faces[f].surface, u, v, p);
            assert_true(sc_camera_project(&cam, sc_v3(p[0], p[1], p[2]), &px, &py, &z));
            dev[n_dev++] = hypot(px - (x + 0.5), py - (y + 0.5));
            if (!sc_test_ray_faces_inside(rf, f, u, v)) {
                ++trimmed;
                /* The G-buffer holds (u,v) as float: within float rounding of a trim curve the
                 * double-precision reference may decide either way. */
                trimmed_far += sc_test_ray_faces_trim_distance(rf, f, u, v) > 1e-5 * sc_model_size(m);
            }
        }
    double max_dev = 0;
    for (int i = 0; i < n_dev; ++i)
        max_dev = fmax(max_dev, dev[i]);
    double p95 = percentile(dev, n_dev, 0.95);

    /* (b) CPU ray hits vs G-buffer coverage. */
    int hits = 0, agree = 0, wrong_face = 0, missing = 0, misses = 0, extra = 0, excluded_b = 0;
    for (int i = 0; i < n; ++i) {
        if (graze[i]) {
            ++excluded_b;
            continue;
        }
        if (hit[i].face >= 0) {
            ++hits;
            agree += s.face[i] == hit[i].face;
            wrong_face += s.face[i] >= 0 && s.face[i] != hit[i].face;
            missing += s.face[i] < 0;
        } else {
            ++misses;
            extra += s.face[i] >= 0;
        }
    }
    double rate = hits ? (double)agree / hits : 0;
    print_message("%s (%s, %dx%d, zoom %.3g): %d covered px, %d faces, %u sub-patches\n", c->path, c->view, w,
                  h, c->zoom, s.covered, m->n_faces, s.stats.subpatches);
    print_message("  (a) %d px checked (%d excluded near silhouettes/background): |proj S(u,v) - centre| "
                  "max %.4f px, p95 %.4f px; %d classified trimmed (%d farther than 1e-5 of a curve)\n",
                  n_dev, excluded_a, max_dev, p95, trimmed, trimmed_far);
    print_message("  (b) %d CPU-hit px (%d px excluded as grazing): %.3f %% covered by the same face "
                  "(%d by another face, %d uncovered); %d CPU-miss px, %d of them covered\n",
                  hits, excluded_b, 100 * rate, wrong_face, missing, misses, extra);
    assert_true(n_dev > s.covered / 3);
    assert_true(max_dev <= 0.5);
    assert_int_equal(trimmed_far, 0);
    assert_true(hits > n / 20);
    assert_true(rate >= 0.995);
    assert_true(extra <= 0.005 * (misses + hits));
    free(dev);
    free(graze);
    free(bg_near);
    free(hit);
    sc_test_ray_faces_destroy(rf);
    sc_test_scene_free(&s);
    sc_model_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

static void test_bracket(void **state)
{
    check_case(state, &(accuracy_case){"samples/bracket.igs", "iso", 192, 1.6});
}

static void test_vase(void **state)
{
    check_case(state, &(accuracy_case){"samples/vase.igs", "front", 160, 1});
}

static void test_trimtest(void **state)
{
    check_case(state, &(accuracy_case){"samples/trimtest.igs", "top", 160, 1});
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bracket),
        cmocka_unit_test(test_vase),
        cmocka_unit_test(test_trimtest),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
