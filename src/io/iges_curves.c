/* IGES curve entities as exact NURBS curves (IGES 5.3 §4.3–4.23): 100 circular arc, 102
 * composite curve, 104 conic arc, 106 copious data (forms 1-3, 11-13, 63 as polylines), 110 line,
 * 112 parametric spline, 126 rational B-spline.
 * Every conversion is exact — rational quadratics for arcs and conics, Bézier form of each
 * cubic polynomial segment for 112 — so that model-space trim curves and the 3D edges they
 * bound stay on the surface (thesis §2.1.3: trimming must not open cracks).
 *
 * Parameters: 110, 112 and 126 keep the IGES parametrisation. Arcs are parametrised by angle
 * in IGES, which no rational curve is; their NURBS uses the angle range as its domain and
 * iges_map_apply() gives the exact correspondence (a Möbius function of tan(angle/2) per
 * segment), which surfaces of revolution and tabulated cylinders need for their trim curves. */
#include "io/iges_file.h"
#include "math/nurbs_conic.h"
#include "math/nurbs_restrict.h"

#include "core/alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int iges_is_curve(int type)
{
    return type == 100 || type == 102 || type == 104 || type == 106 || type == 110 || type == 112 ||
           type == 126;
}

/* --- parameter maps --------------------------------------------------------------------- */

double iges_map_apply(const iges_param_map *m, double t)
{
    if (m->kind == IGES_MAP_IDENTITY)
        return t;
    if (m->kind == IGES_MAP_UNIT_ARC)
        t = m->a0 + t * (m->a1 - m->a0);
    double step = (m->a1 - m->a0) / m->n_seg, q = floor((t - m->a0) / step);
    if (!isfinite(t))
        return t;
    int k = q < 0 ? 0 : q >= m->n_seg ? m->n_seg - 1 : (int)q; /* clamped before the conversion */
    /* A rational quadratic arc of sweep step with middle weight cos(step/2) meets the angle
     * phi (from the segment start) at s with tan((phi - step/2)/2) = (2s - 1) tan(step/4). */
    double phi = t - (m->a0 + k * step);
    double s = 0.5 * (tan(0.5 * (phi - 0.5 * step)) / tan(0.25 * step) + 1.0);
    return m->a0 + (k + s) * step;
}

sc_status iges_arc_nurbs(const double centre[3], const double ex[3], const double ey[3], double r, double a0,
                         double a1, sc_nurbs_curve *out, iges_param_map *map)
{
    int n_seg;
    sc_status st = sc_nurbs_arc(centre, ex, ey, r, r, a0, a1, out, &n_seg);
    if (st == SC_OK && map)
        *map = (iges_param_map){IGES_MAP_ARC, a0, a1, n_seg};
    return st;
}

/* --- entity converters ------------------------------------------------------------------ */

static sc_status circular_arc(iges_file *f, int idx, sc_nurbs_curve *c, iges_param_map *map)
{
    double p[7];
    sc_status st = iges_reals(f, idx, 1, 7, p);
    if (st != SC_OK)
        return st;
    double zt = p[0], cx = p[1], cy = p[2];
    double r = hypot(p[3] - cx, p[4] - cy), r_end = hypot(p[5] - cx, p[6] - cy);
    if (!(r > 0))
        return iges_fail(f, idx, SC_ERR_INVALID, "circular arc with zero radius");
    /* Writers round the end point; the spec's arc ends at its angle anyway. */
    if (fabs(r - r_end) > 1e-3 * r)
        return iges_fail(f, idx, SC_ERR_INVALID, "start and end point at different radii (%g, %g)", r, r_end);
    double a0 = atan2(p[4] - cy, p[3] - cx), a1 = atan2(p[6] - cy, p[5] - cx);
    /* Counter-clockwise from start to end; coinciding points are a full circle (§4.3). */
    while (a1 <= a0 + 1e-12)
        a1 += 2 * IGES_PI;
    const double centre[3] = {cx, cy, zt}, ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
    st = iges_arc_nurbs(centre, ex, ey, r, a0, a1, c, map);
    return st == SC_OK ? st : iges_fail(f, idx, st, "cannot build the arc");
}

/* 106 (§4.6) forms 11-13 (piecewise linear curve; tuples of IP = 1: x, y with a common z
 * (after ZT), 2: x, y, z, 3: x, y, z, i, j, k) and 63 (closed planar curve, IP = 1): the
 * polyline through the points, parametrised by cumulative chord length (the spec leaves the
 * parametrisation open; trim curves of model space are projected, so it does not matter there).
 * Repeated points are dropped; form 63 is closed if its data is not. Forms 1-3 (data points,
 * same tuples) are read the same way: as the polyline through the points in their order,
 * which is what a 106 used as a curve (a boundary, a ruled surface's rail) means. */
static sc_status copious_data(iges_file *f, int idx, sc_nurbs_curve *c)
{
    int ip, n, form = f->ent[idx].form;
    sc_status st;
    if (!(form >= 1 && form <= 3) && form != 11 && form != 12 && form != 13 && form != 63)
        return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "copious data form %d is not a curve", form);
    if ((st = iges_int(f, idx, 1, &ip)) || (st = iges_int(f, idx, 2, &n)))
        return st;
    int stride = ip == 1 ? 2 : ip == 2 ? 3 : ip == 3 ? 6 : 0, first = ip == 1 ? 4 : 3;
    double zt = 0;
    if (!stride || n < 2 || n > iges_n_params(f, idx) ||
        first - 1 + (long long)stride * n > iges_n_params(f, idx))
        return iges_fail(f, idx, SC_ERR_PARSE, "%d tuples of interpretation %d do not fit the data", n, ip);
    if (ip == 1 && (st = iges_real(f, idx, 3, &zt)))
        return st;
    double *p = sc_calloc((size_t)n + 1, 3 * sizeof *p);
    if (!p)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory for %d points", n);
    int k = 0;
    for (int i = 0; st == SC_OK && i < n; ++i) {
        double *q = p + 3 * k;
        q[2] = zt;
        if ((st = iges_reals(f, idx, first + stride * i, ip == 1 ? 2 : 3, q)))
            break;
        if (k == 0 || q[0] != q[-3] || q[1] != q[-2] || q[2] != q[-1])
            ++k;
    }
    if (st == SC_OK && form == 63 && k > 1 && memcmp(p, p + 3 * (k - 1), 3 * sizeof *p) != 0)
        memcpy(p + 3 * k++, p, 3 * sizeof *p);
    if (st == SC_OK && k < 2)
        st = iges_fail(f, idx, SC_ERR_INVALID, "copious data with fewer than two distinct points");
    if (st == SC_OK && sc_nurbs_curve_init(c, 1, k, 3) != SC_OK)
        st = iges_fail(f, idx, SC_ERR_NOMEM, "out of memory for %d points", k);
    if (st == SC_OK) {
        memcpy(c->ctrl, p, sizeof(double) * 3 * (size_t)k);
        c->knots[0] = c->knots[1] = 0;
        for (int i = 1; i < k; ++i) {
            const double *a = p + 3 * (i - 1), *b = p + 3 * i;
            c->knots[i + 1] =
                c->knots[i] + sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                   (b[2] - a[2]) * (b[2] - a[2]));
        }
        c->knots[k + 1] = c->knots[k];
    }
    free(p);
    return st;
}

static sc_status line(iges_file *f, int idx, sc_nurbs_curve *c)
{
    double p[6];
    sc_status st = iges_reals(f, idx, 1, 6, p);
    if (st != SC_OK)
        return st;
    if (sc_nurbs_line(p, p + 3, 3, c) != SC_OK) /* P1 + t (P2 - P1), t in [0,1] (§4.13) */
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

/* Rational quadratic Bézier of a conic arc < 180 degrees through its end points: the middle
 * point is where the end tangents meet, and the weight follows from the point where the line
 * from the chord midpoint to that point crosses the conic (M = (Q + w P1) / (1 + w)). */
typedef struct conic {
    double a, b, c, d, e, f;
} conic;

static double conic_value(const conic *q, double x, double y)
{
    return q->a * x * x + q->b * x * y + q->c * y * y + q->d * x + q->e * y + q->f;
}

static int conic_segment(const conic *q, const double p0[2], const double p2[2], double p1[2], double *w)
{
    double g0[2] = {2 * q->a * p0[0] + q->b * p0[1] + q->d, q->b * p0[0] + 2 * q->c * p0[1] + q->e};
    double g2[2] = {2 * q->a * p2[0] + q->b * p2[1] + q->d, q->b * p2[0] + 2 * q->c * p2[1] + q->e};
    double t0[2] = {-g0[1], g0[0]}, t2[2] = {-g2[1], g2[0]};
    double den = t0[0] * t2[1] - t0[1] * t2[0];
    if (fabs(den) < 1e-300)
        return 0;
    double s = ((p2[0] - p0[0]) * t2[1] - (p2[1] - p0[1]) * t2[0]) / den;
    p1[0] = p0[0] + s * t0[0], p1[1] = p0[1] + s * t0[1];
    double m[2] = {0.5 * (p0[0] + p2[0]), 0.5 * (p0[1] + p2[1])};
    double dx = p1[0] - m[0], dy = p1[1] - m[1];
    /* conic(m + l*(dx,dy)) = qa l^2 + qb l + qc */
    double qa = q->a * dx * dx + q->b * dx * dy + q->c * dy * dy;
    double qb = (2 * q->a * m[0] + q->b * m[1] + q->d) * dx + (q->b * m[0] + 2 * q->c * m[1] + q->e) * dy;
    double qc = conic_value(q, m[0], m[1]);
    double l = -1;
    if (fabs(qa) < 1e-300 * (fabs(qb) + 1e-300))
        l = -qc / qb;
    else {
        double disc = qb * qb - 4 * qa * qc;
        if (disc < 0)
            return 0;
        double r1 = (-qb + sqrt(disc)) / (2 * qa), r2 = (-qb - sqrt(disc)) / (2 * qa);
        l = (r1 > 0 && r1 < 1) ? r1 : r2;
    }
    if (!(l > 0 && l < 1))
        return 0;
    *w = l / (1 - l);
    return 1;
}

static sc_status conic_arc(iges_file *f, int idx, sc_nurbs_curve *c)
{
    double p[11];
    sc_status st = iges_reals(f, idx, 1, 11, p);
    if (st != SC_OK)
        return st;
    conic q = {p[0], p[1], p[2], p[3], p[4], p[5]};
    double zt = p[6], s0[2] = {p[7], p[8]}, s1[2] = {p[9], p[10]};
    double disc = q.b * q.b - 4 * q.a * q.c;
    int form = f->ent[idx].form;
    if (form == 1 || (form == 0 && disc < 0)) {
        /* Ellipse: an affine image of the unit circle, so the exact rational arc of the circle
         * mapped by the affinity is the ellipse arc. */
        double det = 4 * q.a * q.c - q.b * q.b;
        if (!(det > 0))
            return iges_fail(f, idx, SC_ERR_INVALID, "conic of form 1 is not an ellipse");
        double cx = (q.b * q.e - 2 * q.c * q.d) / det, cy = (q.b * q.d - 2 * q.a * q.e) / det;
        double fc = conic_value(&q, cx, cy);
        double th = 0.5 * atan2(q.b, q.a - q.c), ct = cos(th), sn = sin(th);
        double l1 = q.a * ct * ct + q.b * ct * sn + q.c * sn * sn;
        double l2 = q.a * sn * sn - q.b * ct * sn + q.c * ct * ct;
        if (!(-fc / l1 > 0) || !(-fc / l2 > 0))
            return iges_fail(f, idx, SC_ERR_INVALID, "degenerate ellipse");
        double ra = sqrt(-fc / l1), rb = sqrt(-fc / l2);
        double ex[3] = {ra * ct, ra * sn, 0}, ey[3] = {-rb * sn, rb * ct, 0}, centre[3] = {cx, cy, zt};
        double ang[2];
        const double *pts[2] = {s0, s1};
        for (int k = 0; k < 2; ++k) {
            double x = pts[k][0] - cx, y = pts[k][1] - cy;
            ang[k] = atan2((-sn * x + ct * y) / rb, (ct * x + sn * y) / ra);
        }
        while (ang[1] <= ang[0] + 1e-12)
            ang[1] += 2 * IGES_PI;
        st = iges_arc_nurbs(centre, ex, ey, 1.0, ang[0], ang[1], c, NULL);
        return st == SC_OK ? st : iges_fail(f, idx, st, "cannot build the ellipse arc");
    }
    double p1[2], w;
    if (!conic_segment(&q, s0, s1, p1, &w))
        return iges_fail(f, idx, SC_ERR_INVALID, "conic arc end tangents do not meet in a single segment");
    if (sc_nurbs_curve_init(c, 2, 3, 3) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    const double pts[9] = {s0[0], s0[1], zt, p1[0], p1[1], zt, s1[0], s1[1], zt};
    memcpy(c->ctrl, pts, sizeof pts);
    c->weights[1] = w;
    const double kn[6] = {0, 0, 0, 1, 1, 1};
    memcpy(c->knots, kn, sizeof kn);
    return SC_OK;
}

/* 112: x(u) = A + B s + C s^2 + D s^3 with s = u - T(i) on [T(i), T(i+1)] (§4.14). With
 * t = s / h, the power coefficients become (A, B h, C h^2, D h^3) and their Bézier points
 * follow from the power-to-Bernstein matrix; the knots T(i) keep the parametrisation. */
static sc_status parametric_spline(iges_file *f, int idx, sc_nurbs_curve *c)
{
    int ctype, h, ndim, n;
    sc_status st;
    if ((st = iges_int(f, idx, 1, &ctype)) || (st = iges_int(f, idx, 2, &h)) ||
        (st = iges_int(f, idx, 3, &ndim)) || (st = iges_int(f, idx, 4, &n)))
        return st;
    if (n < 1 || (long long)n * 13 + 5 > iges_n_params(f, idx))
        return iges_fail(f, idx, SC_ERR_PARSE, "segment count %d does not match the parameter data", n);
    if (sc_nurbs_curve_init(c, 3, 3 * n + 1, 3) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory for %d segments", n);
    double *t = malloc(sizeof(double) * ((size_t)n + 1));
    if (!t)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    st = iges_reals(f, idx, 5, n + 1, t);
    for (int i = 0; st == SC_OK && i < n; ++i) {
        double co[12];
        st = iges_reals(f, idx, 6 + n + 12 * i, 12, co);
        if (st != SC_OK)
            break;
        double hh = t[i + 1] - t[i];
        if (!(hh > 0)) {
            st = iges_fail(f, idx, SC_ERR_INVALID, "breakpoints not increasing at segment %d", i + 1);
            break;
        }
        for (int k = 0; k < 3; ++k) {
            double a = co[4 * k], b = co[4 * k + 1] * hh, cc = co[4 * k + 2] * hh * hh,
                   d = co[4 * k + 3] * hh * hh * hh;
            double bz[4] = {a, a + b / 3, a + 2 * b / 3 + cc / 3, a + b + cc + d};
            for (int j = 0; j < 4; ++j)
                c->ctrl[3 * (3 * i + j) + k] = bz[j];
        }
    }
    if (st == SC_OK) {
        double *kn = c->knots;
        kn[0] = kn[1] = kn[2] = kn[3] = t[0];
        for (int i = 1; i < n; ++i)
            kn[3 * i + 1] = kn[3 * i + 2] = kn[3 * i + 3] = t[i];
        kn[3 * n + 1] = kn[3 * n + 2] = kn[3 * n + 3] = kn[3 * n + 4] = t[n];
    }
    free(t);
    (void)ctype, (void)h, (void)ndim;
    return st;
}

/* 126 (§4.23): K, M, PROP1-4, knots T(-M..N+M), weights W(0..K), points P(0..K), V0, V1. */
static sc_status rational_bspline(iges_file *f, int idx, sc_nurbs_curve *c)
{
    int k, m, prop[4];
    sc_status st;
    if ((st = iges_int(f, idx, 1, &k)) || (st = iges_int(f, idx, 2, &m)))
        return st;
    for (int i = 0; i < 4; ++i)
        if ((st = iges_int(f, idx, 3 + i, &prop[i])))
            return st;
    int np = iges_n_params(f, idx);
    if (sc_nurbs_check_shape(m, k + 1LL, -1, "curve", f->err) != SC_OK)
        return iges_blame(f, idx, SC_ERR_INVALID);
    if (k > np || 6 + (k + m + 2) + 4LL * (k + 1) > np)
        return iges_fail(f, idx, SC_ERR_PARSE,
                         "degree %d with %d control points does not fit the data (%d values)", m, k + 1,
                         iges_n_params(f, idx));
    if (sc_nurbs_curve_init(c, m, k + 1, 3) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory for %d control points", k + 1);
    int nk = k + m + 2, p = 7;
    if ((st = iges_reals(f, idx, p, nk, c->knots)) || (st = iges_reals(f, idx, p + nk, k + 1, c->weights)) ||
        (st = iges_reals(f, idx, p + nk + k + 1, 3 * (k + 1), c->ctrl)))
        return st;
    if (prop[2] == 1) /* polynomial: weights are irrelevant, some writers leave them 0 */
        for (int i = 0; i <= k; ++i)
            c->weights[i] = 1.0;
    if (sc_nurbs_curve_validate(c, f->err) != SC_OK)
        return iges_blame(f, idx, SC_ERR_INVALID);
    double v[2];
    if (iges_n_params(f, idx) >= p + nk + 4 * (k + 1) + 1 &&
        iges_reals(f, idx, p + nk + 4 * (k + 1), 2, v) == SC_OK) {
        double t0, t1;
        sc_nurbs_curve_domain(c, &t0, &t1);
        /* Only a proper sub-range is applied; V0, V1 outside the knot range are rounding. */
        double a = fmax(v[0], t0), b = fmin(v[1], t1), eps = 1e-12 * (t1 - t0);
        if ((a > t0 + eps || b < t1 - eps) && b > a &&
            sc_nurbs_curve_restrict(c, a > t0 + eps ? a : t0, b < t1 - eps ? b : t1))
            return iges_fail(f, idx, SC_ERR_INVALID, "cannot restrict the curve to [%g, %g]", v[0], v[1]);
    }
    return SC_OK;
}

sc_status iges_curve_build(iges_file *f, int idx, int depth, sc_curve_list *out, iges_param_map *map)
{
    if (idx < 0 || idx >= f->n_ent)
        return sc_error_set(f->err, SC_ERR_PARSE, f->path, 0, -1, "curve pointer out of range");
    if (depth > IGES_MAX_DEPTH)
        return iges_fail(f, idx, SC_ERR_PARSE, "curve references nested deeper than %d (cycle?)",
                         IGES_MAX_DEPTH);
    if (map)
        *map = (iges_param_map){IGES_MAP_IDENTITY, 0, 0, 0};
    double mat[12];
    sc_status st = iges_params(f, idx);
    if (st == SC_OK)
        st = iges_entity_matrix(f, idx, mat);
    if (st != SC_OK)
        return st;
    int first = out->n;
    sc_nurbs_curve c = {0};
    switch (f->ent[idx].type) {
    case 100: st = circular_arc(f, idx, &c, map); break;
    case 104: st = conic_arc(f, idx, &c); break;
    case 106: st = copious_data(f, idx, &c); break;
    case 110: st = line(f, idx, &c); break;
    case 112: st = parametric_spline(f, idx, &c); break;
    case 126: st = rational_bspline(f, idx, &c); break;
    case 102: {
        int n;
        if ((st = iges_int(f, idx, 1, &n)))
            return st;
        if (n < 0 || n > iges_n_params(f, idx) - 1)
            return iges_fail(f, idx, SC_ERR_PARSE, "composite curve with %d members but %d parameters", n,
                             iges_n_params(f, idx));
        for (int i = 0; i < n; ++i) {
            int child;
            if ((st = iges_ptr(f, idx, 2 + i, &child)))
                return st;
            if (child < 0)
                continue;
            int t = f->ent[child].type;
            if (t == 116 || t == 123)
                continue; /* points in a composite mark its joints; they add no geometry */
            if (!iges_is_curve(t))
                return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "member %d is entity %d of type %d, not a curve",
                                 i + 1, 2 * child + 1, t);
            if ((st = iges_curve_build(f, child, depth + 1, out, n == 1 ? map : NULL)))
                return st;
        }
        break;
    }
    default:
        return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "entity type %d is not a supported curve",
                         f->ent[idx].type);
    }
    if (st != SC_OK) {
        sc_nurbs_curve_free(&c);
        return st;
    }
    if (c.n_ctrl > 0 && sc_curve_list_push(out, &c) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    /* Checked again in model space: a transform (or an arc's radius) can carry finite data
     * beyond SC_COORD_MAX. */
    for (int i = first; i < out->n; ++i) {
        if (!iges_matrix_is_identity(mat))
            sc_nurbs_curve_transform(&out->c[i], mat);
        if (sc_nurbs_curve_validate(&out->c[i], f->err) != SC_OK)
            return iges_blame(f, idx, SC_ERR_INVALID);
    }
    return SC_OK;
}
