/* Every A-buffer strategy of thesis §5.6 (Table 5.1) against the C reference and closed forms, at
 * 64 x 64 on llvmpipe (the 64-bit lock-free ones only where the driver has 64-bit atomics — never
 * on llvmpipe, where they are skipped with a message):
 *  - 40 random tilted view-filling transparent quads (every pixel has 40 layers, intersecting, so
 *    the depth order changes across the image) and one opaque quad: every strategy, in two draw
 *    orders, gives the image the C reference (src/render/abuffer_reference.c) blends from all
 *    fragments the pixel received (read back from a PostSort run), within 1/255 per channel;
 *  - 48 view-filling planes, front to back and back to front: the closed-form geometric sums of
 *    eq. 5.1 (and the saturated variant), independent of the C reference; early termination
 *    stores fewer fragments front to back;
 *  - a deliberately small budget grows and re-renders to the same bytes, for every strategy;
 *  - Fig. 5.6's saturation rule: the fragment that fails insertion in a saturated pixel is in
 *    the G-buffer (depth, object id), those behind it are culled;
 *  - names parse, and a strategy the driver cannot run is refused with a message. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/abuffer_reference.h"
#include "render/frame.h"
#include "render/mesh/stress_scene.h"
#include "render/shading.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { S = 64, QUADS = 40 };
static const float BACKGROUND[3] = {0.0f, 0.05f, 0.2f};

static int byte_of(double linear)
{
    return (int)lround(sc_srgb_encode(linear) * 255.0);
}

typedef struct run_info {
    int grows;
    unsigned needed, truncated, rejected;
} run_info;

/* Renders s with the strategy (unlit, no FXAA) into img; keeps the frame in *keep if non-NULL. */
static sc_status render(sc_gpu_context *gpu, sc_stress_scene *s, sc_abuffer_insert insert, size_t budget,
                        size_t max_budget, uint8_t *img, run_info *info, sc_frame **keep, sc_error *err)
{
    sc_frame *frame = NULL;
    sc_frame_desc d = {.width = S,
                       .height = S,
                       .insert = insert,
                       .abuffer_budget = budget,
                       .abuffer_max_budget = max_budget,
                       .no_fxaa = true,
                       .shading = SC_SHADING_UNLIT};
    memcpy(d.background, BACKGROUND, sizeof BACKGROUND);
    sc_status st = sc_frame_create(gpu, &d, &frame, err);
    if (st == SC_OK)
        st = sc_stress_scene_attach(s, frame, err);
    if (st == SC_OK)
        st = sc_frame_render(frame, err);
    if (st == SC_OK)
        st = sc_frame_read_color(frame, img, (size_t)S * S * 4, err);
    if (st == SC_OK && info) {
        const sc_abuffer *ab = sc_frame_abuffer(frame);
        *info = (run_info){ab->grow_count, ab->last_needed, ab->last_truncated, ab->last_rejected};
    }
    if (keep && st == SC_OK)
        *keep = frame;
    else
        sc_frame_destroy(frame);
    return st;
}

/* Largest per-channel difference between img and the expected bytes. */
static int max_diff(const uint8_t *img, const int *expect)
{
    int worst = 0;
    for (int i = 0; i < S * S; ++i)
        for (int c = 0; c < 3; ++c)
            worst = fmax(worst, abs(img[4 * i + c] - expect[3 * i + c]));
    return worst;
}

static sc_stress_scene random_quads(unsigned seed)
{
    sc_stress_scene s = {.name = "random-quads", .count = QUADS + 1};
    s.objects = calloc(s.count, sizeof *s.objects);
    assert_non_null(s.objects);
    sc_rng rng = {seed};
    for (size_t i = 0; i < s.count; ++i) {
        sc_stress_object *o = &s.objects[i];
        assert_int_equal(sc_mesh_init(&o->mesh, 4, 2, NULL), SC_OK);
        bool opaque = i == QUADS / 2;
        float e = 5.0f, zc = (float)sc_rng_range(&rng, -5.5, -2.5);
        float gx = (float)sc_rng_range(&rng, -0.25, 0.25), gy = (float)sc_rng_range(&rng, -0.25, 0.25);
        float x0 = opaque ? -e : -e, x1 = opaque ? 0.0f : e;
        if (opaque)
            zc = -4.0f, gx = 0.1f, gy = 0.0f;
        const float c[12] = {x0, -e, zc + gx * x0 - gy * e, x1, -e, zc + gx * x1 - gy * e,
                             x1, e,  zc + gx * x1 + gy * e, x0, e,  zc + gx * x0 + gy * e};
        memcpy(o->mesh.positions, c, sizeof c);
        const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
        memcpy(o->mesh.indices, idx, sizeof idx);
        /* Bytes k/255: the A-buffer's 8-bit packing is exact. */
        for (int k = 0; k < 3; ++k)
            o->material.albedo[k] = (float)(sc_rng_next(&rng) % 256) / 255.0f;
        o->material.alpha = opaque ? 1.0f : (float)(20 + sc_rng_next(&rng) % 91) / 255.0f;
        o->material.roughness = 0.5f;
        o->object_id = (int)i + 1;
    }
    s.camera = (sc_camera){.eye = sc_v3(0, 0, 0),
                           .target = sc_v3(0, 0, -1),
                           .up = sc_v3(0, 1, 0),
                           .fov_y_deg = 60,
                           .near_plane = 0.1,
                           .far_plane = 100,
                           .width = S,
                           .height = S};
    return s;
}

static void reverse_objects(sc_stress_scene *s)
{
    for (size_t i = 0, j = s->count - 1; i < j; ++i, --j) {
        sc_stress_object t = s->objects[i];
        s->objects[i] = s->objects[j], s->objects[j] = t;
    }
}

/* Expected bytes of both blend rules from every fragment a PostSort frame stored. */
static void reference_images(sc_gpu_context *gpu, sc_stress_scene *s, int *plain, int *saturating)
{
    uint8_t img[S * S * 4];
    sc_frame *frame = NULL;
    sc_error err = {0};
    if (render(gpu, s, SC_ABUFFER_INSERT_POST_SORT, 48 * S * S, 0, img, NULL, &frame, &err) != SC_OK)
        fail_msg("PostSort gather: %s", err.message);
    uint32_t *heads = NULL;
    sc_abuffer_record *nodes = NULL;
    size_t n = 0;
    assert_int_equal(sc_abuffer_read_lists(sc_frame_abuffer(frame), &heads, &nodes, &n, &err), SC_OK);
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    float *depth = malloc(S * S * sizeof(float));
    int *ids = malloc(S * S * 2 * sizeof(int));
    uint8_t *albedo = malloc(S * S * 4);
    assert_int_equal(
        sc_gpu_texture_read(&gb->channels[SC_GBUFFER_DEPTH], GL_RED, GL_FLOAT, S * S * 4, depth, &err),
        SC_OK);
    assert_int_equal(
        sc_gpu_texture_read(&gb->channels[SC_GBUFFER_IDS], GL_RG_INTEGER, GL_INT, S * S * 8, ids, &err),
        SC_OK);
    assert_int_equal(sc_gpu_texture_read(&gb->channels[SC_GBUFFER_ALBEDO], GL_RGBA, GL_UNSIGNED_BYTE,
                                         S * S * 4, albedo, &err),
                     SC_OK);
    assert_int_equal(n, (size_t)QUADS * S * S); /* the scene really has 40 layers everywhere */
    sc_abuffer_fragment frags[2 * QUADS];
    int opaque_pixels = 0;
    for (int p = 0; p < S * S; ++p) {
        size_t k = 0;
        for (uint32_t node = heads[p]; node; node = nodes[node - 1].next) {
            assert_true(node <= n && k < 2 * QUADS);
            frags[k++] = sc_abuffer_fragment_of(&nodes[node - 1]);
        }
        assert_int_equal(k, QUADS);
        bool opaque = ids[2 * p] >= 0;
        opaque_pixels += opaque;
        float back[3], out[3];
        for (int c = 0; c < 3; ++c)
            back[c] = opaque ? (float)albedo[4 * p + c] / 255.0f : BACKGROUND[c];
        float od = opaque ? depth[p] : INFINITY;
        sc_abuffer_reference_pixel(frags, k, od, back, (sc_abuffer_blend_rule){false, 0}, out);
        for (int c = 0; c < 3; ++c)
            plain[3 * p + c] = byte_of(out[c]);
        sc_abuffer_reference_pixel(frags, k, od, back,
                                   sc_abuffer_blend_rule_of(SC_ABUFFER_INSERT_CRITICAL_SECTION_ET, 0), out);
        for (int c = 0; c < 3; ++c)
            saturating[3 * p + c] = byte_of(out[c]);
    }
    assert_true(opaque_pixels > S * S / 4 && opaque_pixels < 3 * S * S / 4);
    free(heads), free(nodes), free(depth), free(ids), free(albedo);
    sc_frame_destroy(frame);
}

static void test_strategies_match_reference(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    sc_stress_scene s = random_quads(7);
    int *plain = malloc(S * S * 3 * sizeof(int)), *saturating = malloc(S * S * 3 * sizeof(int));
    reference_images(gpu, &s, plain, saturating);
    /* The two rules differ visibly: a test that could not tell them apart could not fail. */
    int rule_diff = 0;
    for (int i = 0; i < 3 * S * S; ++i)
        rule_diff = abs(plain[i] - saturating[i]) > rule_diff ? abs(plain[i] - saturating[i]) : rule_diff;
    assert_true(rule_diff > 1);
    uint8_t img[S * S * 4];
    for (int order = 0; order < 2; ++order) {
        for (int v = 0; v < SC_ABUFFER_INSERT_COUNT; ++v) {
            sc_abuffer_insert insert = (sc_abuffer_insert)v;
            if (!sc_abuffer_insert_available(caps, insert)) {
                if (order == 0)
                    print_message("SKIP %s: no 64-bit atomics on %s\n", sc_abuffer_insert_name(insert),
                                  caps->renderer);
                continue;
            }
            sc_error err = {0};
            run_info info = {0};
            if (render(gpu, &s, insert, 48 * S * S, 0, img, &info, NULL, &err) != SC_OK)
                fail_msg("%s: %s", sc_abuffer_insert_name(insert), err.message);
            const int *expect = sc_abuffer_insert_early_termination(insert) ? saturating : plain;
            int d = max_diff(img, expect);
            print_message("%-17s %s order: max difference %d / 255, %u nodes, %u rejected\n",
                          sc_abuffer_insert_name(insert), order ? "reversed" : "given", d, info.needed,
                          info.rejected);
            if (d > 1)
                fail_msg("%s differs from the C reference by %d / 255", sc_abuffer_insert_name(insert), d);
            assert_int_equal(info.truncated, 0);
        }
        reverse_objects(&s);
    }
    free(plain), free(saturating);
    sc_stress_scene_free(&s);
    sc_test_gpu_assert_clean(gpu);
}

/* Eq. 5.1 for n planes of opacity a, colours alternating c0 (nearest), c1, over bg, summed as
 * geometric series; with early termination the plane at the saturation index K counts as
 * opaque and ends the sum (Fig. 5.6). */
static void planes_closed_form(int n, double a, bool saturating, double theta, const float c0[3],
                               const float c1[3], int *expect)
{
    double q = 1.0 - a;
    int terms = n;
    if (saturating) {
        int K = (int)ceil(log(1.0 - theta) / log(q));
        /* Not within float rounding of the threshold, else the GPU may pick K - 1 or K + 1. */
        assert_true(fabs(pow(q, K) - (1.0 - theta)) > 1e-4 && fabs(pow(q, K - 1) - (1.0 - theta)) > 1e-4);
        terms = K < n ? K : n;
    }
    int even = (terms + 1) / 2, odd = terms / 2;
    double se = (1 - pow(q, 2 * even)) / (1 - q * q), so = q * (1 - pow(q, 2 * odd)) / (1 - q * q);
    for (int c = 0; c < 3; ++c) {
        double v = a * (c0[c] * se + c1[c] * so);
        if (terms < n)
            v += pow(q, terms) * ((terms & 1) ? c1[c] : c0[c]);
        else
            v += pow(q, n) * BACKGROUND[c];
        for (int p = 0; p < S * S; ++p)
            expect[3 * p + c] = byte_of(v);
    }
}

static void test_planes_closed_form(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    enum { N = 48 };
    const float alpha = 26 / 255.0f;
    int *plain = malloc(S * S * 3 * sizeof(int)), *saturating = malloc(S * S * 3 * sizeof(int));
    uint8_t img[S * S * 4];
    for (int f2b = 0; f2b < 2; ++f2b) {
        sc_stress_scene s;
        sc_error err = {0};
        assert_int_equal(sc_stress_planes(&s, N, alpha, f2b, S, S, &err), SC_OK);
        /* The nearest plane (depth rank 0) and the next carry the scene's two colours. */
        const sc_stress_object *near0 = NULL, *near1 = NULL;
        for (size_t i = 0; i < s.count; ++i) {
            if (s.objects[i].object_id == 1)
                near0 = &s.objects[i];
            if (s.objects[i].object_id == 2)
                near1 = &s.objects[i];
        }
        planes_closed_form(N, alpha, false, 0, near0->material.albedo, near1->material.albedo, plain);
        planes_closed_form(N, alpha, true, SC_ABUFFER_SATURATION_DEFAULT, near0->material.albedo,
                           near1->material.albedo, saturating);
        for (int v = 0; v < SC_ABUFFER_INSERT_COUNT; ++v) {
            sc_abuffer_insert insert = (sc_abuffer_insert)v;
            if (!sc_abuffer_insert_available(caps, insert))
                continue;
            run_info info = {0};
            if (render(gpu, &s, insert, 64 * S * S, 0, img, &info, NULL, &err) != SC_OK)
                fail_msg("%s: %s", sc_abuffer_insert_name(insert), err.message);
            bool et = sc_abuffer_insert_early_termination(insert);
            int d = max_diff(img, et ? saturating : plain);
            if (d > 1)
                fail_msg("%s, %s: %d / 255 from the closed form", sc_abuffer_insert_name(insert),
                         f2b ? "front to back" : "back to front", d);
            /* Early termination front to back keeps the 37 planes before saturation (plus at
             * most one more where draws overlapped) and rejects the rest; otherwise all stored. */
            if (et && f2b) {
                assert_true(info.needed <= 38u * S * S);
                assert_true(info.rejected >= 10u * S * S);
            } else {
                assert_int_equal(info.needed, (unsigned)N * S * S);
            }
        }
        sc_stress_scene_free(&s);
    }
    free(plain), free(saturating);
    sc_test_gpu_assert_clean(gpu);
}

static void test_overflow_regrows_every_strategy(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    sc_stress_scene s;
    sc_error err = {0};
    assert_int_equal(sc_stress_planes(&s, 8, 0.4f, false, S, S, &err), SC_OK);
    uint8_t small[S * S * 4], large[S * S * 4];
    for (int v = 0; v < SC_ABUFFER_INSERT_COUNT; ++v) {
        sc_abuffer_insert insert = (sc_abuffer_insert)v;
        if (!sc_abuffer_insert_available(caps, insert))
            continue;
        run_info a = {0}, b = {0};
        assert_int_equal(render(gpu, &s, insert, 100, 0, small, &a, NULL, &err), SC_OK);
        assert_int_equal(render(gpu, &s, insert, 16 * S * S, 0, large, &b, NULL, &err), SC_OK);
        assert_int_equal(a.grows, 1);
        assert_int_equal(b.grows, 0);
        assert_int_equal(a.needed, 8 * S * S);
        assert_memory_equal(small, large, sizeof small);
        assert_int_equal(render(gpu, &s, insert, 100, 5000, small, NULL, NULL, &err), SC_ERR_BUDGET);
        assert_non_null(strstr(err.message, "budget"));
    }
    sc_stress_scene_free(&s);
    sc_test_gpu_assert_clean(gpu);
}

/* Fig. 5.6: 16 view-filling planes of opacity 0.5 (rank k at eye depth 2 + 0.05 k) front to back,
 * saturation 0.98: ranks 0..5 fill the list (1 - 0.5^6 = 0.984), rank 6 fails insertion because
 * the pixel is saturated and is written to the G-buffer instead — its depth and object id in every
 * pixel — and ranks 7.. are culled against that depth before any list walk. Back to front nothing
 * saturates during insertion (each plane goes to the front), so the G-buffer stays empty. */
static void test_saturation_writes_depth(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    enum { N = 16, SATURATING = 6 };
    int ids[S * S * 2];
    float depth[S * S];
    uint8_t img[S * S * 4];
    int checked = 0;
    for (int v = 0; v < SC_ABUFFER_INSERT_COUNT; ++v) {
        const sc_abuffer_insert insert = (sc_abuffer_insert)v;
        if (!sc_abuffer_insert_early_termination(insert) || !sc_abuffer_insert_available(caps, insert))
            continue;
        for (int f2b = 0; f2b < 2; ++f2b) {
            sc_stress_scene s;
            sc_error err = {0};
            assert_int_equal(sc_stress_planes(&s, N, 0.5f, f2b, S, S, &err), SC_OK);
            sc_frame *frame = NULL;
            run_info info = {0};
            if (render(gpu, &s, insert, 64 * S * S, 0, img, &info, &frame, &err) != SC_OK)
                fail_msg("%s: %s", sc_abuffer_insert_name(insert), err.message);
            const sc_gbuffer *gb = sc_frame_gbuffer(frame);
            assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, sizeof ids, &err), SC_OK);
            assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_DEPTH, depth, sizeof depth, &err), SC_OK);
            for (int i = 0; i < S * S; ++i) {
                if (!f2b) {
                    if (ids[2 * i] != -1)
                        fail_msg("%s back to front: pixel %d has G-buffer object %d",
                                 sc_abuffer_insert_name(insert), i, ids[2 * i]);
                    continue;
                }
                if (ids[2 * i] != SATURATING + 1 || fabsf(depth[i] - (2.0f + 0.05f * SATURATING)) > 1e-4f)
                    fail_msg("%s: pixel %d has G-buffer object %d at depth %.5f, want %d at %.5f",
                             sc_abuffer_insert_name(insert), i, ids[2 * i], (double)depth[i], SATURATING + 1,
                             2.0 + 0.05 * SATURATING);
            }
            if (f2b) {
                assert_int_equal(info.needed, (unsigned)SATURATING * S * S);
                assert_int_equal(info.rejected, (unsigned)(N - SATURATING) * S * S);
            } else {
                assert_int_equal(info.needed, (unsigned)N * S * S);
            }
            ++checked;
            sc_frame_destroy(frame);
            sc_stress_scene_free(&s);
        }
    }
    assert_true(checked >= 4); /* PreSortCS* and PreSortLF32* exist everywhere */
    sc_test_gpu_assert_clean(gpu);
}

static void test_names_and_availability(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    sc_error err = {0};
    for (int v = 0; v < SC_ABUFFER_INSERT_COUNT; ++v) {
        sc_abuffer_insert back = SC_ABUFFER_INSERT_COUNT;
        assert_int_equal(sc_abuffer_insert_parse(sc_abuffer_insert_name((sc_abuffer_insert)v), &back, &err),
                         SC_OK);
        assert_int_equal(back, v);
    }
    sc_abuffer_insert x;
    assert_int_equal(sc_abuffer_insert_parse("presortlf32*", &x, &err), SC_OK);
    assert_int_equal(x, SC_ABUFFER_INSERT_LOCK_FREE32_ET);
    assert_int_equal(sc_abuffer_insert_parse("bogus", &x, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "PostMerge16"));
    if (!caps->int64_atomics) {
        sc_frame *frame = NULL;
        sc_status st = sc_frame_create(
            gpu, &(sc_frame_desc){.width = 8, .height = 8, .insert = SC_ABUFFER_INSERT_LOCK_FREE_ET}, &frame,
            &err);
        assert_int_equal(st, SC_ERR_UNSUPPORTED);
        assert_non_null(strstr(err.message, "64-bit atomics"));
        assert_null(frame);
    }
    sc_frame *frame = NULL;
    assert_int_equal(sc_frame_create(gpu,
                                     &(sc_frame_desc){.width = 8, .height = 8, .abuffer_saturation = 1.5f},
                                     &frame, &err),
                     SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "saturation"));
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strategies_match_reference),
        cmocka_unit_test(test_planes_closed_form),
        cmocka_unit_test(test_overflow_regrows_every_strategy),
        cmocka_unit_test(test_saturation_writes_depth),
        cmocka_unit_test(test_names_and_availability),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
