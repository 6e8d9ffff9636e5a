/* IGES surface entities as NURBS surfaces (IGES 5.3 §4.9–4.35): 108 plane, 120 surface of
 * revolution, 122 tabulated cylinder, 128 rational B-spline surface, 140 offset surface, 190
 * plane surface, 196 sphere and 198 torus (exact rational forms), each with the exact map from
 * its IGES parameters to the NURBS ones (trim curves are written in the IGES parameters,
 * model/model.h wants the NURBS ones).
 *
 * Planes have no extent of their own; they are kept as a frame and become a bilinear patch
 * over the box of their trim curves once those are known (model/loop_build.h). Their IGES
 * parameters are the coordinates in that frame, so the patch is parametrised by them. */
#include "io/iges_file.h"
#include "math/nurbs_conic.h"
#include "math/nurbs_restrict.h"
#include "math/nurbs_ruled.h"

#include "core/alloc.h"
#include "model/fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int iges_is_surface(int type)
{
    return type == 108 || type == 114 || type == 118 || type == 120 || type == 122 || type == 128 ||
           type == 140 || type == 190 || type == 192 || type == 194 || type == 196 || type == 198;
}

void iges_surface_free(iges_surface *s)
{
    sc_nurbs_surface_free(&s->s);
    sc_curve_list_free(&s->boundary);
    memset(s, 0, sizeof *s);
}

static void transform_vec(const double m[12], double v[3])
{
    double x = v[0], y = v[1], z = v[2];
    v[0] = m[0] * x + m[1] * y + m[2] * z;
    v[1] = m[4] * x + m[5] * y + m[6] * z;
    v[2] = m[8] * x + m[9] * y + m[10] * z;
}

static void transform_point(const double m[12], double p[3])
{
    transform_vec(m, p);
    p[0] += m[3], p[1] += m[7], p[2] += m[11];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* A frame (ex, ey) perpendicular to the unit normal n: ex is the coordinate axis least aligned
 * with n projected onto the plane, so a plane z = c gets u = x, v = y. */
static void plane_axes(const double n[3], double ex[3], double ey[3])
{
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (fabs(n[i]) < fabs(n[k]))
            k = i;
    double e[3] = {0, 0, 0};
    e[k] = 1;
    double d = dot3(e, n), l = 0;
    for (int i = 0; i < 3; ++i)
        ex[i] = e[i] - d * n[i], l += ex[i] * ex[i];
    for (int i = 0; i < 3; ++i)
        ex[i] /= sqrt(l);
    cross3(n, ex, ey);
}

/* 128 (§4.24): K1, K2, M1, M2, PROP1-5, knots S, T, weights, points (u fastest), U0..V1. */
static sc_status bspline_surface(iges_file *f, int idx, sc_nurbs_surface *s)
{
    int k1, k2, m1, m2, prop[5];
    sc_status st;
    if ((st = iges_int(f, idx, 1, &k1)) || (st = iges_int(f, idx, 2, &k2)) ||
        (st = iges_int(f, idx, 3, &m1)) || (st = iges_int(f, idx, 4, &m2)))
        return st;
    for (int i = 0; i < 5; ++i)
        if ((st = iges_int(f, idx, 5 + i, &prop[i])))
            return st;
    int np = iges_n_params(f, idx);
    /* Counts are bounded by the data before any product is formed (no overflow). */
    long long n = k1 >= 0 && k2 >= 0 && k1 <= np && k2 <= np ? (long long)(k1 + 1) * (k2 + 1) : 0;
    if (sc_nurbs_check_shape(m1, k1 + 1LL, -1, "surface u", f->err) != SC_OK ||
        sc_nurbs_check_shape(m2, k2 + 1LL, -1, "surface v", f->err) != SC_OK)
        return iges_blame(f, idx, SC_ERR_INVALID);
    if (k1 > np || k2 > np || 9 + (long long)(k1 + m1 + 2) + (k2 + m2 + 2) + 4 * n > np)
        return iges_fail(f, idx, SC_ERR_PARSE,
                         "degrees %d x %d with %d x %d control points do not fit the data (%d values)", m1,
                         m2, k1 + 1, k2 + 1, iges_n_params(f, idx));
    if (sc_nurbs_surface_init(s, m1, m2, k1 + 1, k2 + 1) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory for %lld control points", n);
    int p = 10, nu = k1 + m1 + 2, nv = k2 + m2 + 2;
    if ((st = iges_reals(f, idx, p, nu, s->knots_u)) || (st = iges_reals(f, idx, p + nu, nv, s->knots_v)) ||
        (st = iges_reals(f, idx, p + nu + nv, (int)n, s->weights)) ||
        (st = iges_reals(f, idx, p + nu + nv + (int)n, 3 * (int)n, s->ctrl)))
        return st;
    if (prop[2] == 1)
        for (long long i = 0; i < n; ++i)
            s->weights[i] = 1.0;
    if (sc_nurbs_surface_validate(s, f->err) != SC_OK)
        return iges_blame(f, idx, SC_ERR_INVALID);
    /* U0, U1, V0, V1: the surface is only that part of the spline (44 of the corpus's 116 use a
     * proper sub-range). Like 126's V0, V1 only a proper sub-range is applied; ends outside the
     * knot range are rounding. */
    double r[4];
    const int at = p + nu + nv + 4 * (int)n;
    if (np >= at + 3 && iges_reals(f, idx, at, 4, r) == SC_OK) {
        double u0, u1, v0, v1;
        sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
        const double eu = 1e-12 * (u1 - u0), ev = 1e-12 * (v1 - v0);
        const double a = r[0] > u0 + eu ? r[0] : u0, b = r[1] < u1 - eu ? r[1] : u1;
        const double c = r[2] > v0 + ev ? r[2] : v0, d = r[3] < v1 - ev ? r[3] : v1;
        if ((a > u0 || b < u1 || c > v0 || d < v1) && b > a && d > c &&
            sc_nurbs_surface_restrict(s, a, b, c, d) != SC_OK)
            return iges_fail(f, idx, SC_ERR_INVALID, "cannot restrict the surface to [%g, %g] x [%g, %g]",
                             r[0], r[1], r[2], r[3]);
    }
    return SC_OK;
}

/* One curve entity as a single NURBS (generatrix, directrix). */
static sc_status single_curve(iges_file *f, int idx, int child, int depth, sc_nurbs_curve *c,
                              iges_param_map *map, const char *role)
{
    if (child < 0)
        return iges_fail(f, idx, SC_ERR_PARSE, "%s pointer is null", role);
    if (!iges_is_curve(f->ent[child].type))
        return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "%s is entity %d of type %d, not a curve", role,
                         2 * child + 1, f->ent[child].type);
    sc_curve_list l = {0};
    sc_status st = iges_curve_build(f, child, depth + 1, &l, map);
    if (st == SC_OK && l.n != 1)
        st = iges_fail(f, idx, SC_ERR_UNSUPPORTED,
                       "%s (entity %d) has %d pieces; only single curves are supported", role, 2 * child + 1,
                       l.n);
    if (st == SC_OK) {
        *c = l.c[0];
        memset(&l.c[0], 0, sizeof l.c[0]);
    }
    sc_curve_list_free(&l);
    return st;
}

/* The surface swept by generatrix gen rotating about the axis through a with unit direction d
 * by the angles [sa, ta] (ta - sa <= 2 pi), exactly (math/nurbs_conic.h): NURBS u = the
 * generatrix's parameter, v = the rotation's, mapped from the angle by out->map_v (the exact
 * map of the rational arc of (n_v - 1) / 2 segments). */
static sc_status revolve(const sc_nurbs_curve *gen, const double a[3], const double d[3], double sa,
                         double ta, iges_surface *out)
{
    sc_status st = sc_nurbs_revolve(gen, a, d, sa, ta, 0, &out->s);
    if (st == SC_OK)
        out->map_v = (iges_param_map){IGES_MAP_ARC, sa, ta, (out->s.n_v - 1) / 2};
    return st;
}

/* 118 (§4.14) ruled surface: S(u,v) = (1 - v) C1(u) + v C2(u) (DIRFLG 1: C2 runs backwards),
 * u, v in [0, 1], each curve's IGES parameter range mapped linearly onto u (form 1: equal
 * relative parameter; form 0: equal relative arc length, the same for lines and circular arcs,
 * whose IGES parameter is proportional to arc length). Exact (math/nurbs_ruled.h) where the
 * two NURBS parameters correspond affinely: both curves polynomial-parametrised as in IGES, or
 * arcs of the same sweep and segment count; the others have no exact NURBS form here. */
static sc_status ruled_surface(iges_file *f, int idx, int depth, iges_surface *out)
{
    int ci[2], dirflg, form = f->ent[idx].form;
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &ci[0])) || (st = iges_ptr(f, idx, 2, &ci[1])) ||
        (st = iges_int(f, idx, 3, &dirflg)))
        return st;
    sc_nurbs_curve c[2] = {{0}, {0}};
    iges_param_map m[2];
    st = single_curve(f, idx, ci[0], depth, &c[0], &m[0], "first curve");
    if (st == SC_OK)
        st = single_curve(f, idx, ci[1], depth, &c[1], &m[1], "second curve");
    for (int k = 0; st == SC_OK && form == 0 && k < 2; ++k)
        if (f->ent[ci[k]].type != 110 && f->ent[ci[k]].type != 100)
            st = iges_fail(f, idx, SC_ERR_UNSUPPORTED,
                           "form 0 (equal relative arc length) of a curve of type %d: only lines (110) and "
                           "circular arcs (100) are supported",
                           f->ent[ci[k]].type);
    const int arcs = m[0].kind == IGES_MAP_ARC && m[1].kind == IGES_MAP_ARC && m[0].n_seg == m[1].n_seg &&
                     fabs((m[0].a1 - m[0].a0) - (m[1].a1 - m[1].a0)) <= 1e-9 * (m[0].a1 - m[0].a0);
    if (st == SC_OK && !arcs && (m[0].kind != IGES_MAP_IDENTITY || m[1].kind != IGES_MAP_IDENTITY))
        st = iges_fail(f, idx, SC_ERR_UNSUPPORTED,
                       "the curves are parametrised differently (an arc and another curve, or arcs of "
                       "different sweep): no exact NURBS form");
    if (st == SC_OK && dirflg == 1)
        sc_nurbs_curve_reverse(&c[1]); /* an equal-segment arc reverses onto its own map */
    if (st == SC_OK && (st = sc_nurbs_ruled(&c[0], &c[1], &out->s)) != SC_OK)
        st = iges_fail(f, idx, st,
                       st == SC_ERR_UNSUPPORTED ? "the curves' rational weights differ: no exact NURBS form"
                                                : "cannot build the surface");
    if (st == SC_OK && arcs)
        out->map_u = (iges_param_map){IGES_MAP_UNIT_ARC, m[0].a0, m[0].a1, m[0].n_seg};
    else if (st == SC_OK) {
        /* Knots onto [0, 1]: then the NURBS u is the IGES u. */
        sc_nurbs_surface *r = &out->s;
        double u0 = r->knots_u[0], u1 = r->knots_u[r->n_u + r->degree_u];
        for (int i = 0; i < r->n_u + r->degree_u + 1; ++i)
            r->knots_u[i] = i <= r->degree_u ? 0 : i >= r->n_u ? 1 : (r->knots_u[i] - u0) / (u1 - u0);
    }
    sc_nurbs_curve_free(&c[0]), sc_nurbs_curve_free(&c[1]);
    return st;
}

/* In the IGES parameters of a surface of revolution the generatrix parameter is u and the
 * rotation angle (radians) v (§4.18, S(u,v) = rotation of C(u) by v). */
static sc_status revolution(iges_file *f, int idx, int depth, iges_surface *out)
{
    int axis_i, gen_i;
    double sa, ta;
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &axis_i)) || (st = iges_ptr(f, idx, 2, &gen_i)) ||
        (st = iges_real(f, idx, 3, &sa)) || (st = iges_real(f, idx, 4, &ta)))
        return st;
    if (axis_i < 0 || f->ent[axis_i].type != 110)
        return iges_fail(f, idx, SC_ERR_PARSE, "axis is not a line (110) entity");
    if (!(ta > sa) || ta - sa > 2 * IGES_PI + 1e-6)
        return iges_fail(f, idx, SC_ERR_INVALID,
                         "rotation angles %g..%g are not an increasing range of at most 2 pi", sa, ta);
    if (ta - sa > 2 * IGES_PI)
        ta = sa + 2 * IGES_PI;
    sc_nurbs_curve axis = {0}, gen = {0};
    iges_param_map gmap;
    st = single_curve(f, idx, axis_i, depth, &axis, NULL, "axis");
    if (st == SC_OK)
        st = single_curve(f, idx, gen_i, depth, &gen, &gmap, "generatrix");
    double a[3], d[3];
    if (st == SC_OK) {
        memcpy(a, axis.ctrl, sizeof a);
        double l = 0;
        for (int k = 0; k < 3; ++k)
            d[k] = axis.ctrl[3 + k] - a[k], l += d[k] * d[k];
        l = sqrt(l);
        if (!(l > 0))
            st = iges_fail(f, idx, SC_ERR_INVALID, "axis line has zero length");
        for (int k = 0; k < 3; ++k)
            d[k] /= l;
    }
    if (st == SC_OK && revolve(&gen, a, d, sa, ta, out) != SC_OK)
        st = iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    if (st == SC_OK)
        out->map_u = gmap;
    sc_nurbs_curve_free(&axis), sc_nurbs_curve_free(&gen);
    return st;
}

/* 122 (§4.19): S(u,v) = C(u) + v (L - C(u_start)), v in [0,1]. */
static sc_status tabulated_cylinder(iges_file *f, int idx, int depth, iges_surface *out)
{
    int dir_i;
    double l[3];
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &dir_i)) || (st = iges_reals(f, idx, 2, 3, l)))
        return st;
    sc_nurbs_curve c = {0};
    if ((st = single_curve(f, idx, dir_i, depth, &c, &out->map_u, "directrix")))
        return st;
    double t0, t1, c0[3];
    sc_nurbs_curve_domain(&c, &t0, &t1);
    sc_nurbs_curve_eval(&c, t0, c0);
    if (sc_nurbs_surface_init(&out->s, c.degree, 1, c.n_ctrl, 2) != SC_OK) {
        sc_nurbs_curve_free(&c);
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    }
    sc_nurbs_surface *s = &out->s;
    memcpy(s->knots_u, c.knots, sizeof(double) * (size_t)(c.n_ctrl + c.degree + 1));
    s->knots_v[0] = s->knots_v[1] = 0.0, s->knots_v[2] = s->knots_v[3] = 1.0;
    for (int i = 0; i < c.n_ctrl; ++i)
        for (int j = 0; j < 2; ++j) {
            for (int k = 0; k < 3; ++k)
                s->ctrl[3 * (j * c.n_ctrl + i) + k] = c.ctrl[3 * i + k] + j * (l[k] - c0[k]);
            s->weights[j * c.n_ctrl + i] = c.weights[i];
        }
    sc_nurbs_curve_free(&c);
    return SC_OK;
}

/* 108 (§4.10): A x + B y + C z = D; form +-1 is bounded by the closed curve PTR. */
static sc_status plane(iges_file *f, int idx, iges_surface *out)
{
    double abcd[4];
    int bound;
    sc_status st;
    if ((st = iges_reals(f, idx, 1, 4, abcd)) || (st = iges_ptr(f, idx, 5, &bound)))
        return st;
    double n[3] = {abcd[0], abcd[1], abcd[2]}, l = sqrt(dot3(n, n));
    if (!(l > 0))
        return iges_fail(f, idx, SC_ERR_INVALID, "plane with a zero normal");
    for (int k = 0; k < 3; ++k)
        n[k] /= l, out->origin[k] = n[k] * abcd[3] / l;
    plane_axes(n, out->ex, out->ey);
    out->kind = IGES_SURF_PLANE;
    if (bound >= 0 && f->ent[idx].form != 0) {
        if (!iges_is_curve(f->ent[bound].type))
            return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "bounding entity %d of type %d is not a curve",
                             2 * bound + 1, f->ent[bound].type);
        if ((st = iges_curve_build(f, bound, 1, &out->boundary, NULL)))
            return st;
    }
    return SC_OK;
}

/* 116 point / 123 direction used by 190, with the entity's transform (a direction rotates). */
static sc_status point_or_dir(iges_file *f, int from, int idx, int type, double p[3])
{
    if (idx < 0 || f->ent[idx].type != type)
        return iges_fail(f, from, SC_ERR_PARSE, "expected a %s (%d) entity",
                         type == 116 ? "point" : "direction", type);
    double m[12];
    sc_status st = iges_reals(f, idx, 1, 3, p);
    if (st == SC_OK)
        st = iges_entity_matrix(f, idx, m);
    if (st == SC_OK)
        type == 116 ? transform_point(m, p) : transform_vec(m, p);
    return st;
}

/* The frame of an analytic surface (IGES 5.3 §4.30-4.35): z the unit axis (123 at parameter
 * axis_at, or (0,0,1) when axis_at is 0), x the reference direction (123 at ref_at, form 1)
 * projected perpendicular to z, or the plane_axes choice when there is none; y = z x x. */
static sc_status analytic_frame(iges_file *f, int idx, int axis_at, int ref_at, double x[3], double y[3],
                                double z[3])
{
    int ai = -1, ri = -1;
    sc_status st;
    if (axis_at > 0 && (st = iges_ptr(f, idx, axis_at, &ai)))
        return st;
    if (ref_at > 0 && f->ent[idx].form == 1 && (st = iges_ptr(f, idx, ref_at, &ri)))
        return st;
    z[0] = 0, z[1] = 0, z[2] = 1;
    if (axis_at > 0 && (st = point_or_dir(f, idx, ai, 123, z)))
        return st;
    double l = sqrt(dot3(z, z));
    if (!(l > 0))
        return iges_fail(f, idx, SC_ERR_INVALID, "zero axis or normal direction");
    for (int k = 0; k < 3; ++k)
        z[k] /= l;
    plane_axes(z, x, y);
    if (ri >= 0) {
        double ref[3];
        if ((st = point_or_dir(f, idx, ri, 123, ref)))
            return st;
        double d = dot3(ref, z), len = 0;
        for (int k = 0; k < 3; ++k)
            ref[k] -= d * z[k], len += ref[k] * ref[k];
        if (len > 0) {
            for (int k = 0; k < 3; ++k)
                x[k] = ref[k] / sqrt(len);
            cross3(z, x, y);
        }
    }
    return SC_OK;
}

/* 190 (§4.30): location point, normal, and for form 1 a reference direction (the u axis). */
static sc_status plane_surface(iges_file *f, int idx, iges_surface *out)
{
    int pi;
    double n[3];
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &pi)) || (st = point_or_dir(f, idx, pi, 116, out->origin)) ||
        (st = analytic_frame(f, idx, 2, 3, out->ex, out->ey, n)))
        return st;
    out->kind = IGES_SURF_PLANE;
    return SC_OK;
}

/* Swaps the surface's u and v (control net, knots, degrees, parameter maps). */
static sc_status transpose(iges_surface *out)
{
    sc_nurbs_surface *a = &out->s, b;
    sc_status st = sc_nurbs_surface_init(&b, a->degree_v, a->degree_u, a->n_v, a->n_u);
    if (st != SC_OK)
        return st;
    memcpy(b.knots_u, a->knots_v, sizeof(double) * (size_t)(a->n_v + a->degree_v + 1));
    memcpy(b.knots_v, a->knots_u, sizeof(double) * (size_t)(a->n_u + a->degree_u + 1));
    for (int j = 0; j < a->n_v; ++j)
        for (int i = 0; i < a->n_u; ++i) {
            size_t from = (size_t)j * (size_t)a->n_u + (size_t)i, to = (size_t)i * (size_t)a->n_v + (size_t)j;
            memcpy(b.ctrl + 3 * to, a->ctrl + 3 * from, 3 * sizeof(double));
            b.weights[to] = a->weights[from];
        }
    sc_nurbs_surface_free(a);
    *a = b;
    iges_param_map m = out->map_u;
    out->map_u = out->map_v, out->map_v = m;
    return SC_OK;
}

/* 196 (§4.34) sphere and 198 (§4.35) torus, exactly: the meridian circle (latitude v for the
 * sphere, v in [-pi/2, pi/2]; the tube circle for the torus, v in [0, 2 pi]) as a rational arc,
 * revolved about the axis by u in [0, 2 pi] (revolve), then u and v swapped so that they are
 * the IGES parameters: S(u,v) = C + R cos v (cos u x + sin u y) + R sin v z for the sphere,
 * C + (R + r cos v)(cos u x + sin u y) + r sin v z for the torus (x the reference direction). */
static sc_status sphere_or_torus(iges_file *f, int idx, iges_surface *out)
{
    int torus = f->ent[idx].type == 198, ci;
    double c[3], x[3], y[3], z[3], rad[2] = {0, 0};
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &ci)) || (st = point_or_dir(f, idx, ci, 116, c)))
        return st;
    if (torus)
        st = iges_reals(f, idx, 3, 2, rad);
    else
        st = iges_real(f, idx, 2, &rad[1]);
    /* The sphere's axis and reference direction are optional (form 0 has neither). */
    int axis_at = torus ? 2 : iges_n_params(f, idx) >= 3 ? 3 : 0;
    if (st != SC_OK || (st = analytic_frame(f, idx, axis_at, torus ? 5 : 4, x, y, z)))
        return st;
    if (!(rad[1] > 0) || (torus && !(rad[0] > 0)))
        return iges_fail(f, idx, SC_ERR_INVALID, "radius %g%s is not positive", torus ? rad[0] : rad[1],
                         torus ? " (major) or the minor radius" : "");
    double mc[3];
    for (int k = 0; k < 3; ++k)
        mc[k] = c[k] + rad[0] * x[k];
    sc_nurbs_curve gen = {0};
    iges_param_map gmap;
    double v0 = torus ? 0 : -0.5 * IGES_PI, v1 = torus ? 2 * IGES_PI : 0.5 * IGES_PI;
    st = iges_arc_nurbs(mc, x, z, rad[1], v0, v1, &gen, &gmap);
    if (st == SC_OK)
        st = revolve(&gen, c, z, 0, 2 * IGES_PI, out);
    sc_nurbs_curve_free(&gen);
    out->map_u = gmap;
    if (st == SC_OK)
        st = transpose(out);
    return st == SC_OK ? SC_OK : iges_fail(f, idx, st, "cannot build the surface");
}

/* 192 (§4.31) right circular cylinder and 194 (§4.32) right circular cone, exactly: the
 * generator line P + (R + v tan a) x + v z (a = 0 for the cylinder) revolved about the axis,
 * u the angle (u in [0, 2 pi], mapped by map_u), v the IGES axial parameter itself (the line's
 * knots are its v range). The surfaces are unbounded in v: v runs over a provisional range
 * that covers the model (from the apex on for a cone) and is cut to the face's trim loops
 * once they are known (iges_surface.unbounded_v). */
static sc_status cylinder_or_cone(iges_file *f, int idx, iges_surface *out)
{
    int cone = f->ent[idx].type == 194, pi;
    double p[3], x[3], y[3], z[3], r, deg = 0;
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &pi)) || (st = point_or_dir(f, idx, pi, 116, p)) ||
        (st = iges_real(f, idx, 3, &r)) || (cone && (st = iges_real(f, idx, 4, &deg))) ||
        (st = analytic_frame(f, idx, 2, cone ? 5 : 4, x, y, z)))
        return st;
    if (cone ? !(r >= 0 && r <= SC_COORD_MAX) : !(r > 0 && r <= SC_COORD_MAX))
        return iges_fail(f, idx, SC_ERR_INVALID, "radius %g is not %s", r,
                         cone ? "non-negative" : "positive");
    if (cone && !(deg > 0 && deg < 90))
        return iges_fail(f, idx, SC_ERR_INVALID, "semi-angle %g degrees is not in (0, 90)", deg);
    double t = cone ? tan(deg * IGES_PI / 180) : 0, reach = f->size;
    for (int k = 0; k < 3; ++k)
        reach += fabs(p[k] - f->centre[k]);
    double v0 = cone ? -r / t : -reach, v1 = reach > v0 ? reach : v0 + f->size;
    double a[3], b[3];
    for (int k = 0; k < 3; ++k)
        a[k] = p[k] + (r + v0 * t) * x[k] + v0 * z[k], b[k] = p[k] + (r + v1 * t) * x[k] + v1 * z[k];
    sc_nurbs_curve line = {0};
    if (sc_nurbs_line(a, b, 3, &line) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    line.knots[0] = line.knots[1] = v0, line.knots[2] = line.knots[3] = v1;
    st = sc_nurbs_revolve(&line, p, z, 0, 2 * IGES_PI, 1, &out->s);
    sc_nurbs_curve_free(&line);
    if (st != SC_OK)
        return iges_fail(f, idx, st, "cannot build the surface");
    out->map_u = (iges_param_map){IGES_MAP_ARC, 0, 2 * IGES_PI, (out->s.n_u - 1) / 2};
    out->unbounded_v = 1;
    return SC_OK;
}

/* 140 (§4.22): the base surface offset by D along its normal, fitted within the tolerance. */
static sc_status offset_surface(iges_file *f, int idx, int depth, iges_surface *out)
{
    double dist;
    int base;
    sc_status st;
    if ((st = iges_real(f, idx, 4, &dist)) || (st = iges_ptr(f, idx, 5, &base)))
        return st;
    if (base < 0)
        return iges_fail(f, idx, SC_ERR_PARSE, "offset surface without a base surface");
    iges_surface b = {0};
    if ((st = iges_surface_build(f, base, depth + 1, &b)))
        return st;
    if (b.kind == IGES_SURF_PLANE) {
        iges_surface_free(&b);
        return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "offset of an unbounded plane");
    }
    /* Same domain as the base, so the base's parameter maps hold for the trim curves. The
     * fit is tried at the trim tolerance and, for hard bases, at up to 100 times it. */
    double max_err, tol = f->tol;
    st = SC_ERR_INVALID;
    for (int step = 0; step < 3 && st != SC_OK; ++step, tol *= 10)
        st = sc_offset_surface_fit(&b.s, dist, tol, &out->s, &max_err, f->err);
    out->map_u = b.map_u;
    out->map_v = b.map_v;
    out->unbounded_v = b.unbounded_v;
    iges_surface_free(&b);
    return st == SC_OK ? SC_OK : iges_blame(f, idx, st);
}

sc_status iges_surface_build(iges_file *f, int idx, int depth, iges_surface *out)
{
    memset(out, 0, sizeof *out);
    if (depth > IGES_MAX_DEPTH)
        return iges_fail(f, idx, SC_ERR_PARSE, "surface references nested deeper than %d (cycle?)",
                         IGES_MAX_DEPTH);
    double m[12];
    sc_status st = iges_params(f, idx);
    if (st == SC_OK)
        st = iges_entity_matrix(f, idx, m);
    if (st != SC_OK)
        return st;
    switch (f->ent[idx].type) {
    case 128: st = bspline_surface(f, idx, &out->s); break;
    case 114: st = iges_spline_surface(f, idx, &out->s); break;
    case 118: st = ruled_surface(f, idx, depth, out); break;
    case 120: st = revolution(f, idx, depth, out); break;
    case 122: st = tabulated_cylinder(f, idx, depth, out); break;
    case 108: st = plane(f, idx, out); break;
    case 190: st = plane_surface(f, idx, out); break;
    case 196:
    case 198: st = sphere_or_torus(f, idx, out); break;
    case 192:
    case 194: st = cylinder_or_cone(f, idx, out); break;
    case 140: st = offset_surface(f, idx, depth, out); break;
    default:
        return iges_fail(f, idx, SC_ERR_UNSUPPORTED, "entity type %d is not a supported surface",
                         f->ent[idx].type);
    }
    if (st != SC_OK) {
        iges_surface_free(out);
        return st;
    }
    if (!iges_matrix_is_identity(m)) {
        if (out->kind == IGES_SURF_PLANE) {
            transform_point(m, out->origin);
            transform_vec(m, out->ex);
            transform_vec(m, out->ey);
        } else
            sc_nurbs_surface_transform(&out->s, m);
        for (int i = 0; i < out->boundary.n; ++i)
            sc_nurbs_curve_transform(&out->boundary.c[i], m);
    }
    /* Model space is checked once more, as for curves: transforms can overflow finite data. */
    if (out->kind == IGES_SURF_NURBS && sc_nurbs_surface_validate(&out->s, f->err) != SC_OK)
        st = iges_blame(f, idx, SC_ERR_INVALID);
    for (int k = 0; st == SC_OK && out->kind == IGES_SURF_PLANE && k < 3; ++k)
        if (!(fabs(out->origin[k]) <= SC_COORD_MAX && isfinite(out->ex[k]) && isfinite(out->ey[k])))
            st = iges_fail(f, idx, SC_ERR_INVALID, "plane origin or axes not finite or beyond %g",
                           SC_COORD_MAX);
    for (int i = 0; st == SC_OK && i < out->boundary.n; ++i)
        if (sc_nurbs_curve_validate(&out->boundary.c[i], f->err) != SC_OK)
            st = iges_blame(f, idx, SC_ERR_INVALID);
    if (st != SC_OK)
        iges_surface_free(out);
    return st;
}
