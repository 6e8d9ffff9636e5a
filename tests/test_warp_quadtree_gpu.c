/* The GLSL surface-estimation quadtree (shaders/warp/quadtree.comp.glsl) against its C reference
 * (src/render/warp/connectedness.c, quadtree_reduce.c) on the same depth buffers, for all three
 * reductions: every node of every level must agree — flags bit for bit, error and range exactly
 * (both sides evaluate the same float expressions in the same order). Buffers: an inclined plane,
 * a step edge, a curved surface (sphere cap) over background, and random slanted rectangles over
 * each other (seed printed), at a size that is not a multiple of the 32-pixel tile. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/warp/quadtree_gpu.h"

#include <stdlib.h>
#include <string.h>

enum { W = 100, H = 70, CASES = 4 };

static void make_case(int c, float *w, uint64_t seed)
{
    sc_rng rng = {seed};
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            float v = 0;
            if (c == 0)
                v = 0.2f + 0.004f * x + 0.0015f * y;
            else if (c == 1)
                v = x < 41 ? 0.5f + 0.001f * y : 0.25f;
            else if (c == 2) {
                const float dx = (x - 50.0f) / 30.0f, dy = (y - 35.0f) / 30.0f, r2 = dx * dx + dy * dy;
                v = r2 < 1 ? 1.0f / (4.0f - sqrtf(1 - r2)) : 0.0f;
            }
            w[y * W + x] = v;
        }
    if (c == 3)
        for (int k = 0; k < 12; ++k) { /* later rectangles in front */
            const int x0 = (int)sc_rng_range(&rng, -10, W), y0 = (int)sc_rng_range(&rng, -10, H);
            const int x1 = x0 + (int)sc_rng_range(&rng, 3, 40), y1 = y0 + (int)sc_rng_range(&rng, 3, 40);
            const float a = (float)sc_rng_range(&rng, 0.2, 0.6),
                        bx = (float)sc_rng_range(&rng, -0.003, 0.003),
                        by = (float)sc_rng_range(&rng, -0.003, 0.003);
            for (int y = y0 < 0 ? 0 : y0; y < y1 && y < H; ++y)
                for (int x = x0 < 0 ? 0 : x0; x < x1 && x < W; ++x)
                    w[y * W + x] = a + bx * x + by * y + 0.05f * k;
        }
}

static void test_gpu_matches_c(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_warp_quadtree_gpu q;
    if (sc_warp_quadtree_gpu_create(&q, W, H, &err) != SC_OK)
        fail_msg("%s", err.message);
    static float w[W * H];
    const uint64_t seed = 0x9e3779b9u;
    for (int c = 0; c < CASES; ++c) {
        make_case(c, w, seed);
        for (int r = 0; r < SC_WARP_REDUCTION_COUNT; ++r) {
            const sc_warp_params prm = {.k = 8};
            sc_warp_pyramid ref;
            assert_int_equal(sc_warp_pyramid_init(&ref, W, H), 0);
            sc_warp_build_quadtree(w, &prm, (sc_warp_reduction)r, &ref);
            if (sc_warp_quadtree_gpu_build(&q, w, &prm, (sc_warp_reduction)r, &err) != SC_OK ||
                sc_warp_quadtree_gpu_read(&q, &err) != SC_OK)
                fail_msg("%s", err.message);
            size_t bad = 0, surfaces = 0, first = (size_t)-1;
            for (size_t i = 0; i < ref.count; ++i) {
                const sc_warp_node *a = &ref.nodes[i], *b = &q.layout.nodes[i];
                surfaces += (a->flags & SC_WARP_SURFACE) != 0;
                if (a->flags != b->flags || a->error != b->error || a->wmin != b->wmin ||
                    a->wmax != b->wmax) {
                    if (first == (size_t)-1)
                        first = i;
                    ++bad;
                }
            }
            if (bad)
                fail_msg(
                    "seed %#llx case %d reduction %d: %zu of %zu nodes differ (first %zu: flags %#x/%#x, "
                    "error %g/%g)",
                    (unsigned long long)seed, c, r, bad, ref.count, first, ref.nodes[first].flags,
                    q.layout.nodes[first].flags, ref.nodes[first].error, q.layout.nodes[first].error);
            print_message("case %d reduction %d: %zu nodes agree (%zu surfaces)\n", c, r, ref.count,
                          surfaces);
            sc_warp_pyramid_free(&ref);
        }
    }
    sc_warp_quadtree_gpu_destroy(&q);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_gpu_matches_c)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
