/* One-pass value + Jacobian of a rational Bézier cell (see cell_eval.h). */
#include "volume/cell_eval.h"

#include <math.h>
#include <stddef.h>

#define MAX_NC (SC_MAX_DIM + 1)

/* Value val and, if der is not NULL, derivative der of the curve (homogeneous, nc components). */
static inline void curve(const double *pw, size_t stride, int n, int nc, double t, double *val, double *der)
{
    double b0[MAX_NC], b1[MAX_NC];
    sc_bezier_last_two(pw, stride, n, nc, t, b0, b1);
    const double u = 1.0 - t;
    for (int c = 0; c < nc; ++c) {
        val[c] = u * b0[c] + t * b1[c];
        if (der)
            der[c] = (double)n * (b1[c] - b0[c]);
    }
}

/* The reduction of a net of nc components per control point. */
static void eval_nc(const sc_bezier_volume *v, const double uvw[3], double *x, double *jac, int nc)
{
    const int *deg = v->degree;
    const size_t s0 = (size_t)nc, s1 = (size_t)(deg[0] + 1) * s0, s2 = (size_t)(deg[1] + 1) * s1;
    /* Per u index i: the (v, w)-reduced value, its v derivative and its w derivative. */
    double hv[(SC_MAX_DEGREE + 1) * MAX_NC], dv[(SC_MAX_DEGREE + 1) * MAX_NC],
        dw[(SC_MAX_DEGREE + 1) * MAX_NC];
    for (int i = 0; i <= deg[0]; ++i) {
        double hw[(SC_MAX_DEGREE + 1) * MAX_NC], dww[(SC_MAX_DEGREE + 1) * MAX_NC];
        for (int j = 0; j <= deg[1]; ++j)
            curve(v->pw + (size_t)i * s0 + (size_t)j * s1, s2, deg[2], nc, uvw[2], hw + (size_t)j * s0,
                  jac ? dww + (size_t)j * s0 : NULL);
        curve(hw, s0, deg[1], nc, uvw[1], hv + (size_t)i * s0, jac ? dv + (size_t)i * s0 : NULL);
        if (jac && deg[2] > 0)
            curve(dww, s0, deg[1], nc, uvw[1], dw + (size_t)i * s0, NULL);
    }
    double h[MAX_NC], du[MAX_NC], dvv[MAX_NC], dwv[MAX_NC];
    curve(hv, s0, deg[0], nc, uvw[0], h, jac ? du : NULL);
    const double W = h[nc - 1];
    for (int c = 0; c < nc - 1; ++c)
        x[c] = h[c] / W;
    if (!jac)
        return;
    curve(dv, s0, deg[0], nc, uvw[0], dvv, NULL);
    if (deg[2] > 0)
        curve(dw, s0, deg[0], nc, uvw[0], dwv, NULL);
    else /* a surface (sc_volume_surface_eval) */
        for (int c = 0; c < nc; ++c)
            dwv[c] = 0;
    const double *d[3] = {du, dvv, dwv};
    for (int c = 0; c < nc - 1; ++c)
        for (int k = 0; k < 3; ++k)
            jac[3 * c + k] = (d[k][c] - x[c] * d[k][nc - 1]) / W;
}

void sc_volume_bezier_eval(const sc_bezier_volume *v, const double uvw[3], double *x, double *jac)
{
    int ok = v->pw && v->dim >= 1 && v->dim <= SC_MAX_DIM;
    for (int k = 0; k < 3; ++k)
        ok = ok && v->degree[k] >= 1 && v->degree[k] <= SC_MAX_DEGREE;
    if (!ok) {
        for (int c = 0; c < v->dim && c < SC_MAX_DIM; ++c) {
            x[c] = NAN;
            if (jac)
                jac[3 * c] = jac[3 * c + 1] = jac[3 * c + 2] = NAN;
        }
        return;
    }
    eval_nc(v, uvw, x, jac, v->dim + 1);
}

void sc_volume_surface_eval(const sc_bezier_surface *s, double u, double v, double S[3], double Su[3],
                            double Sv[3])
{
    if (!s->pw || s->degree_u < 1 || s->degree_u > SC_MAX_DEGREE || s->degree_v < 1 ||
        s->degree_v > SC_MAX_DEGREE) {
        for (int c = 0; c < 3; ++c)
            S[c] = Su[c] = Sv[c] = NAN;
        return;
    }
    /* The net's layout is a volume's of w degree 0 (u fastest, then v). */
    const sc_bezier_volume vol = {.degree = {s->degree_u, s->degree_v, 0}, .dim = 3, .pw = s->pw};
    const double uvw[3] = {u, v, 0};
    double jac[9];
    eval_nc(&vol, uvw, S, jac, 4);
    for (int c = 0; c < 3; ++c)
        Su[c] = jac[3 * c], Sv[c] = jac[3 * c + 1];
}
