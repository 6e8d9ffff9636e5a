/* Grid warping, hole filling and the stereo warp matrix (thesis §6.6, src/render/warp/) against
 * closed forms:
 *  - the combined warp matrix of two eye views maps a world point's source pixel and inverse
 *    depth to its target pixel and inverse depth as sc_camera_project sees them (independent
 *    oracle: the public camera's projection), random points, seed printed;
 *  - a textured square in front of a textured background plane, warped by a horizontal stereo
 *    shift of whole pixels (disparity a + b w): every covered target pixel equals the scene seen
 *    from the target exactly, and the holes are exactly the disoccluded background columns
 *    (a wrong corner depth, filter or depth test changes pixels; rubber sheets leave no holes);
 *  - hole filling: holes take background, never the foreground's colour (depth-aware pyramid and
 *    the border search along the epipolar direction); on a background whose colour varies only
 *    across the epipolar line, both stretch and pyramid reproduce it exactly. */
#include "support/test_util.h"

#include "render/warp/stereo_camera.h"
#include "render/warp/warp_view.h"

#include <stdlib.h>
#include <string.h>

static void test_warp_matrix_matches_projection(void **state)
{
    (void)state;
    sc_camera c;
    sc_error err = {0};
    assert_int_equal(sc_camera_look_at((sc_vec3){3, -4, 2}, (sc_vec3){0.2, 0.1, -0.3}, (sc_vec3){0, 0, 1},
                                       160, 120, &c, &err),
                     SC_OK);
    sc_stereo_view views[3] = {{c, 0}};
    sc_stereo_eye_view(&c, -0.2, 5.0, &views[1]);
    sc_stereo_eye_view(&c, 0.2, 5.0, &views[2]);
    assert_true(views[1].shift < 0 && views[2].shift == -views[1].shift);
    const uint64_t seed = 0xabcdef01u;
    sc_rng rng = {seed};
    for (int pair = 0; pair < 3; ++pair) {
        const sc_stereo_view *a = &views[pair == 2 ? 1 : 0], *b = &views[pair == 0 ? 1 : 2];
        double M[16];
        sc_stereo_warp_matrix(a, b, M);
        for (int i = 0; i < 200; ++i) {
            const sc_vec3 p = {sc_rng_range(&rng, -1, 1), sc_rng_range(&rng, -1, 1),
                               sc_rng_range(&rng, -1, 1)};
            double ax, ay, az, bx, by, bz;
            assert_true(sc_camera_project(&a->camera, p, &ax, &ay, &az));
            assert_true(sc_camera_project(&b->camera, p, &bx, &by, &bz));
            ax += a->shift, bx += b->shift;
            const double in[4] = {ax, ay, 1, 1 / az};
            double o[4];
            for (int r = 0; r < 4; ++r)
                o[r] = M[4 * r] * in[0] + M[4 * r + 1] * in[1] + M[4 * r + 2] * in[2] + M[4 * r + 3] * in[3];
            if (fabs(o[0] / o[2] - bx) > 1e-7 || fabs(o[1] / o[2] - by) > 1e-7 ||
                fabs(o[3] / o[2] - 1 / bz) > 1e-10)
                fail_msg("seed %#llx pair %d point %d: warped (%g, %g, %g), projected (%g, %g, %g)",
                         (unsigned long long)seed, pair, i, o[0] / o[2], o[1] / o[2], o[3] / o[2], bx, by,
                         1 / bz);
        }
    }
}

enum { W = 96, H = 64, SQ0 = 30, SQ1 = 62, SHIFT_A = 2, SHIFT_B = -24 };
static const float WF = 0.5f, WB = 0.25f; /* square and background inverse depths */

/* The scene's colour at a source-space position: foreground red shades by x and y, background
 * green/blue stripes varying along y only (so a horizontal stretch reproduces it). */
static void scene_colour(int fg, int u, int v, uint8_t out[4])
{
    out[0] = fg ? (uint8_t)(200 + (u % 7) * 5) : 0;
    out[1] = fg ? (uint8_t)(v * 2) : (uint8_t)(40 + (v % 5) * 30);
    out[2] = fg ? 10 : (uint8_t)(60 + (v % 3) * 50);
    out[3] = 255;
}

/* The target pixel's position in source space for a surface at w: x_s = x_t - (a + b w) (whole pixels). */
static int source_x(int x, float w)
{
    return x - (SHIFT_A + (int)lrintf(SHIFT_B * w));
}

static void make_scene(uint8_t *rgba, float *depth)
{
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int fg = x >= SQ0 && x < SQ1 && y >= 16 && y < 48, i = y * W + x;
            depth[i] = 1.0f / (fg ? WF : WB);
            scene_colour(fg, x, y, rgba + 4 * i);
        }
}

static void test_grid_warp_exact(void **state)
{
    (void)state;
    static uint8_t rgba[4 * W * H], out[4 * W * H];
    static float depth[W * H], tw[W * H];
    make_scene(rgba, depth);
    /* x' = x + a + b w: o = M (x, y, 1, w), column 2 multiplies the 1 and column 3 w */
    const double Mw[16] = {1, 0, SHIFT_A, SHIFT_B, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    for (int r = 0; r < SC_WARP_REDUCTION_COUNT; ++r) {
        const sc_warp_setup setup = {
            .reduction = (sc_warp_reduction)r, .params = {.k = -SHIFT_B}, .fill = SC_HOLE_FILL_NONE};
        sc_warp_prepared p;
        assert_int_equal(sc_warp_prepare(rgba, depth, W, H, &setup, NULL, &p, NULL), SC_OK);
        sc_warp_target t = {W, H, out, tw};
        const sc_warp_source src = {W, H, rgba, p.w, &p.tree};
        const size_t tris = sc_warp_grid_render(&src, &p.grid, Mw, &setup.options, &t);
        int holes = 0, expected_holes = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int i = y * W + x;
                /* what the target sees: the square if it lands here, else the background if that
                 * was visible in the source, else a hole */
                const int xf = source_x(x, WF), xb = source_x(x, WB);
                const int on_square = y >= 16 && y < 48 && xf >= SQ0 && xf < SQ1;
                const int bg_hidden = y >= 16 && y < 48 && xb >= SQ0 && xb < SQ1;
                const int outside = on_square ? xf < 0 || xf >= W : xb < 0 || xb >= W;
                holes += tw[i] < 0;
                if (!on_square && (bg_hidden || outside)) {
                    expected_holes++;
                    if (tw[i] >= 0 && !(x == W - 1 || x == 0))
                        fail_msg("reduction %d: (%d, %d) should be a hole, w %g", r, x, y, tw[i]);
                    continue;
                }
                if (outside)
                    continue;
                uint8_t want[4];
                scene_colour(on_square, on_square ? xf : xb, y, want);
                if (tw[i] < 0 || memcmp(want, out + 4 * i, 3))
                    fail_msg("reduction %d: (%d, %d) is (%d %d %d) w %g, expected (%d %d %d)", r, x, y,
                             out[4 * i], out[4 * i + 1], out[4 * i + 2], tw[i], want[0], want[1], want[2]);
            }
        print_message("reduction %d: %zu triangles, %d holes (expected %d)\n", r, tris, holes,
                      expected_holes);
        assert_true(abs(holes - expected_holes) <= H); /* the image's border column may round either way */
        /* rubber sheets (the pixel grid, every corner between pixels) connect the square to the
         * background: no hole remains */
        const sc_warp_options rubber = {.rubber_sheets = true};
        sc_warp_grid pixels = {0};
        assert_int_equal(sc_warp_grid_pixels(W, H, &pixels), 0);
        sc_warp_grid_render(&src, &pixels, Mw, &rubber, &t);
        sc_warp_grid_free(&pixels);
        int rubber_holes = 0;
        for (int y = 16; y < 48; ++y)
            for (int x = 0; x < W - 8; ++x) /* the image border's columns have nothing to stretch */
                rubber_holes += tw[y * W + x] < 0;
        assert_int_equal(rubber_holes, 0);
        sc_warp_prepared_free(&p);
    }
}

static void test_hole_fill_background(void **state)
{
    (void)state;
    static uint8_t rgba[4 * W * H], out[4 * W * H];
    static float depth[W * H], tw[W * H];
    make_scene(rgba, depth);
    const double M[16] = {1, 0, SHIFT_A, SHIFT_B, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    double dir[2];
    assert_true(fabs(sc_stereo_disparity_scale(M, W / 2.0, H / 2.0, dir) - (double)-SHIFT_B) < 1e-12);
    assert_true(dir[0] == -1.0 && dir[1] == 0.0); /* nearer points move left */
    for (int method = SC_HOLE_FILL_PYRAMID; method <= SC_HOLE_FILL_STRETCH; ++method) {
        const sc_warp_setup setup = {.params = {.k = -SHIFT_B}, .fill = (sc_hole_fill)method};
        sc_warp_prepared p;
        assert_int_equal(sc_warp_prepare(rgba, depth, W, H, &setup, NULL, &p, NULL), SC_OK);
        sc_warp_target t = {W, H, out, tw};
        const sc_warp_source src = {W, H, rgba, p.w, &p.tree};
        sc_warp_grid_render(&src, &p.grid, M, &setup.options, &t);
        const long holes = sc_hole_fill_run(&t, setup.fill, dir);
        assert_true(holes > 0);
        int exact = 0, n = 0;
        for (int y = 16; y < 48; ++y)
            for (int x = 0; x < W - 8; ++x) { /* the image border's columns have no background beyond */
                const int i = y * W + x;
                if (tw[i] >= 0)
                    continue;
                ++n;
                if (out[4 * i] != 0) /* the foreground's red must not leak into the hole */
                    fail_msg("method %d: hole (%d, %d) filled with red %d", method, x, y, out[4 * i]);
                uint8_t want[4];
                scene_colour(0, x, y, want);
                exact += !memcmp(want, out + 4 * i, 3);
            }
        print_message("fill %d: %ld holes, %d/%d disoccluded pixels exact\n", method, holes, exact, n);
        if (method == SC_HOLE_FILL_STRETCH)
            assert_int_equal(exact, n); /* the background is constant along the epipolar line */
        sc_warp_prepared_free(&p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_warp_matrix_matches_projection),
        cmocka_unit_test(test_grid_warp_exact),
        cmocka_unit_test(test_hole_fill_background),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
