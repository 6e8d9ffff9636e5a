/* The contour search (src/render/surface/contour.c, shaders/surface/contour.glsl):
 *  1. independent oracle: the sphere sample (radius 40 at the origin) seen from a camera aimed at
 *     its centre has as contour the circle of radius f tan(asin(R / D)) around the centre's image
 *     (perspective) or R f' (orthographic); from surface points near the contour and pixel
 *     centres up to 1.5 px off them, the C search's signed distance equals the circle's;
 *  2. GLSL and C agree on the same inputs (sphere and torus, perspective and orthographic) —
 *     success flags, line normals and the distance of the query pixel — within float accuracy.
 * A search that found a contour point other than the pixel's foot point (the tangent line's
 * error would be the contour's sag, ~0.05 px here) or a wrong pixel-space normal fails 1. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "model/model.h"
#include "render/camera.h"
#include "render/surface/contour.h"
#include "render/surface/patch_buffer.h"
#include "splinecast/sc_model.h"

#include <epoxy/gl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct scene {
    sc_model *model;
    sc_patch_buffer pb;
    sc_bezier_surface *patches; /* the patch buffer's float nets in double, as the GPU sees them */
    sc_camera cam;
    sc_contour_view view;
    float mv[16], proj[16];
} scene;

static void scene_load(scene *s, const char *path, int size, bool ortho)
{
    memset(s, 0, sizeof *s);
    sc_error err = {0};
    if (sc_model_load(path, NULL, &s->model, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_int_equal(sc_patch_buffer_build(s->model, &s->pb, &err), SC_OK);
    s->patches = calloc((size_t)s->pb.n_patches, sizeof *s->patches);
    for (int i = 0; i < s->pb.n_patches; ++i) {
        const sc_gpu_patch *g = &s->pb.patches[i];
        sc_bezier_surface *p = &s->patches[i];
        p->degree_u = (int)(g->degrees & 0xffff), p->degree_v = (int)(g->degrees >> 16);
        size_t n = (size_t)(p->degree_u + 1) * (size_t)(p->degree_v + 1) * 4;
        p->pw = malloc(n * sizeof(double));
        for (size_t k = 0; k < n; ++k)
            p->pw[k] = s->pb.points[4 * (size_t)g->ctrl_offset + k];
    }
    sc_model_stats st;
    sc_model_compute_stats(s->model, &st);
    /* aimed at the model's centre (the sphere's: its image is a circle) */
    assert_int_equal(
        sc_camera_view("iso", sc_v3(0, 0, 0), 0.5 * sc_box3_diag(st.bounds), size, size, &s->cam, &err),
        SC_OK);
    if (ortho)
        assert_int_equal(sc_camera_set_orthographic(&s->cam, 0, &err), SC_OK);
    float mvp[16];
    sc_camera_gl_matrices(&s->cam, s->pb.origin, s->mv, mvp);
    sc_camera_gl_projection(&s->cam, s->proj);
    for (int k = 0; k < 16; ++k)
        s->view.model_view[k] = s->mv[k], s->view.projection[k] = s->proj[k];
    s->view.viewport[0] = s->view.viewport[1] = size;
}

static void scene_free(scene *s)
{
    for (int i = 0; i < s->pb.n_patches; ++i)
        free(s->patches[i].pw);
    free(s->patches);
    sc_patch_buffer_free(&s->pb);
    sc_model_destroy(s->model);
}

/* Window position (pixels, y up) of a recentred point. */
static void window_point(const scene *s, const double x[3], double w[2])
{
    const double *m = s->view.model_view, *p = s->view.projection;
    double e[4] = {0, 0, 0, 1}, c[4] = {0};
    for (int r = 0; r < 3; ++r)
        e[r] = m[r] * x[0] + m[4 + r] * x[1] + m[8 + r] * x[2] + m[12 + r];
    for (int r = 0; r < 4; ++r)
        c[r] = p[r] * e[0] + p[4 + r] * e[1] + p[8 + r] * e[2] + p[12 + r] * e[3];
    for (int k = 0; k < 2; ++k)
        w[k] = (c[k] / c[3] * 0.5 + 0.5) * s->view.viewport[k];
}

/* Queries: per patch, grid points with |c| < 0.25 (within about a pixel of the contour here), the
 * pixel centre q up to 1.5 px off their image. 8 floats each (patch, s, t, 0, q, 0, 0). */
static int make_queries(const scene *s, sc_rng *rng, float *q, int cap)
{
    int n = 0;
    for (int i = 0; i < s->pb.n_patches; ++i)
        for (int b = 0; b <= 24; ++b)
            for (int a = 0; a <= 24 && n < cap; ++a) {
                double st[2] = {a / 24.0, b / 24.0};
                if (!(fabs(sc_contour_cosine(&s->patches[i], &s->view, st[0], st[1])) < 0.25))
                    continue;
                double x[3], w[2];
                sc_bezier_surface_eval(&s->patches[i], st[0], st[1], x, NULL, NULL);
                window_point(s, x, w);
                float *f = q + 8 * n++;
                f[0] = (float)i, f[1] = (float)st[0], f[2] = (float)st[1];
                f[4] = (float)(w[0] + sc_rng_range(rng, -1.5, 1.5));
                f[5] = (float)(w[1] + sc_rng_range(rng, -1.5, 1.5));
            }
    return n;
}

static bool c_line(const scene *s, const float *f, double line[3], double *fold_rate)
{
    const double q[2] = {f[4], f[5]};
    return sc_contour_line(&s->patches[(int)f[0]], &s->view, f[1], f[2], q, line, fold_rate);
}

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void test_sphere_contour_is_the_exact_circle(void **state)
{
    (void)state;
    for (int ortho = 0; ortho < 2; ++ortho) {
        scene s;
        scene_load(&s, "samples/sphere.igs", 128, ortho);
        const double zero[3] = {-s.pb.origin[0], -s.pb.origin[1], -s.pb.origin[2]};
        double ctr[2];
        window_point(&s, zero, ctr);
        sc_vec3 dv = sc_v3_sub(s.cam.target, s.cam.eye);
        const double dist = sc_v3_len(dv),
                     fpx = 0.5 * 128 / tan(0.5 * s.cam.fov_y_deg * 3.141592653589793 / 180);
        const double radius = ortho ? 40.0 * 128 / s.cam.ortho_height : fpx * tan(asin(40.0 / dist));
        sc_rng rng = {20261218};
        enum { CAP = 4000 };
        float *q = calloc(8 * CAP, sizeof(float));
        int n = make_queries(&s, &rng, q, CAP), found = 0;
        /* the fold rate c^2 / delta at the contour: along a ray at angle b from the centre's
         * direction c^2 = 1 - (D sin b / R)^2 and the image radius is f tan b, so at the contour
         * (sin b = R / D) it is 2 D cos^3 b / (R f); orthographic: c^2 = 1 - (x / radius)^2, 2 / radius */
        const double cb = sqrt(1 - (40.0 / dist) * (40.0 / dist));
        const double rate = ortho ? 2 / radius : 2 * dist * cb * cb * cb / (40.0 * fpx);
        double worst = 0, worst_rate = 0, *rate_err = calloc((size_t)n, sizeof(double));
        for (int i = 0; i < n; ++i) {
            const float *f = q + 8 * i;
            double line[3], fold_rate;
            if (!c_line(&s, f, line, &fold_rate))
                continue;
            ++found; /* signed: positive inside the disc */
            double d = line[0] * f[4] + line[1] * f[5] + line[2];
            worst = fmax(worst, fabs(d - (radius - hypot(f[4] - ctr[0], f[5] - ctr[1]))));
            worst_rate = fmax(worst_rate, fabs(fold_rate / rate - 1));
            rate_err[found - 1] = fabs(fold_rate / rate - 1);
        }
        qsort(rate_err, (size_t)found, sizeof *rate_err, by_value);
        const double median_rate = found ? rate_err[found / 2] : 1.0;
        free(rate_err);
        print_message(
            "sphere, %s: contour radius %.3f px, %d of %d searches found it, |d - exact| <= %.2g px, "
            "fold rate %.4g/px: relative error median %.2g, worst %.2g\n",
            ortho ? "orthographic" : "perspective", radius, found, n, worst, rate, median_rate, worst_rate);
        /* the misses are the poles' degenerate normals (st = 0 or 1 in v) */
        assert_true(n > 500 && found > 0.95 * n);
        assert_true(worst < 1e-4);
        /* the side samples sit 0.02 in the parameters off the contour along the cosine's
         * parameter gradient, which near the poles maps to a skewed screen direction: the rate is
         * a first-order estimate (the shading cosine takes its square root) */
        assert_true(median_rate < 0.05 && worst_rate < 0.5);
        free(q);
        scene_free(&s);
    }
}

static void test_glsl_matches_c(void **state)
{
    sc_test_gpu(state);
    sc_error err = {0};
    GLuint prog = 0;
    if (sc_shader_program_create(&(sc_program_desc){.compute = "test/contour.comp.glsl"}, &prog, &err) !=
        SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    const char *models[] = {"samples/sphere.igs", "samples/torus.igs"};
    for (int mi = 0; mi < 2; ++mi)
        for (int ortho = 0; ortho < 2; ++ortho) {
            scene s;
            scene_load(&s, models[mi], 128, ortho);
            sc_rng rng = {7 + 2 * mi + ortho};
            enum { CAP = 4000 };
            float *q = calloc(8 * CAP, sizeof(float)), *res = calloc(8 * CAP, sizeof(float));
            int n = make_queries(&s, &rng, q, CAP);
            sc_gpu_buffer bp, bpts, bin, bout;
            assert_int_equal(
                sc_gpu_buffer_create(&bp, sizeof(sc_gpu_patch) * (size_t)s.pb.n_patches, s.pb.patches, &err),
                SC_OK);
            assert_int_equal(sc_gpu_buffer_create(&bpts, 16 * s.pb.n_points, s.pb.points, &err), SC_OK);
            assert_int_equal(sc_gpu_buffer_create(&bin, sizeof(float) * 8 * (size_t)n, q, &err), SC_OK);
            assert_int_equal(sc_gpu_buffer_create(&bout, sizeof(float) * 8 * (size_t)n, NULL, &err), SC_OK);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, bin.id);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, bout.id);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, bp.id);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, bpts.id);
            glUseProgram(prog);
            glUniform1ui(glGetUniformLocation(prog, "u_count"), (GLuint)n);
            glUniformMatrix4fv(glGetUniformLocation(prog, "u_model_view"), 1, GL_FALSE, s.mv);
            glUniformMatrix4fv(glGetUniformLocation(prog, "u_projection"), 1, GL_FALSE, s.proj);
            glUniform2f(glGetUniformLocation(prog, "u_viewport"), 128, 128);
            glDispatchCompute((GLuint)(n + 63) / 64, 1, 1);
            glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
            assert_int_equal(sc_gpu_buffer_read(&bout, 0, sizeof(float) * 8 * (size_t)n, res, &err), SC_OK);
            int found = 0, differ = 0;
            double worst_n = 0, worst_d = 0, worst_c = 0, worst_r = 0;
            for (int i = 0; i < n; ++i) {
                const float *f = q + 8 * i, *r = res + 8 * i;
                double line[3], fold_rate = 0;
                bool ok = c_line(&s, f, line, &fold_rate);
                if (ok != (r[3] != 0)) {
                    ++differ;
                    continue;
                }
                if (!ok)
                    continue;
                ++found; /* (the cosine where the search succeeded: the poles' normals are noise) */
                worst_c =
                    fmax(worst_c, fabs(r[4] - sc_contour_cosine(&s.patches[(int)f[0]], &s.view, f[1], f[2])));
                worst_n = fmax(worst_n, fmax(fabs(r[0] - line[0]), fabs(r[1] - line[1])));
                worst_r = fmax(worst_r, fabs(r[5] - fold_rate) / fmax(fold_rate, 1e-3));
                const double dc = line[0] * f[4] + line[1] * f[5] + line[2],
                             dg = r[0] * f[4] + r[1] * f[5] + r[2];
                worst_d = fmax(worst_d, fabs(dg - dc));
            }
            print_message("%s, %s: %d queries, %d found by both, %d flags differ: cosine %.2g, normal %.2g, "
                          "distance %.2g px, fold rate %.2g (relative)\n",
                          models[mi], ortho ? "orthographic" : "perspective", n, found, differ, worst_c,
                          worst_n, worst_d, worst_r);
            /* the torus's misses: its contour ends in cusps and runs into its hidden part */
            assert_true(n > 300 && found > (mi == 0 ? 0.9 : 0.75) * n);
            assert_true(differ <= n / 100);
            assert_true(worst_c < 1e-5);
            assert_true(worst_n < 1e-3);
            assert_true(worst_d < 5e-3);
            assert_true(worst_r < 0.1); /* c^2 ~ 1e-3 over offsets ~ 0.03 px, in float */
            sc_test_gpu_assert_clean(sc_test_gpu(state));
            sc_gpu_buffer_destroy(&bp), sc_gpu_buffer_destroy(&bpts), sc_gpu_buffer_destroy(&bin),
                sc_gpu_buffer_destroy(&bout);
            free(q), free(res);
            scene_free(&s);
        }
    glDeleteProgram(prog);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_contour_is_the_exact_circle),
        cmocka_unit_test(test_glsl_matches_c),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
