#include "render/surface/contour.h"

#include <math.h>

/* Eye-space point and normal of the patch at (s,t). */
static void eye_point(const sc_bezier_surface *patch, const sc_contour_view *view, double s, double t,
                      double p[3], double n[3])
{
    double x[3], du[3], dv[3];
    sc_bezier_surface_eval(patch, s, t, x, du, dv);
    const double g[3] = {du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2],
                         du[0] * dv[1] - du[1] * dv[0]};
    const double *m = view->model_view;
    for (int r = 0; r < 3; ++r) {
        p[r] = m[r] * x[0] + m[4 + r] * x[1] + m[8 + r] * x[2] + m[12 + r];
        n[r] = m[r] * g[0] + m[4 + r] * g[1] + m[8 + r] * g[2];
    }
}

static bool perspective(const sc_contour_view *view)
{
    return view->projection[11] != 0.0; /* -1: w = -z */
}

static double cosine_at(const sc_contour_view *view, const double p[3], const double n[3])
{
    const double v[3] = {perspective(view) ? -p[0] : 0.0, perspective(view) ? -p[1] : 0.0,
                         perspective(view) ? -p[2] : 1.0};
    const double l =
        sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return l > 0 ? (n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) / l : 1.0;
}

double sc_contour_cosine(const sc_bezier_surface *patch, const sc_contour_view *view, double s, double t)
{
    double p[3], n[3];
    eye_point(patch, view, s, t, p, n);
    return cosine_at(view, p, n);
}

/* The patch at (s,t) as the search sees it: the cosine, the window position (pixels, y up), the
 * unit pixel-space normal of the screen trace of the tangent plane (the contour's screen tangent
 * where c = 0) and the normal's length. False where the point is behind the eye or the normal
 * degenerates. */
static bool sample(const sc_bezier_surface *patch, const sc_contour_view *view, double s, double t, double *c,
                   double w[2], double m[2], double *nl)
{
    double p[3], n[3];
    eye_point(patch, view, s, t, p, n);
    *c = cosine_at(view, p, n);
    *nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double *P = view->projection;
    const double cw = P[3] * p[0] + P[7] * p[1] + P[11] * p[2] + P[15];
    const double cx = P[0] * p[0] + P[4] * p[1] + P[8] * p[2] + P[12];
    const double cy = P[1] * p[0] + P[5] * p[1] + P[9] * p[2] + P[13];
    const double mx = n[0] / (P[0] * view->viewport[0]), my = n[1] / (P[5] * view->viewport[1]);
    const double ml = hypot(mx, my);
    if (!(cw > 0) || !(ml > 0) || isinf(ml))
        return false;
    w[0] = (cx / cw * 0.5 + 0.5) * view->viewport[0], w[1] = (cy / cw * 0.5 + 0.5) * view->viewport[1];
    m[0] = mx / ml, m[1] = my / ml;
    return true;
}

bool sc_contour_line(const sc_bezier_surface *patch, const sc_contour_view *view, double s, double t,
                     const double q[2], double line[3], double *fold_rate)
{
    const double h = SC_CONTOUR_STEP, lo = -SC_CONTOUR_MARGIN, hi = 1 + SC_CONTOUR_MARGIN;
    double c0, w0[2], m0[2], n0, n_start = 0, a = 0, b = 0;
    /* Newton on F(s,t) = (c, tau . (w - q)): the contour point whose screen position is the
     * foot of q on the contour (tau, the screen tangent, frozen per step) */
    for (int it = 0; it < SC_CONTOUR_NEWTON_STEPS; ++it) {
        double c1, c2, w1[2], w2[2], m1[2], m2[2], n1, n2;
        if (!sample(patch, view, s, t, &c0, w0, m0, &n0) ||
            !sample(patch, view, s + h, t, &c1, w1, m1, &n1) ||
            !sample(patch, view, s, t + h, &c2, w2, m2, &n2))
            return false;
        n_start = it == 0 ? n0 : n_start;
        const double tx = -m0[1], ty = m0[0];
        a = (c1 - c0) / h, b = (c2 - c0) / h;
        const double e = (tx * (w1[0] - w0[0]) + ty * (w1[1] - w0[1])) / h;
        const double f = (tx * (w2[0] - w0[0]) + ty * (w2[1] - w0[1])) / h;
        const double g = tx * (w0[0] - q[0]) + ty * (w0[1] - q[1]);
        const double det = a * f - b * e;
        if (!(fabs(det) > 0) || isinf(det))
            return false;
        s -= (f * c0 - b * g) / det, t -= (a * g - e * c0) / det;
        if (!(s >= lo && s <= hi && t >= lo && t <= hi))
            return false;
    }
    if (!sample(patch, view, s, t, &c0, w0, m0, &n0) || !(fabs(c0) <= SC_CONTOUR_TOLERANCE) ||
        !(n0 >= SC_CONTOUR_MIN_NORMAL * n_start))
        return false;
    /* the covered side: the fold maps both sides of the contour across it onto the same side of
     * its screen tangent (the first-order displacements run along it, so this is second order) */
    const double gl = hypot(a, b), gs = SC_CONTOUR_SIDE_STEP * a / gl, gt = SC_CONTOUR_SIDE_STEP * b / gl;
    double cp, cm, wp[2], wm[2], mp[2], mm[2], np, nm;
    if (!sample(patch, view, s + gs, t + gt, &cp, wp, mp, &np) ||
        !sample(patch, view, s - gs, t - gt, &cm, wm, mm, &nm))
        return false;
    const double fold = m0[0] * (wp[0] + wm[0] - 2 * w0[0]) + m0[1] * (wp[1] + wm[1] - 2 * w0[1]);
    if (!(fabs(fold) >= SC_CONTOUR_MIN_FOLD))
        return false;
    if (fold < 0)
        m0[0] = -m0[0], m0[1] = -m0[1];
    line[0] = m0[0], line[1] = m0[1], line[2] = -(m0[0] * w0[0] + m0[1] * w0[1]);
    /* c^2 / delta on both sheets, averaged: both side samples lie inside by their offset along n */
    const double dp = m0[0] * (wp[0] - w0[0]) + m0[1] * (wp[1] - w0[1]);
    const double dm = m0[0] * (wm[0] - w0[0]) + m0[1] * (wm[1] - w0[1]);
    *fold_rate = dp > 0 && dm > 0 ? 0.5 * (cp * cp / dp + cm * cm / dm) : 0.0;
    return true;
}
