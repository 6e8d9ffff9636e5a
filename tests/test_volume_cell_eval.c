/* The one-pass cell evaluator (volume/cell_eval.h) against the per-derivative tensor reduction of
 * math/bezier.h on random rational nets of mixed degrees and dimensions, and its Jacobian against
 * central differences of its own points (an axis or a weight mixed up breaks both). */
#include "support/test_util.h"

#include "volume/cell_eval.h"

#include <math.h>
#include <stdlib.h>

static void random_net(sc_rng *rng, const int deg[3], int dim, sc_bezier_volume *v, double *pw)
{
    *v = (sc_bezier_volume){.degree = {deg[0], deg[1], deg[2]}, .dim = dim, .pw = pw};
    const int n = (deg[0] + 1) * (deg[1] + 1) * (deg[2] + 1);
    for (int i = 0; i < n; ++i) {
        const double w = sc_rng_range(rng, 0.3, 2.5);
        for (int c = 0; c < dim; ++c)
            pw[i * (dim + 1) + c] = w * sc_rng_range(rng, -1, 1);
        pw[i * (dim + 1) + dim] = w;
    }
}

static void test_matches_tensor_reduction(void **state)
{
    (void)state;
    sc_rng rng = {20261218};
    double pw[6 * 6 * 6 * 4];
    double worst_x = 0, worst_j = 0, worst_fd = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const int deg[3] = {1 + (int)(sc_rng_uniform(&rng) * 5), 1 + (int)(sc_rng_uniform(&rng) * 5),
                            1 + (int)(sc_rng_uniform(&rng) * 5)};
        const int dim = trial % 3 == 0 ? 1 : 3;
        sc_bezier_volume v;
        random_net(&rng, deg, dim, &v, pw);
        /* Clustered at the ends too, and slightly outside [0,1] (Newton iterates go there). */
        const double uvw[3] = {sc_rng_range(&rng, -0.2, 1.2), trial % 5 == 0 ? 1e-9 : sc_rng_uniform(&rng),
                               trial % 7 == 0 ? 1 - 1e-9 : sc_rng_uniform(&rng)};
        double x[3], jac[9], xr[3], jr[9];
        sc_volume_bezier_eval(&v, uvw, x, jac);
        sc_bezier_volume_eval(&v, uvw, xr, jr);
        for (int c = 0; c < dim; ++c) {
            worst_x = fmax(worst_x, fabs(x[c] - xr[c]));
            for (int k = 0; k < 3; ++k)
                worst_j = fmax(worst_j, fabs(jac[3 * c + k] - jr[3 * c + k]) / (1 + fabs(jr[3 * c + k])));
        }
        /* Point-only calls give the same point. */
        double xo[3];
        sc_volume_bezier_eval(&v, uvw, xo, NULL);
        for (int c = 0; c < dim; ++c)
            assert_true(xo[c] == x[c]);
        const double h = 1e-6;
        for (int k = 0; k < 3; ++k) {
            double up[3] = {uvw[0], uvw[1], uvw[2]}, dn[3] = {uvw[0], uvw[1], uvw[2]}, xp[3], xm[3];
            up[k] += h, dn[k] -= h;
            sc_volume_bezier_eval(&v, up, xp, NULL);
            sc_volume_bezier_eval(&v, dn, xm, NULL);
            for (int c = 0; c < dim; ++c)
                worst_fd = fmax(worst_fd, fabs((xp[c] - xm[c]) / (2 * h) - jac[3 * c + k]) /
                                              (1 + fabs(jac[3 * c + k])));
        }
    }
    print_message("cell eval vs tensor reduction: point %.1e, Jacobian %.1e (rel), vs differences %.1e\n",
                  worst_x, worst_j, worst_fd);
    assert_true(worst_x < 1e-12);
    assert_true(worst_j < 1e-10);
    assert_true(worst_fd < 1e-5);
}

/* Face surfaces: the same against sc_bezier_surface_eval. */
static void test_surface_matches(void **state)
{
    (void)state;
    sc_rng rng = {7};
    double pw[6 * 6 * 2 * 4]; /* random_net fills both w layers of a degree-1 net */
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const int deg[3] = {1 + (int)(sc_rng_uniform(&rng) * 5), 1 + (int)(sc_rng_uniform(&rng) * 5), 1};
        sc_bezier_volume v;
        random_net(&rng, deg, 3, &v, pw); /* one w layer of it: a surface net */
        const sc_bezier_surface s = {.degree_u = deg[0], .degree_v = deg[1], .pw = pw};
        const double u = sc_rng_range(&rng, -0.2, 1.2), w = sc_rng_uniform(&rng);
        double S[3], Su[3], Sv[3], R[3], Ru[3], Rv[3];
        sc_volume_surface_eval(&s, u, w, S, Su, Sv);
        sc_bezier_surface_eval(&s, u, w, R, Ru, Rv);
        for (int c = 0; c < 3; ++c)
            worst = fmax(worst, fmax(fabs(S[c] - R[c]), fmax(fabs(Su[c] - Ru[c]) / (1 + fabs(Ru[c])),
                                                             fabs(Sv[c] - Rv[c]) / (1 + fabs(Rv[c])))));
    }
    print_message("surface eval vs tensor reduction: %.1e\n", worst);
    assert_true(worst < 1e-10);
}

/* Outside the supported degrees the result is NaN, as sc_bezier_volume_eval's. */
static void test_bad_degree_is_nan(void **state)
{
    (void)state;
    double pw[64] = {0};
    const sc_bezier_volume v = {.degree = {0, 1, 1}, .dim = 3, .pw = pw};
    double x[3], jac[9];
    sc_volume_bezier_eval(&v, (const double[3]){0.5, 0.5, 0.5}, x, jac);
    assert_true(isnan(x[0]) && isnan(x[2]) && isnan(jac[8]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_matches_tensor_reduction),
                                       cmocka_unit_test(test_surface_matches),
                                       cmocka_unit_test(test_bad_degree_is_nan)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
