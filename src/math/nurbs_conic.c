/* Rational quadratic conics and surfaces of revolution (nurbs_conic.h): a circular arc of
 * sweep s <= pi/2 is exactly the rational quadratic Bézier with end weights 1 and middle weight
 * cos(s/2) at the intersection of the end tangents (Piegl & Tiller §7.3); an ellipse is its
 * affine image, and rotating a control net about an axis rotates each point on such an arc.
 * A parabola is a polynomial quadratic; a hyperbola arc is the circle's construction with
 * cosh/sinh (the tangents at m -+ h of x^2 - y^2 = 1 meet at (cosh m, sinh m) / cosh h, and
 * weight cosh h puts the curve's midpoint at (cosh m, sinh m)). */
#include "math/nurbs_conic.h"

#include <math.h>
#include <string.h>

#define CONIC_PI 3.14159265358979323846

sc_status sc_nurbs_arc(const double centre[3], const double ex[3], const double ey[3], double rx, double ry,
                       double a0, double a1, sc_nurbs_curve *out, int *n_seg_out)
{
    double sweep = a1 - a0;
    if (!(sweep > 0) || sweep > 2 * CONIC_PI + 1e-9 || !isfinite(a0))
        return SC_ERR_INVALID;
    /* At most a quarter turn per segment keeps the middle weight >= cos(pi/4). */
    int n_seg = (int)ceil(sweep / (0.5 * CONIC_PI) - 1e-9);
    n_seg = n_seg < 1 ? 1 : n_seg;
    sc_status st = sc_nurbs_curve_init(out, 2, 2 * n_seg + 1, 3);
    if (st != SC_OK)
        return st;
    double step = sweep / n_seg, w = cos(0.5 * step);
    for (int i = 0; i <= 2 * n_seg; ++i) {
        double a = a0 + 0.5 * i * step, s = (i % 2) ? 1.0 / w : 1.0;
        for (int k = 0; k < 3; ++k)
            out->ctrl[3 * i + k] = centre[k] + s * (rx * cos(a) * ex[k] + ry * sin(a) * ey[k]);
        out->weights[i] = (i % 2) ? w : 1.0;
    }
    double *kn = out->knots;
    kn[0] = kn[1] = kn[2] = a0;
    for (int s = 1; s < n_seg; ++s)
        kn[2 * s + 1] = kn[2 * s + 2] = a0 + s * step;
    kn[2 * n_seg + 1] = kn[2 * n_seg + 2] = kn[2 * n_seg + 3] = a1;
    if (n_seg_out)
        *n_seg_out = n_seg;
    return SC_OK;
}

sc_status sc_nurbs_parabola(const double centre[3], const double ex[3], const double ey[3], double a,
                            double t0, double t1, sc_nurbs_curve *out)
{
    if (!(t1 > t0) || !isfinite(t0) || !isfinite(t1) || !isfinite(a))
        return SC_ERR_INVALID;
    sc_status st = sc_nurbs_curve_init(out, 2, 3, 3);
    if (st != SC_OK)
        return st;
    /* Bernstein coefficients of x = a t^2, y = 2 a t on [t0, t1]: the ends and the tangents'
     * intersection, x = a t0 t1, y = a (t0 + t1). */
    const double x[3] = {a * t0 * t0, a * t0 * t1, a * t1 * t1},
                 y[3] = {2 * a * t0, a * (t0 + t1), 2 * a * t1};
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            out->ctrl[3 * i + k] = centre[k] + x[i] * ex[k] + y[i] * ey[k];
    out->knots[0] = out->knots[1] = out->knots[2] = t0;
    out->knots[3] = out->knots[4] = out->knots[5] = t1;
    return SC_OK;
}

sc_status sc_nurbs_hyperbola(const double centre[3], const double ex[3], const double ey[3], double a,
                             double b, double t0, double t1, sc_nurbs_curve *out)
{
    if (!(t1 > t0) || !isfinite(t0) || !isfinite(t1) || !isfinite(a) || !isfinite(b))
        return SC_ERR_INVALID;
    /* At most 1 in t per segment keeps the middle weight <= cosh(1/2). */
    int n_seg = (int)ceil(t1 - t0 - 1e-9);
    n_seg = n_seg < 1 ? 1 : n_seg;
    sc_status st = sc_nurbs_curve_init(out, 2, 2 * n_seg + 1, 3);
    if (st != SC_OK)
        return st;
    double step = (t1 - t0) / n_seg, w = cosh(0.5 * step);
    for (int i = 0; i <= 2 * n_seg; ++i) {
        double t = t0 + 0.5 * i * step, s = (i % 2) ? 1.0 / w : 1.0;
        for (int k = 0; k < 3; ++k)
            out->ctrl[3 * i + k] = centre[k] + s * (a * cosh(t) * ex[k] + b * sinh(t) * ey[k]);
        out->weights[i] = (i % 2) ? w : 1.0;
    }
    double *kn = out->knots;
    kn[0] = kn[1] = kn[2] = t0;
    for (int s = 1; s < n_seg; ++s)
        kn[2 * s + 1] = kn[2 * s + 2] = t0 + s * step;
    kn[2 * n_seg + 1] = kn[2 * n_seg + 2] = kn[2 * n_seg + 3] = t1;
    return SC_OK;
}

sc_status sc_nurbs_revolve(const sc_nurbs_curve *profile, const double axis_pt[3], const double axis_dir[3],
                           double a0, double a1, int angle_in_u, sc_nurbs_surface *out)
{
    if (profile->dim != 3)
        return SC_ERR_INVALID;
    const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0};
    sc_nurbs_curve arc = {0};
    sc_status st = sc_nurbs_arc(o, x, y, 1.0, 1.0, a0, a1, &arc, NULL);
    if (st != SC_OK)
        return st;
    int np = profile->n_ctrl, na = arc.n_ctrl;
    st = angle_in_u ? sc_nurbs_surface_init(out, 2, profile->degree, na, np)
                    : sc_nurbs_surface_init(out, profile->degree, 2, np, na);
    if (st != SC_OK) {
        sc_nurbs_curve_free(&arc);
        return st;
    }
    size_t kp = (size_t)(np + profile->degree + 1), ka = (size_t)(na + 3);
    memcpy(angle_in_u ? out->knots_v : out->knots_u, profile->knots, sizeof(double) * kp);
    memcpy(angle_in_u ? out->knots_u : out->knots_v, arc.knots, sizeof(double) * ka);
    const double *d = axis_dir;
    for (int i = 0; i < np; ++i) {
        const double *p = profile->ctrl + 3 * i;
        double rel[3] = {p[0] - axis_pt[0], p[1] - axis_pt[1], p[2] - axis_pt[2]};
        double h = rel[0] * d[0] + rel[1] * d[1] + rel[2] * d[2], ctr[3], r[3], dr[3];
        for (int k = 0; k < 3; ++k)
            ctr[k] = axis_pt[k] + h * d[k], r[k] = p[k] - ctr[k];
        dr[0] = d[1] * r[2] - d[2] * r[1], dr[1] = d[2] * r[0] - d[0] * r[2],
        dr[2] = d[0] * r[1] - d[1] * r[0];
        for (int j = 0; j < na; ++j) {
            /* The unit arc's control points (with their 1/w scaling) are exactly (cos, sin)
             * pairs: O + cos t r + sin t (d x r) rotates P about the axis. */
            double cs = arc.ctrl[3 * j], sn = arc.ctrl[3 * j + 1];
            size_t at = angle_in_u ? (size_t)i * (size_t)na + (size_t)j : (size_t)j * (size_t)np + (size_t)i;
            for (int k = 0; k < 3; ++k)
                out->ctrl[3 * at + k] = ctr[k] + cs * r[k] + sn * dr[k];
            out->weights[at] = profile->weights[i] * arc.weights[j];
        }
    }
    sc_nurbs_curve_free(&arc);
    return SC_OK;
}
