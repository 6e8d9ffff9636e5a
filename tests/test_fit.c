/* Fitting tools (model/fit.h): curve fitting, point inversion, pcurves, offset surfaces.
 * Every deviation is re-measured here independently of the fitter's own check: on random
 * parameters (fixed seeds, printed on failure) against the closed form of the target. */
#include "support/test_util.h"

#include "math/nurbs.h"
#include "model/fit.h"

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
        double t = sc_rng_range(&rng, t0, t1), want[SC_MAX_DIM], got[SC_MAX_DIM], s = 0;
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_cos_sin),
        cmocka_unit_test(test_fit_rational_circle),
        cmocka_unit_test(test_fit_impossible),
        cmocka_unit_test(test_fit_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
