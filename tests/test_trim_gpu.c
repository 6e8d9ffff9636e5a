/* GLSL trim classifiers (shaders/trim/classify_*.glsl) against their C originals: the same
 * (u,v) points, as floats, of random faces (tests/support/trim_faces.h) are classified by a
 * compute shader with all three methods and by the C classifiers on the same words. Property:
 * no inside/outside disagreement for any point farther than 1e-6 of the domain size from a trim
 * curve (distance by the independent brute force of trim/reference.h). Nearer points may differ
 * because the GPU maps (u,v) to the normalised box in float, C in double rounded once
 * (face_header.h): one float rounding of the [0,1] box is ~6e-8 of the domain size. Half of the
 * points are uniform over the face's box, half lie within a few 1e-4 of the curves, where the
 * bisections run deepest. */
#include "support/test_gpu.h"
#include "support/test_util.h"
#include "support/trim_faces.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "math/bezier.h"
#include "trim/partition.h"
#include "trim/reference.h"

#include <epoxy/gl.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define N_FACES         6
#define POINTS_PER_FACE 10000

typedef struct gpu_point {
    float p[2];
    uint32_t face_offset[3];
    uint32_t pad;
} gpu_point;

static void make_face(int i, sc_rng *rng, sc_face *f)
{
    memset(f, 0, sizeof *f);
    f->entity = -1;
    switch (i % 3) {
    case 0:
        sc_test_star_loop(rng, sc_v2(0.5, 0.5), 0.45, 5 + i, 0, f);
        sc_test_star_loop(rng, sc_v2(0.5, 0.5), 0.15, 4, 1, f);
        break;
    case 1: sc_test_many_curves_loop(rng, sc_v2(100.0, -3.0), 0.01, 40 + 10 * i, 0.02, f); break;
    default:
        sc_test_circle_loop(sc_v2(-2.0, 7.0), 1.5, i & 1, 0, f);
        sc_test_star_loop(rng, sc_v2(-2.0, 7.0), 0.8, 6, 1, f);
        break;
    }
}

static void test_glsl_matches_c(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const uint64_t seed = 0x7A1D6E5ull;
    sc_rng rng = {seed};
    sc_error err = {0};
    sc_face faces[N_FACES];
    sc_trim_reference refs[N_FACES];
    sc_trim_buffer bufs[3];
    const sc_trim_method methods[3] = {SC_TRIM_KD, SC_TRIM_DOUBLE_BINARY, SC_TRIM_CURVE_LIST};
    for (int m = 0; m < 3; ++m)
        assert_int_equal(sc_trim_buffer_init(&bufs[m], methods[m]), SC_OK);
    for (int i = 0; i < N_FACES; ++i) {
        make_face(i, &rng, &faces[i]);
        assert_int_equal(sc_trim_reference_build(&faces[i], &refs[i], &err), SC_OK);
        for (int m = 0; m < 3; ++m)
            if (sc_trim_buffer_add_face(&bufs[m], &faces[i], NULL, NULL, &err) != SC_OK)
                fail_msg("seed %llx face %d: %s", (unsigned long long)seed, i, err.message);
    }
    /* One SSBO: the three buffers' words one after the other. */
    size_t base[3] = {0, bufs[0].n_words, bufs[0].n_words + bufs[1].n_words};
    size_t n_words = base[2] + bufs[2].n_words;
    uint32_t *words = malloc(n_words * 4);
    assert_non_null(words);
    for (int m = 0; m < 3; ++m)
        memcpy(words + base[m], bufs[m].words, bufs[m].n_words * 4);

    const unsigned n = N_FACES * POINTS_PER_FACE;
    gpu_point *pts = calloc(n, sizeof *pts);
    int *face_of = calloc(n, sizeof *face_of);
    assert_non_null(pts);
    assert_non_null(face_of);
    for (int i = 0; i < N_FACES; ++i) {
        sc_box2 box = sc_box2_empty();
        for (int k = 0; k < refs[i].n_pieces; ++k)
            sc_box2_add(&box, refs[i].hulls[k].min), sc_box2_add(&box, refs[i].hulls[k].max);
        double size = refs[i].size;
        for (int k = 0; k < POINTS_PER_FACE; ++k) {
            sc_vec2 p;
            if (k % 2 == 0) {
                double mu = 0.05 * (box.max.x - box.min.x), mv = 0.05 * (box.max.y - box.min.y);
                p = sc_v2(sc_rng_range(&rng, box.min.x - mu, box.max.x + mu),
                          sc_rng_range(&rng, box.min.y - mv, box.max.y + mv));
            } else {
                const sc_bezier_curve *c = &refs[i].pieces[(int)(sc_rng_uniform(&rng) * refs[i].n_pieces)];
                double q[2], r = pow(10.0, sc_rng_range(&rng, -6.0, -3.3)) * size,
                             a = sc_rng_range(&rng, 0, 6.283);
                sc_bezier_horner(c->pw, c->degree, 2, sc_rng_uniform(&rng), q);
                p = sc_v2(q[0] + r * cos(a), q[1] + r * sin(a));
            }
            unsigned j = (unsigned)(i * POINTS_PER_FACE + k);
            pts[j].p[0] = (float)p.x, pts[j].p[1] = (float)p.y;
            for (int m = 0; m < 3; ++m)
                pts[j].face_offset[m] = (uint32_t)(base[m] + bufs[m].face_offset[i]);
            face_of[j] = i;
        }
    }

    GLuint prog = 0;
    if (sc_shader_program_create(&(sc_program_desc){.compute = "test/trim_classify.comp.glsl"}, &prog,
                                 &err) != SC_OK)
        fail_msg("%s", err.message);
    sc_gpu_buffer wbuf, pbuf, rbuf;
    assert_int_equal(sc_gpu_buffer_create(&wbuf, n_words * 4, words, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&pbuf, n * sizeof *pts, pts, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&rbuf, n * 4, NULL, &err), SC_OK);
    glUseProgram(prog);
    glUniform1ui(glGetUniformLocation(prog, "n"), n);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, wbuf.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, pbuf.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, rbuf.id);
    glDispatchCompute((n + 63) / 64, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    uint32_t *res = malloc(n * 4);
    assert_non_null(res);
    assert_int_equal(sc_gpu_buffer_read(&rbuf, 0, n * 4, res, &err), SC_OK);
    sc_test_gpu_assert_clean(gpu);

    int far[3] = {0}, near_diff[3] = {0}, far_diff[3] = {0}, inside[3] = {0};
    for (unsigned j = 0; j < n; ++j) {
        int i = face_of[j];
        sc_vec2 p = sc_v2(pts[j].p[0], pts[j].p[1]); /* the very float point the GPU got */
        double d = sc_trim_reference_distance(&refs[i], p);
        for (int m = 0; m < 3; ++m) {
            int c = sc_trim_classify(&bufs[m], i, p).inside;
            int g = (int)((res[j] >> m) & 1u);
            inside[m] += g;
            if (d > 1e-6 * refs[i].size) {
                far[m]++;
                if (c != g) {
                    far_diff[m]++;
                    print_message("%s: face %d point (%.9g, %.9g) C %d GLSL %d, distance %.3g (seed %llx)\n",
                                  sc_trim_method_name(methods[m]), i, p.x, p.y, c, g, d,
                                  (unsigned long long)seed);
                }
            } else if (c != g) {
                near_diff[m]++;
            }
        }
    }
    for (int m = 0; m < 3; ++m)
        print_message("%-13s: %u points, %d inside (GLSL), %d farther than 1e-6: %d disagreements; "
                      "%d disagreements nearer\n",
                      sc_trim_method_name(methods[m]), n, inside[m], far[m], far_diff[m], near_diff[m]);
    for (int m = 0; m < 3; ++m)
        assert_int_equal(far_diff[m], 0);

    free(res);
    sc_gpu_buffer_destroy(&wbuf);
    sc_gpu_buffer_destroy(&pbuf);
    sc_gpu_buffer_destroy(&rbuf);
    glDeleteProgram(prog);
    free(pts);
    free(face_of);
    free(words);
    for (int m = 0; m < 3; ++m)
        sc_trim_buffer_free(&bufs[m]);
    for (int i = 0; i < N_FACES; ++i) {
        sc_trim_reference_free(&refs[i]);
        sc_face_free(&faces[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glsl_matches_c),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
