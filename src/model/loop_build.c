/* Format-independent trim-loop building (loop_build.h), shared by the IGES and STEP readers:
 * parameter-space curves of model-space edges and the closing of loops in a surface's domain.
 *
 * Loops are oriented by model-space distances, unwrapped across seams, bridged along poles;
 * gaps <= tolerance are snapped, gaps <= 1 % of the domain diagonal (or within the file's
 * vertex tolerance in model space, lb->vertex_slack) closed by a line, larger ones are an error. A loop
 * crossing the seam of a closed surface is kept continuous (reaching out of the domain by less than a period)
 * and duplicated one period over (even-odd rule). A loop that comes back whole periods off (it winds around a
 * cone-like surface) is closed along the surface's (near) pole at the junction nearest to it. */
#include "model/loop_build.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/curve_list.h"
#include "model/fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sc_loop_builder_init(sc_loop_builder *lb, sc_nurbs_surface *s, double tol)
{
    memset(lb, 0, sizeof *lb);
    lb->s = *s;
    memset(s, 0, sizeof *s);
    lb->tol = tol;
    /* The ratio of domain size to model size of the surface maps the model tolerance into the
     * parameter domain. */
    double u0, u1, v0, v1, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY},
                           d = 0;
    sc_nurbs_surface_domain(&lb->s, &u0, &u1, &v0, &v1);
    for (int i = 0; i < lb->s.n_u * lb->s.n_v; ++i)
        for (int k = 0; k < 3; ++k)
            lo[k] = fmin(lo[k], lb->s.ctrl[3 * i + k]), hi[k] = fmax(hi[k], lb->s.ctrl[3 * i + k]);
    for (int k = 0; k < 3; ++k)
        d += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    double model = sqrt(d), t = model > 0 ? tol * hypot(u1 - u0, v1 - v0) / model : tol;
    lb->tol_uv = isfinite(t) && t > 0 ? t : tol; /* a corrupt net (infinite extent) keeps tol */
}

static sc_status plane_patch(sc_loop_builder *lb, double u0, double u1, double v0, double v1)
{
    if (!(u1 > u0) || !(v1 > v0))
        return SC_ERR_INVALID;
    sc_nurbs_surface_free(&lb->s); /* a provisional patch may exist */
    sc_status st = sc_nurbs_surface_init(&lb->s, 1, 1, 2, 2);
    if (st != SC_OK)
        return st;
    const double u[2] = {u0, u1}, v[2] = {v0, v1};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
            for (int k = 0; k < 3; ++k)
                lb->s.ctrl[3 * (2 * j + i) + k] = lb->origin[k] + u[i] * lb->ex[k] + v[j] * lb->ey[k];
    lb->s.knots_u[0] = lb->s.knots_u[1] = u0, lb->s.knots_u[2] = lb->s.knots_u[3] = u1;
    lb->s.knots_v[0] = lb->s.knots_v[1] = v0, lb->s.knots_v[2] = lb->s.knots_v[3] = v1;
    return SC_OK;
}

sc_status sc_loop_builder_init_plane(sc_loop_builder *lb, const double origin[3], const double ex[3],
                                     const double ey[3], double tol)
{
    memset(lb, 0, sizeof *lb);
    lb->plane = 1;
    memcpy(lb->origin, origin, sizeof lb->origin);
    memcpy(lb->ex, ex, sizeof lb->ex);
    memcpy(lb->ey, ey, sizeof lb->ey);
    lb->tol = tol;
    lb->tol_uv = tol; /* the frame is unit-speed */
    /* A provisional domain while loops are chained (the gap limit needs a diagonal). */
    double size = tol * 1e6;
    return plane_patch(lb, -size, size, -size, size);
}

void sc_loop_builder_free(sc_loop_builder *lb)
{
    sc_nurbs_surface_free(&lb->s);
    memset(lb, 0, sizeof *lb);
}

/* Parameters of model-space point p in a plane's frame (exact for points on the plane; the
 * frame may be sheared by a transform, hence the 2x2 normal equations). */
static void plane_coords(const sc_loop_builder *lb, const double *p, double uv[2])
{
    double d[3] = {p[0] - lb->origin[0], p[1] - lb->origin[1], p[2] - lb->origin[2]};
    double a = 0, bb = 0, c = 0, ru = 0, rv = 0;
    for (int k = 0; k < 3; ++k) {
        a += lb->ex[k] * lb->ex[k], bb += lb->ex[k] * lb->ey[k], c += lb->ey[k] * lb->ey[k];
        ru += d[k] * lb->ex[k], rv += d[k] * lb->ey[k];
    }
    double det = a * c - bb * bb;
    uv[0] = (c * ru - bb * rv) / det;
    uv[1] = (a * rv - bb * ru) / det;
}

sc_status sc_loop_pcurve(sc_loop_builder *lb, const sc_nurbs_curve *c3, sc_nurbs_curve *out, sc_error *err)
{
    if (lb->plane) {
        /* The frame coordinates are an affine function of the point, and affine maps carry a
         * rational curve to the curve of the mapped control points with the same weights. */
        if (sc_nurbs_curve_init(out, c3->degree, c3->n_ctrl, 2) != SC_OK)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
        memcpy(out->knots, c3->knots, sizeof(double) * (size_t)(c3->n_ctrl + c3->degree + 1));
        memcpy(out->weights, c3->weights, sizeof(double) * (size_t)c3->n_ctrl);
        for (int i = 0; i < c3->n_ctrl; ++i)
            plane_coords(lb, c3->ctrl + 3 * i, out->ctrl + 2 * i);
        return SC_OK;
    }
    /* Exported model-space curves are often only near the surface (to the exporter's own
     * tolerance, which can exceed ours): the tolerance is loosened in at most four steps up to
     * 1e4 x tol (1e-2 of the model size for the default tol; 6-digit exports) before the curve
     * is rejected. A non-finite tolerance is not tried at all. */
    if (!(lb->tol > 0) || !isfinite(lb->tol))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "trim tolerance %g is not a positive number",
                            lb->tol);
    double loosest = isfinite(1e4 * lb->tol) ? 1e4 * lb->tol : lb->tol, tol_met;
    if (sc_pcurve_fit_loosened(&lb->s, c3, lb->tol, loosest, out, NULL, &tol_met, err) != SC_OK)
        return SC_ERR_INVALID;
    lb->loosened_fits += tol_met > lb->tol;
    return SC_OK;
}

static void curve_ends(const sc_nurbs_curve *c, double a[2], double b[2])
{
    double t0, t1;
    sc_nurbs_curve_domain(c, &t0, &t1);
    sc_nurbs_curve_eval(c, t0, a);
    sc_nurbs_curve_eval(c, t1, b);
}

static double dist2(const double a[2], const double b[2])
{
    return hypot(a[0] - b[0], a[1] - b[1]);
}

static void free_curve_array(sc_nurbs_curve *c, int n)
{
    for (int i = 0; i < n; ++i)
        sc_nurbs_curve_free(&c[i]);
    free(c);
}

/* Surface point at uv; in a closed direction (lb->period) uv is first wrapped into the domain,
 * so that curves already moved by whole periods evaluate where they lie on the surface
 * (clamping would put them on the seam). */
static void eval_wrapped(const sc_loop_builder *lb, const double uv[2], double p[3])
{
    double u0, u1, v0, v1, w[2] = {uv[0], uv[1]};
    sc_nurbs_surface_domain(&lb->s, &u0, &u1, &v0, &v1);
    const double lo[2] = {u0, v0}, hi[2] = {u1, v1};
    for (int k = 0; k < 2; ++k)
        if (lb->period[k] > 0 && isfinite(w[k]) && (w[k] < lo[k] || w[k] > hi[k]))
            w[k] -= lb->period[k] * floor((w[k] - lo[k]) / lb->period[k]);
    sc_nurbs_surface_eval(&lb->s, w[0], w[1], p);
}

static double surface_dist(sc_loop_builder *lb, const double a[2], const double b[2])
{
    double p[3], q[3];
    eval_wrapped(lb, a, p);
    eval_wrapped(lb, b, q);
    return hypot(hypot(p[0] - q[0], p[1] - q[1]), p[2] - q[2]);
}

static void shift_curve(sc_nurbs_curve *c, int k, double d)
{
    for (int i = 0; i < c->n_ctrl; ++i)
        c->ctrl[2 * i + k] += d;
}

/* How far the straight parameter-space bridge a-b strays from S(a) in model space: zero when
 * it runs along a pole (e.g. the apex of a cone), where closing the loop with it is exact. */
static double bridge_extent(sc_loop_builder *lb, const double a[2], const double b[2])
{
    double e = 0;
    for (int k = 1; k <= 8; ++k) {
        double m[2] = {a[0] + (b[0] - a[0]) * k / 8, a[1] + (b[1] - a[1]) * k / 8};
        e = fmax(e, surface_dist(lb, a, m));
    }
    return e;
}

static int bridge_is_degenerate(sc_loop_builder *lb, const double a[2], const double b[2])
{
    return bridge_extent(lb, a, b) <= 10 * lb->tol;
}

/* Whether the bridge a-b runs along an iso-parameter line (u or v the same at both ends): the
 * edge an export left out along a surface's natural boundary or a ruling (trj3_s1-al-214.stp:
 * two arcs of a tube whose straight sides were not written). A straight iso-line is a curve of
 * the surface, so bridging it keeps the face on its surface whatever the gap. */
static int bridge_is_iso(const double a[2], const double b[2], double diag)
{
    return fabs(a[0] - b[0]) <= 1e-9 * diag || fabs(a[1] - b[1]) <= 1e-9 * diag;
}

/* Whether the surface's opposite boundaries in direction k meet (a seam), to 100 times the
 * tolerance: exporters write "2 pi" as 6.28318, which leaves a sliver no loop goes around. */
static int nearly_closed(sc_loop_builder *lb, int k)
{
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&lb->s, &u0, &u1, &v0, &v1);
    for (int i = 0; i <= 8; ++i) {
        double a[2], b[2];
        if (k == 0)
            a[0] = u0, b[0] = u1, a[1] = b[1] = v0 + (v1 - v0) * i / 8;
        else
            a[1] = v0, b[1] = v1, a[0] = b[0] = u0 + (u1 - u0) * i / 8;
        if (surface_dist(lb, a, b) > 100 * lb->tol)
            return 0;
    }
    return 1;
}

/* A loop on a closed surface that crosses the seam reaches beyond the domain (by less than a
 * period, it is centred). Its copy shifted by one period covers the part of the face beyond
 * the seam; under the even-odd rule the two together classify every domain point as the face
 * does. (Splitting the curves at the seam would keep them inside the domain; the copy is
 * exact and needs no root finding.) A loop across both seams of a torus (bug28414: a patch
 * around the corner of the domain) has a part beyond each seam and one beyond both: three
 * copies, shifted in u, in v, and in both. copies[0..2] get them (n_curves 0: none). */
static sc_status seam_copies(sc_loop_builder *lb, const sc_trim_loop *loop, const double period[2],
                             sc_trim_loop copies[3])
{
    double lo[2], hi[2], box[2][2] = {{INFINITY, -INFINITY}, {INFINITY, -INFINITY}};
    sc_nurbs_surface_domain(&lb->s, &lo[0], &hi[0], &lo[1], &hi[1]);
    for (int i = 0; i < loop->n_curves; ++i)
        for (int j = 0; j < loop->curves[i].n_ctrl; ++j)
            for (int k = 0; k < 2; ++k) {
                double x = loop->curves[i].ctrl[2 * j + k];
                box[k][0] = fmin(box[k][0], x), box[k][1] = fmax(box[k][1], x);
            }
    double shift[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        if (!(period[k] > 0))
            continue;
        if (box[k][1] > hi[k] + lb->tol_uv)
            shift[k] = -period[k];
        else if (box[k][0] < lo[k] - lb->tol_uv)
            shift[k] = period[k];
    }
    /* mask bit k: shifted in direction k. */
    for (int mask = 1; mask < 4; ++mask) {
        if (((mask & 1) && shift[0] == 0) || ((mask & 2) && shift[1] == 0))
            continue;
        sc_trim_loop *copy = &copies[mask - 1];
        copy->outer = loop->outer;
        copy->curves = sc_calloc((size_t)loop->n_curves, sizeof *copy->curves);
        if (!copy->curves)
            return SC_ERR_NOMEM;
        for (int i = 0; i < loop->n_curves; ++i) {
            if (sc_nurbs_curve_copy(&copy->curves[i], &loop->curves[i]) != SC_OK)
                return SC_ERR_NOMEM;
            copy->n_curves++;
            for (int k = 0; k < 2; ++k)
                if (mask & (1 << k))
                    shift_curve(&copy->curves[i], k, shift[k]);
        }
    }
    return SC_OK;
}

/* How many whole periods in direction k the end of the loop l[0..n-1] lies off its start
 * (0 when it closes, or when the rest is more than a repairable gap). */
static double winding(const sc_curve_list *l, int n, int k, const double period[2], double diag, double a0[2],
                      double bl[2])
{
    double b0[2], al[2];
    curve_ends(&l->c[0], a0, b0);
    curve_ends(&l->c[n - 1], al, bl);
    double off = bl[k] - a0[k], m = round(off / period[k]);
    return fabs(off - m * period[k]) > SC_LOOP_MAX_GAP_FRACTION * diag ? 0 : m;
}

/* Twice the signed area of the closed polygon through 16 points of each curve of l[0..n-1]
 * (the junctions joined straight): positive when the loop runs counterclockwise. */
static double signed_area(const sc_curve_list *l, int n)
{
    double a = 0, first[2], prev[2];
    for (int i = 0; i < n; ++i) {
        double t0, t1;
        sc_nurbs_curve_domain(&l->c[i], &t0, &t1);
        for (int j = 0; j <= 16; ++j) {
            double q[2];
            sc_nurbs_curve_eval(&l->c[i], t0 + (t1 - t0) * j / 16, q);
            if (i == 0 && j == 0)
                memcpy(first, q, sizeof q);
            else
                a += prev[0] * q[1] - q[0] * prev[1];
            memcpy(prev, q, sizeof q);
        }
    }
    return a + prev[0] * first[1] - first[0] * prev[1];
}

/* A loop whose curves meet across poles only (two meridians of a sphere, bridged along both
 * poles) can run on either side of the seam: from junction j on, its curves may lie a period
 * to the left or to the right, and each choice bounds a different face (a 90 or a 270 degree
 * lune). Where the direction of the loop is known (lb->orientation) and the loop as built runs
 * the other way, the curves from j on move by the period that gives the direction the file
 * states, the smaller region where both do (trj3_s1-ct-203.stp, #1677). */
static void orient_across_poles(sc_loop_builder *lb, sc_curve_list *l, int n, int j, const double period[2])
{
    double a0[2], b0[2], al[2], bl[2];
    curve_ends(&l->c[0], a0, b0);
    curve_ends(&l->c[n - 1], al, bl);
    if (!(dist2(bl, a0) <= lb->tol_uv) && !bridge_is_degenerate(lb, bl, a0))
        return; /* the loop does not close across a pole as well */
    double area = signed_area(l, n);
    if (!(area * lb->orientation < 0))
        return;
    for (int k = 0; k < 2; ++k) {
        if (!(period[k] > 0))
            continue;
        double best = INFINITY, best_shift = 0;
        for (int s = -1; s <= 1; s += 2) {
            for (int i = j; i < n; ++i)
                shift_curve(&l->c[i], k, s * period[k]);
            double a = signed_area(l, n);
            if (a * lb->orientation > 0 && fabs(a) < best)
                best = fabs(a), best_shift = s * period[k];
            for (int i = j; i < n; ++i)
                shift_curve(&l->c[i], k, -s * period[k]);
        }
        if (best_shift != 0) {
            for (int i = j; i < n; ++i)
                shift_curve(&l->c[i], k, best_shift);
            return;
        }
    }
}

/* Orients and closes the loop (see the file comment) and adds it to the face. l is consumed.
 * Orientation is decided in model space, where poles and seams do not separate points that
 * belong together; then curves on a closed surface are moved by whole periods so that each
 * starts where the previous one ended. */
static sc_status finish_loop(sc_loop_builder *lb, sc_curve_list *l, int outer, sc_face *face, sc_error *err)
{
    int n = l->n;
    if (n == 0)
        return SC_OK;
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&lb->s, &u0, &u1, &v0, &v1);
    double diag = hypot(u1 - u0, v1 - v0), period[2] = {0, 0};
    if (!lb->plane)
        for (int k = 0; k < 2; ++k)
            period[k] = nearly_closed(lb, k) ? (k ? v1 - v0 : u1 - u0) : 0;
    memcpy(lb->period, period, sizeof period);
    if (n > 1) {
        double a0[2], b0[2], a1[2], b1[2];
        curve_ends(&l->c[0], a0, b0);
        curve_ends(&l->c[1], a1, b1);
        /* A curve that already chains within the tolerance keeps the direction it was given,
         * and so does a closed one (a full circle ends where it starts): for them distances
         * cannot decide (two meridians between a sphere's poles chain either way), rounding
         * would, at random. */
        double keep = fmin(surface_dist(lb, b0, a1), surface_dist(lb, b0, b1));
        double flip = fmin(surface_dist(lb, a0, a1), surface_dist(lb, a0, b1));
        if (flip < keep && !(keep <= lb->tol) && !(surface_dist(lb, a0, b0) <= lb->tol))
            sc_nurbs_curve_reverse(&l->c[0]);
    }
    int pole_junction = -1; /* the first junction bridged along a pole, where no period applied */
    for (int i = 1; i < n; ++i) {
        double pa[2], pb[2], ca[2], cb[2];
        curve_ends(&l->c[i - 1], pa, pb);
        curve_ends(&l->c[i], ca, cb);
        if (surface_dist(lb, pb, cb) < surface_dist(lb, pb, ca) && !(surface_dist(lb, pb, ca) <= lb->tol) &&
            !(surface_dist(lb, ca, cb) <= lb->tol)) {
            sc_nurbs_curve_reverse(&l->c[i]);
            memcpy(ca, cb, sizeof ca);
        }
        /* Across a pole the loop runs along the degenerate edge: no period applies there. */
        if (dist2(pb, ca) <= lb->tol_uv)
            continue;
        if (bridge_is_degenerate(lb, pb, ca)) {
            if (pole_junction < 0)
                pole_junction = i;
            continue;
        }
        for (int k = 0; k < 2; ++k)
            if (period[k] > 0)
                shift_curve(&l->c[i], k, -period[k] * round((ca[k] - pb[k]) / period[k]));
    }
    if (pole_junction > 0 && lb->orientation != 0)
        orient_across_poles(lb, l, n, pole_junction, period);
    /* A loop that comes back whole periods off winds around the surface; on a surface with a
     * pole (a cone's apex) the face boundary then runs along the pole: the curves after the
     * first junction that lies on a pole move by those periods and the pole is bridged. */
    int winding_pole = -1; /* junction bridged along a (near) pole */
    for (int k = 0; k < 2 && n > 1; ++k) {
        if (!(period[k] > 0))
            continue;
        double a0[2], bl[2], m = winding(l, n, k, period, diag, a0, bl);
        if (m == 0)
            continue;
        /* The junction nearest to a pole; exports round apexes off the axis (6-digit data),
         * so "near" is up to the loosest fit tolerance, 1e4 times the trim tolerance. j = n is
         * the closing junction (last curve to first): a loop that starts at the pole
         * (trj6_k1-ec-214.stp: a dome's seam, its rim, the seam back) is bridged there and
         * nothing moves. */
        int best = -1;
        double best_e = 1e4 * lb->tol;
        for (int j = 1; j <= n; ++j) {
            double q[2], qe[2], cand[2];
            curve_ends(&l->c[j - 1], qe, q);
            memcpy(cand, q, sizeof cand);
            cand[k] -= m * period[k];
            double e = bridge_extent(lb, q, cand);
            if (e <= best_e)
                best = j, best_e = e;
        }
        for (int i = best; best > 0 && i < n; ++i)
            shift_curve(&l->c[i], k, -m * period[k]);
        if (best > 0)
            winding_pole = best;
    }
    /* A loop still whole periods off winds around a surface without a pole there (a band of a
     * cylinder bounded by two circles, no seam edge): it is closed along the far boundary of
     * the other direction — the same side for every loop of the face, so that under the
     * even-odd rule two such loops bound the band between them. */
    for (int k = 0; k < 2 && winding_pole < 0 && l->n + 3 <= l->cap; ++k) {
        if (!(period[k] > 0))
            continue;
        double a0[2], bl[2];
        if (winding(l, n, k, period, diag, a0, bl) == 0)
            continue;
        int o = 1 - k;
        double p1[2], p2[2];
        p1[k] = bl[k], p2[k] = a0[k];
        p1[o] = p2[o] = o ? v1 : u1;
        if (sc_nurbs_line(bl, p1, 2, &l->c[n]) != SC_OK || sc_nurbs_line(p1, p2, 2, &l->c[n + 1]) != SC_OK ||
            sc_nurbs_line(p2, a0, 2, &l->c[n + 2]) != SC_OK)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
        l->n = n = n + 3;
        break;
    }
    /* The loop as a whole goes where its box is centred in the domain. */
    if (period[0] > 0 || period[1] > 0) {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY},
               mid[2] = {0.5 * (u0 + u1), 0.5 * (v0 + v1)};
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < l->c[i].n_ctrl; ++j)
                for (int k = 0; k < 2; ++k)
                    lo[k] = fmin(lo[k], l->c[i].ctrl[2 * j + k]),
                    hi[k] = fmax(hi[k], l->c[i].ctrl[2 * j + k]);
        for (int k = 0; k < 2; ++k)
            if (period[k] > 0) {
                double d = -period[k] * round((0.5 * (lo[k] + hi[k]) - mid[k]) / period[k]);
                for (int i = 0; i < n && d != 0; ++i)
                    shift_curve(&l->c[i], k, d);
            }
    }
    /* Gaps first, so that nothing is moved when the loop is rejected; the junction points are
     * kept so that the second pass makes exactly the decisions counted here. */
    double(*junction)[4] = sc_calloc((size_t)n, sizeof *junction); /* end of i, start of i+1 */
    if (!junction)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    int bridges = 0;
    for (int i = 0; i < n; ++i) {
        double a[2], na[2], nb[2];
        curve_ends(&l->c[i], a, junction[i]);
        curve_ends(&l->c[(i + 1) % n], na, nb);
        memcpy(junction[i] + 2, na, sizeof na);
        double gap = dist2(junction[i], na);
        if (!isfinite(gap) ||
            (gap > SC_LOOP_MAX_GAP_FRACTION * diag && i + 1 != winding_pole &&
             !bridge_is_degenerate(lb, junction[i], na) && !bridge_is_iso(junction[i], na, diag) &&
             !(surface_dist(lb, junction[i], na) <= 2 * lb->vertex_slack))) {
            sc_status st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                        "trim loop not closed: gap %g (model space %g) after curve %d of %d "
                                        "(domain diagonal %g)",
                                        gap, surface_dist(lb, junction[i], na), i + 1, n, diag);
            free(junction);
            return st;
        }
        bridges += !(gap <= lb->tol_uv); /* the very test of the second pass */
    }
    sc_trim_loop loop = {0};
    loop.outer = outer;
    loop.curves = sc_calloc((size_t)(n + bridges), sizeof *loop.curves);
    if (!loop.curves) {
        free(junction);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    }
    for (int i = 0; i < n; ++i) {
        const double *b = junction[i], *na = junction[i] + 2;
        sc_nurbs_curve *c = &loop.curves[loop.n_curves++];
        *c = l->c[i];
        memset(&l->c[i], 0, sizeof l->c[i]);
        double gap = dist2(b, na);
        if (gap <= lb->tol_uv) {
            /* A clamped curve interpolates its last control point: snapping that point closes
             * the gap and moves the curve by at most the gap. */
            if (c->knots[c->n_ctrl] == c->knots[c->n_ctrl + c->degree])
                memcpy(c->ctrl + 2 * (c->n_ctrl - 1), na, 2 * sizeof *na);
        } else if (sc_nurbs_line(b, na, 2, &loop.curves[loop.n_curves++]) != SC_OK) {
            free(junction);
            free_curve_array(loop.curves, loop.n_curves);
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
        } else
            lb->n_bridged++;
    }
    free(junction);
    sc_trim_loop copies[3] = {{0}};
    sc_status st = seam_copies(lb, &loop, period, copies);
    if (st == SC_OK && sc_face_add_loop(face, &loop) != SC_OK)
        st = SC_ERR_NOMEM;
    for (int c = 0; c < 3; ++c)
        if (st == SC_OK && copies[c].n_curves && sc_face_add_loop(face, &copies[c]) != SC_OK)
            st = SC_ERR_NOMEM;
    if (st != SC_OK) {
        free_curve_array(loop.curves, loop.n_curves);
        for (int c = 0; c < 3; ++c)
            free_curve_array(copies[c].curves, copies[c].n_curves);
        return sc_error_set(err, st, NULL, 0, -1, "out of memory");
    }
    return SC_OK;
}

sc_status sc_loop_finish(sc_loop_builder *lb, sc_nurbs_curve *curves, int n, int outer, sc_face *face,
                         sc_error *err)
{
    /* Room for the three lines that close a winding loop. */
    sc_curve_list l = {n, n + 3, sc_calloc((size_t)n + 3, sizeof *curves)};
    if (!l.c) {
        for (int i = 0; i < n; ++i)
            sc_nurbs_curve_free(&curves[i]);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    }
    memcpy(l.c, curves, sizeof *curves * (size_t)n);
    memset(curves, 0, sizeof *curves * (size_t)n);
    sc_status st = finish_loop(lb, &l, outer, face, err);
    for (int i = 0; i < l.n; ++i)
        sc_nurbs_curve_free(&l.c[i]); /* those finish_loop did not move */
    free(l.c);
    return st;
}

sc_status sc_loop_builder_take_surface(sc_loop_builder *lb, const sc_face *face, sc_nurbs_surface *out,
                                       sc_error *err)
{
    if (lb->plane) {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (int i = 0; i < face->n_loops; ++i)
            for (int j = 0; j < face->loops[i].n_curves; ++j) {
                const sc_nurbs_curve *c = &face->loops[i].curves[j];
                for (int k = 0; k < c->n_ctrl; ++k)
                    for (int d = 0; d < 2; ++d)
                        lo[d] = fmin(lo[d], c->ctrl[2 * k + d]), hi[d] = fmax(hi[d], c->ctrl[2 * k + d]);
            }
        if (!(hi[0] > lo[0]) || !(hi[1] > lo[1]))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "plane without a bounded trim region");
        /* A margin so that no trim curve touches the patch border. */
        double m = 0.01 * hypot(hi[0] - lo[0], hi[1] - lo[1]);
        if (plane_patch(lb, lo[0] - m, hi[0] + m, lo[1] - m, hi[1] + m) != SC_OK)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    }
    *out = lb->s;
    memset(&lb->s, 0, sizeof lb->s);
    return SC_OK;
}
