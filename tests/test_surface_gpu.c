/* GLSL halves of the surface renderer against their C references on identical inputs:
 * Horner surface evaluation with derivatives (common/bezier.glsl vs src/math/bezier_eval.c) and
 * the estimation pass (surface/estimate.comp.glsl vs src/render/surface/estimate.c). */
#include "support/test_util.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "model/model.h"
#include "render/camera.h"
#include "render/surface/estimate.h"
#include "render/surface/normal_cone.h"
#include "render/surface/patch_buffer.h"
#include "splinecast/sc_gpu.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static sc_gpu_context *g_gpu;

static int setup(void **state)
{
    (void)state;
    sc_error err = {0};
    if (sc_gpu_context_create(&(sc_gpu_desc){.debug = true}, &g_gpu, &err) != SC_OK) {
        print_error("no GL 4.5 context: %s\n", err.message);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    sc_gpu_context_destroy(g_gpu);
    return 0;
}

/* A model of n single-span rational faces of random degree (1..6) with random control nets in
 * [-1,1]^3 and weights in [0.5,2]; the extraction yields one patch per face. */
static void random_model(sc_model *m, int n, uint64_t seed)
{
    sc_rng rng = {seed};
    sc_model_init(m);
    for (int f = 0; f < n; ++f) {
        int du = 1 + (int)(sc_rng_next(&rng) % 6), dv = 1 + (int)(sc_rng_next(&rng) % 6);
        sc_face face = {0};
        assert_int_equal(sc_nurbs_surface_init(&face.surface, du, dv, du + 1, dv + 1), SC_OK);
        for (int i = 0; i <= 2 * du + 1; ++i)
            face.surface.knots_u[i] = i <= du ? 0.0 : 1.0;
        for (int i = 0; i <= 2 * dv + 1; ++i)
            face.surface.knots_v[i] = i <= dv ? 0.0 : 1.0;
        for (int i = 0; i < (du + 1) * (dv + 1); ++i) {
            /* every other face a gently bumped grid: a narrow normal cone */
            const double grid[3] = {(double)(i % (du + 1)) / du, (double)(i / (du + 1)) / dv, 0};
            for (int c = 0; c < 3; ++c)
                face.surface.ctrl[3 * i + c] =
                    (f % 2 ? grid[c] + 0.05 * sc_rng_range(&rng, -1, 1) : sc_rng_range(&rng, -1, 1)) +
                    (c == 0 ? 3.0 * f : 0.0);
            face.surface.weights[i] = sc_rng_range(&rng, 0.5, 2.0);
        }
        face.entity = -1;
        assert_int_equal(sc_model_add_face(m, &face), SC_OK);
    }
    assert_int_equal(sc_model_extract_patches(m, NULL), SC_OK);
}

static GLuint compile(const char *path)
{
    GLuint prog = 0;
    sc_error err = {0};
    if (sc_shader_program_create(&(sc_program_desc){.compute = path}, &prog, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    return prog;
}

static void bind_patches(const sc_patch_buffer *pb, sc_gpu_buffer *bp, sc_gpu_buffer *bq)
{
    sc_error err = {0};
    assert_int_equal(
        sc_gpu_buffer_create(bp, sizeof(sc_gpu_patch) * (size_t)pb->n_patches, pb->patches, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(bq, 16 * pb->n_points, pb->points, &err), SC_OK);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, bp->id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, bq->id);
}

/* Point and both partials from the GLSL evaluator equal the double-precision C Horner within
 * float accuracy (1e-4 of the net size for points, 1e-3 relative for derivatives), for every
 * degree pair up to 6 and random rational nets. A wrong binomial, index stride or eq. 2.10
 * weight term in the GLSL shows as an O(1) error. */
static void test_glsl_surface_eval_matches_c(void **state)
{
    (void)state;
    sc_model m;
    random_model(&m, 40, 2024);
    sc_patch_buffer pb;
    sc_error err = {0};
    assert_int_equal(sc_patch_buffer_build(&m, &pb, &err), SC_OK);
    enum { Q = 2000 };
    float *queries = calloc(Q * 4, sizeof(float));
    sc_rng rng = {77};
    for (int i = 0; i < Q; ++i) {
        queries[4 * i] = (float)(i % m.n_faces);
        queries[4 * i + 1] = (float)(i < 80 ? (i & 1) : sc_rng_uniform(&rng)); /* corners too */
        queries[4 * i + 2] = (float)(i < 80 ? ((i >> 1) & 1) : sc_rng_uniform(&rng));
    }
    GLuint prog = compile("test/surface_eval.comp.glsl");
    sc_gpu_buffer bp, bq, bin, bout;
    bind_patches(&pb, &bp, &bq);
    assert_int_equal(sc_gpu_buffer_create(&bin, sizeof(float) * 4 * Q, queries, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&bout, sizeof(float) * 12 * Q, NULL, &err), SC_OK);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, bin.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, bout.id);
    glUseProgram(prog);
    glUniform1ui(glGetUniformLocation(prog, "u_count"), Q);
    glDispatchCompute((Q + 63) / 64, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    float *res = malloc(sizeof(float) * 12 * Q);
    assert_int_equal(sc_gpu_buffer_read(&bout, 0, sizeof(float) * 12 * Q, res, &err), SC_OK);
    assert_int_equal(sc_gpu_context_take_errors(g_gpu, &err), 0);
    double worst_p = 0, worst_d = 0;
    for (int i = 0; i < Q; ++i) {
        const sc_bezier_surface *p = &m.faces[(int)queries[4 * i]].patches[0];
        double x[3], du[3], dv[3];
        sc_bezier_surface_eval(p, queries[4 * i + 1], queries[4 * i + 2], x, du, dv);
        double dscale =
            1.0 + fmax(sc_v3_len(sc_v3(du[0], du[1], du[2])), sc_v3_len(sc_v3(dv[0], dv[1], dv[2])));
        for (int c = 0; c < 3; ++c) {
            double xc = x[c] - pb.origin[c];
            worst_p = fmax(worst_p, fabs(res[12 * i + c] - xc));
            worst_d = fmax(worst_d, fabs(res[12 * i + 4 + c] - du[c]) / dscale);
            worst_d = fmax(worst_d, fabs(res[12 * i + 8 + c] - dv[c]) / dscale);
        }
    }
    print_message("GLSL vs C surface eval over %d queries: point %.3g, derivative %.3g (relative)\n", Q,
                  worst_p, worst_d);
    assert_true(worst_p < 1e-4 * (1.0 + pb.radius));
    assert_true(worst_d < 1e-3);
    free(res), free(queries);
    sc_gpu_buffer_destroy(&bin), sc_gpu_buffer_destroy(&bout), sc_gpu_buffer_destroy(&bp),
        sc_gpu_buffer_destroy(&bq);
    glDeleteProgram(prog);
    sc_patch_buffer_free(&pb);
    sc_model_free(&m);
}

static int cmp_sub(const void *a, const void *b)
{
    const sc_subpatch *x = a, *y = b;
    if (x->patch != y->patch)
        return x->patch < y->patch ? -1 : 1;
    if (x->t0 != y->t0)
        return x->t0 < y->t0 ? -1 : 1;
    return x->s0 < y->s0 ? -1 : (x->s0 > y->s0);
}

/* The estimation compute shader writes the same sub-patches (patch, domain range, factors) as
 * the C reference, for a far view (no split), a close-up that needs levels above the limit
 * (split) and single-pass mode (clamped). Sub-patch order is free (atomic append), so both lists
 * are sorted before comparison. */
static void test_glsl_estimate_matches_c(void **state)
{
    (void)state;
    sc_model m;
    random_model(&m, 24, 99);
    sc_patch_buffer pb;
    sc_error err = {0};
    assert_int_equal(sc_patch_buffer_build(&m, &pb, &err), SC_OK);
    GLuint prog = compile("surface/estimate.comp.glsl");
    sc_gpu_buffer bp, bq, bsub, bdraw, bcones;
    bind_patches(&pb, &bp, &bq);
    assert_int_equal(sc_gpu_buffer_create(&bcones, 16 * (size_t)pb.n_patches, pb.cones, &err), SC_OK);
    enum { CAP = 1 << 16 };
    assert_int_equal(sc_gpu_buffer_create(&bsub, sizeof(sc_subpatch) * CAP, NULL, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_create(&bdraw, (2 * SC_SURFACE_BINS + 1) * sizeof(uint32_t), NULL, &err),
                     SC_OK);
    const double zooms[] = {1.0, 12.0, 12.0};
    const int pretess[] = {1, 1, 0};
    const double pps[] = {4, 1, 1};
    sc_subpatch *gpu = malloc(sizeof(sc_subpatch) * CAP), *cpu = malloc(sizeof(sc_subpatch) * CAP);
    for (int run = 0; run < 3; ++run) {
        sc_camera cam;
        sc_vec3 c = sc_v3(pb.origin[0], pb.origin[1], pb.origin[2]);
        assert_int_equal(sc_camera_view("iso", c, pb.radius, 256, 256, &cam, &err), SC_OK);
        sc_camera_zoom(&cam, zooms[run]);
        float mv[16], mvp[16];
        sc_camera_gl_matrices(&cam, pb.origin, mv, mvp);
        sc_tess_desc td = {.pixels_per_segment = pps[run], .max_level = 64, .pretessellate = pretess[run]};
        int n_cpu = 0, culled_cpu = 0;
        for (int i = 0; i < pb.n_patches; ++i) {
            int culled;
            sc_obb_screen_area(&pb.patches[i], mvp, 256, 256, &culled);
            culled_cpu += culled;
            n_cpu +=
                sc_estimate_patch(&pb.patches[i], (uint32_t)i, mvp, 256, 256, &td, cpu + n_cpu, CAP - n_cpu);
        }
        const uint32_t draw0[2 * SC_SURFACE_BINS + 1] = {0};
        sc_gpu_buffer_upload(&bdraw, 0, sizeof draw0, draw0, &err);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, bsub.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 6, bdraw.id);
        glUseProgram(prog);
        glUniformMatrix4fv(glGetUniformLocation(prog, "u_mvp"), 1, GL_FALSE, mvp);
        glUniform2f(glGetUniformLocation(prog, "u_viewport"), 256, 256);
        glUniform1f(glGetUniformLocation(prog, "u_pixels_per_segment"), (float)pps[run]);
        glUniform1f(glGetUniformLocation(prog, "u_max_level"), 64);
        glUniform1i(glGetUniformLocation(prog, "u_pretessellate"), pretess[run]);
        glUniform1ui(glGetUniformLocation(prog, "u_patch_count"), (GLuint)pb.n_patches);
        GLuint first[SC_SURFACE_BINS], capacity[SC_SURFACE_BINS];
        for (int b = 0; b < SC_SURFACE_BINS; ++b)
            first[b] = (GLuint)(b * (CAP / SC_SURFACE_BINS)), capacity[b] = CAP / SC_SURFACE_BINS;
        glUniform1uiv(glGetUniformLocation(prog, "u_bin_first"), SC_SURFACE_BINS, first);
        glUniform1uiv(glGetUniformLocation(prog, "u_bin_capacity"), SC_SURFACE_BINS, capacity);
        /* the fins' bin as in coverage AA: the contour test per patch (normal_cone.h) */
        const float eye[4] = {(float)(cam.eye.x - pb.origin[0]), (float)(cam.eye.y - pb.origin[1]),
                              (float)(cam.eye.z - pb.origin[2]), 1};
        glUniform1i(glGetUniformLocation(prog, "u_fins"), 1);
        glUniform4fv(glGetUniformLocation(prog, "u_eye"), 1, eye);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 14, bcones.id);
        glDispatchCompute((GLuint)(pb.n_patches + 63) / 64, 1, 1);
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        uint32_t draw[2 * SC_SURFACE_BINS + 1]; /* count and needed per bin, culled */
        assert_int_equal(sc_gpu_buffer_read(&bdraw, 0, sizeof draw, draw, &err), SC_OK);
        /* the frustum culling counts what C culls */
        assert_int_equal((int)draw[2 * SC_SURFACE_BINS], culled_cpu);
        int n_gpu = 0, contour_bins = 0;
        for (int b = 0; b < SC_SURFACE_BINS; ++b) {
            assert_int_equal(draw[b], draw[SC_SURFACE_BINS + b]);
            assert_true(n_gpu + (int)draw[b] <= n_cpu);
            if (draw[b])
                assert_int_equal(sc_gpu_buffer_read(&bsub, first[b] * sizeof(sc_subpatch),
                                                    sizeof(sc_subpatch) * draw[b], gpu + n_gpu, &err),
                                 SC_OK);
            for (uint32_t k = 0; k < draw[b]; ++k) { /* each in its patch's bin */
                const sc_gpu_patch *g = &pb.patches[gpu[n_gpu + k].patch];
                float half[3];
                for (int a = 0; a < 3; ++a)
                    half[a] =
                        sqrtf(g->obb_axis[a][0] * g->obb_axis[a][0] + g->obb_axis[a][1] * g->obb_axis[a][1] +
                              g->obb_axis[a][2] * g->obb_axis[a][2]);
                const float radius = sqrtf(half[0] * half[0] + half[1] * half[1] + half[2] * half[2]);
                const bool contour = sc_patch_may_show_contour(pb.cones + 4 * gpu[n_gpu + k].patch,
                                                               g->obb_center, radius, eye);
                assert_int_equal(sc_surface_bin(g->flags, contour), (unsigned)b);
                contour_bins += contour;
            }
            n_gpu += (int)draw[b];
        }
        assert_int_equal(n_gpu, n_cpu);
        print_message("run %d: %d of %d sub-patches may show a contour\n", run, contour_bins, n_gpu);
        if (run == 0) /* the bumped grids face the iso view: some bins without fins */
            assert_true(contour_bins < n_gpu);
        qsort(gpu, (size_t)n_cpu, sizeof *gpu, cmp_sub);
        qsort(cpu, (size_t)n_cpu, sizeof *cpu, cmp_sub);
        int max_level_seen = 0;
        for (int i = 0; i < n_cpu; ++i) {
            assert_int_equal(gpu[i].patch, cpu[i].patch);
            sc_assert_near(gpu[i].s0, cpu[i].s0, 1e-6);
            sc_assert_near(gpu[i].t1, cpu[i].t1, 1e-6);
            sc_assert_near(gpu[i].tess_u, cpu[i].tess_u, 1e-3 * cpu[i].tess_u);
            sc_assert_near(gpu[i].tess_v, cpu[i].tess_v, 1e-3 * cpu[i].tess_v);
            assert_true(cpu[i].tess_u <= 64 && cpu[i].tess_v <= 64);
            max_level_seen = (int)fmax(max_level_seen, fmax(cpu[i].tess_u, cpu[i].tess_v));
        }
        print_message(
            "run %d (zoom %g, pretess %d): %d sub-patches from %d patches (%d culled), max level %d\n", run,
            zooms[run], pretess[run], n_cpu, pb.n_patches, culled_cpu, max_level_seen);
        int distinct = 0;
        for (int i = 0; i < n_cpu; ++i)
            distinct += i == 0 || cpu[i].patch != cpu[i - 1].patch;
        if (run == 1)
            assert_true(n_cpu > distinct); /* the close-up needs splitting */
        if (run == 2)
            assert_true(n_cpu <= pb.n_patches);
    }
    assert_int_equal(sc_gpu_context_take_errors(g_gpu, &err), 0);
    free(gpu), free(cpu);
    sc_gpu_buffer_destroy(&bcones);
    sc_gpu_buffer_destroy(&bsub), sc_gpu_buffer_destroy(&bdraw), sc_gpu_buffer_destroy(&bp),
        sc_gpu_buffer_destroy(&bq);
    glDeleteProgram(prog);
    sc_patch_buffer_free(&pb);
    sc_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glsl_surface_eval_matches_c),
        cmocka_unit_test(test_glsl_estimate_matches_c),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
