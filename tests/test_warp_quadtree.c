/* Surface-estimation quadtrees and the adaptive grid (thesis §6.5.1, src/render/warp/) against
 * exact cases:
 *  - a slanted plane in perspective: w = 1/z is affine in the pixel position, so every
 *    collinearity test passes and the cross and partial cross grids collapse to one cell per
 *    32x32 tile; Didyk's min/max grid must split it (its disparity range exceeds the threshold),
 *    which is the over-tessellation of Fig. 6.4a;
 *  - a step edge: no cell may straddle the step (an oracle from the known edge); at an odd
 *    column both kernels split the pixels next to it down to 1-pixel cells; at an even column
 *    the cross kernel still splits two pixels each side (its crosses reach over the step) and
 *    the partial kernel none;
 *  - the irregular grid (§6.5.1.3): a step halving a tile gives two 16x32 cells instead of four
 *    16x16 ones, and never a cell across the step;
 *  - the grid covers every pixel exactly once (cells tile the image);
 *  - pyramid levels: a node's range contains its children's (random depths, seed printed). */
#include "support/test_util.h"

#include "render/warp/warp_grid.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

enum { W = 96, H = 64 };

static sc_warp_grid build_grid(const float *w, sc_warp_reduction r, bool irregular, const sc_warp_params *prm,
                               sc_warp_pyramid *p)
{
    assert_int_equal(sc_warp_pyramid_init(p, W, H), 0);
    sc_warp_build_quadtree(w, prm, r, p);
    sc_warp_grid g = {0};
    assert_int_equal(sc_warp_grid_build(p, r, irregular, prm, 0, &g), 0);
    return g;
}

static sc_warp_grid build(const float *w, sc_warp_reduction r, const sc_warp_params *prm, sc_warp_pyramid *p)
{
    return build_grid(w, r, false, prm, p);
}

/* Every pixel in exactly one cell. */
static void assert_tiles(const sc_warp_grid *g)
{
    static unsigned char seen[W * H];
    memset(seen, 0, sizeof seen);
    for (size_t k = 0; k < g->count; ++k)
        for (int y = g->cells[k].y; y < g->cells[k].y + g->cells[k].h && y < H; ++y)
            for (int x = g->cells[k].x; x < g->cells[k].x + g->cells[k].w && x < W; ++x)
                seen[y * W + x]++;
    for (int i = 0; i < W * H; ++i)
        if (seen[i] != 1)
            fail_msg("pixel (%d, %d) covered %d times", i % W, i / W, seen[i]);
}

static void test_plane_collapses(void **state)
{
    (void)state;
    static float w[W * H];
    /* z = 1 / (a + b x + c y): a plane seen in perspective, strongly inclined */
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            w[y * W + x] = 0.2f + 0.004f * (x + 0.5f) + 0.0015f * (y + 0.5f);
    const sc_warp_params prm = {.k = 40}; /* disparity 40 w: 8..25 px across the image */
    for (int r = 0; r < SC_WARP_REDUCTION_COUNT; ++r) {
        sc_warp_pyramid p;
        sc_warp_grid g = build(w, (sc_warp_reduction)r, &prm, &p);
        assert_tiles(&g);
        print_message("plane, reduction %d: %zu cells\n", r, g.count);
        if (r == SC_WARP_REDUCTION_DIDYK)
            assert_true(g.count > (W / 32) * (H / 32) * 16); /* a 32-pixel tile spans 5+ px of disparity */
        else
            assert_int_equal(g.count, (W / 32) * (H / 32));
        sc_warp_grid_free(&g);
        sc_warp_pyramid_free(&p);
    }
}

static int straddles(const sc_warp_cell *c, int edge)
{
    return c->x < edge && c->x + c->w > edge;
}

/* The cells of both kernels at a step between columns edge - 1 and edge; returns the count
 * of 1-pixel cells in the four columns around it, per row. */
static double step_cells(int edge, sc_warp_reduction r, size_t *count)
{
    static float w[W * H];
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            w[y * W + x] = x < edge ? 0.5f + 0.001f * y : 0.25f;
    const sc_warp_params prm = {.k = 8}; /* the step is 2 disparity pixels, epsilon 0.5 */
    sc_warp_pyramid p;
    sc_warp_grid g = build(w, r, &prm, &p);
    assert_tiles(&g);
    int small = 0;
    for (size_t k = 0; k < g.count; ++k) {
        const sc_warp_cell *c = &g.cells[k];
        if (straddles(c, edge))
            fail_msg("cell (%d, %d) %dx%d straddles the step at x = %d", c->x, c->y, c->w, c->h, edge);
        small += c->w == 1 && c->h == 1 && c->x >= edge - 2 && c->x <= edge + 1;
    }
    /* the links across the step are cut, those along it kept */
    for (int y = 1; y + 1 < H; ++y) {
        assert_false(sc_warp_node_at(&p, 0, edge - 1, y)->flags & (1u << SC_WARP_RIGHT));
        assert_false(sc_warp_node_at(&p, 0, edge, y)->flags & (1u << SC_WARP_LEFT));
        assert_true(sc_warp_node_at(&p, 0, edge - 1, y)->flags & (1u << SC_WARP_DOWN));
    }
    *count = g.count;
    sc_warp_grid_free(&g);
    sc_warp_pyramid_free(&p);
    return (double)small / H;
}

static void test_step_edge(void **state)
{
    (void)state;
    size_t partial, cross;
    /* odd column: the 2x2 blocks over the step straddle it, both kernels split them to pixels */
    assert_true(step_cells(41, SC_WARP_REDUCTION_PARTIAL_CROSS, &partial) == 2.0);
    assert_true(step_cells(41, SC_WARP_REDUCTION_CROSS, &cross) == 2.0);
    /* even column: no block straddles; the cross kernel still fails the blocks whose crosses
     * reach over the step (Fig. 6.4b), the partial kernel keeps them (Fig. 6.4c) */
    assert_true(step_cells(40, SC_WARP_REDUCTION_CROSS, &cross) == 4.0);
    assert_true(step_cells(40, SC_WARP_REDUCTION_PARTIAL_CROSS, &partial) == 0.0);
    print_message("step edge at x = 40: partial cross %zu cells, cross %zu cells\n", partial, cross);
    assert_true(cross > partial);
}

/* A step at x = 48 halves the middle tile column: the quadtree needs its four 16x16 children per
 * tile, the irregular grid two 16x32 columns (merge type "both columns", Fig. 6.6). */
static void test_irregular_merges(void **state)
{
    (void)state;
    static float w[W * H];
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            w[y * W + x] = x < 48 ? 0.5f + 0.001f * y : 0.25f;
    const sc_warp_params prm = {.k = 8};
    sc_warp_pyramid p;
    sc_warp_grid quad = build_grid(w, SC_WARP_REDUCTION_PARTIAL_CROSS, false, &prm, &p);
    sc_warp_pyramid_free(&p);
    sc_warp_grid irr = build_grid(w, SC_WARP_REDUCTION_PARTIAL_CROSS, true, &prm, &p);
    assert_tiles(&quad);
    assert_tiles(&irr);
    assert_int_equal(quad.count, 4 + 2 * 4);
    assert_int_equal(irr.count, 4 + 2 * 2);
    for (size_t k = 0; k < irr.count; ++k) {
        assert_false(straddles(&irr.cells[k], 48));
        if (irr.cells[k].x >= 32 && irr.cells[k].x < 64)
            assert_true(irr.cells[k].w == 16 && irr.cells[k].h == 32);
    }
    /* at an odd column the pixels next to the step pair up along it: fewer cells, none across */
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            w[y * W + x] = x < 41 ? 0.5f + 0.001f * y : 0.25f;
    sc_warp_grid_free(&quad), sc_warp_grid_free(&irr), sc_warp_pyramid_free(&p);
    quad = build_grid(w, SC_WARP_REDUCTION_PARTIAL_CROSS, false, &prm, &p);
    sc_warp_pyramid_free(&p);
    irr = build_grid(w, SC_WARP_REDUCTION_PARTIAL_CROSS, true, &prm, &p);
    assert_tiles(&irr);
    for (size_t k = 0; k < irr.count; ++k)
        assert_false(straddles(&irr.cells[k], 41));
    print_message("step at x = 41: quadtree %zu cells, irregular %zu\n", quad.count, irr.count);
    assert_true(irr.count < quad.count);
    sc_warp_grid_free(&quad), sc_warp_grid_free(&irr), sc_warp_pyramid_free(&p);
}

static void test_ranges_nest(void **state)
{
    (void)state;
    static float w[W * H];
    const uint64_t seed = 0x5eed1234u;
    sc_rng rng = {seed};
    for (int i = 0; i < W * H; ++i)
        w[i] = sc_rng_uniform(&rng) < 0.2 ? 0.0f : (float)sc_rng_range(&rng, 0.1, 1.0);
    sc_warp_pyramid p;
    assert_int_equal(sc_warp_pyramid_init(&p, W, H), 0);
    sc_warp_build_quadtree(w, &(sc_warp_params){.k = 4}, SC_WARP_REDUCTION_PARTIAL_CROSS, &p);
    for (int l = 1; l < SC_WARP_LEVELS; ++l)
        for (int y = 0; y < p.dims[l][1]; ++y)
            for (int x = 0; x < p.dims[l][0]; ++x) {
                const sc_warp_node *n = sc_warp_node_at(&p, l, x, y);
                for (int k = 0; k < 4; ++k) {
                    const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
                    if (cx >= p.dims[l - 1][0] || cy >= p.dims[l - 1][1])
                        continue;
                    const sc_warp_node *c = sc_warp_node_at(&p, l - 1, cx, cy);
                    if (c->wmin < n->wmin || c->wmax > n->wmax || c->error > n->error)
                        fail_msg("seed %#llx: level %d node (%d, %d) does not contain its child %d",
                                 (unsigned long long)seed, l, x, y, k);
                    if ((n->flags & SC_WARP_SURFACE) && !(c->flags & SC_WARP_SURFACE))
                        fail_msg("seed %#llx: surface node over a non-surface child",
                                 (unsigned long long)seed);
                }
            }
    sc_warp_pyramid_free(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plane_collapses),
        cmocka_unit_test(test_step_edge),
        cmocka_unit_test(test_irregular_merges),
        cmocka_unit_test(test_ranges_nest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
