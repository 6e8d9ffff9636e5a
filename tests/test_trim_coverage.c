/* Curve coverage estimation (thesis §3.5.4): the estimate from a classification hit, the
 * fragment Jacobian and the prefiltered table agrees with the pixel coverage measured by 32x32
 * supersampling of the pixel footprint, each sample classified exactly against the true curve.
 *
 * Setup: an edge is built in pixel space around the origin (straight line, circle of radius
 * 3..60 px, random rational quadratic arc), then taken to the domain by a random affine map
 * p = o + J q (rotation, anisotropic scale up to 1:4, shear, random domain scale), so J is the
 * fragment Jacobian [dp/dx dp/dy] of every pixel. Rational quadratics stay rational quadratics
 * under affine maps (same weights), so the domain curve is exact, not an approximation. */
#include "support/test_util.h"

#include "trim/coverage.h"
#include "trim/curve_words.h"
#include "trim/methods.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- Exact geometry of rational quadratic Bézier arcs ------------------------------------- */

typedef struct rquad {
    sc_vec2 P[3];
    double w[3];
} rquad;

static sc_vec2 rq_eval(const rquad *q, double t)
{
    double s = 1 - t, b[3] = {s * s, 2 * s * t, t * t}, x = 0, y = 0, w = 0;
    for (int i = 0; i < 3; ++i) {
        x += b[i] * q->w[i] * q->P[i].x, y += b[i] * q->w[i] * q->P[i].y, w += b[i] * q->w[i];
    }
    return sc_v2(x / w, y / w);
}

/* Roots of A t^2 + B t + C in [lo, hi) (cancellation-free form); returns their count. */
static int quad_roots(double A, double B, double C, double lo, double hi, double r[2])
{
    int n = 0;
    double scale = fabs(A) + fabs(B) + fabs(C);
    if (scale == 0)
        return 0;
    if (fabs(A) <= 1e-14 * scale) {
        if (B != 0)
            r[n++] = -C / B;
    } else {
        double disc = B * B - 4 * A * C;
        if (disc < 0)
            return 0;
        double qq = -0.5 * (B + copysign(sqrt(disc), B));
        r[n++] = qq / A;
        if (qq != 0)
            r[n++] = C / qq;
    }
    int k = 0;
    for (int i = 0; i < n; ++i)
        if (r[i] >= lo && r[i] < hi)
            r[k++] = r[i];
    return k;
}

/* Crossings of the +u ray from x with the arc: the solutions of v(t) = x.v (numerator of a
 * rational quadratic = quadratic in t) with u(t) > x.u. Exact up to rounding, independent of
 * any bisection or polyline. */
static int rq_crossings(const rquad *q, sc_vec2 x)
{
    double c[3];
    for (int i = 0; i < 3; ++i)
        c[i] = q->w[i] * (q->P[i].y - x.y);
    double r[2];
    int n = quad_roots(c[0] - 2 * c[1] + c[2], 2 * (c[1] - c[0]), c[0], 0.0, 1.0, r), k = 0;
    for (int i = 0; i < n; ++i)
        k += rq_eval(q, r[i]).x > x.x;
    return k;
}

/* Parameters in (0,1) where du/dt or dv/dt vanishes: C'(t) W^2 / 2 = w0w1 (P1-P0)(1-t)^2 +
 * w0w2 (P2-P0) t(1-t) + w1w2 (P2-P1) t^2 for a rational quadratic. */
static int rq_extrema(const rquad *q, double out[4])
{
    int n = 0;
    for (int axis = 0; axis < 2; ++axis) {
        double x[3];
        for (int i = 0; i < 3; ++i)
            x[i] = axis ? q->P[i].y : q->P[i].x;
        double a = q->w[0] * q->w[1] * (x[1] - x[0]), b = q->w[0] * q->w[2] * (x[2] - x[0]);
        double c = q->w[1] * q->w[2] * (x[2] - x[1]);
        double r[2];
        int k = quad_roots(a - b + c, b - 2 * a, a, 1e-9, 1 - 1e-9, r);
        for (int i = 0; i < k; ++i)
            out[n++] = r[i];
    }
    for (int i = 1; i < n; ++i) /* sort */
        for (int j = i; j > 0 && out[j] < out[j - 1]; --j) {
            double t = out[j];
            out[j] = out[j - 1], out[j - 1] = t;
        }
    return n;
}

/* ---- The classifier's view: bi-monotonic pieces and the curve bisection of [123] -------- */

typedef struct piece {
    const rquad *q;
    double t0, t1;
    sc_vec2 a, b; /* q(t0), q(t1) */
} piece;

/* Distance from p to the chord ab: how near a remaining piece is, from what the search knows. */
static double chord_dist(sc_vec2 p, sc_vec2 a, sc_vec2 b)
{
    sc_vec2 ab = sc_v2_sub(b, a), ap = sc_v2_sub(p, a);
    double l2 = sc_v2_dot(ab, ab), t = l2 > 0 ? fmin(fmax(sc_v2_dot(ap, ab) / l2, 0), 1) : 0;
    return sc_v2_len(sc_v2_sub(ap, sc_v2_scale(ab, t)));
}

/* The hit rule of the classifiers (docs/trim-layout-baselines.md, "Hit"): a piece that may be
 * nearer to p than the current hit (its box is nearer than the hit's chord) is narrowed towards
 * p — keep the half whose chord is nearer — until its chord is no longer than its distance to p
 * (or shorter than eps). The chord is then a tangent approximation whose error is second order
 * in a length that is at most the distance, which is what the linear edge model of §3.5.4
 * needs; the end point nearer to p is the closest known point. The factor 1/2 keeps the rule
 * safe under Jacobians of anisotropy up to 1:4 on arcs of radius >= 3 px (1 gives max errors
 * of 0.18 on 3 px circles, 1/2 gives 0.11, 1/4 0.08 for one more evaluation). */
static double box_dist(sc_vec2 p, sc_vec2 a, sc_vec2 b)
{
    double dx = fmax(fmax(fmin(a.x, b.x) - p.x, p.x - fmax(a.x, b.x)), 0);
    double dy = fmax(fmax(fmin(a.y, b.y) - p.y, p.y - fmax(a.y, b.y)), 0);
    return hypot(dx, dy);
}

static void hit_refine(sc_trim_hit *hit, const piece *s, sc_vec2 p, double eps)
{
    sc_vec2 a = s->a, b = s->b;
    if (hit->has_boundary && box_dist(p, a, b) >= chord_dist(p, hit->seg_start, hit->seg_end))
        return;
    double ta = s->t0, tb = s->t1;
    for (;;) {
        double len = sc_v2_len(sc_v2_sub(b, a));
        if (len <= 0.5 * chord_dist(p, a, b) || len < eps)
            break;
        double tm = 0.5 * (ta + tb);
        sc_vec2 m = rq_eval(s->q, tm);
        hit->curve_evals++;
        if (chord_dist(p, a, m) <= chord_dist(p, m, b))
            b = m, tb = tm;
        else
            a = m, ta = tm;
    }
    if (hit->has_boundary && chord_dist(p, hit->seg_start, hit->seg_end) <= chord_dist(p, a, b))
        return;
    hit->has_boundary = 1;
    hit->seg_start = a, hit->seg_end = b;
    hit->closest = sc_v2_len(sc_v2_sub(p, a)) <= sc_v2_len(sc_v2_sub(p, b)) ? a : b;
}

/* The test's own copy of the curve bisection of [123] (sc_trim_segment_crosses semantics):
 * decide from the box when p leaves it in u, else halve t and keep the half whose v-range holds
 * p.v; a box below eps is decided by its chord. */
static int piece_crosses(const piece *s, sc_vec2 p, double eps, sc_trim_hit *hit)
{
    sc_vec2 a = s->a, b = s->b;
    double ta = s->t0, tb = s->t1;
    if (a.y > b.y) {
        sc_vec2 t = a;
        a = b, b = t;
        double tt = ta;
        ta = tb, tb = tt;
    }
    if (!(a.y <= p.y && p.y < b.y))
        return 0;
    for (;;) {
        if (p.x < fmin(a.x, b.x))
            return 1;
        if (p.x > fmax(a.x, b.x))
            return 0;
        if (fmax(fabs(b.x - a.x), b.y - a.y) < eps)
            return p.x < 0.5 * (a.x + b.x);
        double tm = 0.5 * (ta + tb);
        sc_vec2 m = rq_eval(s->q, tm);
        hit->curve_evals++;
        if (p.y < m.y)
            b = m, tb = tm;
        else
            a = m, ta = tm;
    }
}

/* ---- Random edges ------------------------------------------------------------------------ */

typedef enum edge_kind { EDGE_LINE, EDGE_CIRCLE, EDGE_RQUAD, EDGE_KINDS } edge_kind;
static const char *const edge_names[EDGE_KINDS] = {"line", "circle", "rational quadratic"};

/* A closed loop of rational quadratics in pixel space; elements [0, n_test) form the edge under
 * test, the others close the loop far (> 2 px) from every pixel the test samples. */
typedef struct edge {
    rquad el[6];
    int n, n_test;
    double min_radius; /* smallest radius of curvature of the tested edge, pixels */
} edge;

static rquad rq_line(sc_vec2 a, sc_vec2 b)
{
    return (rquad){{a, sc_v2_scale(sc_v2_add(a, b), 0.5), b}, {1, 1, 1}};
}

/* Smallest radius of curvature |C'|^3 / |C' x C''| over the arc, derivatives by central
 * differences on a fine grid (used only to select arcs, so approximate is enough). */
static double rq_min_radius(const rquad *q)
{
    double best = INFINITY, h = 1e-4;
    for (int k = 1; k < 250; ++k) {
        double t = k / 250.0;
        sc_vec2 m = rq_eval(q, t - h), c = rq_eval(q, t), p = rq_eval(q, t + h);
        sc_vec2 d1 = sc_v2_scale(sc_v2_sub(p, m), 0.5 / h);
        sc_vec2 d2 = sc_v2_scale(sc_v2_add(sc_v2_sub(p, sc_v2_scale(c, 2)), m), 1 / (h * h));
        double v = sc_v2_len(d1);
        best = fmin(best, v * v * v / fabs(sc_v2_cross(d1, d2)));
    }
    return best;
}

static void make_edge(edge *e, edge_kind kind, sc_rng *rng)
{
    memset(e, 0, sizeof *e);
    if (kind == EDGE_LINE) { /* long thin box: only the edge through the origin is near */
        double th = sc_rng_range(rng, 0, 2 * PI), L = 400, D = 200;
        sc_vec2 d = {cos(th), sin(th)}, n = {-d.y, d.x};
        sc_vec2 c[4] = {sc_v2_scale(d, -L), sc_v2_scale(d, L),
                        sc_v2_add(sc_v2_scale(d, L), sc_v2_scale(n, D)),
                        sc_v2_add(sc_v2_scale(d, -L), sc_v2_scale(n, D))};
        for (int i = 0; i < 4; ++i)
            e->el[i] = rq_line(c[i], c[(i + 1) % 4]);
        e->n = 4, e->n_test = 1, e->min_radius = INFINITY;
    } else if (kind == EDGE_CIRCLE) { /* four exact quarter arcs */
        double r = exp(sc_rng_range(rng, log(3.0), log(60.0))), ph = sc_rng_range(rng, 0, 2 * PI);
        sc_vec2 o = {sc_rng_range(rng, -1, 1), sc_rng_range(rng, -1, 1)};
        for (int i = 0; i < 4; ++i) {
            double a0 = ph + i * PI / 2, a1 = a0 + PI / 2, am = a0 + PI / 4;
            e->el[i] = (rquad){{sc_v2(o.x + r * cos(a0), o.y + r * sin(a0)),
                                sc_v2(o.x + r * sqrt(2.0) * cos(am), o.y + r * sqrt(2.0) * sin(am)),
                                sc_v2(o.x + r * cos(a1), o.y + r * sin(a1))},
                               {1, sqrt(0.5), 1}};
        }
        e->n = 4, e->n_test = 4, e->min_radius = r;
    } else { /* arc P0 P1 P2 with random weight, closed by its chord */
        double size = exp(sc_rng_range(rng, log(6.0), log(120.0)));
        rquad q;
        for (int i = 0; i < 3; ++i)
            q.P[i] = sc_v2(sc_rng_range(rng, -size, size), sc_rng_range(rng, -size, size));
        q.w[0] = q.w[2] = 1, q.w[1] = exp(sc_rng_range(rng, log(0.2), log(5.0)));
        e->el[0] = q, e->el[1] = rq_line(q.P[2], q.P[0]);
        e->min_radius = rq_min_radius(&q);
        e->n = 2, e->n_test = 1;
    }
}

static int edge_inside(const edge *e, sc_vec2 x)
{
    int k = 0;
    for (int i = 0; i < e->n; ++i)
        k += rq_crossings(&e->el[i], x);
    return k & 1;
}

/* Minimum distance from x to the closing elements [from, to) of the loop; they are straight
 * lines (rq_line), so the distance to their chord is exact. */
static double edge_dist(const edge *e, int from, int to, sc_vec2 x)
{
    double best = INFINITY;
    for (int i = from; i < to; ++i)
        best = fmin(best, chord_dist(x, e->el[i].P[0], e->el[i].P[2]));
    return best;
}

/* Random fragment Jacobian: rotation, anisotropic scale (ratio up to 4), shear, and a random
 * overall domain scale (1e-4 .. 1 domain units per pixel). */
static void random_jacobian(sc_rng *rng, double J[4])
{
    double s = exp(sc_rng_range(rng, log(1e-4), log(1.0)));
    double ratio = exp(sc_rng_range(rng, 0, log(4.0))), sh = sc_rng_range(rng, -0.5, 0.5);
    double th = sc_rng_range(rng, 0, 2 * PI), c = cos(th), sn = sin(th);
    double A[4] = {s, s * sh, 0, s / ratio}; /* upper triangular: scale + shear */
    if (sc_rng_uniform(rng) < 0.5)
        A[0] = s / ratio, A[3] = s;
    double R[4] = {c, -sn, sn, c};
    J[0] = R[0] * A[0] + R[1] * A[2], J[1] = R[0] * A[1] + R[1] * A[3];
    J[2] = R[2] * A[0] + R[3] * A[2], J[3] = R[2] * A[1] + R[3] * A[3];
}

static sc_vec2 map_point(const double J[4], sc_vec2 o, sc_vec2 q)
{
    return sc_v2(o.x + J[0] * q.x + J[1] * q.y, o.y + J[2] * q.x + J[3] * q.y);
}

static rquad map_rquad(const double J[4], sc_vec2 o, const rquad *q)
{
    rquad r = *q;
    for (int i = 0; i < 3; ++i)
        r.P[i] = map_point(J, o, q->P[i]);
    return r;
}

/* The loop's bi-monotonic pieces in the domain, as sc_trim_segments_build would split it. */
static int split_pieces(const rquad *els, int n, piece *out)
{
    int k = 0;
    for (int i = 0; i < n; ++i) {
        double t[6] = {0}, ex[4];
        int ne = rq_extrema(&els[i], ex), nt = 0;
        t[nt++] = 0;
        for (int j = 0; j < ne; ++j)
            t[nt++] = ex[j];
        t[nt++] = 1;
        for (int j = 0; j + 1 < nt; ++j)
            if (t[j + 1] > t[j])
                out[k++] =
                    (piece){&els[i], t[j], t[j + 1], rq_eval(&els[i], t[j]), rq_eval(&els[i], t[j + 1])};
    }
    return k;
}

#define SS 32 /* supersampling grid per pixel axis */

typedef struct err_stats {
    double sum, max;
    int n, worst_seed;
    long evals; /* curve evaluations the hits cost, summed over the pixels */
} err_stats;

/* Where the hit comes from: the test's own bisection, the curve-list, double-binary and kd
 * classifiers on their serialised words, and segment.c's sc_trim_segment_crosses. The
 * classifiers narrow the nearest pieces they know towards p (docs/trim-layout-baselines.md,
 * "Hit"); segment.c keeps the last bisection box and is reported, not asserted. */
enum { SRC_OWN, SRC_CURVE_LIST, SRC_DOUBLE_BINARY, SRC_KD, SRC_SEGMENT, SRC_COUNT };
static const char *const src_names[SRC_COUNT] = {"own bisection", "curve-list", "double-binary", "kd",
                                                 "segment_crosses"};

static void stats_add(err_stats *st, double err, int seed, const sc_trim_hit *h)
{
    st->sum += err, st->n++, st->evals += h->curve_evals;
    if (err > st->max)
        st->max = err, st->worst_seed = seed;
}

/* The loop as a face of rational quadratic NURBS curves, for the library's segment builder. */
static void edge_face(const edge *de, sc_face *f)
{
    memset(f, 0, sizeof *f);
    f->entity = -1;
    sc_nurbs_curve *c = calloc((size_t)de->n, sizeof *c);
    assert_non_null(c);
    for (int i = 0; i < de->n; ++i) {
        assert_int_equal(sc_nurbs_curve_init(&c[i], 2, 3, 2), SC_OK);
        for (int k = 0; k < 6; ++k)
            c[i].knots[k] = k < 3 ? 0 : 1;
        for (int k = 0; k < 3; ++k)
            c[i].ctrl[2 * k] = de->el[i].P[k].x, c[i].ctrl[2 * k + 1] = de->el[i].P[k].y,
                          c[i].weights[k] = de->el[i].w[k];
    }
    sc_trim_loop loop = {.n_curves = de->n, .curves = c, .outer = 1};
    assert_int_equal(sc_face_add_loop(f, &loop), SC_OK);
}

/* The boundary search radius (partition.h) changes nothing that is used: within
 * sc_trim_coverage_radius(J) the coverage equals the unlimited search's (coverage.h argues
 * why), and radius 0 gives the same parity without any boundary. The same for the pixel 3 px
 * further along its x axis, which mostly lies beyond the radius from the edge: there the
 * limited search finds nothing and the coverage must be as binary as the unlimited one's. */
static void check_radius(const sc_trim_buffer *b, sc_vec2 p, const double J[4],
                         const sc_coverage_table *table, const sc_trim_hit *unlimited, int seed)
{
    sc_trim_buffer one = *b;
    uint32_t off = 0;
    one.face_offset = &off, one.n_faces = 1;
    double want = sc_trim_coverage(unlimited, p, J, table);
    sc_trim_hit hr = sc_trim_classify_within(&one, 0, p, sc_trim_coverage_radius(J));
    sc_trim_hit h0 = sc_trim_classify_within(&one, 0, p, 0.0);
    if (hr.inside != unlimited->inside || sc_trim_coverage(&hr, p, J, table) != want)
        fail_msg("seed %d %s: coverage %.9g within the coverage radius, %.9g unlimited", seed,
                 sc_trim_method_name(b->method), sc_trim_coverage(&hr, p, J, table), want);
    if (h0.inside != unlimited->inside || h0.has_boundary)
        fail_msg("seed %d %s: radius 0 gives inside %d boundary %d (unlimited: inside %d)", seed,
                 sc_trim_method_name(b->method), h0.inside, h0.has_boundary, unlimited->inside);
    /* the pixel 3 px further along its x axis */
    sc_vec2 far = sc_v2(p.x + 3 * J[0], p.y + 3 * J[2]);
    sc_trim_hit hu = sc_trim_classify(&one, 0, far);
    sc_trim_hit hf = sc_trim_classify_within(&one, 0, far, sc_trim_coverage_radius(J));
    if (hf.inside != hu.inside ||
        sc_trim_coverage(&hf, far, J, table) != sc_trim_coverage(&hu, far, J, table))
        fail_msg("seed %d %s: coverage 3 px away %.9g within the radius, %.9g unlimited", seed,
                 sc_trim_method_name(b->method), sc_trim_coverage(&hf, far, J, table),
                 sc_trim_coverage(&hu, far, J, table));
}

/* For each edge kind: many edges x Jacobians x pixels whose footprint straddles the edge. */
static void run_kind(edge_kind kind, int n_pixels, err_stats st[SRC_COUNT], const sc_coverage_table *table)
{
    memset(st, 0, SRC_COUNT * sizeof *st);
    for (int trial = 0; st[SRC_OWN].n < n_pixels; ++trial) {
        int seed = 1000 * (int)kind + trial + 1;
        sc_rng rng = {0x9E3779B97F4A7C15ull ^ (uint64_t)seed * 0x100000001B3ull};
        edge e;
        make_edge(&e, kind, &rng);
        if (e.min_radius < 3.0)
            continue;
        double J[4];
        random_jacobian(&rng, J);
        sc_vec2 o = {sc_rng_range(&rng, -5, 5), sc_rng_range(&rng, -5, 5)};
        edge de = e; /* the same loop in the domain */
        for (int i = 0; i < e.n; ++i)
            de.el[i] = map_rquad(J, o, &e.el[i]);
        piece pcs[6 * 5];
        int np = split_pieces(de.el, de.n, pcs);
        sc_face face;
        edge_face(&de, &face);
        sc_trim_segment *segs = NULL;
        int nseg = 0;
        sc_error err = {0};
        if (sc_trim_segments_build(&face, &segs, &nseg, &err) != SC_OK)
            fail_msg("seed %d: %s", seed, err.message);
        sc_trim_buffer bufs[3] = {
            {.method = SC_TRIM_CURVE_LIST}, {.method = SC_TRIM_DOUBLE_BINARY}, {.method = SC_TRIM_KD}};
        assert_int_equal(sc_trim_curve_list_serialize(segs, nseg, &face, NULL, &bufs[0], &err), SC_OK);
        assert_int_equal(sc_trim_double_binary_serialize(segs, nseg, &face, NULL, &bufs[1], &err), SC_OK);
        assert_int_equal(sc_trim_kd_serialize(segs, nseg, &face, NULL, &bufs[2], &err), SC_OK);
        for (int k = 0; k < 8; ++k) {
            /* pixel centre within 1.2 px of a random point of the tested edge */
            int el = (int)(sc_rng_uniform(&rng) * e.n_test);
            double t = e.n_test == 1 ? sc_rng_range(&rng, 0.05, 0.95) : sc_rng_uniform(&rng);
            sc_vec2 q = sc_v2_add(rq_eval(&e.el[el], t),
                                  sc_v2(sc_rng_range(&rng, -1.2, 1.2), sc_rng_range(&rng, -1.2, 1.2)));
            if (e.n > e.n_test && edge_dist(&e, e.n_test, e.n, q) < 2.0)
                continue; /* footprint would touch a second curve */
            int in = 0;
            for (int i = 0; i < SS; ++i)
                for (int j = 0; j < SS; ++j) {
                    sc_vec2 off = {(i + 0.5) / SS - 0.5, (j + 0.5) / SS - 0.5};
                    in += edge_inside(&de, map_point(J, o, sc_v2_add(q, off)));
                }
            if (in == 0 || in == SS * SS)
                continue; /* footprint does not touch the edge */
            double truth = (double)in / (SS * SS);
            sc_vec2 p = map_point(J, o, q);
            sc_trim_hit hit = {0};
            int parity = 0;
            double dom_size = fmax(fabs(J[0]) + fabs(J[1]), fabs(J[2]) + fabs(J[3])) * 400;
            for (int i = 0; i < np; ++i) {
                parity ^= piece_crosses(&pcs[i], p, 1e-7 * dom_size, &hit);
                hit_refine(&hit, &pcs[i], p, 1e-7 * dom_size);
            }
            hit.inside = parity;
            if (hit.inside != edge_inside(&de, p))
                fail_msg("seed %d: bisection parity %d disagrees with exact classification", seed, parity);
            stats_add(&st[SRC_OWN], fabs(sc_trim_coverage(&hit, p, J, table) - truth), seed, &hit);
            sc_trim_hit hl = sc_trim_curve_list_classify(bufs[0].words, 0, p, SC_TRIM_RADIUS_UNLIMITED);
            sc_trim_hit hd = sc_trim_double_binary_classify(bufs[1].words, 0, p, SC_TRIM_RADIUS_UNLIMITED);
            sc_trim_hit hk = sc_trim_kd_classify(bufs[2].words, 0, p, SC_TRIM_RADIUS_UNLIMITED);
            const sc_trim_hit unlimited[3] = {hl, hd, hk};
            for (int m = 0; m < 3; ++m)
                check_radius(&bufs[m], p, J, table, &unlimited[m], seed);
            sc_trim_hit hs = {0};
            for (int i = 0; i < nseg; ++i)
                hs.inside ^= sc_trim_segment_crosses(&segs[i], p, 1e-7 * dom_size, &hs);
            stats_add(&st[SRC_CURVE_LIST], fabs(sc_trim_coverage(&hl, p, J, table) - truth), seed, &hl);
            stats_add(&st[SRC_DOUBLE_BINARY], fabs(sc_trim_coverage(&hd, p, J, table) - truth), seed, &hd);
            stats_add(&st[SRC_KD], fabs(sc_trim_coverage(&hk, p, J, table) - truth), seed, &hk);
            stats_add(&st[SRC_SEGMENT], fabs(sc_trim_coverage(&hs, p, J, table) - truth), seed, &hs);
        }
        free(bufs[0].words);
        free(bufs[1].words);
        free(bufs[2].words);
        sc_trim_segments_free(segs, nseg);
        sc_face_free(&face);
    }
}

/* Mean absolute error <= 0.03 and max <= 0.15 over pixels touching one curve (the lead's
 * acceptance). The ground truth carries up to ~1/32 of quantisation per axis-aligned edge. */
static void test_coverage_vs_supersampling(void **state)
{
    (void)state;
    sc_coverage_table table;
    assert_int_equal(sc_coverage_table_init(&table, NULL, NULL), SC_OK);
    err_stats all[SRC_COUNT] = {{0}};
    for (int k = 0; k < EDGE_KINDS; ++k) {
        err_stats st[SRC_COUNT];
        run_kind((edge_kind)k, 3000, st, &table);
        for (int s = 0; s < SRC_COUNT; ++s) {
            print_message("coverage %-18s hits %-15s: %d pixels, mean |err| %.4f, max |err| %.4f (seed %d)\n",
                          edge_names[k], src_names[s], st[s].n, st[s].sum / st[s].n, st[s].max,
                          st[s].worst_seed);
            all[s].sum += st[s].sum, all[s].n += st[s].n, all[s].evals += st[s].evals,
                all[s].max = fmax(all[s].max, st[s].max);
        }
    }
    for (int s = 0; s < SRC_COUNT; ++s)
        print_message("coverage all kinds         hits %-15s: %d pixels, mean |err| %.4f, max |err| %.4f, "
                      "%.2f curve evaluations per pixel\n",
                      src_names[s], all[s].n, all[s].sum / all[s].n, all[s].max,
                      (double)all[s].evals / all[s].n);
    sc_coverage_table_free(&table);
    /* Asserted for the test's own bisection and the three classifiers; segment.c's last-box
     * hits are reported only. */
    for (int s = SRC_OWN; s <= SRC_KD; ++s) {
        assert_true(all[s].sum / all[s].n <= 0.03);
        assert_true(all[s].max <= 0.15);
    }
}

/* The closed-form half-plane area equals a 256x256 midpoint count of the unit pixel (error of
 * the count <= ~2/256 for a straight edge), and the table's bilinear lookup stays within 0.01 of
 * it: a wrong ramp or a wrong angle reduction breaks the first, a wrong node map the second. */
static void test_table_matches_area(void **state)
{
    (void)state;
    sc_coverage_table t;
    assert_int_equal(sc_coverage_table_init(&t, NULL, NULL), SC_OK);
    assert_int_equal(t.n_angles, SC_COVERAGE_DEFAULT_ANGLES);
    assert_int_equal(t.n_dist, SC_COVERAGE_DEFAULT_DISTANCES);
    sc_rng rng = {777};
    double max_lookup = 0;
    for (int k = 0; k < 200; ++k) {
        double d = sc_rng_range(&rng, -1.2, 1.2), alpha = sc_rng_range(&rng, -PI, PI);
        double nx = cos(alpha), ny = sin(alpha);
        int in = 0, N = 256;
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j)
                in += nx * ((i + 0.5) / N - 0.5) + ny * ((j + 0.5) / N - 0.5) < d;
        double area = (double)in / (N * N);
        if (fabs(sc_coverage_exact(d, alpha) - area) > 4.0 / N)
            fail_msg("seed 777 case %d: exact %.6f vs counted %.6f (d %.4f alpha %.4f)", k,
                     sc_coverage_exact(d, alpha), area, d, alpha);
        sc_assert_near(sc_coverage_exact(d, alpha) + sc_coverage_exact(-d, alpha), 1.0, 1e-12);
        double reduced = atan2(fmin(fabs(nx), fabs(ny)), fmax(fabs(nx), fabs(ny)));
        max_lookup = fmax(max_lookup, fabs(sc_coverage_table_lookup(&t, d, reduced) - area));
    }
    print_message("table: max |lookup - area| = %.4f\n", max_lookup);
    assert_true(max_lookup <= 0.01);
    sc_coverage_table_free(&t);
    sc_coverage_table_free(&t); /* zeroed: freeing twice is harmless */
    sc_coverage_table_free(NULL);
    sc_error err = {0};
    assert_int_equal(sc_coverage_table_init(&t, &(sc_coverage_table_desc){.n_angles = 1}, &err),
                     SC_ERR_INVALID);
    assert_null(t.data);
}

/* Without a boundary, with a singular Jacobian or a degenerate line the estimate falls back to
 * the binary classification instead of producing NaN. */
static void test_degenerate_hits(void **state)
{
    (void)state;
    sc_coverage_table t;
    assert_int_equal(sc_coverage_table_init(&t, NULL, NULL), SC_OK);
    const double J[4] = {0.01, 0, 0, 0.01}, S[4] = {1, 2, 2, 4}, N[4] = {NAN, 0, 0, 1};
    sc_vec2 p = {0.5, 0.5};
    sc_trim_hit none = {.inside = 1};
    assert_true(sc_trim_coverage(&none, p, J, &t) == 1.0);
    sc_trim_hit h = {.inside = 0,
                     .has_boundary = 1,
                     .closest = {0.5, 0.5},
                     .seg_start = {0.4, 0.5},
                     .seg_end = {0.6, 0.5}};
    assert_true(sc_trim_coverage(&h, p, S, &t) == 0.0);
    assert_true(sc_trim_coverage(&h, p, N, &t) == 0.0);
    sc_assert_near(sc_trim_coverage(&h, p, J, &t), 0.5, 1e-6); /* centre on the edge */
    h.seg_start = h.seg_end = sc_v2(0.5, 0.5);                 /* no direction, no offset */
    assert_true(sc_trim_coverage(&h, p, J, &t) == 0.0);
    h.closest = sc_v2(0.5, 0.502); /* no direction: edge through c facing the centre, 0.2 px */
    sc_assert_near(sc_trim_coverage(&h, p, J, &t), 1 - 0.7, 1e-6);
    sc_coverage_table_free(&t);
}

/* The line through the hit's piece counts only near the piece: with J = 0.01 * I, a horizontal
 * piece 0.2 px above the centre, ending 3 px left of it (beyond a corner whose other side the
 * hit did not keep), is at least 3 - 1 px away: the pixel is fully on its side (inside: 1). A
 * piece ending 0.5 px left keeps the line's 0.2 px (an axis-aligned line: 0.5 + 0.2), like a
 * piece abreast of the centre. */
static void test_piece_ends(void **state)
{
    (void)state;
    sc_coverage_table t;
    assert_int_equal(sc_coverage_table_init(&t, NULL, NULL), SC_OK);
    const double J[4] = {0.01, 0, 0, 0.01};
    sc_vec2 p = {0.5, 0.5};
    sc_trim_hit h = {.inside = 1,
                     .has_boundary = 1,
                     .closest = {0.47, 0.502},
                     .seg_start = {0.4, 0.502},
                     .seg_end = {0.47, 0.502}};
    assert_true(sc_trim_coverage(&h, p, J, &t) == 1.0);
    h.closest = h.seg_end = sc_v2(0.495, 0.502);
    sc_assert_near(sc_trim_coverage(&h, p, J, &t), 0.7, 1e-6);
    h.seg_end = sc_v2(0.6, 0.502);
    sc_assert_near(sc_trim_coverage(&h, p, J, &t), 0.7, 1e-6);
    sc_coverage_table_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_matches_area),
        cmocka_unit_test(test_degenerate_hits),
        cmocka_unit_test(test_piece_ends),
        cmocka_unit_test(test_coverage_vs_supersampling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
