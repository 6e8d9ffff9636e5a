/* Silhouette coverage (src/render/surface/silhouette.c, shaders/surface/silhouette.glsl):
 *  1. GLSL and C agree on the same random inputs (orientation, cosine, shading normal, contour
 *     edge line, outward normal up to float rounding; coverage within the table's texture
 *     filtering, 0.02); the outward normal against the sphere's closed form;
 *  2. the contour-edge classification on a fold's cosine field, and the line's coverage against
 *     the exact box-filtered half-plane area (sc_coverage_exact);
 *  3. independent oracle: the sphere sample at 64² against a 16x16 supersampled render (1024²
 *     without AA, box-filtered in linear light): on the silhouette band (pixels within one pixel
 *     of a covered/background change in the render without AA), --aa coverage must reduce the
 *     squared error of --aa none to less than 0.035 of it (0.0138 with the exact contour of
 *     contour.h, outward shading normals and the covered part's cosine; 0.0152 with the
 *     centre's; 0.052 with normals oriented by the triangle's eye-facing side,
 *     sc_silhouette_outward's case; 0.42 with the tessellated outline's edge).
 *     Without silhouette AA (coverage = 1 at contours) the two images are the same and the test
 *     fails;
 *  4. independent oracle: the sphere seen from a camera aimed at its centre projects to a circle,
 *     so every pixel's exact coverage is the area of the pixel inside it (integrated on 64 x 64
 *     points per pixel against the circle's closed form); rendered unlit on black, the image's
 *     linear value over the albedo is the pixel's alpha, which must match it on the silhouette
 *     band (mean and rms error). */
#include "support/surface_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "render/image_metrics.h"
#include "render/surface/silhouette.h"
#include "splinecast/sc_model.h"

#include <epoxy/gl.h>
#include <stdlib.h>
#include <string.h>

static sc_vec3 random_dir(sc_rng *r)
{
    return sc_v3(sc_rng_range(r, -1, 1), sc_rng_range(r, -1, 1), sc_rng_range(r, -1, 1));
}

static void test_glsl_matches_c(void **state)
{
    sc_test_gpu(state);
    enum { Q = 4096 };
    sc_rng rng = {2026121801};
    float *q = calloc(28 * Q, sizeof(float)), *res = calloc(16 * Q, sizeof(float));
    for (int i = 0; i < Q; ++i) {
        float *f = q + 28 * i;
        sc_vec3 n = random_dir(&rng), p = random_dir(&rng), g = random_dir(&rng);
        p.z -= 2.0; /* in front of the eye */
        const double v[3][3] = {{n.x, n.y, n.z}, {p.x, p.y, p.z}, {g.x, g.y, g.z}};
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c)
                f[4 * k + c] = (float)v[k][c];
        for (int k = 0; k < 6; ++k) /* a screen triangle a few pixels wide at (100, 50) */
            f[12 + k] = (float)((k % 2 ? 50 : 100) + sc_rng_range(&rng, -4, 4));
        f[18] = (float)(sc_rng_next(&rng) % 3);
        for (int k = 0; k < 3; ++k) /* cosines near a contour */
            f[20 + k] = (float)sc_rng_range(&rng, -0.05, 0.4);
        f[24] = (float)(100 + sc_rng_range(&rng, -5, 5));
        f[25] = (float)(50 + sc_rng_range(&rng, -5, 5));
        f[26] = (float)sc_rng_range(&rng, 50, 500),
        f[27] = (float)sc_rng_range(&rng, 50, 500);   /* P00 W, P11 H */
        f[11] = (float)sc_rng_range(&rng, 1e-3, 0.5); /* the shading normal's minimum cosine */
        f[19] = (float)sc_rng_range(&rng, 0, 1),
        f[23] = (float)sc_rng_range(&rng, 0, 0.5); /* coverage, rate */
    }
    sc_error err = {0};
    GLuint prog = 0;
    if (sc_shader_program_create(&(sc_program_desc){.compute = "test/silhouette.comp.glsl"}, &prog, &err) !=
        SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_coverage_table t;
    assert_int_equal(sc_coverage_table_init(&t, NULL, &err), SC_OK);
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, t.n_dist, t.n_angles, 0, GL_RED, GL_FLOAT, t.data);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    sc_gpu_buffer bin, bout;
    assert_int_equal(sc_gpu_buffer_create(&bin, sizeof(float) * 28 * Q, q, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&bout, sizeof(float) * 16 * Q, NULL, &err), SC_OK);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, bin.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, bout.id);
    glUseProgram(prog);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    glUniform1i(glGetUniformLocation(prog, "u_table"), 0);
    glUniform1ui(glGetUniformLocation(prog, "u_count"), Q);
    glDispatchCompute((Q + 63) / 64, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    assert_int_equal(sc_gpu_buffer_read(&bout, 0, sizeof(float) * 16 * Q, res, &err), SC_OK);
    double worst_vec = 0, worst_cov = 0, worst_line = 0;
    int contour = 0, fractional = 0, flag_differs = 0, flipped = 0;
    for (int i = 0; i < Q; ++i) {
        const float *f = q + 28 * i, *r = res + 16 * i;
        sc_vec3 n = sc_v3(f[0], f[1], f[2]), p = sc_v3(f[4], f[5], f[6]), g = sc_v3(f[8], f[9], f[10]);
        sc_vec3 o = sc_silhouette_orient(n, p, g), sn = sc_silhouette_shading_normal(o, p, f[11]);
        const double s[6] = {f[12], f[13], f[14], f[15], f[16], f[17]}, c[3] = {f[20], f[21], f[22]};
        double line[3];
        bool is_contour = sc_silhouette_contour_edge(s, c, (int)f[18], line);
        double cov = sc_silhouette_coverage(line, f[24], f[25], &t);
        const double e[7] = {o.x, o.y, o.z, sc_silhouette_cosine(p, o), sn.x, sn.y, sn.z};
        for (int k = 0; k < 7; ++k)
            worst_vec = fmax(worst_vec, fabs(r[k] - e[k]));
        /* the flag may differ only where float and double land on opposite sides of a threshold */
        if ((r[11] != 0) != is_contour) {
            ++flag_differs;
            continue;
        }
        contour += is_contour;
        fractional += cov > 0 && cov < 1;
        const double scale[2] = {f[26], f[27]};
        sc_vec3 out = sc_silhouette_outward(o, line, scale);
        flipped += is_contour && sc_v3_dot(out, o) < 0;
        worst_vec =
            fmax(worst_vec, fmax(fabs(r[12] - out.x), fmax(fabs(r[13] - out.y), fabs(r[14] - out.z))));
        worst_vec = fmax(worst_vec, fabs(r[15] - sc_silhouette_covered_cosine(f[23], f[19])));
        worst_cov = fmax(worst_cov, fabs(r[7] - cov));
        for (int k = 0; k < 2; ++k)
            worst_line = fmax(worst_line, fabs(r[8 + k] - line[k]));
        worst_line = fmax(worst_line, fabs(r[10] - line[2]) / 200.0); /* relative to |s| ~ 100 px */
    }
    print_message("GLSL vs C over %d queries (%d contour edges, %d fractional coverages, %d flags differ, "
                  "%d normals flipped outwards): vectors %.3g, line %.3g, coverage %.3g\n",
                  Q, contour, fractional, flag_differs, flipped, worst_vec, worst_line, worst_cov);
    assert_true(contour > Q / 20 && fractional > Q / 50 && flipped > contour / 10 && flipped < contour);
    assert_true(flag_differs <= Q / 500);
    assert_true(worst_vec < 1e-5);
    assert_true(worst_line < 1e-5);
    assert_true(worst_cov < 0.02);
    sc_coverage_table_free(&t);
    glDeleteTextures(1, &tex);
    glDeleteProgram(prog);
    sc_gpu_buffer_destroy(&bin), sc_gpu_buffer_destroy(&bout);
    free(q), free(res);
}

/* The outward orientation on the sphere's closed form: at a contour point of a sphere seen from
 * the origin the outward normal is n = (x - centre) / R, and the covered side of the contour
 * (the disc) lies towards the centre's image; both n and -n go in, n must come out, for points
 * all around the contour (perspective: pixel scale P00 W = P11 H = 200 here, any positive
 * scale gives the same signs). Without the flip -n would come out for half the inputs. */
static void test_outward_normal_on_the_sphere(void **state)
{
    (void)state;
    const sc_vec3 centre = sc_v3(0.3, -0.2, -5);
    const double R = 1, f = 200, D = sc_v3_len(centre), r = sqrt(D * D - R * R);
    const double scale[2] = {f, f};
    int checked = 0;
    for (int k = 0; k < 32; ++k) {
        /* a contour point: on the sphere with (x - centre).x = 0, i.e. |x| = r, angle R / D off centre */
        const double a = 2 * 3.141592653589793 * k / 32;
        sc_vec3 w = sc_v3_norm(centre), u = sc_v3_norm(sc_v3_cross(w, sc_v3(0, 1, 0))), v = sc_v3_cross(u, w);
        sc_vec3 dir =
            sc_v3_add(sc_v3_scale(w, r / D),
                      sc_v3_scale(sc_v3_add(sc_v3_scale(u, cos(a)), sc_v3_scale(v, sin(a))), R / D));
        sc_vec3 x = sc_v3_scale(dir, r), n = sc_v3_scale(sc_v3_sub(x, centre), 1 / R);
        /* window positions (pixels, origin at the optical axis) of x and of the centre */
        const double wx = -f * x.x / x.z, wy = -f * x.y / x.z, cx = -f * centre.x / centre.z,
                     cy = -f * centre.y / centre.z;
        double lx = cx - wx, ly = cy - wy, ll = hypot(lx, ly);
        const double line[3] = {lx / ll, ly / ll, -(lx * wx + ly * wy) / ll};
        for (int s = -1; s <= 1; s += 2) {
            sc_vec3 o = sc_silhouette_outward(sc_v3_scale(n, s), line, scale);
            assert_true(sc_v3_dot(o, n) > 0.999);
            ++checked;
        }
    }
    assert_int_equal(checked, 64);
}

/* The classification: a triangle over the cosine field c = sqrt(max(x0 - x, 0) / 10) of a fold
 * along the vertical line x = x0 (contour) has its edge nearest the contour classified, with the
 * line pointing into the triangle; an edge along which c is large, or an inner edge, is not.
 * The coverage of a pixel by the line is the exact half-plane area (sc_coverage_exact) within
 * the table's bilinear interpolation error (65 x 64 nodes: a few 1e-3). */
static void test_contour_edge_and_coverage(void **state)
{
    (void)state;
    const double x0 = 20.3;
    /* vertical outer edge at x = 20 (0.3 px inside the contour), third vertex at x = 16 */
    const double s[6] = {20, 10, 20, 14, 16, 12};
    double c[3];
    for (int k = 0; k < 3; ++k)
        c[k] = sqrt(fmax(x0 - s[2 * k], 0) / 10);
    double line[3];
    assert_true(sc_silhouette_contour_edge(s, c, 0, line));
    sc_assert_near(line[0], -1, 1e-12); /* inside is towards -x */
    sc_assert_near(line[0] * 19.5 + line[1] * 12 + line[2], 0.5, 1e-12);
    assert_false(sc_silhouette_contour_edge(s, c, 1, line)); /* inner edges */
    assert_false(sc_silhouette_contour_edge(s, c, 2, line));
    const double far[3] = {0.8, 0.8, 0.9}; /* the normal is far from grazing */
    assert_false(sc_silhouette_contour_edge(s, far, 0, line));
    sc_coverage_table t;
    sc_error err = {0};
    assert_int_equal(sc_coverage_table_init(&t, NULL, &err), SC_OK);
    sc_rng rng = {99};
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        double a = sc_rng_range(&rng, -3.14159265358979, 3.14159265358979), d = sc_rng_range(&rng, -1.2, 1.2);
        const double qx = 7, qy = -3, l[3] = {cos(a), sin(a), d - (cos(a) * qx + sin(a) * qy)};
        worst = fmax(worst, fabs(sc_silhouette_coverage(l, qx, qy, &t) - sc_coverage_exact(d, a)));
    }
    print_message("edge line coverage: |coverage - exact| <= %.2g\n", worst);
    assert_true(worst < 5e-3);
    sc_coverage_table_free(&t);
}

static void render_rgba(void **state, const sc_model *m, const sc_camera *cam, sc_aa_mode aa,
                        sc_test_scene *s)
{
    sc_error err = {0};
    sc_frame_desc fd = {.background = {0.92f, 0.93f, 0.95f}};
    if (sc_test_scene_render_frame(sc_test_gpu(state), m, &(sc_surface_renderer_desc){.aa = aa}, &fd, cam, s,
                                   &err) != SC_OK)
        fail_msg("%s", err.message);
}

static void test_sphere_against_supersampling(void **state)
{
    enum { N = 64, K = 16 };
    sc_error err = {0};
    sc_model *m = NULL;
    if (sc_model_load("samples/sphere.igs", NULL, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_camera small = sc_test_scene_camera(m, "iso", N, N, 1.5),
              big = sc_test_scene_camera(m, "iso", N * K, N * K, 1.5);
    sc_test_scene ref_s, none, cov;
    render_rgba(state, m, &big, SC_AA_NONE, &ref_s);
    render_rgba(state, m, &small, SC_AA_NONE, &none);
    render_rgba(state, m, &small, SC_AA_COVERAGE, &cov);
    uint8_t *ref = malloc(4 * N * N);
    sc_image_downsample_rgba8(ref_s.rgba, N, N, K, ref);
    /* the silhouette band: pixels of the render without AA where the pixel or one of its 8
     * neighbours is covered while another is not */
    double e_none = 0, e_cov = 0;
    int ring = 0;
    for (int y = 1; y + 1 < N; ++y)
        for (int x = 1; x + 1 < N; ++x) {
            int covered = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    covered += none.face[(y + dy) * N + x + dx] >= 0;
            if (covered == 0 || covered == 9)
                continue;
            ++ring;
            const int i = y * N + x;
            for (int c = 0; c < 3; ++c) {
                double a = (none.rgba[4 * i + c] - ref[4 * i + c]) / 255.0;
                double b = (cov.rgba[4 * i + c] - ref[4 * i + c]) / 255.0;
                e_none += a * a, e_cov += b * b;
            }
        }
    print_message("sphere %dx%d, %d ring pixels: squared error none %.4f, coverage %.4f (ratio %.2f)\n", N, N,
                  ring, e_none, e_cov, e_cov / e_none);
    assert_true(ring > 50);
    assert_true(e_cov < 0.035 * e_none);
    free(ref);
    sc_test_scene_free(&ref_s), sc_test_scene_free(&none), sc_test_scene_free(&cov);
    sc_model_destroy(m);
}

static double srgb_decode(int v)
{
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static void test_sphere_alpha_is_the_exact_disc_coverage(void **state)
{
    enum { N = 96, S = 64 };
    sc_error err = {0};
    sc_model *m = NULL;
    if (sc_model_load("samples/sphere.igs", NULL, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_camera cam = sc_test_scene_camera(m, "iso", N, N, 1.0); /* aimed at the centre, the origin */
    double cx, cy, depth;
    assert_true(sc_camera_project(&cam, sc_v3(0, 0, 0), &cx, &cy, &depth));
    const double dist = sc_v3_len(sc_v3_sub(cam.target, cam.eye));
    const double radius =
        0.5 * N / tan(0.5 * cam.fov_y_deg * 3.141592653589793 / 180) * tan(asin(40.0 / dist));
    const sc_aa_mode modes[2] = {SC_AA_NONE, SC_AA_COVERAGE};
    double mean[2] = {0}, rms[2] = {0};
    int band = 0;
    for (int k = 0; k < 2; ++k) {
        sc_test_scene sc;
        sc_frame_desc fd = {.shading = SC_SHADING_UNLIT}; /* black background, colour = albedo x alpha */
        if (sc_test_scene_render_frame(sc_test_gpu(state), m, &(sc_surface_renderer_desc){.aa = modes[k]},
                                       &fd, &cam, &sc, &err) != SC_OK)
            fail_msg("%s", err.message);
        const double albedo = srgb_decode(sc.rgba[4 * ((int)cy * N + (int)cx) + 1]);
        band = 0;
        for (int y = 0; y < N; ++y)
            for (int x = 0; x < N; ++x) {
                const double r = hypot(x + 0.5 - cx, y + 0.5 - cy);
                if (fabs(r - radius) > 0.75)
                    continue;
                int in = 0;
                for (int j = 0; j < S; ++j)
                    for (int i = 0; i < S; ++i) {
                        const double px = x + (i + 0.5) / S - cx, py = y + (j + 0.5) / S - cy;
                        in += px * px + py * py < radius * radius;
                    }
                const double exact = in / (double)(S * S);
                if (exact <= 0 || exact >= 1)
                    continue;
                const double e = srgb_decode(sc.rgba[4 * (y * N + x) + 1]) / albedo - exact;
                mean[k] += e, rms[k] += e * e, ++band;
            }
        mean[k] /= band, rms[k] = sqrt(rms[k] / band);
        sc_test_scene_free(&sc);
    }
    print_message("sphere %dx%d, contour radius %.3f px, %d partially covered pixels: alpha - exact coverage "
                  "none mean %+.4f rms %.4f, coverage mean %+.4f rms %.4f\n",
                  N, N, radius, band, mean[0], rms[0], mean[1], rms[1]);
    assert_true(band > 150);
    assert_true(rms[0] > 0.15);                          /* the staircase */
    assert_true(fabs(mean[1]) < 0.005 && rms[1] < 0.03); /* 8-bit output: 1/255 steps */
    sc_model_destroy(m);
}

/* Fins only where a contour is possible (normal_cone.h): the faces of trimtest.igs seen from the
 * top get none; of the sphere's 8 patches in the iso view those the contour can cross get them
 * (the image is the same as with fins everywhere: bench aa's PSNR did not change); the count is
 * the renderer's own (stats.finned). */
static void test_fins_only_where_a_contour_is_possible(void **state)
{
    static const struct {
        const char *model, *view;
        int finned;
    } cases[] = {{"samples/trimtest.igs", "top", 0}, {"samples/sphere.igs", "iso", 1}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        sc_error err = {0};
        sc_model *m = NULL;
        if (sc_model_load(cases[k].model, NULL, &m, &err) != SC_OK)
            fail_msg("%s:%d: %s", err.file, err.line, err.message);
        sc_camera cam = sc_test_scene_camera(m, cases[k].view, 64, 64, 1);
        sc_test_scene s;
        render_rgba(state, m, &cam, SC_AA_COVERAGE, &s);
        print_message("%s, %s view: %u of %u sub-patches drawn with fins\n", cases[k].model, cases[k].view,
                      s.stats.finned, s.stats.subpatches);
        if (cases[k].finned)
            assert_true(s.stats.finned > 0);
        else
            assert_int_equal(s.stats.finned, 0);
        sc_test_scene_free(&s);
        sc_model_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glsl_matches_c),
        cmocka_unit_test(test_outward_normal_on_the_sphere),
        cmocka_unit_test(test_contour_edge_and_coverage),
        cmocka_unit_test(test_sphere_against_supersampling),
        cmocka_unit_test(test_sphere_alpha_is_the_exact_disc_coverage),
        cmocka_unit_test(test_fins_only_where_a_contour_is_possible),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
