/* NURBS derivatives (P&T A2.3 / A4.2 / A4.4) against central finite differences of
 * sc_nurbs_*_eval on random rational curves and surfaces. The finite differences use points of
 * one knot span only (derivatives jump across knots). With step h the central first difference
 * is off by O(h^2 |C'''|) + O(eps |C| / h) and the second by O(h^2 |C''''|) + O(eps |C| / h^2);
 * with h = 1e-4 on unit-size data and derivatives of order 1e2 that is < 1e-5 — a wrong
 * quotient-rule term (e.g. a dropped w' C' product) is off by O(1). */
#include "support/test_util.h"

#include "math/nurbs.h"
#include "math/nurbs_deriv.h"

#include <stdio.h>
#include <string.h>

static const double H = 1e-4;

/* Random clamped knot vector on [0,1] with distinct inner knots at least 0.02 apart. */
static void random_knots(sc_rng *rng, int degree, int n_ctrl, double *k)
{
    int m = n_ctrl + degree + 1, inner = n_ctrl - degree - 1;
    for (int i = 0; i <= degree; ++i)
        k[i] = 0, k[m - 1 - i] = 1;
    for (int i = 1; i <= inner; ++i)
        k[degree + i] = (i + 0.6 * (sc_rng_uniform(rng) - 0.5)) / (inner + 1);
}

/* A parameter whose +-2H neighbourhood lies inside one span. */
static double interior_param(sc_rng *rng, const double *knots, int degree, int n_ctrl)
{
    for (;;) {
        double t = sc_rng_range(rng, 0.01, 0.99);
        if (sc_nurbs_find_span(degree, n_ctrl, knots, t - 2 * H) ==
            sc_nurbs_find_span(degree, n_ctrl, knots, t + 2 * H))
            return t;
    }
}

static void test_curve_derivs(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0001;
    sc_rng rng = {seed};
    for (int trial = 0; trial < 200; ++trial) {
        int degree = 1 + (int)(sc_rng_uniform(&rng) * 5), n = degree + 1 + (int)(sc_rng_uniform(&rng) * 6);
        int dim = 2 + trial % 2;
        sc_nurbs_curve c;
        assert_int_equal(sc_nurbs_curve_init(&c, degree, n, dim), SC_OK);
        random_knots(&rng, degree, n, c.knots);
        for (int i = 0; i < n; ++i) {
            c.weights[i] = sc_rng_range(&rng, 0.5, 2.0);
            for (int d = 0; d < dim; ++d)
                c.ctrl[i * dim + d] = sc_rng_range(&rng, -1, 1);
        }
        double t = interior_param(&rng, c.knots, degree, n);
        double der[3 * SC_MAX_DIM], p0[SC_MAX_DIM], pp[SC_MAX_DIM], pm[SC_MAX_DIM];
        sc_nurbs_curve_derivs(&c, t, 2, der);
        sc_nurbs_curve_eval(&c, t, p0);
        sc_nurbs_curve_eval(&c, t + H, pp);
        sc_nurbs_curve_eval(&c, t - H, pm);
        for (int d = 0; d < dim; ++d) {
            double fd1 = (pp[d] - pm[d]) / (2 * H), fd2 = (pp[d] - 2 * p0[d] + pm[d]) / (H * H);
            if (fabs(der[d] - p0[d]) > 1e-13 || fabs(der[dim + d] - fd1) > 1e-5 * (1 + fabs(fd1)) ||
                fabs(der[2 * dim + d] - fd2) > 1e-4 * (1 + fabs(fd2)))
                fail_msg("seed %#llx trial %d degree %d t %.17g coord %d: C %g/%g C' %g/%g C'' %g/%g",
                         (unsigned long long)seed, trial, degree, t, d, der[d], p0[d], der[dim + d], fd1,
                         der[2 * dim + d], fd2);
        }
        sc_nurbs_curve_free(&c);
    }
}

static void test_surface_derivs(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed0002;
    sc_rng rng = {seed};
    for (int trial = 0; trial < 200; ++trial) {
        int pu = 1 + (int)(sc_rng_uniform(&rng) * 4), pv = 1 + (int)(sc_rng_uniform(&rng) * 4);
        int nu = pu + 1 + (int)(sc_rng_uniform(&rng) * 4), nv = pv + 1 + (int)(sc_rng_uniform(&rng) * 4);
        sc_nurbs_surface s;
        assert_int_equal(sc_nurbs_surface_init(&s, pu, pv, nu, nv), SC_OK);
        random_knots(&rng, pu, nu, s.knots_u);
        random_knots(&rng, pv, nv, s.knots_v);
        for (int i = 0; i < nu * nv; ++i) {
            s.weights[i] = sc_rng_range(&rng, 0.5, 2.0);
            for (int d = 0; d < 3; ++d)
                s.ctrl[i * 3 + d] = sc_rng_range(&rng, -1, 1);
        }
        double u = interior_param(&rng, s.knots_u, pu, nu), v = interior_param(&rng, s.knots_v, pv, nv);
        double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3];
        sc_nurbs_surface_derivs(&s, u, v, 2, D);
        double c[3], up[3], um[3], vp[3], vm[3], pp[3], pm[3], mp[3], mm[3];
        sc_nurbs_surface_eval(&s, u, v, c);
        sc_nurbs_surface_eval(&s, u + H, v, up), sc_nurbs_surface_eval(&s, u - H, v, um);
        sc_nurbs_surface_eval(&s, u, v + H, vp), sc_nurbs_surface_eval(&s, u, v - H, vm);
        sc_nurbs_surface_eval(&s, u + H, v + H, pp), sc_nurbs_surface_eval(&s, u + H, v - H, pm);
        sc_nurbs_surface_eval(&s, u - H, v + H, mp), sc_nurbs_surface_eval(&s, u - H, v - H, mm);
        for (int d = 0; d < 3; ++d) {
            double ref[3][3] = {{c[d], (vp[d] - vm[d]) / (2 * H), (vp[d] - 2 * c[d] + vm[d]) / (H * H)},
                                {(up[d] - um[d]) / (2 * H), (pp[d] - pm[d] - mp[d] + mm[d]) / (4 * H * H), 0},
                                {(up[d] - 2 * c[d] + um[d]) / (H * H), 0, 0}};
            for (int k = 0; k <= 2; ++k)
                for (int l = 0; k + l <= 2; ++l) {
                    double tol = (k + l == 0 ? 1e-13 : k + l == 1 ? 1e-5 : 1e-4) * (1 + fabs(ref[k][l]));
                    if (fabs(D[k][l][d] - ref[k][l]) > tol)
                        fail_msg("seed %#llx trial %d deg %d,%d (u,v)=(%.17g,%.17g) S_%d%d[%d] = %g, fd %g",
                                 (unsigned long long)seed, trial, pu, pv, u, v, k, l, d, D[k][l][d],
                                 ref[k][l]);
                }
        }
        sc_nurbs_surface_free(&s);
    }
}

/* Orders above the degree vanish, and a linear curve's derivative is the constant slope: the
 * basis-derivative recurrence must not read past degree. */
static void test_high_order_zero(void **state)
{
    (void)state;
    sc_nurbs_curve c;
    assert_int_equal(sc_nurbs_curve_init(&c, 1, 2, 2), SC_OK);
    c.knots[0] = c.knots[1] = 0, c.knots[2] = c.knots[3] = 2;
    c.ctrl[0] = 1, c.ctrl[1] = 1, c.ctrl[2] = 5, c.ctrl[3] = -3;
    double der[6];
    sc_nurbs_curve_derivs(&c, 0.7, 2, der);
    sc_assert_near(der[2], 2.0, 1e-15);
    sc_assert_near(der[3], -2.0, 1e-15);
    sc_assert_near(der[4], 0.0, 0.0);
    sc_assert_near(der[5], 0.0, 0.0);
    sc_nurbs_curve_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_curve_derivs),
        cmocka_unit_test(test_surface_derivs),
        cmocka_unit_test(test_high_order_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
