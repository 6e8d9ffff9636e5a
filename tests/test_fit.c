/* Fitting tools (model/fit.h): curve fitting, point inversion, pcurves, offset surfaces.
 * Every deviation is re-measured here independently of the fitter's own check: on random
 * parameters (fixed seeds, printed on failure) against the closed form of the target. */
#include "support/test_util.h"

#include "math/nurbs.h"
#include "model/fit.h"
#include "splinecast/sc_model.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const double TWO_PI = 6.283185307179586;

/* Independent deviation of a fitted curve from f: max over n random parameters. */
static double curve_deviation(const sc_nurbs_curve *c, sc_curve_fn f, void *ctx, double t0, double t1,
                              uint64_t seed, int n)
{
    sc_rng rng = {seed};
    double e = 0;
    for (int k = 0; k < n; ++k) {
        double t = sc_rng_range(&rng, t0, t1), want[SC_MAX_DIM] = {0}, got[SC_MAX_DIM], s = 0;
        f(ctx, t, want);
        sc_nurbs_curve_eval(c, t, got);
        for (int d = 0; d < c->dim; ++d)
            s += (want[d] - got[d]) * (want[d] - got[d]);
        e = fmax(e, sqrt(s));
    }
    return e;
}

static void cos_sin(void *ctx, double t, double *out)
{
    (void)ctx;
    out[0] = cos(t), out[1] = sin(t);
}

static void sin_1d(void *ctx, double t, double *out)
{
    (void)ctx;
    out[0] = sin(t);
}

/* The fitted (cos t, sin t) meets 1e-6 everywhere, not only on the fitter's check points; the
 * end points are interpolated exactly (clamped knots + fixed end control points). */
static void test_fit_cos_sin(void **state)
{
    (void)state;
    sc_nurbs_curve c;
    double max_err = -1;
    sc_error err = {0};
    assert_int_equal(sc_fit_curve(cos_sin, NULL, 2, 0, TWO_PI, 3, 1e-6, 1000, &c, &max_err, &err), SC_OK);
    assert_true(max_err >= 0 && max_err <= 1e-6);
    double e = curve_deviation(&c, cos_sin, NULL, 0, TWO_PI, 0xf17c05, 20000);
    print_message("cos/sin: %d control points, fitter %.3g, independent %.3g\n", c.n_ctrl, max_err, e);
    if (!(e <= 1e-6))
        fail_msg("seed 0xf17c05: deviation %.3g > 1e-6", e);
    double p[2];
    sc_nurbs_curve_eval(&c, 0, p);
    sc_assert_near(p[0], 1.0, 1e-15);
    sc_assert_near(p[1], 0.0, 1e-15);
    sc_nurbs_curve_eval(&c, TWO_PI, p);
    sc_assert_near(p[0], 1.0, 1e-15);
    sc_assert_near(p[1], sin(TWO_PI), 1e-15);
    sc_nurbs_curve_free(&c);
    /* Degree 5 and a 1D function, to exercise another bandwidth. */
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, -1, 4, 5, 1e-7, 1000, &c, &max_err, &err), SC_OK);
    e = curve_deviation(&c, sin_1d, NULL, -1, 4, 0xf17c06, 20000);
    if (!(e <= 1e-7))
        fail_msg("seed 0xf17c06: deviation %.3g > 1e-7", e);
    sc_nurbs_curve_free(&c);
}

/* Exact rational circle of radius 1 (quadratic, 9 control points, t in [0,4]). */
static void make_circle(sc_nurbs_curve *c, double r, double z, double t_scale)
{
    assert_int_equal(sc_nurbs_curve_init(c, 2, 9, 3), SC_OK);
    const double kn[] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};
    const double xy[] = {1, 0, 1, 1, 0, 1, -1, 1, -1, 0, -1, -1, 0, -1, 1, -1, 1, 0};
    for (int i = 0; i < 12; ++i)
        c->knots[i] = kn[i] * t_scale;
    for (int i = 0; i < 9; ++i) {
        c->ctrl[3 * i] = r * xy[2 * i], c->ctrl[3 * i + 1] = r * xy[2 * i + 1], c->ctrl[3 * i + 2] = z;
        c->weights[i] = (i % 2) ? sqrt(0.5) : 1.0;
    }
}

static void eval_curve_fn(void *ctx, double t, double *out)
{
    sc_nurbs_curve_eval(ctx, t, out);
}

/* A rational circle is not polynomial, so the fit must refine; the result lies on the unit
 * circle within tol (closed form: | |C(t)| - 1 | <= |C(t) - circle(t)|). */
static void test_fit_rational_circle(void **state)
{
    (void)state;
    sc_nurbs_curve circle, c;
    make_circle(&circle, 1, 0, 1);
    double max_err;
    assert_int_equal(sc_fit_curve(eval_curve_fn, &circle, 3, 0, 4, 3, 1e-6, 2000, &c, &max_err, NULL), SC_OK);
    double e = curve_deviation(&c, eval_curve_fn, &circle, 0, 4, 0xc1c1e, 20000);
    print_message("circle: %d control points, fitter %.3g, independent %.3g\n", c.n_ctrl, max_err, e);
    if (!(e <= 1e-6))
        fail_msg("seed 0xc1c1e: deviation %.3g > 1e-6", e);
    sc_rng rng = {0xc1c1f};
    for (int k = 0; k < 5000; ++k) {
        double p[3];
        sc_nurbs_curve_eval(&c, sc_rng_range(&rng, 0, 4), p);
        sc_assert_near(hypot(p[0], p[1]), 1.0, 1e-6);
        sc_assert_near(p[2], 0.0, 1e-12);
    }
    sc_nurbs_curve_free(&c);
    sc_nurbs_curve_free(&circle);
}

static void kink_fn(void *ctx, double t, double *out)
{
    (void)ctx;
    out[0] = fabs(t - 0.3), out[1] = t * t;
}

/* Known breakpoints are kept: |t - 0.3| with a triple knot at 0.3 is exactly piecewise
 * polynomial (deviation at rounding level, no refinement: 4 + 3 control points); the circle's
 * C1 joints at t = 1, 2, 3 as double knots need fewer control points than the plain fit. */
static void test_fit_breaks(void **state)
{
    (void)state;
    sc_nurbs_curve c, plain, circle;
    double e;
    sc_error err = {0};
    const double b1[] = {0.3};
    const int m1[] = {3};
    assert_int_equal(sc_fit_curve_breaks(kink_fn, NULL, 2, 0, 1, 3, b1, m1, 1, 1e-9, 100, &c, &e, &err),
                     SC_OK);
    assert_true(e <= 1e-13);
    assert_int_equal(c.n_ctrl, 7);
    double dev = curve_deviation(&c, kink_fn, NULL, 0, 1, 0xb4ea, 20000);
    if (!(dev <= 1e-13))
        fail_msg("seed 0xb4ea: kink deviation %.3g", dev);
    sc_nurbs_curve_free(&c);

    make_circle(&circle, 1, 0, 1);
    const double b2[] = {1, 2, 3};
    const int m2[] = {2, 2, 2};
    assert_int_equal(
        sc_fit_curve_breaks(eval_curve_fn, &circle, 3, 0, 4, 3, b2, m2, 3, 1e-6, 2000, &c, &e, &err), SC_OK);
    assert_int_equal(sc_fit_curve(eval_curve_fn, &circle, 3, 0, 4, 3, 1e-6, 2000, &plain, &e, &err), SC_OK);
    dev = curve_deviation(&c, eval_curve_fn, &circle, 0, 4, 0xb4eb, 20000);
    print_message("circle with breakpoints: %d control points (plain fit %d), deviation %.3g\n", c.n_ctrl,
                  plain.n_ctrl, dev);
    if (!(dev <= 1e-6))
        fail_msg("seed 0xb4eb: circle deviation %.3g", dev);
    assert_true(c.n_ctrl < plain.n_ctrl);
    sc_nurbs_curve_free(&c), sc_nurbs_curve_free(&plain), sc_nurbs_curve_free(&circle);

    const double bad[] = {0.5, 0.4};
    const int mb[] = {1, 1}, m0[] = {0};
    assert_int_equal(sc_fit_curve_breaks(kink_fn, NULL, 2, 0, 1, 3, bad, mb, 2, 1e-6, 100, &c, &e, NULL),
                     SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve_breaks(kink_fn, NULL, 2, 0, 1, 3, b1, m0, 1, 1e-6, 100, &c, &e, NULL),
                     SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve_breaks(kink_fn, NULL, 2, 0, 1, 3, bad, mb, 1, 1e-6, 4, &c, &e, NULL),
                     SC_ERR_INVALID);
}

/* A cubic with 5 control points cannot follow sin over 20 periods to 1e-12: the fitter must say
 * so (SC_ERR_INVALID), report the deviation it reached, and leave no result behind. */
static void test_fit_impossible(void **state)
{
    (void)state;
    sc_nurbs_curve c;
    double max_err = 0;
    sc_error err = {0};
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 0, 40 * TWO_PI, 3, 1e-12, 5, &c, &max_err, &err),
                     SC_ERR_INVALID);
    assert_true(isfinite(max_err) && max_err > 1e-12);
    assert_non_null(strstr(err.message, "tolerance"));
    assert_null(c.knots);
    assert_null(c.ctrl);
}

/* A sampled function that jumps between two branches at a fine, irregular scale, as a fuzzed curve
 * off its surface inverts: no fit converges. ctx counts the samples asked for. */
static void branch_noise_fn(void *ctx, double t, double *out)
{
    ++*(long *)ctx;
    uint32_t h = (uint32_t)(long)floor(t * 1e5) * 2654435761u;
    out[0] = (h >> 31) ? 1000.0 : 0.0;
}

static void counted_sin_fn(void *ctx, double t, double *out)
{
    ++*(long *)ctx;
    out[0] = sin(t);
}

static void kink_1d_fn(void *ctx, double t, double *out)
{
    (void)ctx;
    out[0] = fabs(t - 0.31371);
}

/* The refinement gives up as soon as its rate of progress cannot reach the tolerance within the
 * control-point budget (it used to run to the limit: 28 rounds, ~57 000 samples for a fuzzed IGES
 * curve), while functions that do converge — slowly at first (40 periods of sin from 4 spans, to 1e-6 with
 * 2048) or only linearly (a kink between breakpoints) — still meet their tolerance. */
static void test_fit_gives_up_early(void **state)
{
    (void)state;
    sc_nurbs_curve c;
    double e;
    sc_error err = {0};
    long noise_samples = 0;
    assert_int_equal(sc_fit_curve(branch_noise_fn, &noise_samples, 1, 0, 1, 3, 1e-3, 1024, &c, &e, &err),
                     SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "too slowly"));
    assert_null(c.knots);
    long sin_samples = 0;
    assert_int_equal(
        sc_fit_curve(counted_sin_fn, &sin_samples, 1, 0, 40 * TWO_PI, 3, 1e-6, 4000, &c, &e, NULL), SC_OK);
    assert_true(e <= 1e-6);
    sc_nurbs_curve_free(&c);
    /* Without the test the noise fit asks for about as many samples as a converging fit to the
     * budget of 1024 control points does; with it, a small fraction. */
    assert_true(noise_samples < sin_samples / 4);
    assert_int_equal(sc_fit_curve(kink_1d_fn, NULL, 1, 0, 1, 3, 1e-8, 1000, &c, &e, NULL), SC_OK);
    assert_true(e <= 1e-8);
    sc_nurbs_curve_free(&c);
}

/* Two IGES inputs libFuzzer found, each a face whose trim curve lies off its surface so that its
 * inverted samples jump between branches: every pcurve fit ran to its control-point limit (18.9
 * and 3.4 s CPU). Now the fit gives up on its rate of progress, and the face is skipped, named.
 * The first file's warning names the give-up; the second's face fails later, at its loop, as it
 * did before (it checks that the outcome is unchanged: its time is the benchmark's business).
 * Both are also replayed, under a CPU-time limit, by test_fuzz_regressions. */
static void test_fit_fuzzed_iges_gives_up(void **state)
{
    (void)state;
    const char *files[] = {"tests/fuzz-regressions/iges/pcurve-fit-slow-convergence.igs",
                           "tests/fuzz-regressions/iges/pcurve-fit-stagnant-deviation.igs"};
    const char *reasons[] = {"falling too slowly", "trim loop not closed"};
    for (int i = 0; i < 2; ++i) {
        sc_model *m = NULL;
        sc_error err = {0};
        assert_int_equal(sc_model_load(files[i], &(sc_load_desc){0}, &m, &err), SC_OK);
        assert_int_equal(sc_model_skipped_faces(m), 1);
        assert_int_equal(sc_model_warning_count(m), 1);
        sc_error w = {0};
        sc_model_warning(m, 0, &w);
        if (!strstr(w.message, reasons[i]))
            fail_msg("%s: warning '%s' lacks '%s'", files[i], w.message, reasons[i]);
        sc_model_destroy(m);
    }
}

static void nan_fn(void *ctx, double t, double *out)
{
    (void)ctx;
    out[0] = t > 0.5 ? NAN : t;
}

static void test_fit_bad_input(void **state)
{
    (void)state;
    sc_nurbs_curve c;
    double e;
    sc_error err = {0};
    assert_int_equal(sc_fit_curve(nan_fn, NULL, 1, 0, 1, 3, 1e-6, 100, &c, &e, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "not finite"));
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 0, 1, 3, 0, 100, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 0, 1, 3, -1, 100, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 0, 1, 3, NAN, 100, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 1, 1, 3, 1e-6, 100, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 0, NAN, 3, 1e-6, 100, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 0, 0, 1, 3, 1e-6, 100, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(sin_1d, NULL, 1, 0, 1, 3, 1e-6, 3, &c, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_fit_curve(NULL, NULL, 1, 0, 1, 3, 1e-6, 100, &c, &e, NULL), SC_ERR_INVALID);
}

/* ---- surfaces built as exact rational NURBS ---- */

static const double UNIT_CIRCLE[] = {1, 0, 1, 1, 0, 1, -1, 1, -1, 0, -1, -1, 0, -1, 1, -1, 1, 0};
static const double CIRCLE_KNOTS[] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};

/* Cylinder x^2 + y^2 = r^2, z in [0, h]: u in [0,4] the exact rational circle (angle 0 at u = 0
 * and u = 4: the seam), v in [0,1] linear in z. */
static void make_cylinder(sc_nurbs_surface *s, double r, double h)
{
    assert_int_equal(sc_nurbs_surface_init(s, 2, 1, 9, 2), SC_OK);
    memcpy(s->knots_u, CIRCLE_KNOTS, sizeof CIRCLE_KNOTS);
    s->knots_v[0] = s->knots_v[1] = 0, s->knots_v[2] = s->knots_v[3] = 1;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 9; ++i) {
            double *P = s->ctrl + 3 * (j * 9 + i);
            P[0] = r * UNIT_CIRCLE[2 * i], P[1] = r * UNIT_CIRCLE[2 * i + 1], P[2] = h * j;
            s->weights[j * 9 + i] = (i % 2) ? sqrt(0.5) : 1.0;
        }
}

/* Sphere of radius r about the origin: revolution (u, the circle above) of the exact rational
 * half circle from the south pole (v = 0) to the north pole (v = 2). Both v edges collapse to a
 * pole; u is closed. */
static void make_sphere(sc_nurbs_surface *s, double r)
{
    static const double prof[] = {0, -1, 1, -1, 1, 0, 1, 1, 0, 1}; /* (x, z) */
    assert_int_equal(sc_nurbs_surface_init(s, 2, 2, 9, 5), SC_OK);
    memcpy(s->knots_u, CIRCLE_KNOTS, sizeof CIRCLE_KNOTS);
    const double kv[] = {0, 0, 0, 1, 1, 2, 2, 2};
    memcpy(s->knots_v, kv, sizeof kv);
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 9; ++i) {
            double *P = s->ctrl + 3 * (j * 9 + i);
            P[0] = r * prof[2 * j] * UNIT_CIRCLE[2 * i], P[1] = r * prof[2 * j] * UNIT_CIRCLE[2 * i + 1];
            P[2] = r * prof[2 * j + 1];
            s->weights[j * 9 + i] = ((i % 2) ? sqrt(0.5) : 1.0) * ((j % 2) ? sqrt(0.5) : 1.0);
        }
}

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* Seams and poles are found from the control net: a wrong row index would miss the sphere's
 * poles or report the cylinder closed in v. */
static void test_topology(void **state)
{
    (void)state;
    sc_nurbs_surface cyl, sph;
    make_cylinder(&cyl, 2, 3);
    make_sphere(&sph, 1.5);
    sc_surface_topology t;
    sc_surface_detect_topology(&cyl, &t);
    assert_int_equal(t.closed[0], 1);
    assert_int_equal(t.closed[1], 0);
    for (int e = 0; e < 4; ++e)
        assert_int_equal(t.degenerate[e], 0);
    sc_surface_detect_topology(&sph, &t);
    assert_int_equal(t.closed[0], 1);
    assert_int_equal(t.closed[1], 0);
    assert_int_equal(t.degenerate[0] + t.degenerate[1], 0);
    assert_int_equal(t.degenerate[2], 1);
    assert_int_equal(t.degenerate[3], 1);
    sc_assert_near(t.pole[2][2], -1.5, 1e-15);
    sc_assert_near(t.pole[3][2], 1.5, 1e-15);
    /* Moving one seam point opens the seam. */
    cyl.ctrl[3 * 8 + 1] += 1e-3;
    sc_surface_detect_topology(&cyl, &t);
    assert_int_equal(t.closed[0], 0);
    sc_nurbs_surface_free(&cyl);
    sc_nurbs_surface_free(&sph);
}

/* Foot points on a cylinder are radial projections (z clamped to the height), on a sphere the
 * point scaled to radius r; the distance is | |p| - r | there. Checked from the grid start and
 * from a perturbed guess, including points on the sphere's axis whose foot is a pole. */
static void test_invert_closed_form(void **state)
{
    (void)state;
    const uint64_t seed = 0x1a7e55;
    sc_rng rng = {seed};
    const double R = 2, H = 3, r = 1.5;
    sc_nurbs_surface cyl, sph;
    make_cylinder(&cyl, R, H);
    make_sphere(&sph, r);
    for (int k = 0; k < 400; ++k) {
        double th = sc_rng_range(&rng, 0, TWO_PI), rho = sc_rng_range(&rng, 0.2 * R, 3 * R);
        double z = sc_rng_range(&rng, -0.5, H + 0.5);
        double p[3] = {rho * cos(th), rho * sin(th), z};
        double foot[3] = {R * cos(th), R * sin(th), fmin(fmax(z, 0), H)};
        double uv[2], d, q[3];
        assert_int_equal(sc_surface_invert(&cyl, p, NULL, uv, &d), SC_OK);
        sc_nurbs_surface_eval(&cyl, uv[0], uv[1], q);
        if (!(dist3(q, foot) <= 1e-9) || !(fabs(d - dist3(p, foot)) <= 1e-9))
            fail_msg("seed %#llx cylinder point %d: foot off by %.3g, dist %.17g vs %.17g",
                     (unsigned long long)seed, k, dist3(q, foot), d, dist3(p, foot));
        double guess[2] = {uv[0] + sc_rng_range(&rng, -0.1, 0.1), uv[1] + sc_rng_range(&rng, -0.1, 0.1)};
        assert_int_equal(sc_surface_invert(&cyl, p, guess, uv, &d), SC_OK);
        sc_nurbs_surface_eval(&cyl, uv[0], uv[1], q);
        if (!(dist3(q, foot) <= 1e-9))
            fail_msg("seed %#llx cylinder point %d from guess: foot off by %.3g", (unsigned long long)seed, k,
                     dist3(q, foot));
    }
    for (int k = 0; k < 400; ++k) {
        double p[3], len;
        do {
            p[0] = sc_rng_range(&rng, -1, 1), p[1] = sc_rng_range(&rng, -1, 1),
            p[2] = sc_rng_range(&rng, -1, 1);
            len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        } while (len < 0.1 || len > 1);
        if (k < 4) /* on the axis: the foot is a pole */
            p[0] = p[1] = 0, p[2] = (k % 2 ? 1 : -1) * (0.5 + k), len = fabs(p[2]);
        double rho = sc_rng_range(&rng, 0.3 * r, 3 * r) / len;
        for (int d = 0; d < 3; ++d)
            p[d] *= rho;
        double plen = rho * len, foot[3] = {p[0] * r / plen, p[1] * r / plen, p[2] * r / plen};
        double uv[2], d, q[3];
        assert_int_equal(sc_surface_invert(&sph, p, NULL, uv, &d), SC_OK);
        sc_nurbs_surface_eval(&sph, uv[0], uv[1], q);
        if (!(dist3(q, foot) <= 1e-8) || !(fabs(d - fabs(plen - r)) <= 1e-8))
            fail_msg("seed %#llx sphere point %d: foot off by %.3g, dist %.17g vs %.17g",
                     (unsigned long long)seed, k, dist3(q, foot), d, fabs(plen - r));
    }
    double bad[3] = {0, NAN, 0}, uv[2], d;
    assert_int_equal(sc_surface_invert(&sph, bad, NULL, uv, &d), SC_ERR_INVALID);
    double p[3] = {1, 1, 1}, nan_guess[2] = {NAN, 0};
    assert_int_equal(sc_surface_invert(&sph, p, nan_guess, uv, &d), SC_ERR_INVALID);
    sc_nurbs_surface_free(&cyl);
    sc_nurbs_surface_free(&sph);
}

/* Newton started on a pole (a pcurve's previous sample at a sphere's pole or a cone's apex: the
 * longitude there is arbitrary) must still reach points near the pole at every longitude; the
 * derivative along the longitude vanishes at the pole, so from longitude 0 the iteration used
 * to stay at the pole for points on the far side (distance = the point's distance from it). */
static void test_invert_from_pole(void **state)
{
    (void)state;
    const uint64_t seed = 0x901e;
    sc_rng rng = {seed};
    const double r = 1.5;
    sc_nurbs_surface sph;
    make_sphere(&sph, r);
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&sph, &u0, &u1, &v0, &v1);
    for (int k = 0; k < 200; ++k) {
        double th = sc_rng_range(&rng, 0, TWO_PI), polar = sc_rng_range(&rng, 0.01, 0.3);
        double zs = k % 2 ? 1 : -1, rho = r * sc_rng_range(&rng, 0.9, 1.1);
        double dir[3] = {sin(polar) * cos(th), sin(polar) * sin(th), zs * cos(polar)};
        double p[3] = {rho * dir[0], rho * dir[1], rho * dir[2]},
               foot[3] = {r * dir[0], r * dir[1], r * dir[2]};
        double guess[2] = {u0, zs > 0 ? v1 : v0}, uv[2], d, q[3];
        assert_int_equal(sc_surface_invert(&sph, p, guess, uv, &d), SC_OK);
        sc_nurbs_surface_eval(&sph, uv[0], uv[1], q);
        if (!(dist3(q, foot) <= 1e-8))
            fail_msg("seed %#llx point %d (longitude %.3f, %.3f from the pole): foot off by %.3g",
                     (unsigned long long)seed, k, th, polar, dist3(q, foot));
    }
    sc_nurbs_surface_free(&sph);
}

/* A model-space curve given analytically in cylindrical/spherical coordinates. */
typedef struct polar_curve {
    double th0, th1; /* angle range */
    double z0, z1;   /* height (cylinder) or latitude (sphere) range */
    double r;        /* radius */
    int on_sphere;
} polar_curve;

static void polar_fn(void *ctx, double t, double *out)
{
    const polar_curve *pc = ctx;
    double th = pc->th0 + (pc->th1 - pc->th0) * t, z = pc->z0 + (pc->z1 - pc->z0) * t;
    if (pc->on_sphere)
        out[0] = pc->r * cos(z) * cos(th), out[1] = pc->r * cos(z) * sin(th), out[2] = pc->r * sin(z);
    else
        out[0] = pc->r * cos(th), out[1] = pc->r * sin(th), out[2] = z;
}

/* c3 as a B-spline within 1e-10 of the analytic curve (so it lies on the surface to 1e-10,
 * far below the pcurve tolerance). */
static void make_polar_curve(const polar_curve *pc, sc_nurbs_curve *c3)
{
    double e;
    assert_int_equal(sc_fit_curve(polar_fn, (void *)pc, 3, 0, 1, 3, 1e-10, 4000, c3, &e, NULL), SC_OK);
}

/* 3D deviation of a pcurve from c3 on 5000 random parameters (u wrapped by the period on a
 * closed surface); fails above tol. */
static double pcurve_deviation(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, const sc_nurbs_curve *pc,
                               double tol, uint64_t seed, int closed_u)
{
    double u0, u1, v0, v1, t0, t1;
    sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    sc_nurbs_curve_domain(c3, &t0, &t1);
    sc_rng rng = {seed};
    double e = 0;
    for (int k = 0; k < 5000; ++k) {
        double t = sc_rng_range(&rng, t0, t1), p[3], uv[2], q[3];
        sc_nurbs_curve_eval(c3, t, p);
        sc_nurbs_curve_eval(pc, t, uv);
        if (closed_u) {
            double per = u1 - u0, w = fmod(uv[0] - u0, per);
            uv[0] = u0 + (w < 0 ? w + per : w);
        }
        sc_nurbs_surface_eval(s, uv[0], uv[1], q);
        e = fmax(e, dist3(p, q));
    }
    if (!(e <= tol))
        fail_msg("seed %#llx: pcurve 3D deviation %.3g > %.3g", (unsigned long long)seed, e, tol);
    return e;
}

/* Independent check of a pcurve: 3D deviation on random parameters (u wrapped by the period on
 * the closed surfaces),
 * continuity (no jump between 4000 consecutive samples beyond what the curve's speed allows),
 * and the unwrapped u range. */
static void check_pcurve(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, const sc_nurbs_curve *pc,
                         double tol, uint64_t seed, int closed_u, double *u_min, double *u_max)
{
    double u0, u1, v0, v1, t0, t1;
    sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    sc_nurbs_curve_domain(c3, &t0, &t1);
    double t0p, t1p;
    sc_nurbs_curve_domain(pc, &t0p, &t1p);
    sc_assert_near(t0p, t0, 0);
    sc_assert_near(t1p, t1, 0);
    double e = pcurve_deviation(s, c3, pc, tol, seed, closed_u);
    double prev[2];
    *u_min = INFINITY, *u_max = -INFINITY;
    for (int k = 0; k <= 4000; ++k) {
        double uv[2];
        sc_nurbs_curve_eval(pc, t0 + (t1 - t0) * k / 4000, uv);
        if (k > 0 && (fabs(uv[0] - prev[0]) > 0.01 * (u1 - u0) || fabs(uv[1] - prev[1]) > 0.01 * (v1 - v0)))
            fail_msg("pcurve jumps from (%g,%g) to (%g,%g) at sample %d", prev[0], prev[1], uv[0], uv[1], k);
        prev[0] = uv[0], prev[1] = uv[1];
        *u_min = fmin(*u_min, uv[0]), *u_max = fmax(*u_max, uv[0]);
    }
    print_message("pcurve: %d control points, 3D deviation %.3g\n", pc->n_ctrl, e);
}

/* The circle z = 1.5 on the cylinder, with the cylinder's own parametrisation: the pcurve is
 * v = 0.5 and u = t (the same rational parametrisation), running exactly seam to seam. */
static void test_pcurve_circle_on_cylinder(void **state)
{
    (void)state;
    sc_nurbs_surface cyl;
    sc_nurbs_curve c3, pc;
    make_cylinder(&cyl, 2, 3);
    make_circle(&c3, 2, 1.5, 1);
    double e;
    sc_error err = {0};
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 1e-6, &pc, &e, &err), SC_OK);
    assert_true(e <= 1e-6);
    double umin, umax;
    check_pcurve(&cyl, &c3, &pc, 1e-6, 0xc71, 1, &umin, &umax);
    sc_assert_near(umin, 0, 1e-6);
    sc_assert_near(umax, 4, 1e-6);
    for (int k = 0; k <= 100; ++k) {
        double uv[2];
        sc_nurbs_curve_eval(&pc, 4.0 * k / 100, uv);
        sc_assert_near(uv[0], 4.0 * k / 100, 1e-6);
        sc_assert_near(uv[1], 0.5, 1e-7);
    }
    sc_nurbs_curve_free(&pc);
    sc_nurbs_curve_free(&c3);
    sc_nurbs_surface_free(&cyl);
}

/* Curves crossing the seam: a helix arc on the cylinder from angle -1 to 1.5 rad, and a full
 * latitude circle on the sphere starting at angle 2. The pcurve must be continuous (unwrapped),
 * so its u range leaves the domain, and still within tol in 3D. */
static void test_pcurve_across_seam(void **state)
{
    (void)state;
    sc_nurbs_surface cyl, sph;
    sc_nurbs_curve c3, pc;
    make_cylinder(&cyl, 2, 3);
    make_sphere(&sph, 1.5);
    double e, umin, umax;
    sc_error err = {0};

    const polar_curve helix = {.th0 = -1, .th1 = 1.5, .z0 = 0.5, .z1 = 2.5, .r = 2};
    make_polar_curve(&helix, &c3);
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 1e-6, &pc, &e, &err), SC_OK);
    check_pcurve(&cyl, &c3, &pc, 1e-6, 0x5ea1, 1, &umin, &umax);
    assert_true(umin < -1e-3 && umax > 1e-3); /* crosses u = 0 instead of jumping to 4 */
    assert_true(umax - umin < 4);
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3);

    const polar_curve lat = {.th0 = 2, .th1 = 2 + TWO_PI, .z0 = 0.6, .z1 = 0.6, .r = 1.5, .on_sphere = 1};
    make_polar_curve(&lat, &c3);
    assert_int_equal(sc_pcurve_fit(&sph, &c3, 1e-6, &pc, &e, &err), SC_OK);
    check_pcurve(&sph, &c3, &pc, 1e-6, 0x5ea2, 1, &umin, &umax);
    sc_assert_near(umax - umin, 4, 1e-6); /* exactly one period, continuously */
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3);

    /* A line running along the seam itself (a common trim edge of closed faces): every sample
     * has two valid u, the pcurve must stay on one side (u = 0 or u = 4), not alternate. */
    const polar_curve seam = {.th0 = 0, .th1 = 0, .z0 = 0.2, .z1 = 2.8, .r = 2};
    make_polar_curve(&seam, &c3);
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 1e-6, &pc, &e, &err), SC_OK);
    check_pcurve(&cyl, &c3, &pc, 1e-6, 0x5ea4, 1, &umin, &umax);
    assert_true(umax - umin < 1e-6);
    assert_true(fabs(umin) < 1e-6 || fabs(umin - 4) < 1e-6);
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3);

    /* A meridian from the equator up to the north pole: at the pole u is free and must follow
     * the neighbours (constant), not whatever the inversion returned. */
    const polar_curve mer = {.th0 = 1, .th1 = 1, .z0 = 0, .z1 = TWO_PI / 4, .r = 1.5, .on_sphere = 1};
    make_polar_curve(&mer, &c3);
    assert_int_equal(sc_pcurve_fit(&sph, &c3, 1e-6, &pc, &e, &err), SC_OK);
    check_pcurve(&sph, &c3, &pc, 1e-6, 0x5ea3, 1, &umin, &umax);
    assert_true(umax - umin < 1e-6);
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3);
    sc_nurbs_surface_free(&cyl), sc_nurbs_surface_free(&sph);
}

/* Exported model-space curves often lie a fraction of the tolerance off their surface: every
 * inversion then ends at a foot point with d > 0, where Newton's distance is flat. A helix 0.4 tol
 * outside the cylinder must still be fitted within tol (the deviation then includes the offset). */
static void test_pcurve_off_surface(void **state)
{
    (void)state;
    sc_nurbs_surface cyl;
    sc_nurbs_curve c3, pc;
    make_cylinder(&cyl, 2, 3);
    const double tol = 1e-6;
    const polar_curve helix = {.th0 = 0.3, .th1 = 5.5, .z0 = 0.5, .z1 = 2.5, .r = 2 + 0.4 * tol};
    make_polar_curve(&helix, &c3);
    double e, umin, umax;
    sc_error err = {0};
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, tol, &pc, &e, &err), SC_OK);
    assert_true(e >= 0.3 * tol && e <= tol); /* the offset is seen, the tolerance met */
    check_pcurve(&cyl, &c3, &pc, tol, 0x0ff5, 1, &umin, &umax);
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3), sc_nurbs_surface_free(&cyl);
}

/* A great circle of the sphere passing delta (radians) from the north pole: p(theta) =
 * r (cos theta e1 + sin theta e2), e1 = (0,1,0), e2 = (sin delta, 0, cos delta). */
static void near_pole_fn(void *ctx, double t, double *out)
{
    const double *rd = ctx, r = rd[0], delta = rd[1], th = 0.3 + 2.5 * t;
    out[0] = r * sin(th) * sin(delta), out[1] = r * cos(th), out[2] = r * sin(th) * cos(delta);
}

/* Passing near a pole, the inverted u turns by half a turn within a parameter interval of about
 * delta (here across the seam u = 0 as well), while the surface point hardly moves with u. A fit
 * held to a uniform 2D tolerance (the 3D one over the largest parametric speed) cannot follow
 * that turn with few control points (here 620 for a c3 of 259; on bug33398.step such fits ran
 * to their limit of 1024); measured in model space it needs 377. The count bound is what fails
 * if the deviation were measured in (u,v) again. */
static void test_pcurve_near_pole(void **state)
{
    (void)state;
    sc_nurbs_surface sph;
    sc_nurbs_curve c3, pc;
    make_sphere(&sph, 1.5);
    const double rd[2] = {1.5, 1e-4}, tol = 1e-6;
    double e;
    assert_int_equal(sc_fit_curve(near_pole_fn, (void *)rd, 3, 0, 1, 3, 1e-10, 4000, &c3, &e, NULL), SC_OK);
    sc_error err = {0};
    assert_int_equal(sc_pcurve_fit(&sph, &c3, tol, &pc, &e, &err), SC_OK);
    assert_true(e <= tol);
    e = pcurve_deviation(&sph, &c3, &pc, tol, 0x901e, 1);
    print_message("near the pole: %d control points (c3 %d), 3D deviation %.3g\n", pc.n_ctrl, c3.n_ctrl, e);
    assert_true(pc.n_ctrl <= 2 * c3.n_ctrl);
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3), sc_nurbs_surface_free(&sph);
}

static void test_pcurve_bad_input(void **state)
{
    (void)state;
    sc_nurbs_surface cyl;
    sc_nurbs_curve c3, pc;
    make_cylinder(&cyl, 2, 3);
    make_circle(&c3, 3, 1.5, 1); /* radius 3 around a radius-2 cylinder: 1 away */
    double e = 0;
    sc_error err = {0};
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 1e-6, &pc, &e, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "from the surface"));
    sc_assert_near(e, 1.0, 1e-9);
    assert_null(pc.ctrl);
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 0, &pc, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, NAN, &pc, &e, NULL), SC_ERR_INVALID);
    c3.ctrl[4] = NAN;
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 1e-6, &pc, &e, NULL), SC_ERR_INVALID);
    c3.dim = 2;
    assert_int_equal(sc_pcurve_fit(&cyl, &c3, 1e-6, &pc, &e, NULL), SC_ERR_INVALID);
    c3.dim = 3;
    sc_nurbs_curve_free(&c3);
    sc_nurbs_surface_free(&cyl);
}

/* Plane z = 1 + 0.3x - 0.2y as a polynomial patch of degree 2 x 3 with uneven knots and
 * control spacing (so its parametrisation is not linear); domain [0,1] x [-1,2]. */
static void make_plane(sc_nurbs_surface *pl)
{
    assert_int_equal(sc_nurbs_surface_init(pl, 2, 3, 4, 5), SC_OK);
    const double ku[] = {0, 0, 0, 0.3, 1, 1, 1}, kv[] = {-1, -1, -1, -1, 0.5, 2, 2, 2, 2};
    memcpy(pl->knots_u, ku, sizeof ku), memcpy(pl->knots_v, kv, sizeof kv);
    sc_rng rng = {0x91a4e};
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 4; ++i) {
            double *P = pl->ctrl + 3 * (j * 4 + i);
            P[0] = i + sc_rng_range(&rng, -0.3, 0.3), P[1] = j + sc_rng_range(&rng, -0.3, 0.3);
            P[2] = 1 + 0.3 * P[0] - 0.2 * P[1];
        }
}

/* A polyline on planes. On an affinely parametrised one (a parallelogram) the pcurve is exactly
 * the polyline in (u,v): with c3's knots kept as triple knots the cubic reproduces it at rounding
 * level with 4 + 3 * 5 control points, where refining around 5 kinks would cost hundreds. On the
 * unevenly parametrised plane it also crosses the surface's C1 knot lines; within tol there. */
static void test_pcurve_polyline(void **state)
{
    (void)state;
    sc_nurbs_surface pl;
    sc_nurbs_curve c3, pc;
    make_plane(&pl);
    const double xy[] = {0.5, 0.5, 2.5, 0.7, 2.0, 3.5, 1.0, 2.0, 0.6, 3.6, 2.4, 3.0, 1.5, 1.0};
    assert_int_equal(sc_nurbs_curve_init(&c3, 1, 7, 3), SC_OK);
    c3.knots[0] = 0, c3.knots[8] = 6;
    for (int i = 0; i < 7; ++i) {
        c3.knots[i + 1] = i;
        c3.ctrl[3 * i] = xy[2 * i], c3.ctrl[3 * i + 1] = xy[2 * i + 1];
        c3.ctrl[3 * i + 2] = 1 + 0.3 * xy[2 * i] - 0.2 * xy[2 * i + 1];
    }
    c3.knots[7] = 6;
    double e, umin, umax;
    sc_error err = {0};
    assert_int_equal(sc_pcurve_fit(&pl, &c3, 1e-6, &pc, &e, &err), SC_OK);
    check_pcurve(&pl, &c3, &pc, 1e-6, 0x9011, 0, &umin, &umax);
    sc_nurbs_curve_free(&pc);
    sc_nurbs_surface_free(&pl);

    assert_int_equal(sc_nurbs_surface_init(&pl, 1, 1, 2, 2), SC_OK);
    pl.knots_u[2] = pl.knots_u[3] = pl.knots_v[2] = pl.knots_v[3] = 1;
    const double corners[] = {-1, -1, 4, -0.5, -0.5, 4, 4.5, 4.5};
    for (int i = 0; i < 4; ++i) {
        pl.ctrl[3 * i] = corners[2 * i], pl.ctrl[3 * i + 1] = corners[2 * i + 1];
        pl.ctrl[3 * i + 2] = 1 + 0.3 * corners[2 * i] - 0.2 * corners[2 * i + 1];
    }
    assert_int_equal(sc_pcurve_fit(&pl, &c3, 1e-6, &pc, &e, &err), SC_OK);
    check_pcurve(&pl, &c3, &pc, 1e-12, 0x9012, 0, &umin, &umax);
    assert_int_equal(pc.n_ctrl, 19);
    sc_nurbs_curve_free(&pc), sc_nurbs_curve_free(&c3);
    sc_nurbs_surface_free(&pl);
}

/* Max distance, over random (u,v) of the base domain, between the fitted offset and the
 * closed-form offset point ref(u,v). */
typedef void (*offset_ref_fn)(const sc_nurbs_surface *base, double d, double u, double v, double out[3]);

static double offset_deviation(const sc_nurbs_surface *base, const sc_nurbs_surface *off, double d,
                               offset_ref_fn ref, uint64_t seed)
{
    double u0, u1, v0, v1, a0, a1, b0, b1;
    sc_nurbs_surface_domain(base, &u0, &u1, &v0, &v1);
    sc_nurbs_surface_domain(off, &a0, &a1, &b0, &b1);
    sc_assert_near(a0, u0, 0);
    sc_assert_near(a1, u1, 0);
    sc_assert_near(b0, v0, 0);
    sc_assert_near(b1, v1, 0);
    sc_rng rng = {seed};
    double e = 0;
    for (int k = 0; k < 20000; ++k) {
        double u = sc_rng_range(&rng, u0, u1), v = sc_rng_range(&rng, v0, v1), want[3], got[3];
        if (k < 4) /* the corners, where poles and seams sit */
            u = (k & 1) ? u1 : u0, v = (k & 2) ? v1 : v0;
        ref(base, d, u, v, want);
        sc_nurbs_surface_eval(off, u, v, got);
        e = fmax(e, dist3(want, got));
    }
    return e;
}

/* Plane z = 1 + 0.3x - 0.2y, unit normal (-0.3, 0.2, 1)/|.| (the sense of dS/du x dS/dv
 * for x growing with u and y with v). */
static void plane_ref(const sc_nurbs_surface *base, double d, double u, double v, double out[3])
{
    const double n[3] = {-0.3, 0.2, 1}, len = sqrt(0.09 + 0.04 + 1);
    sc_nurbs_surface_eval(base, u, v, out);
    for (int k = 0; k < 3; ++k)
        out[k] += d * n[k] / len;
}

/* Cylinder / sphere about the origin: the offset point is the base point scaled radially
 * (in xy for the cylinder, in 3D for the sphere) from radius r to r + d. */
static double ref_radius;
static void cylinder_ref(const sc_nurbs_surface *base, double d, double u, double v, double out[3])
{
    sc_nurbs_surface_eval(base, u, v, out);
    out[0] *= (ref_radius + d) / ref_radius, out[1] *= (ref_radius + d) / ref_radius;
}
static void sphere_ref(const sc_nurbs_surface *base, double d, double u, double v, double out[3])
{
    sc_nurbs_surface_eval(base, u, v, out);
    for (int k = 0; k < 3; ++k)
        out[k] *= (ref_radius + d) / ref_radius;
}

/* A polynomial plane patch (degree 2 x 3, uneven knots and control spacing) has a polynomial
 * offset of the same degrees, which the bicubic fit on the base's breakpoints reproduces to
 * rounding; a wrong normal or a lost breakpoint would show at once. */
static void test_offset_plane(void **state)
{
    (void)state;
    sc_nurbs_surface pl, off;
    make_plane(&pl);
    double e;
    sc_error err = {0};
    assert_int_equal(sc_offset_surface_fit(&pl, 0.7, 1e-6, &off, &e, &err), SC_OK);
    double dev = offset_deviation(&pl, &off, 0.7, plane_ref, 0x91a4f);
    print_message("plane offset: %d x %d control points, fitter %.3g, independent %.3g\n", off.n_u, off.n_v,
                  e, dev);
    if (!(dev <= 1e-12 && e <= 1e-12))
        fail_msg("seed 0x91a4f: plane offset deviation %.3g (fitter %.3g) is not exact", dev, e);
    sc_nurbs_surface_free(&off);
    sc_nurbs_surface_free(&pl);
}

/* Offsets of the rational cylinder (radius 2 -> 2.5 outwards, 1.5 inwards) meet 1e-6 and of the
 * sphere (radius 1.5 -> 1.8, through both poles, where dS/du = 0) 1e-4 (a coarser tolerance
 * only to keep the sanitizer build fast) against the closed form, with the base's parametrisation kept. */
static void test_offset_cylinder_sphere(void **state)
{
    (void)state;
    sc_nurbs_surface base, off;
    double e, dev;
    sc_error err = {0};
    make_cylinder(&base, 2, 3);
    ref_radius = 2;
    for (int k = 0; k < 2; ++k) {
        double d = k ? -0.5 : 0.5;
        assert_int_equal(sc_offset_surface_fit(&base, d, 1e-6, &off, &e, &err), SC_OK);
        dev = offset_deviation(&base, &off, d, cylinder_ref, 0xcc1 + k);
        print_message("cylinder offset %g: %d x %d control points, fitter %.3g, independent %.3g\n", d,
                      off.n_u, off.n_v, e, dev);
        if (!(dev <= 1e-6 && e <= 1e-6))
            fail_msg("seed %#x: cylinder offset deviation %.3g (fitter %.3g)", 0xcc1 + k, dev, e);
        sc_nurbs_surface_free(&off);
    }
    sc_nurbs_surface_free(&base);
    make_sphere(&base, 1.5);
    ref_radius = 1.5;
    assert_int_equal(sc_offset_surface_fit(&base, 0.3, 1e-4, &off, &e, &err), SC_OK);
    dev = offset_deviation(&base, &off, 0.3, sphere_ref, 0x5b4);
    print_message("sphere offset: %d x %d control points, fitter %.3g, independent %.3g\n", off.n_u, off.n_v,
                  e, dev);
    if (!(dev <= 1e-4 && e <= 1e-4))
        fail_msg("seed 0x5b4: sphere offset deviation %.3g (fitter %.3g)", dev, e);
    double pole[3];
    sc_nurbs_surface_eval(&off, 1.3, 2, pole);
    sc_assert_near(pole[2], 1.8, 1e-4);
    sc_assert_near(hypot(pole[0], pole[1]), 0, 1e-4);
    sc_nurbs_surface_free(&off);
    sc_nurbs_surface_free(&base);
}

static void test_offset_bad_input(void **state)
{
    (void)state;
    sc_nurbs_surface base, off;
    double e;
    sc_error err = {0};
    make_cylinder(&base, 2, 3);
    assert_int_equal(sc_offset_surface_fit(&base, NAN, 1e-6, &off, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_offset_surface_fit(&base, 1, 0, &off, &e, NULL), SC_ERR_INVALID);
    assert_int_equal(sc_offset_surface_fit(&base, 1, INFINITY, &off, &e, NULL), SC_ERR_INVALID);
    /* An impossible tolerance (below rounding, on the plane whose offset is otherwise exact)
     * ends with an error once refining stops helping, and leaves no result. */
    {
        sc_nurbs_surface pl;
        assert_int_equal(sc_nurbs_surface_init(&pl, 1, 1, 2, 2), SC_OK);
        pl.knots_u[2] = pl.knots_u[3] = pl.knots_v[2] = pl.knots_v[3] = 1;
        const double P[12] = {0, 0, 0, 1, 0, 0.3, 0, 1, 0.2, 1, 1, 0.5};
        memcpy(pl.ctrl, P, sizeof P);
        assert_int_equal(sc_offset_surface_fit(&pl, 1, 1e-300, &off, &e, &err), SC_ERR_INVALID);
        assert_true(isfinite(e) && e > 1e-300 && e < 1e-12);
        assert_null(off.ctrl);
        sc_nurbs_surface_free(&pl);
    }
    /* A surface collapsed to one point has no normal anywhere. */
    for (int i = 0; i < 18; ++i)
        base.ctrl[3 * i] = base.ctrl[3 * i + 1] = base.ctrl[3 * i + 2] = 1;
    assert_int_equal(sc_offset_surface_fit(&base, 1, 1e-6, &off, &e, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "normal"));
    base.ctrl[5] = NAN;
    assert_int_equal(sc_offset_surface_fit(&base, 1, 1e-6, &off, &e, NULL), SC_ERR_INVALID);
    sc_nurbs_surface_free(&base);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_cos_sin),
        cmocka_unit_test(test_fit_rational_circle),
        cmocka_unit_test(test_fit_breaks),
        cmocka_unit_test(test_fit_impossible),
        cmocka_unit_test(test_fit_gives_up_early),
        cmocka_unit_test(test_fit_fuzzed_iges_gives_up),
        cmocka_unit_test(test_fit_bad_input),
        cmocka_unit_test(test_topology),
        cmocka_unit_test(test_invert_closed_form),
        cmocka_unit_test(test_invert_from_pole),
        cmocka_unit_test(test_pcurve_circle_on_cylinder),
        cmocka_unit_test(test_pcurve_across_seam),
        cmocka_unit_test(test_pcurve_polyline),
        cmocka_unit_test(test_pcurve_off_surface),
        cmocka_unit_test(test_pcurve_near_pole),
        cmocka_unit_test(test_pcurve_bad_input),
        cmocka_unit_test(test_offset_plane),
        cmocka_unit_test(test_offset_cylinder_sphere),
        cmocka_unit_test(test_offset_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
