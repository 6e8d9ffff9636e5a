/* Bi-monotonic trim segments (thesis §3.5.1) and the curve bisection of [123]. */
#include "trim/segment.h"

#include "core/alloc.h"
#include "core/error.h"
#include "trim/bernstein.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Extrema closer than this (in the Bézier parameter) to each other or to an end are merged or
 * dropped: the piece between them is so short that its non-monotone part cannot move the curve
 * by more than ~(1e-9)^2 of its size, and splitting there would create slivers whose boxes are
 * pure round-off. Dropping never opens the loop: pieces come from de Casteljau splits, which
 * share their end control point exactly. */
#define ROOT_MERGE_T 1e-9
#define MAX_ROOTS    (2 * SC_BERNSTEIN_MAX_DEGREE + 2)

static double bernstein_value(const double *c, int m, double t)
{
    double tmp[SC_BERNSTEIN_MAX_DEGREE + 1];
    memcpy(tmp, c, (size_t)(m + 1) * sizeof(double));
    for (int r = 1; r <= m; ++r)
        for (int i = 0; i <= m - r; ++i)
            tmp[i] = (1 - t) * tmp[i] + t * tmp[i + 1];
    return tmp[0];
}

static int sign_tol(double x, double tol)
{
    return x > tol ? 1 : (x < -tol ? -1 : 0);
}

/* Roots of odd multiplicity (sign changes) of the polynomial c on [a,b] (c is its Bernstein form
 * on that interval). Variation diminishing: no sign change in the coefficients means no root;
 * exactly one with opposite end signs means exactly one, found by bisection; otherwise
 * subdivide. Near-zero coefficients (|c| <= tol) count as zero so that round-off on a constant
 * component cannot invent extrema. */
static void find_sign_changes(const double *c, int m, double a, double b, double tol, int depth,
                              double *roots, int *n)
{
    int changes = 0, last = 0;
    for (int i = 0; i <= m; ++i) {
        int s = sign_tol(c[i], tol);
        if (s != 0 && last != 0 && s != last)
            ++changes;
        if (s != 0)
            last = s;
    }
    if (changes == 0 || *n >= MAX_ROOTS)
        return;
    int s0 = sign_tol(c[0], tol), s1 = sign_tol(c[m], tol);
    if (changes == 1 && s0 != 0 && s1 != 0 && s0 != s1) {
        double lo = 0, hi = 1;
        for (int it = 0; it < 60 && hi - lo > 1e-16; ++it) {
            double mid = 0.5 * (lo + hi);
            if (sign_tol(bernstein_value(c, m, mid), 0) == s0)
                lo = mid;
            else
                hi = mid;
        }
        roots[(*n)++] = a + (b - a) * 0.5 * (lo + hi);
        return;
    }
    if (b - a < 1e-12 || depth > 48) {
        /* Only a sign change across the tiny interval is an extremum; an even cluster is a
         * tangency that leaves the piece monotone. */
        if (s0 != 0 && s1 != 0 && s0 != s1)
            roots[(*n)++] = 0.5 * (a + b);
        return;
    }
    double left[SC_BERNSTEIN_MAX_DEGREE + 1], right[SC_BERNSTEIN_MAX_DEGREE + 1];
    sc_bernstein_split(c, m, 1, 0.5, left, right);
    double mid = 0.5 * (a + b);
    find_sign_changes(left, m, a, mid, tol, depth + 1, roots, n);
    find_sign_changes(right, m, mid, b, tol, depth + 1, roots, n);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Interior u and v extrema of a rational Bézier curve (dim 2), sorted and merged. */
static int interior_extrema(const sc_bezier_curve *c, double *roots)
{
    int n = 0;
    if (c->degree < 2)
        return 0; /* a line is monotone */
    const int m = 2 * c->degree - 1;
    for (int comp = 0; comp < 2; ++comp) {
        double num[SC_BERNSTEIN_MAX_DEGREE + 1];
        sc_bernstein_rational_deriv_numerator(c->pw, c->degree, 2, comp, num);
        double scale = 0;
        for (int i = 0; i <= m; ++i)
            scale = fmax(scale, fabs(num[i]));
        if (scale == 0)
            continue;
        find_sign_changes(num, m, 0, 1, 1e-13 * scale, 0, roots, &n);
    }
    qsort(roots, (size_t)n, sizeof(double), cmp_double);
    int k = 0;
    double prev = 0;
    for (int i = 0; i < n; ++i) {
        if (roots[i] - prev < ROOT_MERGE_T || 1 - roots[i] < ROOT_MERGE_T)
            continue;
        roots[k++] = prev = roots[i];
    }
    return k;
}

static int sgn(double x)
{
    return (x > 0) - (x < 0);
}

static sc_vec2 end_point(const sc_bezier_curve *c, int last)
{
    const double *q = c->pw + (last ? c->degree : 0) * 3;
    return sc_v2(q[0] / q[2], q[1] / q[2]);
}

static void segment_finish(sc_trim_segment *s, int loop, int curve_index)
{
    s->p0 = end_point(&s->curve, 0);
    s->p1 = end_point(&s->curve, 1);
    s->box = sc_box2_empty();
    sc_box2_add(&s->box, s->p0);
    sc_box2_add(&s->box, s->p1);
    /* Exact comparisons: consecutive segments share their end points bit for bit, so the
     * half-open v rule sees exactly one owner of every shared point. */
    s->dir_u = sgn(s->p1.x - s->p0.x);
    s->dir_v = sgn(s->p1.y - s->p0.y);
    s->loop = loop;
    s->curve_index = curve_index;
}

static sc_status push_segment(sc_trim_segment **segs, int *n, size_t *cap, const sc_bezier_curve *c, int loop,
                              int ci, sc_error *err)
{
    if (sc_grow((void **)segs, cap, (size_t)*n + 1, sizeof(sc_trim_segment)) != 0)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "loop %d curve %d: out of memory", loop, ci);
    sc_trim_segment *s = &(*segs)[(*n)++];
    memset(s, 0, sizeof *s);
    s->curve = *c;
    segment_finish(s, loop, ci);
    return SC_OK;
}

/* Splits one Bézier piece at its interior extrema and appends the pieces; takes ownership of
 * bz->pw. */
static sc_status split_monotone(sc_bezier_curve *bz, int loop, int ci, sc_trim_segment **segs, int *n,
                                size_t *cap, sc_error *err)
{
    double roots[MAX_ROOTS];
    int nr = interior_extrema(bz, roots);
    sc_bezier_curve rest = *bz;
    double done = 0; /* rest covers [done, 1] of the original parameter */
    sc_status st = SC_OK;
    for (int i = 0; i < nr && st == SC_OK; ++i) {
        sc_bezier_curve left, right;
        double t = (roots[i] - done) / (1 - done);
        st = sc_bezier_curve_split(&rest, t, &left, &right);
        if (st != SC_OK) {
            sc_error_set(err, st, NULL, 0, -1, "loop %d curve %d: Bezier split failed", loop, ci);
            break;
        }
        sc_bezier_curve_free(&rest);
        rest = right;
        done = roots[i];
        st = push_segment(segs, n, cap, &left, loop, ci, err);
        if (st != SC_OK)
            sc_bezier_curve_free(&left);
    }
    if (st == SC_OK)
        st = push_segment(segs, n, cap, &rest, loop, ci, err);
    if (st != SC_OK)
        sc_bezier_curve_free(&rest);
    return st;
}

sc_status sc_trim_segments_build(const sc_face *face, sc_trim_segment **out, int *count, sc_error *err)
{
    sc_trim_segment *segs = NULL;
    int n = 0;
    size_t cap = 0;
    *out = NULL;
    *count = 0;
    for (int l = 0; l < face->n_loops; ++l) {
        const sc_trim_loop *loop = &face->loops[l];
        for (int ci = 0; ci < loop->n_curves; ++ci) {
            const sc_nurbs_curve *c = &loop->curves[ci];
            sc_status st = SC_OK;
            if (c->dim != 2) {
                st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, face->entity,
                                  "loop %d curve %d: trim curve has dim %d, not 2", l, ci, c->dim);
            } else if ((st = sc_nurbs_curve_validate(c, err)) != SC_OK) {
                sc_error_prefix(err, "loop %d curve %d: ", l, ci);
            }
            sc_bezier_curve *bz = NULL;
            int nb = 0;
            if (st == SC_OK && (st = sc_nurbs_curve_to_bezier(c, &bz, &nb)) != SC_OK)
                sc_error_set(err, st, NULL, 0, face->entity, "loop %d curve %d: Bezier extraction failed", l,
                             ci);
            for (int i = 0; i < nb; ++i) {
                if (st == SC_OK)
                    st = split_monotone(&bz[i], l, ci, &segs, &n, &cap, err);
                else
                    sc_bezier_curve_free(&bz[i]);
            }
            free(bz);
            if (st != SC_OK) {
                sc_trim_segments_free(segs, n);
                return st;
            }
        }
    }
    *out = segs;
    *count = n;
    return SC_OK;
}

void sc_trim_segments_free(sc_trim_segment *segs, int count)
{
    if (!segs)
        return;
    for (int i = 0; i < count; ++i)
        sc_bezier_curve_free(&segs[i].curve);
    free(segs);
}

/* Offers the piece [a,b] (points in curve order) to the hit record. */
static void offer_hit(sc_trim_hit *hit, sc_vec2 p, sc_vec2 a, sc_vec2 b)
{
    double da = sc_v2_len(sc_v2_sub(a, p)), db = sc_v2_len(sc_v2_sub(b, p));
    sc_vec2 c = da <= db ? a : b;
    double d = fmin(da, db);
    if (hit->has_boundary && sc_v2_len(sc_v2_sub(hit->closest, p)) <= d)
        return;
    hit->has_boundary = 1;
    hit->closest = c;
    hit->seg_start = a;
    hit->seg_end = b;
}

int sc_trim_segment_crosses(const sc_trim_segment *s, sc_vec2 p, double eps, sc_trim_hit *hit)
{
    sc_vec2 a = s->p0, b = s->p1;
    double vlo = fmin(a.y, b.y), vhi = fmax(a.y, b.y);
    int result = -1;
    if (!(vlo <= p.y && p.y < vhi))
        result = 0;
    else if (p.x < s->box.min.x)
        result = 1;
    else if (p.x >= s->box.max.x)
        result = 0;
    double ta = 0, tb = 1;
    /* Invariant: p.y lies in the half-open v-range of [ta,tb] and inside its u-range. Each step
     * halves t; 64 steps exhaust double precision, so the loop always ends. */
    for (int it = 0; result < 0 && it < 64; ++it) {
        double tm = 0.5 * (ta + tb), q[2];
        sc_bezier_horner(s->curve.pw, s->curve.degree, 2, tm, q);
        if (hit)
            ++hit->curve_evals;
        sc_vec2 m = sc_v2(q[0], q[1]);
        /* Which half holds p.y under the half-open rule: [v(ta), v(tm)) for increasing v. */
        int lower = (s->dir_v > 0) ? (p.y < m.y) : (p.y >= m.y);
        if (lower)
            tb = tm, b = m;
        else
            ta = tm, a = m;
        double umin = fmin(a.x, b.x), umax = fmax(a.x, b.x);
        if (p.x < umin)
            result = 1;
        else if (p.x >= umax)
            result = 0;
        else if (umax - umin < eps && fabs(b.y - a.y) < eps)
            result = p.x < 0.5 * (a.x + b.x);
    }
    if (result < 0)
        result = p.x < 0.5 * (a.x + b.x);
    if (hit)
        offer_hit(hit, p, a, b);
    return result;
}
