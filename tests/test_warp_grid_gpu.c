/* The adaptive warp grid refined on the GPU (shaders/warp/grid.comp.glsl, §6.5.1.4) against its C
 * reference (sc_warp_grid_build) on the GPU quadtree of the same depth buffers, for every
 * reduction, the irregular grid and three bending tolerances: the two must emit the same cells,
 * cell for cell (compared sorted: the GPU emits them breadth first, the C depth first). Buffers:
 * tests/support/warp_cases.c (plane, step, sphere cap, random rectangles; seed printed), at a
 * size that is not a multiple of the 32-pixel tile. The GPU's tree equals the C's bit for bit
 * (test_warp_quadtree_gpu.c), so the C grid is built from the C tree here. */
#include "support/test_gpu.h"
#include "support/test_util.h"
#include "support/warp_cases.h"

#include "render/warp/warp_grid_gpu.h"

#include <stdlib.h>
#include <string.h>

enum { W = 100, H = 70 };

static int cell_order(const void *pa, const void *pb)
{
    const sc_warp_cell *a = pa, *b = pb;
    return a->y != b->y   ? (a->y > b->y) - (a->y < b->y)
           : a->x != b->x ? (a->x > b->x) - (a->x < b->x)
           : a->w != b->w ? (a->w > b->w) - (a->w < b->w)
                          : (a->h > b->h) - (a->h < b->h);
}

static void test_gpu_grid_matches_c(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_warp_quadtree_gpu q;
    sc_warp_grid_gpu g;
    if (sc_warp_quadtree_gpu_create(&q, W, H, &err) != SC_OK ||
        sc_warp_grid_gpu_create(&g, &q, &err) != SC_OK)
        fail_msg("%s", err.message);
    static float w[W * H];
    const uint64_t seed = 0x51c0ffeeu;
    static const float tolerances[3] = {0.05f, 0.25f, 2.0f};
    sc_warp_grid ref = {0}, got = {0};
    for (int c = 0; c < SC_TEST_WARP_CASES; ++c) {
        sc_test_warp_case(c, w, W, H, seed);
        for (int r = 0; r <= SC_WARP_REDUCTION_COUNT; ++r) { /* the last: the irregular grid */
            const int irregular = r == SC_WARP_REDUCTION_COUNT;
            const sc_warp_reduction red = irregular ? SC_WARP_REDUCTION_PARTIAL_CROSS : (sc_warp_reduction)r;
            const sc_warp_params prm = {.k = 8};
            sc_warp_pyramid tree;
            assert_int_equal(sc_warp_pyramid_init(&tree, W, H), 0);
            sc_warp_build_quadtree(w, &prm, red, &tree);
            if (sc_warp_quadtree_gpu_build(&q, w, &prm, red, &err) != SC_OK)
                fail_msg("%s", err.message);
            for (int t = 0; t < 3; ++t) {
                assert_int_equal(sc_warp_grid_build(&tree, red, irregular, &prm, tolerances[t], &ref), 0);
                if (sc_warp_grid_gpu_build(&g, &q, red, irregular, &prm, tolerances[t], &err) != SC_OK ||
                    sc_warp_grid_gpu_read(&g, &got, &err) != SC_OK)
                    fail_msg("%s", err.message);
                qsort(ref.cells, ref.count, sizeof *ref.cells, cell_order);
                qsort(got.cells, got.count, sizeof *got.cells, cell_order);
                if (got.count != ref.count)
                    fail_msg("seed %#llx case %d grid %d tolerance %g: GPU %zu cells, C %zu",
                             (unsigned long long)seed, c, r, tolerances[t], got.count, ref.count);
                for (size_t k = 0; k < ref.count; ++k)
                    if (cell_order(&ref.cells[k], &got.cells[k]))
                        fail_msg(
                            "seed %#llx case %d grid %d tolerance %g: cell %zu is (%d %d %d %d) on the GPU, "
                            "(%d %d %d %d) in C",
                            (unsigned long long)seed, c, r, tolerances[t], k, got.cells[k].x, got.cells[k].y,
                            got.cells[k].w, got.cells[k].h, ref.cells[k].x, ref.cells[k].y, ref.cells[k].w,
                            ref.cells[k].h);
                print_message("case %d grid %d tolerance %g: %zu cells agree\n", c, r, tolerances[t],
                              ref.count);
            }
            sc_warp_pyramid_free(&tree);
        }
    }
    sc_warp_grid_free(&ref), sc_warp_grid_free(&got);
    sc_warp_grid_gpu_destroy(&g);
    sc_warp_quadtree_gpu_destroy(&q);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_gpu_grid_matches_c)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
