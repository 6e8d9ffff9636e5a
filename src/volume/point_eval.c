/* Point evaluation by Newton iteration on the ray's planes (thesis §4.5, eq. 4.2–4.6). */
#include "volume/point_eval.h"

#include "volume/cell_eval.h"

#include <math.h>

int sc_volume_ray_frame(const double o[3], const double d[3], sc_ray_frame *fr)
{
    const double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 0) || !isfinite(len))
        return 0;
    for (int c = 0; c < 3; ++c)
        fr->o[c] = o[c], fr->d[c] = d[c] / len, fr->n[2][c] = fr->d[c];
    /* n0: d crossed with the axis least parallel to it, so it is never near zero. */
    const double *D = fr->d;
    int ax = fabs(D[0]) <= fabs(D[1]) && fabs(D[0]) <= fabs(D[2]) ? 0 : fabs(D[1]) <= fabs(D[2]) ? 1 : 2;
    double e[3] = {0, 0, 0};
    e[ax] = 1;
    sc_vec3 n0 = sc_v3_norm(sc_v3_cross(sc_v3(D[0], D[1], D[2]), sc_v3(e[0], e[1], e[2])));
    sc_vec3 n1 = sc_v3_cross(sc_v3(D[0], D[1], D[2]), n0);
    fr->n[0][0] = n0.x, fr->n[0][1] = n0.y, fr->n[0][2] = n0.z;
    fr->n[1][0] = n1.x, fr->n[1][1] = n1.y, fr->n[1][2] = n1.z;
    return 1;
}

/* Gaussian elimination with partial pivoting, unrolled (rows swapped as pointers): it runs once
 * per Newton iteration and per sample, 11-13 % of a frame as the generic loop over a copied 3x4
 * matrix. */
int sc_volume_solve3(const double a[9], const double b[3], double x[3])
{
    double scale = 0;
    for (int i = 0; i < 9; ++i) {
        const double m = fabs(a[i]);
        scale = m > scale ? m : scale;
    }
    if (!(scale > 0) || !isfinite(scale))
        return 0;
    /* Relative to the matrix scale: a pivot at rounding level means a singular Jacobian. */
    const double tiny = 1e-14 * scale;
    double r0[4] = {a[0], a[1], a[2], b[0]}, r1[4] = {a[3], a[4], a[5], b[1]},
           r2[4] = {a[6], a[7], a[8], b[2]};
    double *p0 = r0, *p1 = r1, *p2 = r2, *tmp;
    if (fabs(p1[0]) > fabs(p0[0]))
        tmp = p0, p0 = p1, p1 = tmp;
    if (fabs(p2[0]) > fabs(p0[0]))
        tmp = p0, p0 = p2, p2 = tmp;
    if (!(fabs(p0[0]) > tiny))
        return 0;
    const double f1 = p1[0] / p0[0], f2 = p2[0] / p0[0];
    for (int k = 1; k < 4; ++k)
        p1[k] -= f1 * p0[k], p2[k] -= f2 * p0[k];
    if (fabs(p2[1]) > fabs(p1[1]))
        tmp = p1, p1 = p2, p2 = tmp;
    if (!(fabs(p1[1]) > tiny))
        return 0;
    const double f = p2[1] / p1[1];
    p2[2] -= f * p1[2], p2[3] -= f * p1[3];
    if (!(fabs(p2[2]) > tiny))
        return 0;
    x[2] = p2[3] / p2[2];
    x[1] = (p1[3] - p1[2] * x[2]) / p1[1];
    x[0] = (p0[3] - p0[1] * x[1] - p0[2] * x[2]) / p0[0];
    return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]);
}

int sc_volume_param_velocity(const double jac[9], const double d[3], double dudt[3])
{
    return sc_volume_solve3(jac, d, dudt);
}

int sc_volume_point_eval(const sc_bezier_volume *geom, const sc_ray_frame *fr, double t, const double uvw0[3],
                         const sc_point_eval_desc *desc, sc_point_eval *out)
{
    const double eps = desc && desc->eps > 0 ? desc->eps : 1e-12;
    const int max_iter = desc && desc->max_iter > 0 ? desc->max_iter : 24;
    const double itol = desc && desc->inside_tol > 0 ? desc->inside_tol : 1e-9;
    double u[3] = {uvw0[0], uvw0[1], uvw0[2]};
    out->converged = out->inside = 0;
    out->iterations = 0;
    int pinned_run = 0;
    for (int it = 0; it <= max_iter; ++it) {
        sc_volume_bezier_eval(geom, u, out->x, out->jac);
        /* eq. 4.4: distances of C(u) to the three planes through the sample point. */
        double f[3], J[9];
        const double r[3] = {out->x[0] - fr->o[0], out->x[1] - fr->o[1], out->x[2] - fr->o[2]};
        for (int j = 0; j < 3; ++j) {
            f[j] = fr->n[j][0] * r[0] + fr->n[j][1] * r[1] + fr->n[j][2] * r[2] - (j == 2 ? t : 0);
            /* eq. 4.6: row j = n_j . dC/du, n_j . dC/dv, n_j . dC/dw */
            for (int k = 0; k < 3; ++k)
                J[3 * j + k] =
                    fr->n[j][0] * out->jac[k] + fr->n[j][1] * out->jac[3 + k] + fr->n[j][2] * out->jac[6 + k];
        }
        for (int c = 0; c < 3; ++c)
            out->uvw[c] = u[c];
        const double fn = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        if (!isfinite(fn))
            return 0;
        if (fn <= eps) {
            out->converged = 1;
            out->inside = u[0] >= -itol && u[0] <= 1 + itol && u[1] >= -itol && u[1] <= 1 + itol &&
                          u[2] >= -itol && u[2] <= 1 + itol;
            return 1;
        }
        if (it == max_iter)
            break;
        double step[3];
        if (!sc_volume_solve3(J, f, step))
            return 0;
        /* eq. 4.3, with the step and the iterate limited (see header). */
        int pinned = 0;
        for (int c = 0; c < 3; ++c) {
            const double next = u[c] - sc_volume_clamp(step[c], -0.5, 0.5);
            pinned |= next < -1.0 || next > 2.0;
            u[c] = sc_volume_clamp(next, -1.0, 2.0);
        }
        /* An iterate that Newton keeps pushing out of the clamp box has no preimage there: give up
         * after SC_POINT_EVAL_MAX_PINNED such steps in a row instead of running to max_iter. */
        pinned_run = pinned ? pinned_run + 1 : 0;
        if (pinned_run >= SC_POINT_EVAL_MAX_PINNED)
            return 0;
        out->iterations = it + 1;
    }
    return 0;
}

int sc_volume_point_invert(const sc_bezier_volume *geom, const double x[3], const double uvw0[3],
                           const sc_point_eval_desc *desc, sc_point_eval *out)
{
    sc_ray_frame fr;
    const double d[3] = {0, 0, 1};
    sc_volume_ray_frame(x, d, &fr);
    return sc_volume_point_eval(geom, &fr, 0, uvw0, desc, out);
}
