/* The GLSL surface-estimation quadtree (shaders/warp/quadtree.comp.glsl) against its C reference
 * (src/render/warp/connectedness.c, quadtree_reduce.c) on the same depth buffers, for all three
 * reductions: every node of every level must agree — flags bit for bit, error and range exactly
 * (both sides evaluate the same float expressions in the same order). Buffers: an inclined plane,
 * a step edge, a curved surface (sphere cap) over background, and random slanted rectangles over
 * each other (seed printed), at a size that is not a multiple of the 32-pixel tile. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/warp/quadtree_gpu.h"
#include "support/warp_cases.h"

#include <stdlib.h>
#include <string.h>

enum { W = 100, H = 70 };

static void test_gpu_matches_c(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_warp_quadtree_gpu q;
    if (sc_warp_quadtree_gpu_create(&q, W, H, &err) != SC_OK)
        fail_msg("%s", err.message);
    static float w[W * H];
    const uint64_t seed = 0x9e3779b9u;
    for (int c = 0; c < SC_TEST_WARP_CASES; ++c) {
        sc_test_warp_case(c, w, W, H, seed);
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
