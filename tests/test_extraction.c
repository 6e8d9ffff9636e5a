/* Knot insertion and Bézier extraction (thesis §2.1.4: NURBS are converted into geometrically
 * equivalent rational Bézier pieces). Property: at random parameters the Bézier piece holding t,
 * evaluated at (t-t0)/(t1-t0) by Horner, equals the Cox–de Boor evaluation of the source NURBS
 * (math/nurbs.c, which shares no code with insertion or Horner); likewise the refined curve after
 * knot insertion. Inputs: random rational NURBS, degree 1..7, random knot vectors with repeated
 * interior knots (multiplicity up to the degree), clamped and unclamped.
 *
 * Tolerance 1e-9 relative to the control net size S (points in [-1,1], so S <= 1 and the bound is
 * absolute): insertion forms convex combinations, so each of the <= 2p insertions per span adds
 * a few ulps of S, and both evaluators are backward stable — agreement is ~1e-15 (printed). A
 * wrong alpha, a wrong span or a lost weight moves the curve by O(S). */
#include "support/test_util.h"

#include "math/bezier.h"
#include "math/nurbs_restrict.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL 1e-9

static int rand_int(sc_rng *rng, int lo, int hi)
{
    return lo + (int)(sc_rng_next(rng) % (uint64_t)(hi - lo + 1));
}

/* Random knot vector of n+p+1 knots: increasing values with random gaps, each repeated with
 * probability 0.4 up to multiplicity p (C0), so repeated interior knots are common. Clamped
 * vectors have p+1 knots at 0 and at 1 with the interior in (0,1); unclamped ones have no end
 * multiplicity and extend past the domain [U_p, U_n] on both sides. */
static void random_knots(sc_rng *rng, int n, int p, int clamped, double *U)
{
    const int m = n + p + 1, first = clamped ? p + 1 : 0, last = clamped ? n : m; /* free range */
    do {
        double x = 0.0;
        int run = 0;
        for (int i = first; i < last; ++i) {
            if (i > first && run < p && sc_rng_uniform(rng) < 0.4) {
                ++run;
            } else {
                x += sc_rng_range(rng, 0.1, 1.0);
                run = 1;
            }
            U[i] = x;
        }
        /* Clamped: scale the interior into (0,1), leaving a gap before 1. */
        const double scale = clamped ? 1.0 / (x + sc_rng_range(rng, 0.1, 1.0)) : 1.0;
        for (int i = first; i < last; ++i)
            U[i] *= scale;
        if (clamped)
            for (int i = 0; i <= p; ++i)
                U[i] = 0.0, U[m - 1 - i] = 1.0;
    } while (!(U[p] < U[n]));
}

static void random_points(sc_rng *rng, size_t npts, int dim, double *ctrl, double *w)
{
    for (size_t i = 0; i < npts; ++i) {
        w[i] = sc_rng_range(rng, 0.3, 3.0);
        for (int c = 0; c < dim; ++c)
            ctrl[i * (size_t)dim + (size_t)c] = sc_rng_range(rng, -1.0, 1.0);
    }
}

/* Index of the piece holding t, given the pieces' upper ends hi[0..count-1] (increasing). */
static int find_segment(const double *hi, int count, double t)
{
    int i = 0;
    while (i + 1 < count && t > hi[i])
        ++i;
    return i;
}

static double local(double t, double a, double b)
{
    return (t - a) / (b - a);
}

static int random_curve(sc_rng *rng, sc_nurbs_curve *c, int *clamped)
{
    const int p = rand_int(rng, 1, 7), n = p + 1 + rand_int(rng, 0, 8), dim = rand_int(rng, 2, 3);
    *clamped = (int)(sc_rng_next(rng) & 1);
    if (sc_nurbs_curve_init(c, p, n, dim) != SC_OK)
        return 0;
    random_knots(rng, n, p, *clamped, c->knots);
    random_points(rng, (size_t)n, dim, c->ctrl, c->weights);
    return sc_nurbs_curve_validate(c, NULL) == SC_OK;
}

static void test_curve_extraction(void **state)
{
    (void)state;
    const uint64_t seed = 0xe7c0001;
    sc_rng rng = {seed};
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
        sc_nurbs_curve c;
        int clamped;
        assert_true(random_curve(&rng, &c, &clamped));
        sc_bezier_curve *seg;
        int count;
        assert_int_equal(sc_nurbs_curve_to_bezier(&c, &seg, &count), SC_OK);
        int spans = 0;
        for (int k = c.degree; k < c.n_ctrl; ++k)
            spans += c.knots[k] < c.knots[k + 1];
        assert_int_equal(count, spans);
        double t0, t1;
        sc_nurbs_curve_domain(&c, &t0, &t1);
        assert_true(seg[0].t0 == t0 && seg[count - 1].t1 == t1);
        for (int i = 0; i < count; ++i) {
            assert_true(seg[i].t0 < seg[i].t1 && seg[i].degree == c.degree && seg[i].dim == c.dim);
            if (i > 0)
                assert_true(seg[i].t0 == seg[i - 1].t1);
        }
        double hi[64];
        assert_true(count <= 64);
        for (int i = 0; i < count; ++i)
            hi[i] = seg[i].t1;
        for (int k = 0; k < 1000 / 20 + 2; ++k) {
            const double t = k == 0 ? t0 : k == 1 ? t1 : sc_rng_range(&rng, t0, t1);
            const int i = find_segment(hi, count, t);
            double a[3], b[3];
            sc_bezier_horner(seg[i].pw, seg[i].degree, seg[i].dim, local(t, seg[i].t0, seg[i].t1), a);
            sc_nurbs_curve_eval(&c, t, b);
            for (int d = 0; d < c.dim; ++d) {
                if (!(fabs(a[d] - b[d]) <= TOL))
                    fail_msg("seed %#llx trial %d (degree %d, n %d, %s) t %.17g: bezier %.17g vs nurbs %.17g",
                             (unsigned long long)seed, trial, c.degree, c.n_ctrl,
                             clamped ? "clamped" : "unclamped", t, a[d], b[d]);
                worst = fmax(worst, fabs(a[d] - b[d]));
            }
        }
        sc_bezier_curves_free(seg, count);
        sc_nurbs_curve_free(&c);
    }
    print_message("curve extraction vs Cox-de Boor (200 curves x 52 params): %.2e\n", worst);
}

static void test_knot_insertion(void **state)
{
    (void)state;
    const uint64_t seed = 0xe7c0002;
    sc_rng rng = {seed};
    double worst = 0;
    for (int trial = 0; trial < 300; ++trial) {
        sc_nurbs_curve c, r;
        int clamped;
        assert_true(random_curve(&rng, &c, &clamped));
        double t0, t1;
        sc_nurbs_curve_domain(&c, &t0, &t1);
        /* Existing knots (to raise multiplicity), domain ends (to clamp) and fresh values. */
        const int kind = rand_int(&rng, 0, 2);
        double t = kind == 0   ? c.knots[rand_int(&rng, c.degree, c.n_ctrl)]
                   : kind == 1 ? ((sc_rng_next(&rng) & 1) ? t0 : t1)
                               : sc_rng_range(&rng, t0, t1);
        int s = 0;
        for (int i = 0; i < c.n_ctrl + c.degree + 1; ++i)
            s += c.knots[i] == t;
        if (s >= c.degree) {
            assert_int_equal(sc_nurbs_curve_insert_knot(&c, t, 1, &r), SC_ERR_INVALID);
            sc_nurbs_curve_free(&c);
            continue;
        }
        const int times = rand_int(&rng, 1, c.degree - s);
        assert_int_equal(sc_nurbs_curve_insert_knot(&c, t, times, &r), SC_OK);
        assert_int_equal(r.n_ctrl, c.n_ctrl + times);
        assert_int_equal(sc_nurbs_curve_validate(&r, NULL), SC_OK);
        int s2 = 0;
        for (int i = 0; i < r.n_ctrl + r.degree + 1; ++i)
            s2 += r.knots[i] == t;
        assert_int_equal(s2, s + times);
        double r0, r1;
        sc_nurbs_curve_domain(&r, &r0, &r1);
        assert_true(r0 == t0 && r1 == t1);
        for (int k = 0; k < 60; ++k) {
            const double x = k == 0 ? t0 : k == 1 ? t1 : k == 2 ? t : sc_rng_range(&rng, t0, t1);
            double a[3], b[3];
            sc_nurbs_curve_eval(&r, x, a);
            sc_nurbs_curve_eval(&c, x, b);
            for (int d = 0; d < c.dim; ++d) {
                if (!(fabs(a[d] - b[d]) <= TOL))
                    fail_msg(
                        "seed %#llx trial %d: insert %.17g x%d (mult %d, degree %d): at %.17g %.17g vs %.17g",
                        (unsigned long long)seed, trial, t, times, s, c.degree, x, a[d], b[d]);
                worst = fmax(worst, fabs(a[d] - b[d]));
            }
        }
        /* In place (dst == src) gives the same curve. */
        assert_int_equal(sc_nurbs_curve_insert_knot(&c, t, times, &c), SC_OK);
        assert_int_equal(c.n_ctrl, r.n_ctrl);
        assert_memory_equal(c.ctrl, r.ctrl, sizeof(double) * (size_t)r.n_ctrl * (size_t)r.dim);
        sc_nurbs_curve_free(&r);
        sc_nurbs_curve_free(&c);
    }
    print_message("knot insertion preserves the curve: %.2e\n", worst);
}

static void test_insert_rejects(void **state)
{
    (void)state;
    sc_nurbs_curve c, r;
    assert_int_equal(sc_nurbs_curve_init(&c, 2, 4, 2), SC_OK);
    const double kn[] = {0, 0, 0, 0.5, 1, 1, 1};
    memcpy(c.knots, kn, sizeof kn);
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, 1.5, 1, &r), SC_ERR_INVALID);
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, NAN, 1, &r), SC_ERR_INVALID);
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, 0.5, -1, &r), SC_ERR_INVALID);
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, 0.5, 2, &r), SC_ERR_INVALID);
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, 0.0, 1, &r), SC_ERR_INVALID); /* already p+1 */
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, 0.5, 0, &r), SC_OK);
    sc_nurbs_curve_free(&r);
    c.weights[2] = 0.0;
    assert_int_equal(sc_nurbs_curve_insert_knot(&c, 0.5, 1, &r), SC_ERR_INVALID);
    sc_bezier_curve *seg = (sc_bezier_curve *)&c;
    int count = 7;
    assert_int_equal(sc_nurbs_curve_to_bezier(&c, &seg, &count), SC_ERR_INVALID);
    assert_null(seg);
    assert_int_equal(count, 0);
    c.weights[2] = 1.0, c.degree = 0;
    assert_int_equal(sc_nurbs_curve_to_bezier(&c, &seg, &count), SC_ERR_INVALID);
    c.degree = 4; /* n_ctrl <= degree */
    assert_int_equal(sc_nurbs_curve_to_bezier(&c, &seg, &count), SC_ERR_INVALID);
    c.degree = 2;
    sc_nurbs_curve_free(&c);
}

static void test_surface_extraction(void **state)
{
    (void)state;
    const uint64_t seed = 0xe7c0003;
    sc_rng rng = {seed};
    double worst = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int pu = rand_int(&rng, 1, 7), pv = rand_int(&rng, 1, 7);
        const int nu = pu + 1 + rand_int(&rng, 0, 6), nv = pv + 1 + rand_int(&rng, 0, 6);
        const int cu = (int)(sc_rng_next(&rng) & 1), cv = (int)(sc_rng_next(&rng) & 1);
        sc_nurbs_surface s;
        assert_int_equal(sc_nurbs_surface_init(&s, pu, pv, nu, nv), SC_OK);
        random_knots(&rng, nu, pu, cu, s.knots_u);
        random_knots(&rng, nv, pv, cv, s.knots_v);
        random_points(&rng, (size_t)nu * (size_t)nv, 3, s.ctrl, s.weights);
        assert_int_equal(sc_nurbs_surface_validate(&s, NULL), SC_OK);
        sc_bezier_surface *pat;
        int count;
        assert_int_equal(sc_nurbs_surface_to_bezier(&s, &pat, &count), SC_OK);
        int su = 0, sv = 0;
        for (int k = pu; k < nu; ++k)
            su += s.knots_u[k] < s.knots_u[k + 1];
        for (int k = pv; k < nv; ++k)
            sv += s.knots_v[k] < s.knots_v[k + 1];
        assert_int_equal(count, su * sv);
        /* v-major: patch iv*su + iu. */
        for (int i = 0; i < count; ++i) {
            const int iu = i % su, iv = i / su;
            assert_true(pat[i].u0 == pat[iu].u0 && pat[i].v0 == pat[iv * su].v0);
            if (iu > 0)
                assert_true(pat[i].u0 == pat[i - 1].u1);
            if (iv > 0)
                assert_true(pat[i].v0 == pat[i - su].v1);
        }
        double u0, u1, v0, v1;
        sc_nurbs_surface_domain(&s, &u0, &u1, &v0, &v1);
        double hu[64], hv[64];
        for (int i = 0; i < su; ++i)
            hu[i] = pat[i].u1;
        for (int i = 0; i < sv; ++i)
            hv[i] = pat[i * su].v1;
        for (int k = 0; k < 1000 / 40 + 2; ++k) {
            const double u = k == 0 ? u0 : k == 1 ? u1 : sc_rng_range(&rng, u0, u1);
            const double v = k == 0 ? v1 : k == 1 ? v0 : sc_rng_range(&rng, v0, v1);
            const int iu = find_segment(hu, su, u), iv = find_segment(hv, sv, v);
            const sc_bezier_surface *b = &pat[iv * su + iu];
            double a[3], r[3];
            sc_bezier_surface_eval(b, local(u, b->u0, b->u1), local(v, b->v0, b->v1), a, NULL, NULL);
            sc_nurbs_surface_eval(&s, u, v, r);
            for (int d = 0; d < 3; ++d) {
                if (!(fabs(a[d] - r[d]) <= TOL))
                    fail_msg("seed %#llx trial %d (%d,%d) at (%.17g,%.17g): %.17g vs %.17g",
                             (unsigned long long)seed, trial, pu, pv, u, v, a[d], r[d]);
                worst = fmax(worst, fabs(a[d] - r[d]));
            }
        }
        sc_bezier_surfaces_free(pat, count);
        sc_nurbs_surface_free(&s);
    }
    print_message("surface extraction vs Cox-de Boor (40 surfaces x 27 params): %.2e\n", worst);
}

static void test_volume_extraction(void **state)
{
    (void)state;
    const uint64_t seed = 0xe7c0004;
    sc_rng rng = {seed};
    double worst = 0;
    for (int trial = 0; trial < 30; ++trial) {
        int deg[3], n[3], cl[3], ns[3];
        for (int d = 0; d < 3; ++d)
            deg[d] = rand_int(&rng, 1, 7), n[d] = deg[d] + 1 + rand_int(&rng, 0, 3),
            cl[d] = (int)(sc_rng_next(&rng) & 1);
        const int dim = rand_int(&rng, 1, SC_MAX_DIM);
        sc_nurbs_volume v;
        assert_int_equal(sc_nurbs_volume_init(&v, deg, n, dim), SC_OK);
        for (int d = 0; d < 3; ++d) {
            random_knots(&rng, n[d], deg[d], cl[d], v.knots[d]);
            ns[d] = 0;
            for (int k = deg[d]; k < n[d]; ++k)
                ns[d] += v.knots[d][k] < v.knots[d][k + 1];
        }
        random_points(&rng, (size_t)n[0] * (size_t)n[1] * (size_t)n[2], dim, v.ctrl, v.weights);
        assert_int_equal(sc_nurbs_volume_validate(&v, NULL), SC_OK);
        sc_bezier_volume *cell;
        int count;
        assert_int_equal(sc_nurbs_volume_to_bezier(&v, &cell, &count), SC_OK);
        assert_int_equal(count, ns[0] * ns[1] * ns[2]);
        for (int k = 0; k < 1000 / 30 + 2; ++k) {
            double x[3];
            int idx[3];
            for (int d = 0; d < 3; ++d) {
                const double lo = v.knots[d][deg[d]], hi = v.knots[d][n[d]];
                x[d] = k == 0 ? lo : k == 1 ? hi : sc_rng_range(&rng, lo, hi);
            }
            /* Cells are w, v, u ordered with u fastest. */
            int stride = 1;
            for (int d = 0; d < 3; ++d) {
                idx[d] = 0;
                while (idx[d] + 1 < ns[d] && x[d] > cell[(size_t)idx[d] * (size_t)stride].hi[d])
                    ++idx[d];
                stride *= ns[d];
            }
            const sc_bezier_volume *b = &cell[(idx[2] * ns[1] + idx[1]) * ns[0] + idx[0]];
            double y[3], a[SC_MAX_DIM], r[SC_MAX_DIM];
            for (int d = 0; d < 3; ++d) {
                assert_true(b->lo[d] <= x[d] && x[d] <= b->hi[d]);
                y[d] = local(x[d], b->lo[d], b->hi[d]);
            }
            sc_bezier_volume_eval(b, y, a, NULL);
            sc_nurbs_volume_eval(&v, x, r);
            for (int c = 0; c < dim; ++c) {
                if (!(fabs(a[c] - r[c]) <= TOL))
                    fail_msg("seed %#llx trial %d at (%g,%g,%g): %.17g vs %.17g", (unsigned long long)seed,
                             trial, x[0], x[1], x[2], a[c], r[c]);
                worst = fmax(worst, fabs(a[c] - r[c]));
            }
        }
        sc_bezier_volumes_free(cell, count);
        sc_nurbs_volume_free(&v);
    }
    print_message("volume extraction vs Cox-de Boor (30 volumes x 35 params): %.2e\n", worst);
}

/* Restriction to a sub-range (IGES 126 V0..V1, 128 U0..V1): the restricted surface has the
 * sub-range as its domain and equals the original there (Cox-de Boor on both, 1e-9), with
 * ranges ending at random values, at existing knots and at the domain ends. */
static void test_surface_restrict(void **state)
{
    (void)state;
    const uint64_t seed = 0x5e571c7;
    sc_rng rng = {seed};
    double worst = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int pu = rand_int(&rng, 1, 5), pv = rand_int(&rng, 1, 5);
        const int nu = pu + 1 + rand_int(&rng, 0, 5), nv = pv + 1 + rand_int(&rng, 0, 5);
        const int cu = (int)(sc_rng_next(&rng) & 1), cv = (int)(sc_rng_next(&rng) & 1);
        sc_nurbs_surface s, r;
        assert_int_equal(sc_nurbs_surface_init(&s, pu, pv, nu, nv), SC_OK);
        random_knots(&rng, nu, pu, cu, s.knots_u);
        random_knots(&rng, nv, pv, cv, s.knots_v);
        random_points(&rng, (size_t)nu * (size_t)nv, 3, s.ctrl, s.weights);
        assert_int_equal(sc_nurbs_surface_validate(&s, NULL), SC_OK);
        double u0, u1, v0, v1, a[4];
        sc_nurbs_surface_domain(&s, &u0, &u1, &v0, &v1);
        const double lo[2] = {u0, v0}, hi[2] = {u1, v1};
        for (int d = 0; d < 2; ++d) {
            const double *kn = d ? s.knots_v : s.knots_u;
            const int n = d ? nv : nu, p = d ? pv : pu, kind = trial % 3;
            double x = sc_rng_range(&rng, lo[d], hi[d]), y = sc_rng_range(&rng, lo[d], hi[d]);
            if (kind == 1) /* an existing interior knot (or the domain end) as one end */
                x = kn[rand_int(&rng, p, n)];
            a[2 * d] = fmin(x, y), a[2 * d + 1] = kind == 2 ? hi[d] : fmax(x, y);
            if (!(a[2 * d + 1] > a[2 * d]))
                a[2 * d] = lo[d], a[2 * d + 1] = hi[d];
        }
        assert_int_equal(sc_nurbs_surface_init(&r, pu, pv, nu, nv), SC_OK);
        memcpy(r.knots_u, s.knots_u, sizeof(double) * (size_t)(nu + pu + 1));
        memcpy(r.knots_v, s.knots_v, sizeof(double) * (size_t)(nv + pv + 1));
        memcpy(r.ctrl, s.ctrl, sizeof(double) * 3 * (size_t)(nu * nv));
        memcpy(r.weights, s.weights, sizeof(double) * (size_t)(nu * nv));
        if (sc_nurbs_surface_restrict(&r, a[0], a[1], a[2], a[3]) != SC_OK)
            fail_msg("seed %#llx trial %d: restrict to [%g,%g]x[%g,%g] failed", (unsigned long long)seed,
                     trial, a[0], a[1], a[2], a[3]);
        assert_int_equal(sc_nurbs_surface_validate(&r, NULL), SC_OK);
        double ru0, ru1, rv0, rv1;
        sc_nurbs_surface_domain(&r, &ru0, &ru1, &rv0, &rv1);
        assert_true(ru0 == a[0] && ru1 == a[1] && rv0 == a[2] && rv1 == a[3]);
        for (int k = 0; k < 30; ++k) {
            const double u = k == 0 ? a[0] : k == 1 ? a[1] : sc_rng_range(&rng, a[0], a[1]);
            const double v = k == 0 ? a[3] : k == 1 ? a[2] : sc_rng_range(&rng, a[2], a[3]);
            double x[3], y[3];
            sc_nurbs_surface_eval(&s, u, v, x);
            sc_nurbs_surface_eval(&r, u, v, y);
            for (int d = 0; d < 3; ++d) {
                if (!(fabs(x[d] - y[d]) <= TOL))
                    fail_msg("seed %#llx trial %d at (%.17g,%.17g): %.17g vs %.17g", (unsigned long long)seed,
                             trial, u, v, x[d], y[d]);
                worst = fmax(worst, fabs(x[d] - y[d]));
            }
        }
        sc_nurbs_surface_free(&r);
        sc_nurbs_surface_free(&s);
    }
    print_message("restricted vs original surface (40 surfaces x 30 params): %.2e\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_curve_extraction),  cmocka_unit_test(test_knot_insertion),
        cmocka_unit_test(test_insert_rejects),    cmocka_unit_test(test_surface_extraction),
        cmocka_unit_test(test_volume_extraction), cmocka_unit_test(test_surface_restrict),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
