/* STEP geometry (ISO 10303-42) as exact rational NURBS: points, directions, placements;
 * curves LINE, CIRCLE, ELLIPSE, PARABOLA, HYPERBOLA, POLYLINE, B-splines (B_SPLINE_CURVE_WITH_KNOTS, BEZIER,
 * UNIFORM, QUASI_UNIFORM, rational complex instances), TRIMMED_CURVE, COMPOSITE_CURVE and the
 * SURFACE_CURVE family; surfaces PLANE, CYLINDRICAL, CONICAL, SPHERICAL, TOROIDAL,
 * SURFACE_OF_REVOLUTION, SURFACE_OF_LINEAR_EXTRUSION, B-spline surfaces, RECTANGULAR_TRIMMED
 * and OFFSET_SURFACE.
 *
 * Edges are trimmed by their vertices, not by curve parameters: a vertex is a model-space
 * point, and the NURBS of a circle is not parametrised by angle as STEP's circle is, so the
 * vertex's angle (circles, ellipses) or its closest curve parameter (splines) is where a
 * piece starts or ends. Analytic surfaces get the orientation STEP defines (dS/du x dS/dv is
 * the surface normal of ISO 10303-42 §4.4): u is the angle about the axis, v the height or the
 * profile parameter. Infinite ones (cylinder, cone, extrusion) are cut to the extent of the
 * face's edges; trim curves then come from the edges by projection (model/loop_build.h). */
#include "io/step_import.h"

#include "core/alloc.h"
#include "math/nurbs_conic.h"
#include "math/nurbs_restrict.h"
#include "model/fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define STEP_PI 3.14159265358979323846

/* Largest control net accepted (a corrupt count must not allocate gigabytes). */
#define STEP_MAX_CTRL (1 << 22)

int step_params_of(const step_reader *r, int idx, step_type t)
{
    return step_part_params(r->f, idx, r->t[t]);
}

int step_has(const step_reader *r, int idx, step_type t)
{
    return step_params_of(r, idx, t) >= 0;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1], o[1] = a[2] * b[0] - a[0] * b[2], o[2] = a[0] * b[1] - a[1] * b[0];
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* The parameters of the (simple or single-part) instance: list node, and the offset of the
 * first attribute after the inherited name of representation_item. */
static int own_params(const step_reader *r, int idx)
{
    return r->f->parts[r->f->ent[idx].part0].params;
}

/* --- points, directions, placements --------------------------------------------------------- */

sc_status step_point(step_reader *r, int idx, double p[3])
{
    if (idx < 0 || !step_has(r, idx, STEP_T_CARTESIAN_POINT))
        return step_fail(r->f, idx, SC_ERR_PARSE, "expected a CARTESIAN_POINT");
    int n;
    p[2] = 0;
    return step_reals(r->f, idx, step_params_of(r, idx, STEP_T_CARTESIAN_POINT), 1, p, 1, 3, &n);
}

sc_status step_direction(step_reader *r, int idx, double d[3])
{
    if (idx < 0 || !step_has(r, idx, STEP_T_DIRECTION))
        return step_fail(r->f, idx, SC_ERR_PARSE, "expected a DIRECTION");
    int n;
    d[2] = 0;
    sc_status st = step_reals(r->f, idx, step_params_of(r, idx, STEP_T_DIRECTION), 1, d, 2, 3, &n);
    if (st != SC_OK)
        return st;
    double l = sqrt(dot3(d, d));
    if (!(l > 0))
        return step_fail(r->f, idx, SC_ERR_INVALID, "zero direction");
    for (int k = 0; k < 3; ++k)
        d[k] /= l;
    return SC_OK;
}

/* VECTOR(name, orientation, magnitude): direction times magnitude. */
static sc_status vector(step_reader *r, int idx, double v[3])
{
    if (idx < 0 || !step_has(r, idx, STEP_T_VECTOR))
        return step_fail(r->f, idx, SC_ERR_PARSE, "expected a VECTOR");
    int l = step_params_of(r, idx, STEP_T_VECTOR), d;
    double mag;
    sc_status st;
    if ((st = step_ref(r->f, idx, l, 1, 0, &d)) || (st = step_direction(r, d, v)) ||
        (st = step_real(r->f, idx, l, 2, &mag)))
        return st;
    for (int k = 0; k < 3; ++k)
        v[k] *= mag;
    return SC_OK;
}

sc_status step_placement(step_reader *r, int idx, double o[3], double x[3], double y[3], double z[3])
{
    step_file *f = r->f;
    int three = idx >= 0 && step_has(r, idx, STEP_T_AXIS2_PLACEMENT_3D);
    if (idx < 0 || (!three && !step_has(r, idx, STEP_T_AXIS2_PLACEMENT_2D)))
        return step_fail(f, idx, SC_ERR_PARSE, "expected an AXIS2_PLACEMENT_3D");
    int l = own_params(r, idx), pi, ai = -1, ri;
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &pi)) || (st = step_point(r, pi, o)))
        return st;
    if (three && (st = step_ref(f, idx, l, 2, 1, &ai)))
        return st;
    if ((st = step_ref(f, idx, l, three ? 3 : 2, 1, &ri)))
        return st;
    z[0] = z[1] = 0, z[2] = 1;
    if (ai >= 0 && (st = step_direction(r, ai, z)))
        return st;
    double ref[3] = {1, 0, 0};
    if (ri >= 0 && (st = step_direction(r, ri, ref)))
        return st;
    /* The reference direction projected perpendicular to the axis (ISO 10303-42 build_axes);
     * one parallel to the axis is replaced by the coordinate axis least aligned with it. */
    double d = dot3(ref, z), len = 0;
    for (int k = 0; k < 3; ++k)
        x[k] = ref[k] - d * z[k], len += x[k] * x[k];
    if (len < 1e-20) {
        int m = 0;
        for (int k = 1; k < 3; ++k)
            if (fabs(z[k]) < fabs(z[m]))
                m = k;
        double e[3] = {0, 0, 0};
        e[m] = 1;
        d = dot3(e, z), len = 0;
        for (int k = 0; k < 3; ++k)
            x[k] = e[k] - d * z[k], len += x[k] * x[k];
    }
    for (int k = 0; k < 3; ++k)
        x[k] /= sqrt(len);
    cross3(z, x, y);
    return SC_OK;
}

/* --- B-splines --------------------------------------------------------------------------- */

/* Expands (knot, multiplicity) lists into knots[0..count-1]. */
static sc_status knot_vector(step_reader *r, int idx, int list, int mi, int ki, int count, double *knots)
{
    step_file *f = r->f;
    int mn, nm, kn, nk;
    sc_status st;
    if ((st = step_list(f, idx, list, mi, &mn, &nm)) || (st = step_list(f, idx, list, ki, &kn, &nk)))
        return st;
    if (nm != nk)
        return step_fail(f, idx, SC_ERR_PARSE, "%d knot multiplicities for %d knots", nm, nk);
    int at = 0;
    int m = f->par[mn].u.list.first, k = f->par[kn].u.list.first;
    for (int i = 0; i < nk; ++i, m = f->par[m].next, k = f->par[k].next) {
        double kv;
        if (f->par[m].kind != STEP_P_INT || f->par[m].u.i < 1 || f->par[m].u.i > count)
            return step_fail(f, idx, SC_ERR_PARSE, "knot multiplicity %d is not a positive integer", i + 1);
        if ((st = step_node_real(f, idx, k, &kv)))
            return st;
        for (long long j = 0; j < f->par[m].u.i; ++j) {
            if (at >= count)
                return step_fail(f, idx, SC_ERR_INVALID,
                                 "knot multiplicities sum beyond %d (control points + degree + 1)", count);
            knots[at++] = kv;
        }
    }
    if (at != count)
        return step_fail(f, idx, SC_ERR_INVALID,
                         "knot multiplicities sum to %d, expected %d (control points + degree + 1)", at,
                         count);
    for (int i = 1; i < count; ++i)
        if (knots[i] < knots[i - 1])
            return step_fail(f, idx, SC_ERR_INVALID, "knot vector decreases at knot %d (%g after %g)", i + 1,
                             knots[i], knots[i - 1]);
    return SC_OK;
}

/* Implicit knots of BEZIER / UNIFORM / QUASI_UNIFORM curves and surfaces (ISO 10303-42
 * §4.3.5): uniform from -degree, clamped uniform, or Bézier segments 0, 1, ... */
static int implicit_knots(const step_reader *r, int idx, int degree, int n, double *knots, int is_surface)
{
    int m = n + degree + 1;
    step_type bez = is_surface ? STEP_T_BEZIER_SURFACE : STEP_T_BEZIER_CURVE;
    step_type uni = is_surface ? STEP_T_UNIFORM_SURFACE : STEP_T_UNIFORM_CURVE;
    step_type quasi = is_surface ? STEP_T_QUASI_UNIFORM_SURFACE : STEP_T_QUASI_UNIFORM_CURVE;
    if (step_has(r, idx, uni)) {
        for (int i = 0; i < m; ++i)
            knots[i] = i - degree;
        return 1;
    }
    if (step_has(r, idx, quasi)) {
        for (int i = 0; i < m; ++i)
            knots[i] = i <= degree ? 0 : i >= n ? n - degree : i - degree;
        return 1;
    }
    if (step_has(r, idx, bez)) {
        if ((n - 1) % degree)
            return 0;
        for (int i = 0; i < m; ++i)
            knots[i] = i <= degree ? 0 : i >= n ? (n - 1) / degree : (i - 1) / degree;
        return 1;
    }
    return 0;
}

/* Reads one control point list entry (a #ref to a CARTESIAN_POINT). */
static sc_status ctrl_point(step_reader *r, int idx, int node, double *p, int dim)
{
    int pi;
    double q[3];
    sc_status st = step_node_ref(r->f, idx, node, &pi);
    if (st == SC_OK)
        st = step_point(r, pi, q);
    if (st == SC_OK)
        memcpy(p, q, sizeof(double) * (size_t)dim);
    return st;
}

static sc_status bspline_curve(step_reader *r, int idx, int dim, sc_nurbs_curve *c)
{
    step_file *f = r->f;
    int base = step_params_of(r, idx, STEP_T_B_SPLINE_CURVE), off = 0;
    int simple = base < 0;
    if (simple)
        base = own_params(r, idx), off = 1;
    long long degree;
    int pn, n;
    sc_status st;
    if ((st = step_int(f, idx, base, off, &degree)) || (st = step_list(f, idx, base, off + 1, &pn, &n)))
        return st;
    if (degree < 1 || degree > SC_MAX_DEGREE)
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "degree %lld (supported 1..%d)", degree, SC_MAX_DEGREE);
    if (n <= degree || n > STEP_MAX_CTRL)
        return step_fail(f, idx, SC_ERR_INVALID, "%d control points for degree %lld", n, degree);
    if (sc_nurbs_curve_init(c, (int)degree, n, dim) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    int node = f->par[pn].u.list.first;
    for (int i = 0; i < n; ++i, node = f->par[node].next)
        if ((st = ctrl_point(r, idx, node, c->ctrl + dim * i, dim)))
            return st;
    int m = n + (int)degree + 1;
    int kp = step_params_of(r, idx, STEP_T_B_SPLINE_CURVE_WITH_KNOTS);
    if (kp >= 0) {
        if ((st = knot_vector(r, idx, kp, simple ? 6 : 0, simple ? 7 : 1, m, c->knots)))
            return st;
    } else if (!implicit_knots(r, idx, (int)degree, n, c->knots, 0))
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "B-spline curve without knots");
    int wp = step_params_of(r, idx, STEP_T_RATIONAL_B_SPLINE_CURVE);
    if (wp >= 0) {
        int wn, nw;
        if ((st = step_list(f, idx, wp, 0, &wn, &nw)))
            return st;
        if (nw != n)
            return step_fail(f, idx, SC_ERR_PARSE, "%d weights for %d control points", nw, n);
        int w = f->par[wn].u.list.first;
        for (int i = 0; i < n; ++i, w = f->par[w].next)
            if ((st = step_node_real(f, idx, w, &c->weights[i])))
                return st;
    }
    if (sc_nurbs_curve_validate(c, f->err) != SC_OK)
        return step_blame(f, idx, SC_ERR_INVALID);
    return SC_OK;
}

static sc_status polyline(step_reader *r, int idx, int dim, sc_nurbs_curve *c)
{
    step_file *f = r->f;
    int pn, n;
    sc_status st = step_list(f, idx, own_params(r, idx), 1, &pn, &n);
    if (st != SC_OK)
        return st;
    if (n < 2 || n > STEP_MAX_CTRL)
        return step_fail(f, idx, SC_ERR_INVALID, "polyline with %d points", n);
    if (sc_nurbs_curve_init(c, 1, n, dim) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    int node = f->par[pn].u.list.first;
    for (int i = 0; i < n; ++i, node = f->par[node].next)
        if ((st = ctrl_point(r, idx, node, c->ctrl + dim * i, dim)))
            return st;
    /* Knots by index, as STEP parametrises a polyline (segment i is [i-1, i]). */
    c->knots[0] = 0;
    for (int i = 0; i < n; ++i)
        c->knots[i + 1] = i;
    c->knots[n + 1] = n - 1;
    return SC_OK;
}

/* --- trimming by points -------------------------------------------------------------------- */

/* The surface of a parameter-space curve: its points are S(map(c(t))). */
typedef struct on_surface {
    const sc_nurbs_surface *s;
    const step_uv_map *map;
} on_surface;

/* Angle a (radians) to the parameter of an sc_nurbs_arc with segments of `step` from a0. A
 * segment is the rational quadratic with weights 1, cos(h), 1 (h = step / 2); its parameter
 * tau in [0, 1] and the angle phi from the segment's start are related by
 * tan((phi - h) / 2) = (2 tau - 1) tan(h / 2): both sides are Moebius images of a parameter of
 * the same conic (rational quadratic parametrisations differ by a Moebius map), and the map
 * fixed by the segment's ends and its symmetric middle is this linear one. */
static double arc_param(double a, double a0, double step)
{
    double x = (a - a0) / step, seg = floor(x), h = 0.5 * step;
    double tau = 0.5 * (1 + tan(0.5 * ((x - seg) * step - h)) / tan(0.5 * h));
    return a0 + (seg + tau) * step;
}

void step_uv_map_apply(const step_uv_map *m, const double file_uv[2], double uv[2])
{
    for (int k = 0; k < 2; ++k)
        uv[k] = m && m->arc[k] ? arc_param(file_uv[k] * m->scale[k], m->a0[k], m->step[k]) : file_uv[k];
}

/* Point of c at t, through the surface when c is a parameter-space curve on it (on non-NULL). */
static void curve_point(const sc_nurbs_curve *c, const on_surface *on, double t, double q[3])
{
    double fuv[3] = {0, 0, 0}, uv[2];
    if (!on) {
        sc_nurbs_curve_eval(c, t, q);
        return;
    }
    sc_nurbs_curve_eval(c, t, fuv);
    step_uv_map_apply(on->map, fuv, uv);
    sc_nurbs_surface_eval(on->s, uv[0], uv[1], q);
}

/* Parameter of the point of c (on s, if given) nearest to p: the nearest of dense samples,
 * refined by golden-section search on the neighbouring sample intervals. */
static double closest_param(const sc_nurbs_curve *c, const on_surface *s, const double *p, double *dist)
{
    double t0, t1, q[3] = {0, 0, 0};
    sc_nurbs_curve_domain(c, &t0, &t1);
    int samples = 16 * c->n_ctrl;
    samples = samples < 64 ? 64 : samples > 4096 ? 4096 : samples;
    int kb = 0;
    double db = INFINITY;
    for (int k = 0; k <= samples; ++k) {
        curve_point(c, s, t0 + (t1 - t0) * k / samples, q);
        double d = dist3(q, p);
        if (d < db)
            db = d, kb = k;
    }
    double a = t0 + (t1 - t0) * (kb > 0 ? kb - 1 : 0) / samples;
    double b = t0 + (t1 - t0) * (kb < samples ? kb + 1 : samples) / samples,
           best = t0 + (t1 - t0) * kb / samples;
    const double g = 0.5 * (sqrt(5.0) - 1);
    for (int it = 0; it < 80; ++it) {
        double x1 = b - g * (b - a), x2 = a + g * (b - a), q1[3], q2[3];
        curve_point(c, s, x1, q1);
        curve_point(c, s, x2, q2);
        double d1 = dist3(q1, p), d2 = dist3(q2, p);
        if (d1 < db)
            db = d1, best = x1;
        if (d2 < db)
            db = d2, best = x2;
        if (d1 < d2)
            b = x2;
        else
            a = x1;
    }
    if (dist)
        *dist = db;
    return best;
}

double step_closest_param(const sc_nurbs_curve *c, const double p[3], double *dist)
{
    return closest_param(c, NULL, p, dist);
}

/* Appends the piece [a, b] of c (a copy, restricted; nothing if the piece is empty). */
static sc_status push_piece(step_reader *r, int idx, const sc_nurbs_curve *c, double a, double b,
                            step_curves *out)
{
    double t0, t1;
    sc_nurbs_curve_domain(c, &t0, &t1);
    if (!(b - a > 1e-12 * (t1 - t0)))
        return SC_OK;
    sc_nurbs_curve piece;
    if (sc_nurbs_curve_copy(&piece, c) != SC_OK)
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    if ((a > t0 || b < t1) && sc_nurbs_curve_restrict(&piece, a, b) != SC_OK) {
        sc_nurbs_curve_free(&piece);
        return step_fail(r->f, idx, SC_ERR_INVALID, "cannot cut the curve to [%g, %g]", a, b);
    }
    if (sc_curve_list_push(out, &piece) != SC_OK)
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

static int curve_is_closed(const sc_nurbs_curve *c, const on_surface *s, double eps)
{
    double t0, t1, a[3] = {0}, b[3] = {0};
    sc_nurbs_curve_domain(c, &t0, &t1);
    curve_point(c, s, t0, a);
    curve_point(c, s, t1, b);
    return dist3(a, b) <= eps;
}

/* The pieces of a bounded NURBS c from pa to pb along it (wrapping around a closed curve);
 * with s, c is a parameter-space curve on s and pa, pb are model-space points. */
static sc_status trim_nurbs(step_reader *r, int idx, const sc_nurbs_curve *c, const on_surface *s,
                            const double *pa, const double *pb, step_curves *out)
{
    double t0, t1;
    sc_nurbs_curve_domain(c, &t0, &t1);
    if (!pa)
        return push_piece(r, idx, c, t0, t1, out);
    double da, db, ta = closest_param(c, s, pa, &da), tb = closest_param(c, s, pb, &db);
    if (s && (da > 100 * r->tol || db > 100 * r->tol))
        return step_fail(r->f, idx, SC_ERR_INVALID, "parameter curve misses its edge's vertices by %g",
                         fmax(da, db));
    int closed = curve_is_closed(c, s, r->tol * 10);
    if (closed) {
        /* On a closed curve the start and end parameters are the same point: the piece runs
         * forward from ta, so an end at the start means the end of the domain. */
        if (dist3(pa, pb) <= r->tol * 10) {
            if ((ta - t0) < 1e-9 * (t1 - t0) || (t1 - ta) < 1e-9 * (t1 - t0))
                return push_piece(r, idx, c, t0, t1, out);
            sc_status st = push_piece(r, idx, c, ta, t1, out);
            return st ? st : push_piece(r, idx, c, t0, ta, out);
        }
        if ((t1 - ta) < 1e-9 * (t1 - t0))
            ta = t0;
        if ((tb - t0) < 1e-9 * (t1 - t0))
            tb = t1;
        if (tb < ta) {
            sc_status st = push_piece(r, idx, c, ta, t1, out);
            return st ? st : push_piece(r, idx, c, t0, tb, out);
        }
    }
    if (tb < ta) /* a vertex order the curve does not have: the file's sense is wrong */
        return step_fail(r->f, idx, SC_ERR_INVALID,
                         "edge vertices run against the curve (parameters %g > %g)", ta, tb);
    return push_piece(r, idx, c, ta, tb, out);
}

static sc_status line_piece(step_reader *r, int idx, const double *a, const double *b, step_curves *out)
{
    sc_nurbs_curve c;
    if (sc_nurbs_curve_init(&c, 1, 2, 3) != SC_OK)
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    memcpy(c.ctrl, a, 3 * sizeof *a);
    memcpy(c.ctrl + 3, b, 3 * sizeof *b);
    c.knots[0] = c.knots[1] = 0, c.knots[2] = c.knots[3] = 1;
    if (sc_curve_list_push(out, &c) != SC_OK)
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

/* Conic (CIRCLE or ELLIPSE) from angle of pa to angle of pb counter-clockwise in its frame. */
static sc_status conic(step_reader *r, int idx, const double *pa, const double *pb, step_curves *out)
{
    step_file *f = r->f;
    int ell = step_has(r, idx, STEP_T_ELLIPSE), l = own_params(r, idx), pl;
    double o[3], x[3], y[3], z[3], rx, ry;
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &pl)) || (st = step_placement(r, pl, o, x, y, z)) ||
        (st = step_real(f, idx, l, 2, &rx)))
        return st;
    ry = rx;
    if (ell && (st = step_real(f, idx, l, 3, &ry)))
        return st;
    if (!(rx > 0) || !(ry > 0))
        return step_fail(f, idx, SC_ERR_INVALID, "radius %g, %g is not positive", rx, ry);
    double a0 = 0, a1 = 2 * STEP_PI;
    if (pa) {
        double da[3] = {pa[0] - o[0], pa[1] - o[1], pa[2] - o[2]},
               db[3] = {pb[0] - o[0], pb[1] - o[1], pb[2] - o[2]};
        a0 = atan2(dot3(da, y) / ry, dot3(da, x) / rx);
        a1 = atan2(dot3(db, y) / ry, dot3(db, x) / rx);
        /* Closed edge (same vertex) is the full turn; a tiny sweep below the tolerance too. The
         * angular tolerance is capped at a quarter turn: for a radius far below the tolerance it
         * would be huge (or inf), and an unbounded "add a turn until past it" never ends. With
         * a0, a1 in [-pi, pi] two turns always suffice. */
        double arc_tol = fmin(r->tol / fmax(rx, ry), 0.5 * STEP_PI);
        for (int turn = 0; turn < 2 && a1 <= a0 + arc_tol; ++turn)
            a1 += 2 * STEP_PI;
        if (a1 - a0 > 2 * STEP_PI)
            a1 -= 2 * STEP_PI;
        if (dist3(pa, pb) <= r->tol * 10 && a1 - a0 < STEP_PI)
            a1 = a0 + 2 * STEP_PI;
    }
    sc_nurbs_curve c;
    if (sc_nurbs_arc(o, x, y, rx, ry, a0, a1, &c, NULL) != SC_OK)
        return step_fail(f, idx, SC_ERR_INVALID, "cannot build the arc %g..%g", a0, a1);
    if (sc_curve_list_push(out, &c) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

/* PARABOLA(name, position, focal_dist) or HYPERBOLA(name, position, semi_axis, semi_imag_axis):
 * its frame and sizes (b = 0 for a parabola). */
typedef struct open_conic_def {
    double o[3], x[3], y[3], a, b;
    int hyperbola;
} open_conic_def;

static sc_status open_conic_read(step_reader *r, int idx, open_conic_def *c)
{
    step_file *f = r->f;
    int l = own_params(r, idx), pl;
    double z[3];
    sc_status st;
    c->hyperbola = step_has(r, idx, STEP_T_HYPERBOLA), c->b = 0;
    if ((st = step_ref(f, idx, l, 1, 0, &pl)) || (st = step_placement(r, pl, c->o, c->x, c->y, z)) ||
        (st = step_real(f, idx, l, 2, &c->a)) || (c->hyperbola && (st = step_real(f, idx, l, 3, &c->b))))
        return st;
    if (!(c->a > 0) || (c->hyperbola && !(c->b > 0)))
        return step_fail(f, idx, SC_ERR_INVALID, "size %g, %g is not positive", c->a, c->b);
    return SC_OK;
}

/* The point at STEP's parameter t: o + a (t^2 x + 2 t y), or o + a cosh(t) x + b sinh(t) y. */
static void open_conic_point(const open_conic_def *c, double t, double p[3])
{
    double u = c->hyperbola ? c->a * cosh(t) : c->a * t * t, v = c->hyperbola ? c->b * sinh(t) : 2 * c->a * t;
    for (int k = 0; k < 3; ++k)
        p[k] = c->o[k] + u * c->x[k] + v * c->y[k];
}

/* The parameter of a point on the curve, from its y coordinate (monotonic in t on both). */
static double open_conic_param(const open_conic_def *c, const double p[3])
{
    double d[3] = {p[0] - c->o[0], p[1] - c->o[1], p[2] - c->o[2]}, y = dot3(d, c->y);
    return c->hyperbola ? asinh(y / c->b) : y / (2 * c->a);
}

/* The piece of a parabola or hyperbola from vertex pa to vertex pb, exact (math/nurbs_conic.h). */
static sc_status open_conic(step_reader *r, int idx, const double *pa, const double *pb, step_curves *out)
{
    step_file *f = r->f;
    if (!pa)
        return step_fail(f, idx, SC_ERR_INVALID, "unbounded %s used without end points",
                         step_type_name(f, idx));
    open_conic_def c;
    sc_status st = open_conic_read(r, idx, &c);
    if (st != SC_OK)
        return st;
    double ta = open_conic_param(&c, pa), tb = open_conic_param(&c, pb);
    if (!(tb > ta))
        return step_fail(f, idx, SC_ERR_INVALID, "edge vertices run against the curve (parameters %g >= %g)",
                         ta, tb);
    sc_nurbs_curve n;
    st = c.hyperbola ? sc_nurbs_hyperbola(c.o, c.x, c.y, c.a, c.b, ta, tb, &n)
                     : sc_nurbs_parabola(c.o, c.x, c.y, c.a, ta, tb, &n);
    if (st != SC_OK)
        return step_fail(f, idx, st, "cannot build the %s piece %g..%g", step_type_name(f, idx), ta, tb);
    if (sc_curve_list_push(out, &n) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

static void reverse_pieces(step_curves *l, int first)
{
    for (int i = first, j = l->n - 1; i < j; ++i, --j) {
        sc_nurbs_curve t = l->c[i];
        l->c[i] = l->c[j], l->c[j] = t;
    }
    for (int i = first; i < l->n; ++i)
        sc_nurbs_curve_reverse(&l->c[i]);
}

/* TRIMMED_CURVE(name, basis, trim_1, trim_2, sense_agreement, master): the trim points, from
 * CARTESIAN_POINTs or, for lines and conics, PARAMETER_VALUEs. */
static sc_status trim_points(step_reader *r, int idx, int list, int which, int basis, double p[3])
{
    step_file *f = r->f;
    int node, n;
    sc_status st = step_list(f, idx, list, which, &node, &n);
    if (st != SC_OK)
        return st;
    double par = NAN;
    for (int c = f->par[node].u.list.first; c >= 0; c = f->par[c].next) {
        if (f->par[c].kind == STEP_P_REF) {
            int pi;
            if ((st = step_node_ref(f, idx, c, &pi)) == SC_OK && step_has(r, pi, STEP_T_CARTESIAN_POINT))
                return step_point(r, pi, p);
        } else if (step_node_real(f, idx, c, &par) != SC_OK)
            return st;
    }
    if (isnan(par))
        return step_fail(f, idx, SC_ERR_PARSE, "trim %d has neither a point nor a parameter", which - 1);
    int l = own_params(r, basis), pl;
    if (step_has(r, basis, STEP_T_LINE)) {
        double o[3], v[3];
        int vi;
        if ((st = step_ref(f, basis, l, 1, 0, &pl)) || (st = step_point(r, pl, o)) ||
            (st = step_ref(f, basis, l, 2, 0, &vi)) || (st = vector(r, vi, v)))
            return st;
        for (int k = 0; k < 3; ++k)
            p[k] = o[k] + par * v[k];
        return SC_OK;
    }
    if (step_has(r, basis, STEP_T_CIRCLE) || step_has(r, basis, STEP_T_ELLIPSE)) {
        double o[3], x[3], y[3], z[3], rx, ry;
        if ((st = step_ref(f, basis, l, 1, 0, &pl)) || (st = step_placement(r, pl, o, x, y, z)) ||
            (st = step_real(f, basis, l, 2, &rx)))
            return st;
        ry = rx;
        if (step_has(r, basis, STEP_T_ELLIPSE) && (st = step_real(f, basis, l, 3, &ry)))
            return st;
        double a = par * r->angle_scale;
        for (int k = 0; k < 3; ++k)
            p[k] = o[k] + rx * cos(a) * x[k] + ry * sin(a) * y[k];
        return SC_OK;
    }
    if (step_has(r, basis, STEP_T_PARABOLA) || step_has(r, basis, STEP_T_HYPERBOLA)) {
        open_conic_def c;
        if ((st = open_conic_read(r, basis, &c)))
            return st;
        open_conic_point(&c, par, p);
        return SC_OK;
    }
    /* B-splines: STEP's parameter is the knot parameter. */
    step_curves tmp = {0};
    if ((st = step_curve(r, basis, 1, NULL, NULL, 1, &tmp)))
        return st;
    if (tmp.n != 1) {
        sc_curve_list_free(&tmp);
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "parameter trim of a composite basis curve");
    }
    sc_nurbs_curve_eval(&tmp.c[0], par, p);
    sc_curve_list_free(&tmp);
    return SC_OK;
}

sc_status step_curve(step_reader *r, int idx, int depth, const double *p0, const double *p1, int sense,
                     step_curves *out)
{
    step_file *f = r->f;
    if (depth > STEP_MAX_DEPTH)
        return step_fail(f, idx, SC_ERR_PARSE, "curve references nested deeper than %d (a cycle?)",
                         STEP_MAX_DEPTH);
    const double *pa = sense ? p0 : p1, *pb = sense ? p1 : p0;
    int first = out->n, l = own_params(r, idx);
    sc_status st = SC_OK;
    if (step_has(r, idx, STEP_T_SURFACE_CURVE) || step_has(r, idx, STEP_T_SEAM_CURVE) ||
        step_has(r, idx, STEP_T_INTERSECTION_CURVE) || step_has(r, idx, STEP_T_BOUNDED_SURFACE_CURVE)) {
        /* In a complex instance the SURFACE_CURVE part starts at curve_3d (the name belongs to
         * the REPRESENTATION_ITEM part). */
        int c3, sl = step_params_of(r, idx, STEP_T_SURFACE_CURVE);
        if (f->ent[idx].n_parts == 1 || sl < 0)
            sl = -1;
        if ((st = sl >= 0 ? step_ref(f, idx, sl, 0, 0, &c3) : step_ref(f, idx, l, 1, 0, &c3)))
            return st;
        return step_curve(r, c3, depth + 1, p0, p1, sense, out);
    }
    if (step_has(r, idx, STEP_T_LINE)) {
        if (!pa) {
            return step_fail(f, idx, SC_ERR_INVALID, "unbounded line used without end points");
        }
        st = line_piece(r, idx, pa, pb, out);
    } else if (step_has(r, idx, STEP_T_CIRCLE) || step_has(r, idx, STEP_T_ELLIPSE)) {
        st = conic(r, idx, pa, pb, out);
    } else if (step_has(r, idx, STEP_T_PARABOLA) || step_has(r, idx, STEP_T_HYPERBOLA)) {
        st = open_conic(r, idx, pa, pb, out);
    } else if (step_has(r, idx, STEP_T_B_SPLINE_CURVE) ||
               step_has(r, idx, STEP_T_B_SPLINE_CURVE_WITH_KNOTS) || step_has(r, idx, STEP_T_BEZIER_CURVE) ||
               step_has(r, idx, STEP_T_UNIFORM_CURVE) || step_has(r, idx, STEP_T_QUASI_UNIFORM_CURVE) ||
               step_has(r, idx, STEP_T_POLYLINE)) {
        sc_nurbs_curve c = {0};
        st = step_has(r, idx, STEP_T_POLYLINE) ? polyline(r, idx, 3, &c) : bspline_curve(r, idx, 3, &c);
        if (st == SC_OK)
            st = trim_nurbs(r, idx, &c, NULL, pa, pb, out);
        sc_nurbs_curve_free(&c);
    } else if (step_has(r, idx, STEP_T_TRIMMED_CURVE)) {
        int basis;
        const char *agree;
        if ((st = step_ref(f, idx, l, 1, 0, &basis)) || (st = step_enum(f, idx, l, 4, &agree)))
            return st;
        if (pa)
            return step_curve(r, basis, depth + 1, p0, p1, sense, out);
        double t1[3], t2[3];
        if ((st = trim_points(r, idx, l, 2, basis, t1)) || (st = trim_points(r, idx, l, 3, basis, t2)))
            return st;
        /* The trimmed curve runs from trim_1 to trim_2, against the basis for sense_agreement
         * .F. (ISO 10303-42 trimmed_curve: decreasing parameter): the basis from trim_2 to trim_1,
         * reversed. (bm2_pe_t4-B.stp: TRIMMED_CURVE(circle, 90, 0, .F.) is the quarter arc from
         * 90 down to 0 degrees, not three quarters from 0 up to 90.) */
        return step_curve(r, basis, depth + 1, t1, t2, strcmp(agree, "F") != 0, out);
    } else if (step_has(r, idx, STEP_T_COMPOSITE_CURVE)) {
        int segs, n;
        if ((st = step_list(f, idx, l, 1, &segs, &n)))
            return st;
        for (int c = f->par[segs].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next) {
            int seg, parent;
            const char *same;
            if ((st = step_node_ref(f, idx, c, &seg)))
                break;
            if (!step_has(r, seg, STEP_T_COMPOSITE_CURVE_SEGMENT)) {
                st = step_fail(f, seg, SC_ERR_PARSE, "expected a COMPOSITE_CURVE_SEGMENT");
                break;
            }
            int sl = step_params_of(r, seg, STEP_T_COMPOSITE_CURVE_SEGMENT);
            if ((st = step_enum(f, seg, sl, 1, &same)) || (st = step_ref(f, seg, sl, 2, 0, &parent)))
                break;
            st = step_curve(r, parent, depth + 1, NULL, NULL, strcmp(same, "F") != 0, out);
        }
        /* An edge on a composite runs from vertex to vertex, which are its ends. */
    } else {
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "curve type %s is not supported",
                         step_type_name(f, idx));
    }
    if (st == SC_OK && !sense)
        reverse_pieces(out, first);
    return st;
}

/* The 2D line o + t v over [t0, t1], parametrised by t. */
static sc_status line_2d(const double o[2], const double v[2], double t0, double t1, sc_nurbs_curve *c)
{
    sc_status st = sc_nurbs_curve_init(c, 1, 2, 2);
    if (st != SC_OK)
        return st;
    for (int k = 0; k < 2; ++k)
        c->ctrl[k] = o[k] + t0 * v[k], c->ctrl[2 + k] = o[k] + t1 * v[k];
    c->knots[0] = c->knots[1] = t0, c->knots[2] = c->knots[3] = t1;
    return SC_OK;
}

/* The piece of an unbounded 2D LINE(name, pnt, VECTOR) between the vertices pa, pb (in the
 * line's direction). In a periodic direction the line meets each vertex once per turn: pa is
 * sought on the turn centred on the surface's domain, pb on the turn that follows pa (pb = pa
 * is the whole turn: a circle edge). Otherwise both are sought on a stretch twice the domain's
 * size around it. */
static sc_status pcurve_line(step_reader *r, int idx, const on_surface *on, const double *pa,
                             const double *pb, step_curves *out)
{
    step_file *f = r->f;
    int l = own_params(r, idx), pi, vi;
    double o[3], v[3];
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &pi)) || (st = step_point(r, pi, o)) ||
        (st = step_ref(f, idx, l, 2, 0, &vi)) || (st = vector(r, vi, v)))
        return st;
    double vv = v[0] * v[0] + v[1] * v[1];
    if (!(vv > 0))
        return step_fail(f, idx, SC_ERR_INVALID, "zero direction");
    /* The domain in the file's parameters (the arc map is the identity at segment ends, so
     * the NURBS domain's ends are the file's, up to the angle unit). The line is sought where
     * it crosses the domain in its bounded directions; in a periodic one over a turn. */
    double lo[2], hi[2], centre[2], turn = INFINITY, w0 = -INFINITY, w1 = INFINITY;
    sc_nurbs_surface_domain(on->s, &lo[0], &hi[0], &lo[1], &hi[1]);
    for (int k = 0; k < 2; ++k) {
        double sc = on->map && on->map->arc[k] ? on->map->scale[k] : 1.0;
        lo[k] /= sc, hi[k] /= sc, centre[k] = 0.5 * (lo[k] + hi[k]);
        if (v[k] == 0)
            continue;
        if (on->map && on->map->period[k] > 0)
            turn = fmin(turn, on->map->period[k] / fabs(v[k]));
        else {
            double a = (lo[k] - o[k]) / v[k], b = (hi[k] - o[k]) / v[k];
            w0 = fmax(w0, fmin(a, b)), w1 = fmin(w1, fmax(a, b));
        }
    }
    if (!isfinite(w0)) {
        /* Only periodic directions: the turn centred on the domain. */
        double tc = ((centre[0] - o[0]) * v[0] + (centre[1] - o[1]) * v[1]) / vv;
        w0 = tc - 0.5 * turn, w1 = tc + 0.5 * turn;
    }
    if (!(w1 > w0) || !isfinite(w1 - w0))
        return step_fail(f, idx, SC_ERR_INVALID, "parameter line does not cross the surface's domain");
    double ta, tb, da, db;
    sc_nurbs_curve line;
    if (line_2d(o, v, w0, w1, &line) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    ta = closest_param(&line, on, pa, &da);
    if (isfinite(turn)) {
        sc_nurbs_curve_free(&line);
        if (line_2d(o, v, ta, ta + turn, &line) != SC_OK)
            return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
        tb = dist3(pa, pb) <= 10 * r->tol ? (db = 0, ta + turn) : closest_param(&line, on, pb, &db);
    } else
        tb = closest_param(&line, on, pb, &db);
    sc_nurbs_curve_free(&line);
    if (fmax(da, db) > 100 * r->tol)
        return step_fail(f, idx, SC_ERR_INVALID, "parameter line misses its edge's vertices by %g",
                         fmax(da, db));
    if (line_2d(o, v, ta, tb, &line) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    if (sc_curve_list_push(out, &line) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

typedef struct mapped_curve {
    const sc_nurbs_curve *c;
    const step_uv_map *map;
} mapped_curve;

static void mapped_point(void *ctx, double t, double *uv)
{
    const mapped_curve *m = ctx;
    double fuv[3] = {0, 0, 0};
    sc_nurbs_curve_eval(m->c, t, fuv);
    step_uv_map_apply(m->map, fuv, uv);
}

/* The file-parameter pieces out->c[first..] in the NURBS's parameters: a line along
 * one parameter direction by its end points (the map is monotone per direction, so its image
 * is the segment between the images of the ends), anything else by a cubic fit within tol_uv. */
sc_status step_map_pieces(step_reader *r, int idx, const step_uv_map *map, double tol_uv, step_curves *out,
                          int first)
{
    if (!map || (!map->arc[0] && !map->arc[1]))
        return SC_OK;
    for (int i = first; i < out->n; ++i) {
        sc_nurbs_curve *c = &out->c[i];
        if (c->degree == 1 && c->n_ctrl == 2 && (c->ctrl[0] == c->ctrl[2] || c->ctrl[1] == c->ctrl[3])) {
            for (int j = 0; j < 2; ++j) {
                double uv[2];
                step_uv_map_apply(map, c->ctrl + 2 * j, uv);
                c->ctrl[2 * j] = uv[0], c->ctrl[2 * j + 1] = uv[1];
            }
            continue;
        }
        double t0, t1, max_err;
        sc_nurbs_curve_domain(c, &t0, &t1);
        mapped_curve m = {c, map};
        sc_nurbs_curve fit;
        sc_status st = sc_fit_curve(mapped_point, &m, 2, t0, t1, 3, tol_uv, 1024, &fit, &max_err, r->f->err);
        if (st != SC_OK)
            return step_fail(r->f, idx, st, "parameter curve not mapped to the surface within %g (%g)",
                             tol_uv, max_err);
        sc_nurbs_curve_free(c);
        *c = fit;
    }
    return SC_OK;
}

sc_status step_pcurve(step_reader *r, int idx, const sc_nurbs_surface *s, const step_uv_map *map,
                      double tol_uv, const double *p0, const double *p1, int sense, step_curves *out)
{
    step_file *f = r->f;
    const double *pa = sense ? p0 : p1, *pb = sense ? p1 : p0;
    const on_surface on = {s, map};
    int first = out->n;
    sc_status st;
    if (step_has(r, idx, STEP_T_LINE)) {
        if ((st = pcurve_line(r, idx, &on, pa, pb, out)))
            return st;
    } else if (step_has(r, idx, STEP_T_B_SPLINE_CURVE) ||
               step_has(r, idx, STEP_T_B_SPLINE_CURVE_WITH_KNOTS) || step_has(r, idx, STEP_T_BEZIER_CURVE) ||
               step_has(r, idx, STEP_T_UNIFORM_CURVE) || step_has(r, idx, STEP_T_QUASI_UNIFORM_CURVE) ||
               step_has(r, idx, STEP_T_POLYLINE)) {
        sc_nurbs_curve c = {0};
        st = step_has(r, idx, STEP_T_POLYLINE) ? polyline(r, idx, 2, &c) : bspline_curve(r, idx, 2, &c);
        if (st == SC_OK)
            st = trim_nurbs(r, idx, &c, &on, pa, pb, out);
        sc_nurbs_curve_free(&c);
        if (st != SC_OK)
            return st;
    } else
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "parameter curve type %s", step_type_name(f, idx));
    if ((st = step_map_pieces(r, idx, map, tol_uv, out, first)))
        return st;
    if (!sense)
        reverse_pieces(out, first);
    return SC_OK;
}

/* --- surfaces ---------------------------------------------------------------------------- */

void step_surface_free(step_surface *s)
{
    sc_nurbs_surface_free(&s->s);
    memset(s, 0, sizeof *s);
}

/* Range of dot(p - o, d) over the control points of the bounding pieces (a superset of the
 * curves' range, by the convex hull property), widened by 1 %. */
static int extent_along(const step_curves *bound, const double o[3], const double d[3], double *lo,
                        double *hi)
{
    *lo = INFINITY, *hi = -INFINITY;
    for (int i = 0; bound && i < bound->n; ++i)
        for (int j = 0; j < bound->c[i].n_ctrl; ++j) {
            const double *p = bound->c[i].ctrl + 3 * j;
            double q[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]}, h = dot3(q, d);
            *lo = fmin(*lo, h), *hi = fmax(*hi, h);
        }
    if (!(*hi >= *lo))
        return 0;
    double m = 0.01 * (*hi - *lo) + 1e-9 * (fabs(*hi) + fabs(*lo) + 1);
    *lo -= m, *hi += m;
    return 1;
}

static sc_status line_curve(const double a[3], const double b[3], sc_nurbs_curve *c)
{
    sc_status st = sc_nurbs_curve_init(c, 1, 2, 3);
    if (st != SC_OK)
        return st;
    memcpy(c->ctrl, a, 3 * sizeof *a);
    memcpy(c->ctrl + 3, b, 3 * sizeof *b);
    c->knots[0] = c->knots[1] = 0, c->knots[2] = c->knots[3] = 1;
    return SC_OK;
}

/* Full turn of profile about (o, z), u = angle from x (the profile must start in the x-z
 * half-plane for the seam to lie at angle 0 of the placement). */
static sc_status revolve(step_reader *r, int idx, const sc_nurbs_curve *profile, const double o[3],
                         const double z[3], sc_nurbs_surface *s)
{
    sc_status st = sc_nurbs_revolve(profile, o, z, 0, 2 * STEP_PI, 1, s);
    if (st != SC_OK)
        return step_fail(r->f, idx, st, "cannot build the surface of revolution");
    return SC_OK;
}

static sc_status bspline_surface(step_reader *r, int idx, sc_nurbs_surface *s)
{
    step_file *f = r->f;
    int base = step_params_of(r, idx, STEP_T_B_SPLINE_SURFACE), off = 0;
    int simple = base < 0;
    if (simple)
        base = own_params(r, idx), off = 1;
    long long du, dv;
    int rows, nu, nv = -1;
    sc_status st;
    if ((st = step_int(f, idx, base, off, &du)) || (st = step_int(f, idx, base, off + 1, &dv)) ||
        (st = step_list(f, idx, base, off + 2, &rows, &nu)))
        return st;
    if (du < 1 || du > SC_MAX_DEGREE || dv < 1 || dv > SC_MAX_DEGREE)
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "degrees %lld x %lld (supported 1..%d)", du, dv,
                         SC_MAX_DEGREE);
    int row = f->par[rows].u.list.first;
    if (row >= 0 && f->par[row].kind == STEP_P_LIST)
        nv = f->par[row].u.list.count;
    if (nu <= du || nv <= dv || (long long)nu * nv > STEP_MAX_CTRL)
        return step_fail(f, idx, SC_ERR_INVALID, "%d x %d control points for degrees %lld x %lld", nu, nv, du,
                         dv);
    if (sc_nurbs_surface_init(s, (int)du, (int)dv, nu, nv) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    /* control_points_list[i][j]: i runs along u, j along v; ours has u fastest. */
    for (int i = 0; i < nu; ++i, row = f->par[row].next) {
        if (f->par[row].kind != STEP_P_LIST || f->par[row].u.list.count != nv)
            return step_fail(f, idx, SC_ERR_PARSE, "control point row %d does not have %d points", i + 1, nv);
        int node = f->par[row].u.list.first;
        for (int j = 0; j < nv; ++j, node = f->par[node].next)
            if ((st = ctrl_point(r, idx, node, s->ctrl + 3 * ((size_t)j * (size_t)nu + (size_t)i), 3)))
                return st;
    }
    int kp = step_params_of(r, idx, STEP_T_B_SPLINE_SURFACE_WITH_KNOTS);
    if (kp >= 0) {
        int o = simple ? 8 : 0;
        if ((st = knot_vector(r, idx, kp, o, o + 2, nu + (int)du + 1, s->knots_u)) ||
            (st = knot_vector(r, idx, kp, o + 1, o + 3, nv + (int)dv + 1, s->knots_v)))
            return st;
    } else if (!implicit_knots(r, idx, (int)du, nu, s->knots_u, 1) ||
               !implicit_knots(r, idx, (int)dv, nv, s->knots_v, 1))
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "B-spline surface without knots");
    int wp = step_params_of(r, idx, STEP_T_RATIONAL_B_SPLINE_SURFACE);
    if (wp >= 0) {
        int wrows, n;
        if ((st = step_list(f, idx, wp, 0, &wrows, &n)))
            return st;
        if (n != nu)
            return step_fail(f, idx, SC_ERR_PARSE, "%d weight rows for %d control point rows", n, nu);
        int wr = f->par[wrows].u.list.first;
        for (int i = 0; i < nu; ++i, wr = f->par[wr].next) {
            if (f->par[wr].kind != STEP_P_LIST || f->par[wr].u.list.count != nv)
                return step_fail(f, idx, SC_ERR_PARSE, "weight row %d does not have %d weights", i + 1, nv);
            int w = f->par[wr].u.list.first;
            for (int j = 0; j < nv; ++j, w = f->par[w].next)
                if ((st = step_node_real(f, idx, w, &s->weights[(size_t)j * (size_t)nu + (size_t)i])))
                    return st;
        }
    }
    if (sc_nurbs_surface_validate(s, f->err) != SC_OK)
        return step_blame(f, idx, SC_ERR_INVALID);
    return SC_OK;
}

/* CYLINDRICAL_SURFACE(name, position, radius), CONICAL_SURFACE(name, position, radius,
 * semi_angle): a line at distance radius (+ v tan(semi_angle)) from the axis, turned. */
static sc_status cylinder_or_cone(step_reader *r, int idx, const step_curves *bound, sc_nurbs_surface *s)
{
    step_file *f = r->f;
    int cone = step_has(r, idx, STEP_T_CONICAL_SURFACE), l = own_params(r, idx), pl;
    double o[3], x[3], y[3], z[3], rad, ang = 0, lo, hi;
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &pl)) || (st = step_placement(r, pl, o, x, y, z)) ||
        (st = step_real(f, idx, l, 2, &rad)))
        return st;
    if (cone && (st = step_real(f, idx, l, 3, &ang)))
        return st;
    ang *= r->angle_scale;
    if (!(rad >= 0) || (!cone && !(rad > 0)) || !(fabs(ang) < 0.5 * STEP_PI) ||
        (cone && ang == 0 && !(rad > 0)))
        return step_fail(f, idx, SC_ERR_INVALID, "radius %g, semi-angle %g rad", rad, ang);
    if (!extent_along(bound, o, z, &lo, &hi))
        return step_fail(f, idx, SC_ERR_INVALID, "unbounded surface without edges to bound it");
    double t = tan(ang);
    if (cone && t != 0) {
        /* The apex (radius 0) is at height -rad / tan. A face lies on one nappe (on the far one
         * the radius is negative, which the same formula covers): a range that reaches across
         * the apex is cut there, keeping the side of the edges' middle. */
        double apex = -rad / t, mid = 0.5 * (lo + hi);
        if (lo < apex && apex < hi) {
            if (mid >= apex)
                lo = apex;
            else
                hi = apex;
        }
    }
    double a[3], b[3];
    for (int k = 0; k < 3; ++k)
        a[k] = o[k] + lo * z[k] + (rad + lo * t) * x[k], b[k] = o[k] + hi * z[k] + (rad + hi * t) * x[k];
    sc_nurbs_curve prof;
    if (line_curve(a, b, &prof) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    prof.knots[0] = prof.knots[1] = lo, prof.knots[2] = prof.knots[3] = hi;
    st = revolve(r, idx, &prof, o, z, s);
    sc_nurbs_curve_free(&prof);
    return st;
}

/* SPHERICAL_SURFACE(name, position, radius): the meridian half circle from the south pole to
 * the north pole in the x-z half-plane, turned (u longitude, v latitude: outward normal).
 * TOROIDAL_SURFACE(name, position, major, minor): the tube circle at distance major. */
static sc_status sphere_or_torus(step_reader *r, int idx, sc_nurbs_surface *s)
{
    step_file *f = r->f;
    int torus = !step_has(r, idx, STEP_T_SPHERICAL_SURFACE), l = own_params(r, idx), pl;
    double o[3], x[3], y[3], z[3], big = 0, rad;
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &pl)) || (st = step_placement(r, pl, o, x, y, z)))
        return st;
    if (torus && (st = step_real(f, idx, l, 2, &big)))
        return st;
    if ((st = step_real(f, idx, l, torus ? 3 : 2, &rad)))
        return st;
    if (!(rad > 0) || !(big >= 0))
        return step_fail(f, idx, SC_ERR_INVALID, "radii %g, %g", big, rad);
    double c[3];
    for (int k = 0; k < 3; ++k)
        c[k] = o[k] + big * x[k];
    sc_nurbs_curve prof;
    /* Meridian circle c + rad (cos t x + sin t z): t from -pi/2 to pi/2 for the sphere, -pi..pi
     * for the torus (its seam at the inner equator would also do; STEP's v = 0 is outside). */
    double t0 = torus ? 0 : -0.5 * STEP_PI, t1 = torus ? 2 * STEP_PI : 0.5 * STEP_PI;
    if (sc_nurbs_arc(c, x, z, rad, rad, t0, t1, &prof, NULL) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    st = revolve(r, idx, &prof, o, z, s);
    sc_nurbs_curve_free(&prof);
    return st;
}

/* SURFACE_OF_REVOLUTION(name, swept_curve, axis_position AXIS1_PLACEMENT(name, location,
 * axis)). STEP: S(u, v) = C(v) turned by u about the axis. */
static sc_status revolution(step_reader *r, int idx, int depth, const step_curves *bound, sc_nurbs_surface *s)
{
    step_file *f = r->f;
    int l = own_params(r, idx), ci, ai, pi, di;
    double o[3], z[3] = {0, 0, 1};
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &ci)) || (st = step_ref(f, idx, l, 2, 0, &ai)))
        return st;
    if (!step_has(r, ai, STEP_T_AXIS1_PLACEMENT))
        return step_fail(f, idx, SC_ERR_PARSE, "axis is not an AXIS1_PLACEMENT");
    int al = own_params(r, ai);
    if ((st = step_ref(f, ai, al, 1, 0, &pi)) || (st = step_point(r, pi, o)) ||
        (st = step_ref(f, ai, al, 2, 1, &di)))
        return st;
    if (di >= 0 && (st = step_direction(r, di, z)))
        return st;
    step_curves prof = {0};
    if (step_has(r, ci, STEP_T_LINE)) {
        /* An unbounded line profile: cut to the heights of the face's edges along the axis,
         * mapped back onto the line. */
        int ll = own_params(r, ci), lp, lv;
        double lo3[3], v[3], lo, hi;
        if ((st = step_ref(f, ci, ll, 1, 0, &lp)) || (st = step_point(r, lp, lo3)) ||
            (st = step_ref(f, ci, ll, 2, 0, &lv)) || (st = vector(r, lv, v)))
            return st;
        double vl = sqrt(dot3(v, v)), vd[3] = {v[0] / vl, v[1] / vl, v[2] / vl}, along = dot3(vd, z);
        if (fabs(along) > 1e-6) {
            if (!extent_along(bound, lo3, z, &lo, &hi))
                return step_fail(f, idx, SC_ERR_INVALID, "unbounded surface without edges to bound it");
            lo /= along, hi /= along;
        } else {
            /* A line perpendicular to the axis sweeps a plane annulus: bound by the radius. */
            double a = INFINITY, b = -INFINITY;
            for (int i = 0; bound && i < bound->n; ++i)
                for (int j = 0; j < bound->c[i].n_ctrl; ++j) {
                    const double *p = bound->c[i].ctrl + 3 * j;
                    double q[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]}, h = dot3(q, z), rr;
                    rr = sqrt(fmax(0, dot3(q, q) - h * h));
                    a = fmin(a, rr), b = fmax(b, rr);
                }
            double q0[3] = {lo3[0] - o[0], lo3[1] - o[1], lo3[2] - o[2]}, s0 = dot3(q0, vd);
            lo = -b - s0 - 1e-3 * b, hi = b - s0 + 1e-3 * b;
            (void)a;
        }
        if (hi < lo) {
            double t = lo;
            lo = hi, hi = t;
        }
        double a[3], b[3];
        for (int k = 0; k < 3; ++k)
            a[k] = lo3[k] + lo * vd[k], b[k] = lo3[k] + hi * vd[k];
        sc_nurbs_curve c;
        if (line_curve(a, b, &c) != SC_OK || sc_curve_list_push(&prof, &c) != SC_OK)
            return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    } else if ((st = step_curve(r, ci, depth + 1, NULL, NULL, 1, &prof)))
        return st;
    if (prof.n != 1) {
        sc_curve_list_free(&prof);
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "swept curve of %d pieces", prof.n);
    }
    /* The seam of our NURBS is at the profile; STEP's u = 0 is there too. */
    st = revolve(r, idx, &prof.c[0], o, z, s);
    sc_curve_list_free(&prof);
    return st;
}

/* SURFACE_OF_LINEAR_EXTRUSION(name, swept_curve, extrusion_axis VECTOR): C(u) + v d. */
static sc_status extrusion(step_reader *r, int idx, int depth, const step_curves *bound, sc_nurbs_surface *s)
{
    step_file *f = r->f;
    int l = own_params(r, idx), ci, vi;
    double d[3];
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &ci)) || (st = step_ref(f, idx, l, 2, 0, &vi)) ||
        (st = vector(r, vi, d)))
        return st;
    double len = sqrt(dot3(d, d));
    if (!(len > 0))
        return step_fail(f, idx, SC_ERR_INVALID, "zero extrusion vector");
    double du[3] = {d[0] / len, d[1] / len, d[2] / len};
    step_curves prof = {0};
    if ((st = step_curve(r, ci, depth + 1, NULL, NULL, 1, &prof)))
        return st;
    if (prof.n != 1) {
        sc_curve_list_free(&prof);
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "swept curve of %d pieces", prof.n);
    }
    sc_nurbs_curve *c = &prof.c[0];
    /* v range: every face point p = C(u) + v d, so v = dot(p - C(u), d) lies between the
     * edges' range minus the curve's range (both over control points). */
    const double zero[3] = {0, 0, 0};
    double plo, phi, clo = INFINITY, chi = -INFINITY;
    if (!extent_along(bound, zero, du, &plo, &phi)) {
        sc_curve_list_free(&prof);
        return step_fail(f, idx, SC_ERR_INVALID, "unbounded surface without edges to bound it");
    }
    for (int j = 0; j < c->n_ctrl; ++j) {
        double h = dot3(c->ctrl + 3 * j, du);
        clo = fmin(clo, h), chi = fmax(chi, h);
    }
    double v0 = plo - chi, v1 = phi - clo;
    if (sc_nurbs_surface_init(s, c->degree, 1, c->n_ctrl, 2) != SC_OK) {
        sc_curve_list_free(&prof);
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    }
    memcpy(s->knots_u, c->knots, sizeof(double) * (size_t)(c->n_ctrl + c->degree + 1));
    s->knots_v[0] = s->knots_v[1] = v0, s->knots_v[2] = s->knots_v[3] = v1;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < c->n_ctrl; ++i) {
            double v = j ? v1 : v0;
            for (int k = 0; k < 3; ++k)
                s->ctrl[3 * (j * c->n_ctrl + i) + k] = c->ctrl[3 * i + k] + v * du[k];
            s->weights[j * c->n_ctrl + i] = c->weights[i];
        }
    sc_curve_list_free(&prof);
    return SC_OK;
}

int step_is_bspline_surface(const step_reader *r, int idx)
{
    return step_has(r, idx, STEP_T_B_SPLINE_SURFACE) ||
           step_has(r, idx, STEP_T_B_SPLINE_SURFACE_WITH_KNOTS) || step_has(r, idx, STEP_T_BEZIER_SURFACE) ||
           step_has(r, idx, STEP_T_UNIFORM_SURFACE) || step_has(r, idx, STEP_T_QUASI_UNIFORM_SURFACE);
}

sc_status step_surface_build(step_reader *r, int idx, int depth, const step_curves *bound, step_surface *out)
{
    step_file *f = r->f;
    memset(out, 0, sizeof *out);
    if (depth > STEP_MAX_DEPTH)
        return step_fail(f, idx, SC_ERR_PARSE, "surface references nested deeper than %d", STEP_MAX_DEPTH);
    int l = own_params(r, idx);
    if (step_has(r, idx, STEP_T_PLANE)) {
        int pl;
        double z[3];
        sc_status st = step_ref(f, idx, l, 1, 0, &pl);
        if (st == SC_OK)
            st = step_placement(r, pl, out->origin, out->ex, out->ey, z);
        out->plane = 1;
        return st;
    }
    /* u is the angle on all four (one turn from 0 in four quarter arcs, as revolve() builds
     * it); v is the height along the axis on cylinders and cones, the latitude from -pi/2
     * on spheres and the tube's angle from 0 on tori. */
    const double turn = 2 * STEP_PI / r->angle_scale;
    if (step_has(r, idx, STEP_T_CYLINDRICAL_SURFACE) || step_has(r, idx, STEP_T_CONICAL_SURFACE)) {
        out->file_uv = 1;
        out->map = (step_uv_map){
            .arc = {1, 0}, .step = {0.5 * STEP_PI, 0}, .scale = {r->angle_scale, 1}, .period = {turn, 0}};
        return cylinder_or_cone(r, idx, bound, &out->s);
    }
    if (step_has(r, idx, STEP_T_SPHERICAL_SURFACE) || step_has(r, idx, STEP_T_TOROIDAL_SURFACE) ||
        step_has(r, idx, STEP_T_DEGENERATE_TOROIDAL_SURFACE)) {
        int sphere = step_has(r, idx, STEP_T_SPHERICAL_SURFACE);
        out->file_uv = 1;
        out->map = (step_uv_map){.arc = {1, 1},
                                 .a0 = {0, sphere ? -0.5 * STEP_PI : 0},
                                 .step = {0.5 * STEP_PI, 0.5 * STEP_PI},
                                 .scale = {r->angle_scale, r->angle_scale},
                                 .period = {turn, sphere ? 0 : turn}};
        return sphere_or_torus(r, idx, &out->s);
    }
    if (step_has(r, idx, STEP_T_SURFACE_OF_REVOLUTION))
        return revolution(r, idx, depth, bound, &out->s);
    if (step_has(r, idx, STEP_T_SURFACE_OF_LINEAR_EXTRUSION))
        return extrusion(r, idx, depth, bound, &out->s);
    if (step_is_bspline_surface(r, idx)) {
        out->file_uv = 1; /* the same parameters, no map */
        return bspline_surface(r, idx, &out->s);
    }
    if (step_has(r, idx, STEP_T_RECTANGULAR_TRIMMED_SURFACE)) {
        /* The face's loops trim it; the basis alone is the geometry. */
        int basis;
        sc_status st = step_ref(f, idx, l, 1, 0, &basis);
        return st ? st : step_surface_build(r, basis, depth + 1, bound, out);
    }
    if (step_has(r, idx, STEP_T_OFFSET_SURFACE)) {
        int basis;
        double d;
        sc_status st;
        if ((st = step_ref(f, idx, l, 1, 0, &basis)) || (st = step_real(f, idx, l, 2, &d)))
            return st;
        step_surface b;
        if ((st = step_surface_build(r, basis, depth + 1, bound, &b)))
            return st;
        if (b.plane) {
            *out = b;
            double n[3];
            cross3(b.ex, b.ey, n);
            for (int k = 0; k < 3; ++k)
                out->origin[k] += d * n[k];
            return SC_OK;
        }
        /* Fitted within the trim tolerance, and for hard bases at up to 100 times it. */
        double max_err, tol = r->tol;
        st = SC_ERR_INVALID;
        for (int step = 0; step < 3 && st != SC_OK; ++step, tol *= 10)
            st = sc_offset_surface_fit(&b.s, d, tol, &out->s, &max_err, f->err);
        step_surface_free(&b);
        return st == SC_OK ? SC_OK : step_blame(f, idx, st);
    }
    return step_fail(f, idx, SC_ERR_UNSUPPORTED, "surface type %s is not supported", step_type_name(f, idx));
}
