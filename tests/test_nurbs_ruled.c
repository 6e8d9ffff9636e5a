/* sc_nurbs_ruled against its definition, evaluated on the input curves themselves (the oracle):
 * S(u, v) = (1 - v) a(u) + v b(t(u)) with t affine from a's domain onto b's, for random
 * clamped curves of different degrees and knots (non-rational, and rational with the same
 * weights on both), to rounding. A rational pair whose weights differ has no exact ruled
 * NURBS in this construction and is refused. A wrong elevation or knot merge moves the points
 * by the size of the curves. */
#include "support/test_util.h"

#include "math/nurbs_ruled.h"

#include <math.h>

/* Random clamped curve of the given degree with n control points over [t0, t1]. */
static void random_curve(sc_rng *rng, int degree, int n, double t0, double t1, int rational,
                         sc_nurbs_curve *c)
{
    assert_int_equal(sc_nurbs_curve_init(c, degree, n, 3), SC_OK);
    for (int i = 0; i <= degree; ++i)
        c->knots[i] = t0, c->knots[n + i] = t1;
    double t = t0;
    for (int i = degree + 1; i < n; ++i) {
        t += (t1 - t0) / (n - degree) * sc_rng_range(rng, 0.5, 1.0);
        c->knots[i] = t;
    }
    for (int i = 0; i < 3 * n; ++i)
        c->ctrl[i] = sc_rng_range(rng, -5, 5);
    for (int i = 0; i < n; ++i)
        c->weights[i] = rational ? sc_rng_range(rng, 0.4, 2.5) : 1.0;
}

static void check_ruled(const sc_nurbs_curve *a, const sc_nurbs_curve *b, unsigned long long seed)
{
    sc_nurbs_surface s;
    assert_int_equal(sc_nurbs_ruled(a, b, &s), SC_OK);
    double a0, a1, b0, b1, u0, u1, v0, v1;
    sc_nurbs_curve_domain(a, &a0, &a1);
    sc_nurbs_curve_domain(b, &b0, &b1);
    sc_nurbs_surface_domain(&s, &u0, &u1, &v0, &v1);
    sc_assert_near(u0, a0, 0);
    sc_assert_near(u1, a1, 0);
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 4; ++j) {
            double u = a0 + (a1 - a0) * i / 40, v = j / 4.0, pa[3], pb[3], p[3];
            sc_nurbs_curve_eval(a, u, pa);
            sc_nurbs_curve_eval(b, b0 + (u - a0) * (b1 - b0) / (a1 - a0), pb);
            sc_nurbs_surface_eval(&s, u, v, p);
            for (int k = 0; k < 3; ++k)
                if (fabs(p[k] - ((1 - v) * pa[k] + v * pb[k])) > 1e-10)
                    fail_msg("seed %llu: S(%g, %g)[%d] = %.15g, want %.15g", seed, u, v, k, p[k],
                             (1 - v) * pa[k] + v * pb[k]);
        }
    sc_nurbs_surface_free(&s);
}

static void test_ruled_random(void **state)
{
    (void)state;
    for (unsigned long long seed = 1; seed <= 40; ++seed) {
        sc_rng rng = {seed * 7919};
        int da = 1 + (int)(sc_rng_uniform(&rng) * 4), db = 1 + (int)(sc_rng_uniform(&rng) * 4);
        int na = da + 1 + (int)(sc_rng_uniform(&rng) * 5), nb = db + 1 + (int)(sc_rng_uniform(&rng) * 5);
        sc_nurbs_curve a, b;
        random_curve(&rng, da, na, 0, 1, 0, &a);
        random_curve(&rng, db, nb, -2, 3, 0, &b);
        check_ruled(&a, &b, seed);
        sc_nurbs_curve_free(&b);
        /* The same rational weights (b a translate of a, reparametrised): exact too. */
        sc_nurbs_curve_free(&a);
        random_curve(&rng, da, na, 0, 1, 1, &a);
        assert_int_equal(sc_nurbs_curve_copy(&b, &a), SC_OK);
        for (int i = 0; i < b.n_ctrl; ++i)
            b.ctrl[3 * i + 2] += 1, b.weights[i] *= 3; /* a common factor is the same curve */
        for (int i = 0; i < b.n_ctrl + b.degree + 1; ++i)
            b.knots[i] = 10 + 2 * b.knots[i];
        check_ruled(&a, &b, seed);
        /* Different weights: refused. */
        b.weights[b.n_ctrl / 2] *= 1.5;
        sc_nurbs_surface s;
        assert_int_equal(sc_nurbs_ruled(&a, &b, &s), SC_ERR_UNSUPPORTED);
        sc_nurbs_curve_free(&a), sc_nurbs_curve_free(&b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ruled_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
