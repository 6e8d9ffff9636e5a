/* GLSL trim classifiers (shaders/trim/classify_*.glsl) and coverage (coverage.glsl) against
 * their C originals: the same (u,v) points, as floats, are classified by a compute shader with
 * all three methods and by the C classifiers on the same words, over random faces
 * (tests/support/trim_faces.h) and the trimmed faces of samples/trimtest.igs and bracket.igs.
 *
 * Properties: (1) no inside/outside disagreement for any point farther than 1e-6 of the domain
 * size from a trim curve (distance by the independent brute force of trim/reference.h). Nearer
 * points may differ: one float rounding of the normalised point is ~6e-8 of the domain size.
 * (2) the GLSL coverage (table as a GL_R32F texture, linear filtering, clamp, coverage.h's map)
 * is within 1e-3 mean / 0.02 max of the C coverage of the C hit, over the points whose C
 * coverage is fractional; texture filtering in 8-bit fixed-point weights (GL allows it) is the
 * expected difference, ~1/256 of a table step. This needs the GLSL hit's points as offsets from
 * p (hit.glsl: with absolute float points the far-from-origin random face gave mean 2e-2 / max
 * 0.5) and the same length formula in C and GLSL (curve_words.c: with hypotf a near tie in the
 * narrowing went the other way on bracket.igs, 0.028).
 *
 * Points: per face half uniform over the face's trim box (+5%), half within 1e-6 .. 5e-4 of the
 * domain size of a curve point, where the bisections run deepest. Each face gets a Jacobian of
 * a pixel of 1/PIXELS of its domain size (rotated, 1:2 anisotropic), so the near points sit in
 * pixels that the curves cross. The points take turns with three boundary search radii: none
 * (the unlimited search), 0 (parity only) and the coverage's radius for the point's Jacobian.
 * The curve evaluations per point of C and GLSL are printed too (equal but for a few near-tie
 * points: the two do the same work). */
#include "support/test_gpu.h"
#include "support/test_util.h"
#include "support/trim_faces.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "math/bezier.h"
#include "splinecast/sc_model.h"
#include "trim/coverage.h"
#include "trim/curve_words.h"
#include "trim/partition.h"
#include "trim/reference.h"

#include <epoxy/gl.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define N_RANDOM        6
#define POINTS_PER_FACE 10000
/* pixels per domain size: the scale of the Jacobians */
#define PIXELS    256
#define MAX_FACES 64

typedef struct gpu_point {
    float p[2];
    uint32_t face_offset[3];
    float radius; /* boundary search radius in face units (partition.h, sc_trim_classify_within) */
    float J[4];
} gpu_point;

typedef struct gpu_result {
    uint32_t inside;
    float coverage[3];
    int32_t curve_evals[3];
} gpu_result;

static const sc_trim_method methods[3] = {SC_TRIM_KD, SC_TRIM_DOUBLE_BINARY, SC_TRIM_CURVE_LIST};

static void make_face(int i, sc_rng *rng, sc_face *f)
{
    memset(f, 0, sizeof *f);
    f->entity = -1;
    switch (i % 3) {
    case 0:
        sc_test_star_loop(rng, sc_v2(0.5, 0.5), 0.45, 5 + i, 0, f);
        sc_test_star_loop(rng, sc_v2(0.5, 0.5), 0.15, 4, 1, f);
        break;
    case 1: /* far from the origin: the float map's precision matters (face_header.glsl) */
        sc_test_many_curves_loop(rng, sc_v2(100.0, -3.0), 0.01, 40 + 10 * i, 0.02, f);
        break;
    default:
        sc_test_circle_loop(sc_v2(-2.0, 7.0), 1.5, i & 1, 0, f);
        sc_test_star_loop(rng, sc_v2(-2.0, 7.0), 0.8, 6, 1, f);
        break;
    }
}

typedef struct run {
    const char *name;
    int n_faces;
    const sc_face *faces[MAX_FACES];
} run;

static void check_faces(sc_gpu_context *gpu, const run *r, uint64_t seed, GLuint prog, GLuint tex)
{
    sc_rng rng = {seed};
    sc_error err = {0};
    sc_trim_reference *refs = calloc((size_t)r->n_faces, sizeof *refs);
    sc_trim_buffer bufs[3];
    assert_non_null(refs);
    for (int m = 0; m < 3; ++m)
        assert_int_equal(sc_trim_buffer_init(&bufs[m], methods[m]), SC_OK);
    for (int i = 0; i < r->n_faces; ++i) {
        assert_int_equal(sc_trim_reference_build(r->faces[i], &refs[i], &err), SC_OK);
        for (int m = 0; m < 3; ++m)
            if (sc_trim_buffer_add_face(&bufs[m], r->faces[i], NULL, NULL, &err) != SC_OK)
                fail_msg("%s face %d: %s", r->name, i, err.message);
    }
    /* One SSBO: the three buffers' words one after the other (offsets are face-relative). */
    size_t base[3] = {0, bufs[0].n_words, bufs[0].n_words + bufs[1].n_words};
    size_t n_words = base[2] + bufs[2].n_words;
    uint32_t *words = malloc(n_words * 4);
    assert_non_null(words);
    for (int m = 0; m < 3; ++m)
        memcpy(words + base[m], bufs[m].words, bufs[m].n_words * 4);

    const unsigned n = (unsigned)r->n_faces * POINTS_PER_FACE;
    gpu_point *pts = calloc(n, sizeof *pts);
    int *face_of = calloc(n, sizeof *face_of);
    assert_non_null(pts);
    assert_non_null(face_of);
    for (int i = 0; i < r->n_faces; ++i) {
        sc_box2 box = sc_box2_empty();
        for (int k = 0; k < refs[i].n_pieces; ++k)
            sc_box2_add(&box, refs[i].hulls[k].min), sc_box2_add(&box, refs[i].hulls[k].max);
        double size = refs[i].size, px = size / PIXELS, a = sc_rng_range(&rng, 0, 6.283);
        float J[4] = {(float)(px * cos(a)), (float)(-0.5 * px * sin(a)), (float)(px * sin(a)),
                      (float)(0.5 * px * cos(a))};
        for (int k = 0; k < POINTS_PER_FACE; ++k) {
            sc_vec2 p;
            if (k % 2 == 0) {
                double mu = 0.05 * (box.max.x - box.min.x), mv = 0.05 * (box.max.y - box.min.y);
                p = sc_v2(sc_rng_range(&rng, box.min.x - mu, box.max.x + mu),
                          sc_rng_range(&rng, box.min.y - mv, box.max.y + mv));
            } else {
                const sc_bezier_curve *c = &refs[i].pieces[(int)(sc_rng_uniform(&rng) * refs[i].n_pieces)];
                double q[2], d = pow(10.0, sc_rng_range(&rng, -6.0, -3.3)) * size,
                             b = sc_rng_range(&rng, 0, 6.283);
                sc_bezier_horner(c->pw, c->degree, 2, sc_rng_uniform(&rng), q);
                p = sc_v2(q[0] + d * cos(b), q[1] + d * sin(b));
            }
            unsigned j = (unsigned)(i * POINTS_PER_FACE + k);
            pts[j].p[0] = (float)p.x, pts[j].p[1] = (float)p.y;
            for (int m = 0; m < 3; ++m)
                pts[j].face_offset[m] = (uint32_t)(base[m] + bufs[m].face_offset[i]);
            memcpy(pts[j].J, J, sizeof J);
            /* Points take turns with the unlimited boundary search, none (radius 0: the parity
             * alone) and the coverage's radius: C and GLSL must agree in all three. */
            const double Jd[4] = {J[0], J[1], J[2], J[3]};
            const float radius[3] = {SC_TRIM_RADIUS_UNLIMITED, 0.0f, (float)sc_trim_coverage_radius(Jd)};
            pts[j].radius = radius[k % 3];
            face_of[j] = i;
        }
    }

    sc_gpu_buffer wbuf, pbuf, rbuf;
    assert_int_equal(sc_gpu_buffer_create(&wbuf, n_words * 4, words, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&pbuf, n * sizeof *pts, pts, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&rbuf, n * sizeof(gpu_result), NULL, &err), SC_OK);
    glUseProgram(prog);
    glUniform1ui(glGetUniformLocation(prog, "n"), n);
    glUniform1i(glGetUniformLocation(prog, "table"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, wbuf.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, pbuf.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, rbuf.id);
    glDispatchCompute((n + 63) / 64, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    gpu_result *res = malloc(n * sizeof *res);
    assert_non_null(res);
    assert_int_equal(sc_gpu_buffer_read(&rbuf, 0, n * sizeof *res, res, &err), SC_OK);
    sc_test_gpu_assert_clean(gpu);

    sc_coverage_table table;
    assert_int_equal(sc_coverage_table_init(&table, NULL, &err), SC_OK);
    int far[3] = {0}, near_diff[3] = {0}, far_diff[3] = {0}, inside[3] = {0}, n_frac[3] = {0};
    long evals_c[3] = {0}, evals_g[3] = {0};
    int evals_diff[3] = {0};
    double cov_sum[3] = {0}, cov_max[3] = {0}, c_mean[3] = {0}, g_mean[3] = {0};
    for (unsigned j = 0; j < n; ++j) {
        int i = face_of[j];
        sc_vec2 p = sc_v2(pts[j].p[0], pts[j].p[1]); /* the very float point the GPU got */
        double J[4] = {pts[j].J[0], pts[j].J[1], pts[j].J[2], pts[j].J[3]};
        double d = sc_trim_reference_distance(&refs[i], p);
        for (int m = 0; m < 3; ++m) {
            sc_trim_hit h = sc_trim_classify_within(&bufs[m], i, p, pts[j].radius);
            int g = (int)((res[j].inside >> m) & 1u);
            evals_c[m] += h.curve_evals, evals_g[m] += res[j].curve_evals[m];
            if (h.curve_evals != res[j].curve_evals[m] && ++evals_diff[m] <= 3)
                print_message("%s %s: face %d point (%.9g, %.9g): %d curve evaluations in C, %d in GLSL\n",
                              r->name, sc_trim_method_name(methods[m]), i, p.x, p.y, h.curve_evals,
                              res[j].curve_evals[m]);
            inside[m] += g;
            if (d > 1e-6 * refs[i].size) {
                far[m]++;
                if (h.inside != g) {
                    far_diff[m]++;
                    if (far_diff[m] <= 5)
                        print_message(
                            "%s %s: face %d point (%.9g, %.9g) C %d GLSL %d, distance %.3g (seed %llx)\n",
                            r->name, sc_trim_method_name(methods[m]), i, p.x, p.y, h.inside, g, d,
                            (unsigned long long)seed);
                }
            } else if (h.inside != g) {
                near_diff[m]++;
            }
            double cc = sc_trim_coverage(&h, p, J, &table), gc = res[j].coverage[m];
            if (cc > 0 && cc < 1 && h.inside == g) {
                n_frac[m]++;
                cov_sum[m] += fabs(cc - gc), cov_max[m] = fmax(cov_max[m], fabs(cc - gc));
                c_mean[m] += cc, g_mean[m] += gc;
            }
        }
    }
    for (int m = 0; m < 3; ++m) {
        print_message("%-9s %-13s: %u points, %d inside (GLSL), %d farther than 1e-6: %d disagreements; "
                      "%d disagreements nearer\n",
                      r->name, sc_trim_method_name(methods[m]), n, inside[m], far[m], far_diff[m],
                      near_diff[m]);
        print_message("%-9s %-13s: curve evaluations per point C %.2f GLSL %.2f, %d points differ\n", r->name,
                      sc_trim_method_name(methods[m]), (double)evals_c[m] / n, (double)evals_g[m] / n,
                      evals_diff[m]);
        print_message("%-9s %-13s: coverage on %d fractional pixels: mean C %.4f GLSL %.4f, |GLSL - C| "
                      "mean %.2e max %.2e\n",
                      r->name, sc_trim_method_name(methods[m]), n_frac[m], c_mean[m] / n_frac[m],
                      g_mean[m] / n_frac[m], cov_sum[m] / n_frac[m], cov_max[m]);
    }
    for (int m = 0; m < 3; ++m) {
        assert_int_equal(far_diff[m], 0);
        assert_true(n_frac[m] > 0);
        assert_true(cov_sum[m] / n_frac[m] <= 1e-3);
        assert_true(cov_max[m] <= 0.02);
    }

    sc_coverage_table_free(&table);
    free(res);
    sc_gpu_buffer_destroy(&wbuf);
    sc_gpu_buffer_destroy(&pbuf);
    sc_gpu_buffer_destroy(&rbuf);
    free(pts);
    free(face_of);
    free(words);
    for (int m = 0; m < 3; ++m)
        sc_trim_buffer_free(&bufs[m]);
    for (int i = 0; i < r->n_faces; ++i)
        sc_trim_reference_free(&refs[i]);
    free(refs);
}

/* The coverage table as coverage.h documents it: R32F, width n_dist, height n_angles. */
static GLuint table_texture(void)
{
    sc_coverage_table t;
    sc_error err = {0};
    assert_int_equal(sc_coverage_table_init(&t, NULL, &err), SC_OK);
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, t.n_dist, t.n_angles, 0, GL_RED, GL_FLOAT, t.data);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    sc_coverage_table_free(&t);
    return tex;
}

static GLuint classify_program(void)
{
    GLuint prog = 0;
    sc_error err = {0};
    if (sc_shader_program_create(&(sc_program_desc){.compute = "test/trim_classify.comp.glsl"}, &prog,
                                 &err) != SC_OK)
        fail_msg("%s", err.message);
    return prog;
}

static void test_random_faces(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_rng rng = {0x7A1D6E5ull};
    sc_face faces[N_RANDOM];
    run r = {.name = "random", .n_faces = N_RANDOM};
    for (int i = 0; i < N_RANDOM; ++i) {
        make_face(i, &rng, &faces[i]);
        r.faces[i] = &faces[i];
    }
    GLuint prog = classify_program(), tex = table_texture();
    check_faces(gpu, &r, 0x5EED1ull, prog, tex);
    glDeleteTextures(1, &tex);
    glDeleteProgram(prog);
    for (int i = 0; i < N_RANDOM; ++i)
        sc_face_free(&faces[i]);
}

static void check_sample(void **state, const char *path, const char *name)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_model *m = NULL;
    sc_error err = {0};
    if (sc_model_load(path, NULL, &m, &err) != SC_OK)
        fail_msg("%s: %s", path, err.message);
    run r = {.name = name};
    for (int i = 0; i < m->n_faces && r.n_faces < MAX_FACES; ++i)
        if (m->faces[i].n_loops > 0)
            r.faces[r.n_faces++] = &m->faces[i];
    print_message("%s: %d of %d faces trimmed\n", path, r.n_faces, m->n_faces);
    assert_true(r.n_faces > 0);
    GLuint prog = classify_program(), tex = table_texture();
    check_faces(gpu, &r, 0x5EED2ull, prog, tex);
    glDeleteTextures(1, &tex);
    glDeleteProgram(prog);
    sc_model_destroy(m);
}

static void test_trimtest_igs(void **state)
{
    check_sample(state, "samples/trimtest.igs", "trimtest");
}

static void test_bracket_igs(void **state)
{
    check_sample(state, "samples/bracket.igs", "bracket");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_faces),
        cmocka_unit_test(test_trimtest_igs),
        cmocka_unit_test(test_bracket_igs),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
