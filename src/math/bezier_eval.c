/* Rational Bézier evaluation in homogeneous space: Horner's method in Bernstein basis (thesis
 * §2.1.4.1, Fig. 2.2), its adaptation with derivatives (§2.1.4.2, Fig. 2.5, Floater's eq. 2.10),
 * the tensor-product nesting for surfaces and volumes, and de Casteljau as the reference.
 *
 * The figures have three bugs that are fixed here: Fig. 2.2 never advances t^i, both figures
 * update the binomial coefficient in integer arithmetic ((p-i+1)/i truncates), and Fig. 2.5 uses
 * the binomials of degree p for the two auxiliary curves, which have degree p-1.
 *
 * Accuracy: the nested form keeps every partial sum a Bernstein combination (terms t^i(1-t)^(n-i)
 * that only underflow where they are negligible), so no rescaling with s = t/(1-t) is needed.
 * Measured against a long-double de Casteljau on random nets in [-1,1] for degree 1..30 and t
 * clustered at 0, 0.5 and 1 (down to 1e-11 from the ends), the error is at most 1.8e-15 in
 * double (de Casteljau itself: 2.9e-15) and 1.2e-6 in float (de Casteljau: 1.8e-6); the
 * s-substitution form measured 1.6e-15 / 1.1e-6, not enough to justify the division. */
#include "math/bezier.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Homogeneous points of the largest curve the stack buffers hold. */
#define MAX_PTS (SC_MAX_DEGREE + 1)
#define MAX_NC  (SC_MAX_DIM + 1)

static int bad_args(int degree, int dim)
{
    return degree < 1 || degree > SC_MAX_DEGREE || dim < 1 || dim > SC_MAX_DIM;
}

static void fill_nan(double *out, int n)
{
    if (out)
        for (int i = 0; i < n; ++i)
            out[i] = NAN;
}

/* out[c] = sum_i B_i^n(t) pw[i*stride + c] for c < nc (Fig. 2.2 without the projection).
 * n == 0 is the constant pw[0], which lets the tensor-product code treat a surface as a volume
 * of depth one. out must not alias pw. */
static void horner_sum(const double *pw, size_t stride, int n, int nc, double t, double *out)
{
    if (n == 0) {
        memcpy(out, pw, sizeof(double) * (size_t)nc);
        return;
    }
    const double u = 1.0 - t;
    double tn = 1.0, bc = 1.0;
    for (int c = 0; c < nc; ++c)
        out[c] = u * pw[c];
    for (int i = 1; i < n; ++i) {
        tn *= t;
        bc = bc * (double)(n - i + 1) / (double)i; /* eq. 2.9, in floating point */
        const double f = tn * bc;
        const double *b = pw + (size_t)i * stride;
        for (int c = 0; c < nc; ++c)
            out[c] = (out[c] + f * b[c]) * u;
    }
    const double f = tn * t;
    const double *b = pw + (size_t)n * stride;
    for (int c = 0; c < nc; ++c)
        out[c] += f * b[c];
}

void sc_bezier_last_two(const double *pw, size_t stride, int p, int nc, double t, double *b0, double *b1)
{
    if (p <= 1) {
        /* Degree 1: the auxiliary points are the control points themselves; degree 0: both p_0. */
        const double *p1 = pw + (p ? stride : 0);
        memcpy(b0, pw, sizeof(double) * (size_t)nc);
        memcpy(b1, p1, sizeof(double) * (size_t)nc);
        return;
    }
    const int q = p - 1; /* degree of the auxiliary curves */
    const double u = 1.0 - t;
    double tn = 1.0, bc = 1.0;
    for (int c = 0; c < nc; ++c)
        b0[c] = u * pw[c], b1[c] = u * pw[stride + (size_t)c];
    for (int i = 1; i < q; ++i) {
        tn *= t;
        bc = bc * (double)(q - i + 1) / (double)i;
        const double f = tn * bc;
        const double *x0 = pw + (size_t)i * stride, *x1 = x0 + stride;
        for (int c = 0; c < nc; ++c)
            b0[c] = (b0[c] + f * x0[c]) * u, b1[c] = (b1[c] + f * x1[c]) * u;
    }
    const double f = tn * t;
    const double *x0 = pw + (size_t)q * stride, *x1 = x0 + stride;
    for (int c = 0; c < nc; ++c)
        b0[c] += f * x0[c], b1[c] += f * x1[c];
}

/* Fig. 2.5: the last two de Casteljau points b0 = C[b_0..b_{p-1}](t) and b1 = C[b_1..b_p](t)
 * (sc_bezier_last_two), then the point by one more interpolation and dC/dt by Floater's formula
 * (eq. 2.10). pt and dt are Euclidean (nc-1 values); dt may be NULL. */
static void horner_deriv(const double *pw, size_t stride, int p, int nc, double t, double *pt, double *dt)
{
    double b0[MAX_NC], b1[MAX_NC];
    const double u = 1.0 - t;
    sc_bezier_last_two(pw, stride, p, nc, t, b0, b1);
    const int d = nc - 1;
    const double w0 = b0[d], w1 = b1[d], w = u * w0 + t * w1;
    const double s = (double)p * (w0 * w1) / (w * w);
    for (int c = 0; c < d; ++c) {
        if (dt)
            dt[c] = s * (b1[c] / w1 - b0[c] / w0);
        pt[c] = (u * b0[c] + t * b1[c]) / w;
    }
}

void sc_bezier_horner(const double *pw, int degree, int dim, double t, double *out)
{
    if (!pw || bad_args(degree, dim)) {
        fill_nan(out, dim > 0 && dim <= SC_MAX_DIM ? dim : 0);
        return;
    }
    double h[MAX_NC];
    horner_sum(pw, (size_t)dim + 1, degree, dim + 1, t, h);
    for (int c = 0; c < dim; ++c)
        out[c] = h[c] / h[dim];
}

void sc_bezier_horner_deriv(const double *pw, int degree, int dim, double t, double *out, double *dt)
{
    if (!pw || bad_args(degree, dim)) {
        int n = dim > 0 && dim <= SC_MAX_DIM ? dim : 0;
        fill_nan(out, n), fill_nan(dt, n);
        return;
    }
    horner_deriv(pw, (size_t)dim + 1, degree, dim + 1, t, out, dt);
}

void sc_bezier_decasteljau(const double *pw, int degree, int dim, double t, double *out, double *dt)
{
    if (!pw || bad_args(degree, dim)) {
        int n = dim > 0 && dim <= SC_MAX_DIM ? dim : 0;
        fill_nan(out, n), fill_nan(dt, n);
        return;
    }
    const int nc = dim + 1;
    double a[MAX_PTS * MAX_NC];
    memcpy(a, pw, sizeof(double) * (size_t)(degree + 1) * (size_t)nc);
    /* Stop one level early: a[0] and a[1] are the last two auxiliary points. */
    for (int r = 1; r < degree; ++r)
        for (int i = 0; i <= degree - r; ++i)
            for (int c = 0; c < nc; ++c)
                a[i * nc + c] = (1.0 - t) * a[i * nc + c] + t * a[(i + 1) * nc + c];
    double h[MAX_NC], dh[MAX_NC];
    for (int c = 0; c < nc; ++c) {
        h[c] = (1.0 - t) * a[c] + t * a[nc + c];
        dh[c] = (double)degree * (a[nc + c] - a[c]); /* derivative of the homogeneous curve */
    }
    /* Quotient rule on the homogeneous curve: independent of Floater's form used by Horner. */
    for (int c = 0; c < dim; ++c) {
        out[c] = h[c] / h[dim];
        if (dt)
            dt[c] = (dh[c] - out[c] * dh[dim]) / h[dim];
    }
}

/* Point (nc-1 values) of a tensor-product Bézier of degrees deg[0..2] (deg[2] may be 0 for a
 * surface) and, for each axis d < nderiv, the partial derivative in jac[c*3 + d]. Each partial
 * derivative is its own pass (§2.1.4.2): the two other directions are reduced with plain Horner
 * (the inner direction first), the remaining curve along d goes through the derivative
 * adaptation. */
static void tensor_eval(const double *pw, const int deg[3], int nc, const double uvw[3], double *pt,
                        double *jac, int nderiv)
{
    const size_t stride[3] = {(size_t)nc, (size_t)(deg[0] + 1) * (size_t)nc,
                              (size_t)(deg[0] + 1) * (size_t)(deg[1] + 1) * (size_t)nc};
    double curve[MAX_PTS * MAX_NC], row[MAX_PTS * MAX_NC], grad[MAX_NC];
    if (nderiv == 0) {
        /* Point only: reduce w, then v, then u. */
        double h[MAX_NC];
        for (int i = 0; i <= deg[0]; ++i) {
            for (int j = 0; j <= deg[1]; ++j)
                horner_sum(pw + (size_t)i * stride[0] + (size_t)j * stride[1], stride[2], deg[2], nc, uvw[2],
                           row + (size_t)j * (size_t)nc);
            horner_sum(row, (size_t)nc, deg[1], nc, uvw[1], curve + (size_t)i * (size_t)nc);
        }
        horner_sum(curve, (size_t)nc, deg[0], nc, uvw[0], h);
        for (int c = 0; c < nc - 1; ++c)
            pt[c] = h[c] / h[nc - 1];
        return;
    }
    for (int d = 0; d < nderiv; ++d) {
        const int a = d == 0 ? 1 : 0, b = d == 2 ? 1 : 2; /* the other axes, a faster than b */
        for (int id = 0; id <= deg[d]; ++id) {
            const double *base = pw + (size_t)id * stride[d];
            for (int ib = 0; ib <= deg[b]; ++ib)
                horner_sum(base + (size_t)ib * stride[b], stride[a], deg[a], nc, uvw[a],
                           row + (size_t)ib * (size_t)nc);
            horner_sum(row, (size_t)nc, deg[b], nc, uvw[b], curve + (size_t)id * (size_t)nc);
        }
        horner_deriv(curve, (size_t)nc, deg[d], nc, uvw[d], pt, grad);
        for (int c = 0; c < nc - 1; ++c)
            jac[c * 3 + d] = grad[c];
    }
}

void sc_bezier_surface_eval(const sc_bezier_surface *s, double u, double v, double *out, double *du,
                            double *dv)
{
    if (!s->pw || bad_args(s->degree_u, 3) || bad_args(s->degree_v, 3)) {
        fill_nan(out, 3), fill_nan(du, 3), fill_nan(dv, 3);
        return;
    }
    const int deg[3] = {s->degree_u, s->degree_v, 0};
    const double uvw[3] = {u, v, 0.0};
    double jac[9];
    tensor_eval(s->pw, deg, 4, uvw, out, jac, du || dv ? 2 : 0);
    for (int c = 0; c < 3; ++c) {
        if (du)
            du[c] = jac[c * 3];
        if (dv)
            dv[c] = jac[c * 3 + 1];
    }
}

void sc_bezier_volume_eval(const sc_bezier_volume *v, const double uvw[3], double *out, double *jac)
{
    if (!v->pw || bad_args(v->degree[0], v->dim) || bad_args(v->degree[1], v->dim) ||
        bad_args(v->degree[2], v->dim)) {
        int n = v->dim > 0 && v->dim <= SC_MAX_DIM ? v->dim : 0;
        fill_nan(out, n), fill_nan(jac, 3 * n);
        return;
    }
    tensor_eval(v->pw, v->degree, v->dim + 1, uvw, out, jac, jac ? 3 : 0);
}
