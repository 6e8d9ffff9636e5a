/* Faithfulness of the warped adaptive grids (thesis §6.5.1.4, §6.6.1) against closed forms, for
 * every reduction (Didyk min/max, cross, partial cross kernel, irregular grid) with sub-pixel,
 * position-dependent disparities (x' = x + b w, b not an integer):
 *  - a slanted plane: w = 1/z is affine in the pixel position, so a grid cell's corners warp
 *    exactly and, for a horizontal stereo shift, so does its interior (the warp of a plane is
 *    affine in the pixel position). Every target pixel whose source lies inside the image must
 *    carry the exact w' (the target pixel's source point solved in closed form) and the colour of
 *    a ramp texture (bilinear lookups reproduce a linear ramp exactly) within rounding, however
 *    large the cells: the cross kernels collapse the plane to one cell per tile;
 *  - a gently curved surface (a paraboloid in w): the grid's bending tolerance bounds how far
 *    the cells' linear interpolation strays from the surface. The measured w' error stays
 *    within the bound the grid builder promises (the tolerance, in disparity pixels; 5 % for the
 *    warp's own stretch of the surface), and the irregular grid's 2:1 cells need fewer cells;
 *  - a step edge between two slanted planes: every target pixel either shows the surface the
 *    exact solution shows there (its w' within STEP_BOUND) or is a hole inside the
 *    disoccluded gap; no foreground w is stretched into the gap (a rubber sheet), and no pixel
 *    away from the gap's edges is a hole (micro holes). */
#include "support/test_util.h"

#include "render/warp/warp_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { W = 128, H = 96 };
static const double K = 37.3; /* x' = x - K w: the eye moved to the right */

typedef struct surface {
    double w0, gx, gy, c; /* w(u, v) = w0 + gx u + gy v + c ((u - W/2)^2 + (v - H/2)^2) */
} surface;

static double surf_w(const surface *s, double u, double v)
{
    const double du = u - 0.5 * W, dv = v - 0.5 * H;
    return s->w0 + s->gx * u + s->gy * v + s->c * (du * du + dv * dv);
}

/* The source u whose warp lands on target x' (row v): u - K w(u, v) = x', by Newton (the map is
 * monotonic for the slopes used). */
static double solve_u(const surface *s, double xt, double v)
{
    double u = xt;
    for (int i = 0; i < 50; ++i) {
        const double f = u - K * surf_w(s, u, v) - xt, df = 1 - K * (s->gx + 2 * s->c * (u - 0.5 * W));
        u -= f / df;
    }
    return u;
}

/* A linear ramp in both channels: bilinear lookups reproduce it exactly. */
static void ramp(double u, double v, double out[2])
{
    out[0] = 20 + 1.5 * u, out[1] = 30 + 2.0 * v;
}

/* The source image of one or two surfaces: `left` covers x < edge, `right` the rest. */
static void make_source(const surface *left, const surface *right, int edge, uint8_t *rgba, float *depth)
{
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int i = y * W + x;
            const surface *s = x < edge ? left : right;
            depth[i] = (float)(1.0 / surf_w(s, x + 0.5, y + 0.5));
            double c[2];
            ramp(x + 0.5, y + 0.5, c);
            rgba[4 * i] = (uint8_t)lrint(c[0]), rgba[4 * i + 1] = (uint8_t)lrint(c[1]);
            rgba[4 * i + 2] = x < edge ? 200 : 50, rgba[4 * i + 3] = 255;
        }
}

typedef struct warp_run {
    sc_warp_prepared prep;
    sc_warp_target t;
    size_t triangles;
} warp_run;

static const char *const k_names[4] = {"partial cross", "cross", "Didyk", "irregular"};

/* Grid g: 0..2 the reductions (sc_warp_reduction), 3 the irregular grid. */
static void warp(int g, const uint8_t *rgba, const float *depth, warp_run *r)
{
    static uint8_t out[4 * W * H];
    static float tw[W * H];
    const sc_warp_setup setup = {.reduction = g == 3 ? SC_WARP_REDUCTION_PARTIAL_CROSS : (sc_warp_reduction)g,
                                 .params = {.k = (float)K},
                                 .irregular = g == 3,
                                 .fill = SC_HOLE_FILL_NONE};
    assert_int_equal(sc_warp_prepare(rgba, depth, W, H, &setup, NULL, &r->prep, NULL), SC_OK);
    r->t = (sc_warp_target){W, H, out, tw};
    const sc_warp_source src = {W, H, rgba, r->prep.w, &r->prep.tree};
    const double M[16] = {1, 0, 0, -K, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    r->triangles = sc_warp_grid_render(&src, &r->prep.grid, M, &setup.options, &r->t);
}

/* Largest |w' - exact| over the target pixels whose source point lies at least a pixel inside
 * the image; colour errors over 1 level fail. */
static double surface_error(const surface *s, const warp_run *r, int g, int check_colour)
{
    double worst = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double v = y + 0.5, u = solve_u(s, x + 0.5, v);
            if (u < 1.5 || u > W - 1.5)
                continue;
            const int i = y * W + x;
            if (r->t.w[i] < 0)
                fail_msg("%s: (%d, %d) is a hole on a continuous surface", k_names[g], x, y);
            worst = fmax(worst, fabs(r->t.w[i] - surf_w(s, u, v)));
            double c[2];
            ramp(u, v, c);
            if (check_colour &&
                (fabs(r->t.rgba[4 * i] - c[0]) > 1.01 || fabs(r->t.rgba[4 * i + 1] - c[1]) > 1.01))
                fail_msg("%s: (%d, %d) colour (%d %d), exact (%.2f %.2f)", k_names[g], x, y, r->t.rgba[4 * i],
                         r->t.rgba[4 * i + 1], c[0], c[1]);
        }
    return worst;
}

static void test_slanted_plane(void **state)
{
    (void)state;
    static uint8_t rgba[4 * W * H];
    static float depth[W * H];
    /* disparity K w from 7.5 to 16.7 pixels, 0.05 pixels more per pixel to the right */
    const surface plane = {0.2, 0.05 / K, 0.03 / K, 0};
    make_source(&plane, &plane, W, rgba, depth);
    for (int g = 0; g < 4; ++g) {
        warp_run r;
        warp(g, rgba, depth, &r);
        const double e = surface_error(&plane, &r, g, 1);
        print_message("plane, %s: %zu cells, largest w' error %.3g (%.3g disparity px)\n", k_names[g],
                      r.prep.grid.count, e, K * e);
        assert_true(K * e < 1e-3);
        /* the cross kernels see one plane: one cell per 32x32 tile */
        if (g != SC_WARP_REDUCTION_DIDYK)
            assert_int_equal(r.prep.grid.count, (W / 32) * (H / 32));
        sc_warp_prepared_free(&r.prep);
    }
}

static void test_curved_surface(void **state)
{
    (void)state;
    static uint8_t rgba[4 * W * H];
    static float depth[W * H];
    /* a bowl: second differences 2c in w, k 2c = 0.0045 disparity px per px^2 */
    const surface bowl = {0.25, 0.02 / K, 0.01 / K, 0.00225 / K};
    make_source(&bowl, &bowl, W, rgba, depth);
    const double tolerance = 0.25; /* sc_warp_grid_build's default, disparity pixels */
    size_t cells[4] = {0};
    for (int g = 0; g < 4; ++g) {
        if (g == SC_WARP_REDUCTION_DIDYK)
            continue; /* Didyk's grid has no bending term: its range test bounds the spread */
        warp_run r;
        warp(g, rgba, depth, &r);
        const double e = surface_error(&bowl, &r, g, 0);
        print_message("bowl, %s: %zu cells, largest disparity error %.3f px (tolerance %.2f)\n", k_names[g],
                      r.prep.grid.count, K * e, tolerance);
        assert_true(r.prep.grid.count > (W / 32) * (H / 32)); /* it did split */
        assert_true(K * e <= tolerance * 1.05);
        cells[g] = r.prep.grid.count;
        sc_warp_prepared_free(&r.prep);
    }
    /* 2:1 cells bend less than the square they halve: the irregular grid stops a level earlier */
    assert_true(cells[3] < cells[SC_WARP_REDUCTION_PARTIAL_CROSS]);
}

/* Disparity pixels: a 1-pixel cell at the step takes its pixel's own w at all four corners (a
 * fronto-parallel pixel), off by half a pixel of the planes' gradients (K |grad w| <= 0.018). */
static const double STEP_BOUND = 0.02;

static void test_step_edge(void **state)
{
    (void)state;
    static uint8_t rgba[4 * W * H];
    static float depth[W * H];
    /* a nearer slanted plane left of column 61, a farther one right of it: the gap the right eye
     * sees opens between them, K (w_left - w_right) = 7.5 .. 9 pixels wide */
    const surface fg = {0.5, 0.01 / K, 0.015 / K, 0}, bg = {0.3, 0.004 / K, -0.01 / K, 0};
    const int edge = 61;
    make_source(&fg, &bg, edge, rgba, depth);
    for (int g = 0; g < 4; ++g) {
        warp_run r;
        warp(g, rgba, depth, &r);
        int holes = 0, gap = 0;
        for (int y = 0; y < H; ++y) {
            const double v = y + 0.5;
            /* the gap: target x' between the foreground's edge and the background's edge */
            const double xl = edge - K * surf_w(&fg, edge, v), xr = edge - K * surf_w(&bg, edge, v);
            for (int x = 0; x < W; ++x) {
                const double xc = x + 0.5, uf = solve_u(&fg, xc, v), ub = solve_u(&bg, xc, v);
                const int i = y * W + x;
                const int on_fg = uf >= 0 && uf < edge, on_bg = ub >= edge && ub < W;
                if (xc > xl - 0.5 && xc < xr + 0.5) { /* in the gap, or within its pixel of it */
                    const int inside = xc > xl + 0.5 && xc < xr - 0.5;
                    gap += inside;
                    holes += r.t.w[i] < 0 && inside;
                    if (inside && r.t.w[i] >= 0)
                        fail_msg("%s: (%d, %d) inside the gap has w' %g (fg %g, bg %g)", k_names[g], x, y,
                                 r.t.w[i], surf_w(&fg, uf, v), surf_w(&bg, ub, v));
                    continue;
                }
                if (!on_fg && !on_bg)
                    continue; /* its source is outside the image */
                const double u = on_fg ? uf : ub;
                if (u < 1.5 || u > W - 1.5)
                    continue;
                const double want = on_fg ? surf_w(&fg, uf, v) : surf_w(&bg, ub, v);
                if (r.t.w[i] < 0 || fabs(r.t.w[i] - want) * K > STEP_BOUND)
                    fail_msg("%s: (%d, %d) w' %g, exact %g (%s)", k_names[g], x, y, r.t.w[i], want,
                             on_fg ? "foreground" : "background");
            }
        }
        print_message("step, %s: %zu cells, %d of %d gap pixels holes\n", k_names[g], r.prep.grid.count,
                      holes, gap);
        assert_int_equal(holes, gap);
        sc_warp_prepared_free(&r.prep);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slanted_plane),
        cmocka_unit_test(test_curved_surface),
        cmocka_unit_test(test_step_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
