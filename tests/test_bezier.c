/* Rational Bézier evaluation (thesis §2.1.4): Horner in Bernstein basis and its derivative
 * adaptation against de Casteljau (an independent algorithm: repeated interpolation and the
 * quotient rule instead of binomials and Floater's formula), against central finite
 * differences, and — for surfaces and volumes — against the Cox–de Boor NURBS evaluator of a
 * NURBS with Bézier knots [0^(p+1), 1^(p+1)], which shares no code with the Bézier path.
 *
 * Tolerances are relative to the control net size S = max |coordinate| of the Euclidean control
 * points (all in [-1,1] here, so S <= 1 and the bounds below are absolute). Two exact algorithms
 * agree to a few ulps times the degree; 1e-9 S is the contract.
 *
 * Derivatives are checked against Richardson-extrapolated central differences
 * D = (4 D(h) - D(2h)) / 3 with D(h) = (f(t+h) - f(t-h)) / 2h and h = 1e-5. Plain central
 * differences err by h^2/6 |C'''|, and with weights in [0.5, 2] and degree 15, |C'''| reaches
 * 1e4..1e5 S (measured: 1.7e-7 S at h = 1e-6), too much for 1e-9. The extrapolated form errs by
 * h^4/30 |C^(5)| (< 1e-10 S for |C^(5)| < 3e10 S) plus rounding 1.5 delta / h, where delta <=
 * 2e-15 S is the evaluation error of the point (the first test measures it): 3e-10 S. So
 * 1e-9 S holds with margin (measured worst: 1.2e-10), while an error in the formula (binomials of
 * degree p instead of p-1, t^i not advanced, a wrong weight in eq. 2.10) is off by O(S). */
#include "support/test_util.h"

#include "math/bezier.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NC_MAX (SC_MAX_DIM + 1)

/* Random homogeneous net: Euclidean points in [-1,1]^dim, weights in [0.5,2]. */
static void random_net(sc_rng *rng, int npts, int dim, double *pw)
{
    for (int i = 0; i < npts; ++i) {
        const double w = sc_rng_range(rng, 0.5, 2.0);
        for (int c = 0; c < dim; ++c)
            pw[i * (dim + 1) + c] = w * sc_rng_range(rng, -1.0, 1.0);
        pw[i * (dim + 1) + dim] = w;
    }
}

/* Richardson-extrapolated central difference from f(t+h), f(t-h), f(t+2h), f(t-2h). */
static double richardson(double fp1, double fm1, double fp2, double fm2, double h)
{
    const double d1 = (fp1 - fm1) / (2 * h), d2 = (fp2 - fm2) / (4 * h);
    return d1 + (d1 - d2) / 3.0;
}

#define FD_STEP 1e-5
#define TOL     1e-9

/* t = 0 and t = 1 exactly, t within 1e-12..1e-1 of either end (where high degrees would expose
 * cancellation or underflow in t^i (1-t)^(n-i)), then uniform values. */
static double pick_t(sc_rng *rng, int k)
{
    const double near = pow(10.0, -sc_rng_range(rng, 1, 12));
    switch (k) {
    case 0: return 0.0;
    case 1: return 1.0;
    case 2: return near;
    case 3: return 1.0 - near;
    default: return sc_rng_uniform(rng);
    }
}

static void test_horner_matches_decasteljau(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0001;
    sc_rng rng = {seed};
    double worst_pt = 0, worst_dt = 0;
    for (int degree = 1; degree <= SC_MAX_DEGREE; ++degree)
        for (int dim = 2; dim <= 3; ++dim)
            for (int trial = 0; trial < 20; ++trial) {
                double pw[(SC_MAX_DEGREE + 1) * NC_MAX];
                random_net(&rng, degree + 1, dim, pw);
                for (int k = 0; k < 20; ++k) {
                    const double t = pick_t(&rng, k);
                    double h[3], hd[3], hp[3], c[3], cd[3];
                    sc_bezier_horner(pw, degree, dim, t, hp);
                    sc_bezier_horner_deriv(pw, degree, dim, t, h, hd);
                    sc_bezier_decasteljau(pw, degree, dim, t, c, cd);
                    for (int i = 0; i < dim; ++i) {
                        if (!(fabs(h[i] - c[i]) <= TOL && fabs(hp[i] - c[i]) <= TOL &&
                              fabs(hd[i] - cd[i]) <= TOL))
                            fail_msg("seed %#llx degree %d dim %d t %.17g: horner %g/%g deriv %g vs %g %g",
                                     (unsigned long long)seed, degree, dim, t, hp[i], h[i], hd[i], c[i],
                                     cd[i]);
                        worst_pt = fmax(worst_pt, fmax(fabs(h[i] - c[i]), fabs(hp[i] - c[i])));
                        worst_dt = fmax(worst_dt, fabs(hd[i] - cd[i]));
                    }
                }
            }
    print_message("horner vs de Casteljau, degree 1..%d: point %.2e, derivative %.2e\n", SC_MAX_DEGREE,
                  worst_pt, worst_dt);
}

static void test_horner_derivative_finite_differences(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0002;
    sc_rng rng = {seed};
    const double h = FD_STEP;
    double worst = 0;
    for (int degree = 1; degree <= 15; ++degree)
        for (int dim = 2; dim <= 3; ++dim)
            for (int trial = 0; trial < 20; ++trial) {
                double pw[16 * 4];
                random_net(&rng, degree + 1, dim, pw);
                for (int k = 0; k < 20; ++k) {
                    /* The polynomial extends past [0,1], so central differences work at the ends. */
                    const double t = pick_t(&rng, k);
                    double p[3], d[3], f[4][3];
                    sc_bezier_horner_deriv(pw, degree, dim, t, p, d);
                    sc_bezier_horner(pw, degree, dim, t + h, f[0]);
                    sc_bezier_horner(pw, degree, dim, t - h, f[1]);
                    sc_bezier_horner(pw, degree, dim, t + 2 * h, f[2]);
                    sc_bezier_horner(pw, degree, dim, t - 2 * h, f[3]);
                    for (int i = 0; i < dim; ++i) {
                        const double fd = richardson(f[0][i], f[1][i], f[2][i], f[3][i], h);
                        if (!(fabs(fd - d[i]) <= TOL))
                            fail_msg("seed %#llx degree %d t %.17g: dC/dt %.17g vs finite difference %.17g",
                                     (unsigned long long)seed, degree, t, d[i], fd);
                        worst = fmax(worst, fabs(fd - d[i]));
                    }
                }
            }
    print_message("horner derivative vs extrapolated central differences, degree 1..15: %.2e\n", worst);
}

/* A quarter circle as a rational quadratic: closed-form point and tangent. */
static void test_quarter_circle(void **state)
{
    (void)state;
    const double r = sqrt(0.5);
    const double pw[] = {1, 0, 1, r, r, r, 0, 1, 1}; /* (1,0) w=1, (1,1) w=r, (0,1) w=1 */
    for (int k = 0; k <= 100; ++k) {
        const double t = k / 100.0;
        double p[2], d[2];
        sc_bezier_horner_deriv(pw, 2, 2, t, p, d);
        sc_assert_near(hypot(p[0], p[1]), 1.0, 1e-15);
        /* Tangent is perpendicular to the radius and points counter-clockwise. */
        sc_assert_near(p[0] * d[0] + p[1] * d[1], 0.0, 1e-14);
        assert_true(p[0] * d[1] - p[1] * d[0] > 0);
    }
}

/* Tensor-product Bézier as a NURBS with Bézier knots, for the Cox–de Boor reference. */
static void bezier_knots(double *k, int p)
{
    for (int i = 0; i <= p; ++i)
        k[i] = 0.0, k[p + 1 + i] = 1.0;
}

static void homogeneous_to_nurbs(const double *pw, size_t n, int dim, double *ctrl, double *w)
{
    for (size_t i = 0; i < n; ++i) {
        w[i] = pw[i * (size_t)(dim + 1) + (size_t)dim];
        for (int c = 0; c < dim; ++c)
            ctrl[i * (size_t)dim + (size_t)c] = pw[i * (size_t)(dim + 1) + (size_t)c] / w[i];
    }
}

/* Interior parameters so that the evaluator's clamp to the domain does not bias the finite
 * differences (they reach 2h out); the point itself is also checked on the boundary (k < 2). */
static double pick_interior(sc_rng *rng, int k, double h)
{
    return k == 0 ? 0.0 : k == 1 ? 1.0 : sc_rng_range(rng, 3 * h, 1 - 3 * h);
}

/* d f / d x_axis at x by extrapolated central differences of a NURBS evaluator. */
typedef void (*eval_fn)(const void *obj, const double x[3], double *out);
static void fd_partial(eval_fn f, const void *obj, const double x[3], int axis, int dim, double h,
                       double *out)
{
    double v[4][SC_MAX_DIM];
    const double steps[4] = {h, -h, 2 * h, -2 * h};
    for (int s = 0; s < 4; ++s) {
        double y[3] = {x[0], x[1], x[2]};
        y[axis] += steps[s];
        f(obj, y, v[s]);
    }
    for (int c = 0; c < dim; ++c)
        out[c] = richardson(v[0][c], v[1][c], v[2][c], v[3][c], h);
}

static void surface_fn(const void *obj, const double x[3], double *out)
{
    sc_nurbs_surface_eval(obj, x[0], x[1], out);
}
static void volume_fn(const void *obj, const double x[3], double *out)
{
    sc_nurbs_volume_eval(obj, x, out);
}

static void test_surface_eval(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0003;
    sc_rng rng = {seed};
    double worst_pt = 0, worst_d = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int pu = 1 + (int)(sc_rng_next(&rng) % 7), pv = 1 + (int)(sc_rng_next(&rng) % 7);
        sc_nurbs_surface ns;
        assert_int_equal(sc_nurbs_surface_init(&ns, pu, pv, pu + 1, pv + 1), SC_OK);
        double pw[8 * 8 * 4];
        sc_bezier_surface bs = {.degree_u = pu, .degree_v = pv, .pw = pw, .u1 = 1, .v1 = 1};
        random_net(&rng, (pu + 1) * (pv + 1), 3, pw);
        bezier_knots(ns.knots_u, pu), bezier_knots(ns.knots_v, pv);
        homogeneous_to_nurbs(pw, (size_t)(pu + 1) * (size_t)(pv + 1), 3, ns.ctrl, ns.weights);
        for (int k = 0; k < 50; ++k) {
            const double x[3] = {pick_interior(&rng, k, FD_STEP), pick_interior(&rng, k ^ 1, FD_STEP), 0};
            double p[3], du[3], dv[3], ref[3], q[3];
            sc_bezier_surface_eval(&bs, x[0], x[1], p, du, dv);
            sc_bezier_surface_eval(&bs, x[0], x[1], q, NULL, NULL);
            sc_nurbs_surface_eval(&ns, x[0], x[1], ref);
            for (int c = 0; c < 3; ++c) {
                sc_assert_near(p[c], ref[c], TOL);
                sc_assert_near(q[c], ref[c], TOL);
                worst_pt = fmax(worst_pt, fabs(p[c] - ref[c]));
            }
            if (k < 2)
                continue;
            double fu[3], fv[3];
            fd_partial(surface_fn, &ns, x, 0, 3, FD_STEP, fu);
            fd_partial(surface_fn, &ns, x, 1, 3, FD_STEP, fv);
            for (int c = 0; c < 3; ++c) {
                if (!(fabs(fu[c] - du[c]) <= TOL && fabs(fv[c] - dv[c]) <= TOL))
                    fail_msg("seed %#llx trial %d (%d,%d) at (%g,%g): du %.17g vs %.17g, dv %.17g vs %.17g",
                             (unsigned long long)seed, trial, pu, pv, x[0], x[1], du[c], fu[c], dv[c], fv[c]);
                worst_d = fmax(worst_d, fmax(fabs(fu[c] - du[c]), fabs(fv[c] - dv[c])));
            }
        }
        sc_nurbs_surface_free(&ns);
    }
    print_message("surface vs Cox-de Boor: point %.2e, partials vs finite differences %.2e\n", worst_pt,
                  worst_d);
}

static void test_volume_eval(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0004;
    sc_rng rng = {seed};
    double worst_pt = 0, worst_d = 0;
    for (int trial = 0; trial < 40; ++trial) {
        int deg[3], n[3];
        for (int d = 0; d < 3; ++d)
            deg[d] = 1 + (int)(sc_rng_next(&rng) % 5), n[d] = deg[d] + 1;
        const int dim = 1 + (int)(sc_rng_next(&rng) % SC_MAX_DIM);
        sc_nurbs_volume nv;
        assert_int_equal(sc_nurbs_volume_init(&nv, deg, n, dim), SC_OK);
        const size_t npts = (size_t)n[0] * (size_t)n[1] * (size_t)n[2];
        double pw[6 * 6 * 6 * (SC_MAX_DIM + 1)];
        random_net(&rng, (int)npts, dim, pw);
        sc_bezier_volume bv = {.degree = {deg[0], deg[1], deg[2]}, .dim = dim, .pw = pw, .hi = {1, 1, 1}};
        for (int d = 0; d < 3; ++d)
            bezier_knots(nv.knots[d], deg[d]);
        homogeneous_to_nurbs(pw, npts, dim, nv.ctrl, nv.weights);
        for (int k = 0; k < 30; ++k) {
            double x[3];
            for (int d = 0; d < 3; ++d)
                x[d] = pick_interior(&rng, k < 2 ? (k + d) % 2 : k, FD_STEP);
            double p[SC_MAX_DIM], jac[3 * SC_MAX_DIM], ref[SC_MAX_DIM], q[SC_MAX_DIM];
            sc_bezier_volume_eval(&bv, x, p, jac);
            sc_bezier_volume_eval(&bv, x, q, NULL);
            sc_nurbs_volume_eval(&nv, x, ref);
            for (int c = 0; c < dim; ++c) {
                sc_assert_near(p[c], ref[c], TOL);
                sc_assert_near(q[c], ref[c], TOL);
                worst_pt = fmax(worst_pt, fabs(p[c] - ref[c]));
            }
            if (k < 2)
                continue;
            for (int d = 0; d < 3; ++d) {
                double fd[SC_MAX_DIM];
                fd_partial(volume_fn, &nv, x, d, dim, FD_STEP, fd);
                for (int c = 0; c < dim; ++c) {
                    if (!(fabs(fd[c] - jac[c * 3 + d]) <= TOL))
                        fail_msg("seed %#llx trial %d axis %d comp %d: jacobian %.17g vs fd %.17g",
                                 (unsigned long long)seed, trial, d, c, jac[c * 3 + d], fd[c]);
                    worst_d = fmax(worst_d, fabs(fd[c] - jac[c * 3 + d]));
                }
            }
        }
        sc_nurbs_volume_free(&nv);
    }
    print_message("volume vs Cox-de Boor: point %.2e, jacobian vs finite differences %.2e\n", worst_pt,
                  worst_d);
}

/* Splitting reproduces both halves: left(s) = C(s t), right(s) = C(t + s (1-t)). */
static void test_split(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0005;
    sc_rng rng = {seed};
    for (int trial = 0; trial < 200; ++trial) {
        const int degree = 1 + (int)(sc_rng_next(&rng) % 12), dim = 2 + (int)(sc_rng_next(&rng) % 2);
        double pw[13 * 4];
        random_net(&rng, degree + 1, dim, pw);
        sc_bezier_curve c = {.degree = degree, .dim = dim, .pw = pw, .t0 = 2.0, .t1 = 5.0}, l, r;
        const double t = sc_rng_range(&rng, 0.01, 0.99);
        assert_int_equal(sc_bezier_curve_split(&c, t, &l, &r), SC_OK);
        sc_assert_near(l.t1, 2.0 + 3.0 * t, 1e-14);
        sc_assert_near(r.t0, l.t1, 0.0);
        for (int k = 0; k < 20; ++k) {
            const double s = pick_t(&rng, k);
            double a[3], b[3];
            sc_bezier_horner(l.pw, degree, dim, s, a);
            sc_bezier_horner(pw, degree, dim, s * t, b);
            for (int i = 0; i < dim; ++i)
                sc_assert_near(a[i], b[i], 1e-12);
            sc_bezier_horner(r.pw, degree, dim, s, a);
            sc_bezier_horner(pw, degree, dim, t + s * (1 - t), b);
            for (int i = 0; i < dim; ++i)
                sc_assert_near(a[i], b[i], 1e-12);
        }
        sc_bezier_curve_free(&l), sc_bezier_curve_free(&r);
        assert_null(l.pw);
    }
    sc_bezier_curve c = {.degree = 2, .dim = 2, .pw = (double[9]){0}}, l, r;
    assert_int_equal(sc_bezier_curve_split(&c, 0.0, &l, &r), SC_ERR_INVALID);
    assert_int_equal(sc_bezier_curve_split(&c, NAN, &l, &r), SC_ERR_INVALID);
    c.degree = 40;
    assert_int_equal(sc_bezier_curve_split(&c, 0.5, &l, &r), SC_ERR_INVALID);
}

/* Out-of-range degree or dim yields NaN instead of reading past the stack buffers. */
static void test_bad_args(void **state)
{
    (void)state;
    double pw[8] = {0, 0, 1, 1, 1, 1, 0, 0}, out[2], dt[2];
    sc_bezier_horner(pw, 0, 2, 0.5, out);
    assert_true(isnan(out[0]));
    sc_bezier_horner_deriv(pw, SC_MAX_DEGREE + 1, 2, 0.5, out, dt);
    assert_true(isnan(out[0]) && isnan(dt[1]));
    sc_bezier_decasteljau(pw, -3, 2, 0.5, out, NULL);
    assert_true(isnan(out[1]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_horner_matches_decasteljau),
        cmocka_unit_test(test_horner_derivative_finite_differences),
        cmocka_unit_test(test_quarter_circle),
        cmocka_unit_test(test_surface_eval),
        cmocka_unit_test(test_volume_eval),
        cmocka_unit_test(test_split),
        cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
