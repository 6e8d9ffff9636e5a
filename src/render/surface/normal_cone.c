#include "render/surface/normal_cone.h"

#include "core/alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double binomial(int n, int k)
{
    double b = 1;
    for (int i = 1; i <= k; ++i)
        b = b * (n - k + i) / i;
    return b;
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* One tensor-product Bernstein polynomial with 4 components (xyz of the homogeneous point, w):
 * (du + 1) x (dv + 1) coefficients, u fastest. */
typedef struct bern4 {
    int du, dv;
    double *c;
} bern4;

static double *at(const bern4 *b, int i, int j)
{
    return b->c + 4 * (j * (b->du + 1) + i);
}

/* The patch (du == degree_u) or its first difference along u (du == degree_u - 1, times the
 * degree) or along v. */
static void hodograph(const sc_bezier_surface *p, int along_u, bern4 *out)
{
    const int nu = p->degree_u + 1;
    for (int j = 0; j <= out->dv; ++j)
        for (int i = 0; i <= out->du; ++i) {
            const double *a = p->pw + 4 * (j * nu + i);
            const double *b = along_u ? p->pw + 4 * (j * nu + i + 1) : p->pw + 4 * ((j + 1) * nu + i);
            const double k = along_u ? p->degree_u : p->degree_v;
            for (int c = 0; c < 4; ++c)
                at(out, i, j)[c] = k * (b[c] - a[c]);
        }
}

/* h += s * (x_c (y x z)) with x scalar (component 3) or 1, as Bernstein products into h
 * (degree x + y + z per direction). */
static void add_triple(double *h, int hu, const bern4 *x, const bern4 *y, const bern4 *z)
{
    const int mu = x->du + y->du + z->du, mv = x->dv + y->dv + z->dv;
    for (int xj = 0; xj <= x->dv; ++xj)
        for (int xi = 0; xi <= x->du; ++xi) {
            const double w = at(x, xi, xj)[3] * binomial(x->du, xi) * binomial(x->dv, xj);
            if (w == 0)
                continue;
            for (int yj = 0; yj <= y->dv; ++yj)
                for (int yi = 0; yi <= y->du; ++yi) {
                    const double wy = w * binomial(y->du, yi) * binomial(y->dv, yj);
                    for (int zj = 0; zj <= z->dv; ++zj)
                        for (int zi = 0; zi <= z->du; ++zi) {
                            const int I = xi + yi + zi, J = xj + yj + zj;
                            const double s = wy * binomial(z->du, zi) * binomial(z->dv, zj) /
                                             (binomial(mu, I) * binomial(mv, J));
                            double n[3];
                            cross(at(y, yi, yj), at(z, zi, zj), n);
                            double *o = h + 3 * (J * hu + I);
                            for (int c = 0; c < 3; ++c)
                                o[c] += s * n[c];
                        }
                }
        }
}

bool sc_patch_normal_cone(const sc_bezier_surface *p, double axis[3], double *cos_half_angle)
{
    const int du = p->degree_u, dv = p->degree_v, n = (du + 1) * (dv + 1);
    *cos_half_angle = -2;
    axis[0] = axis[1] = 0, axis[2] = 1;
    if (du < 1 || dv < 1)
        return false;
    bool rational = false;
    double extent = 0, magnitude = 0;
    for (int i = 0; i < n; ++i) {
        rational |= p->pw[4 * i + 3] != p->pw[3];
        for (int c = 0; c < 3; ++c) {
            const double x = p->pw[4 * i + c] / p->pw[4 * i + 3];
            extent = fmax(extent, fabs(x - p->pw[c] / p->pw[3]));
            magnitude = fmax(magnitude, fabs(x));
        }
    }
    if (!(extent > 1e-9 * magnitude)) /* collapsed to a point: its normals are rounding noise */
        return false;
    /* H's degree: (3p - 1, 3q - 1), or (2p - 1, 2q - 1) for equal weights (then w = 1 below) */
    bern4 P = {du, dv, NULL}, Pu = {du - 1, dv, NULL}, Pv = {du, dv - 1, NULL};
    bern4 one = {0, 0, (double[4]){0, 0, 0, 1}};
    const int hu = rational ? 3 * du : 2 * du, hv = rational ? 3 * dv : 2 * dv;
    double *h = sc_calloc((size_t)(hu * hv), 3 * sizeof(double));
    Pu.c = sc_calloc((size_t)(du * (dv + 1)), 4 * sizeof(double));
    Pv.c = sc_calloc((size_t)((du + 1) * dv), 4 * sizeof(double));
    bool ok = h && Pu.c && Pv.c;
    if (ok) {
        P.c = p->pw;
        hodograph(p, 1, &Pu);
        hodograph(p, 0, &Pv);
        if (rational) {
            add_triple(h, hu, &P, &Pu, &Pv); /* w (P_u x P_v) */
            add_triple(h, hu, &Pv, &P, &Pu); /* w_v (P x P_u) */
            add_triple(h, hu, &Pu, &Pv, &P); /* w_u (P_v x P) */
        } else
            add_triple(h, hu, &one, &Pu, &Pv); /* P_u x P_v (the weights are equal) */
    }
    /* the cone: axis the mean of the unit coefficients, half-angle the widest of them */
    double sum[3] = {0, 0, 0}, scale = 0;
    for (int i = 0; ok && i < hu * hv; ++i)
        scale = fmax(scale, fabs(h[3 * i]) + fabs(h[3 * i + 1]) + fabs(h[3 * i + 2]));
    for (int i = 0; ok && i < hu * hv; ++i) {
        const double *v = h + 3 * i, l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (l > 1e-12 * scale) /* a zero coefficient adds nothing to the combination */
            for (int c = 0; c < 3; ++c)
                sum[c] += v[c] / l;
    }
    /* S_u x S_v is of the order (degree x extent)^2 (times w^3 for H): far below that, the
     * patch has no area (collapsed along u or v) and its normals are rounding noise */
    double wmax = 0;
    for (int i = 0; i < n; ++i)
        wmax = fmax(wmax, fabs(p->pw[4 * i + 3]));
    const double expected = du * dv * extent * extent * (rational ? wmax * wmax * wmax : wmax * wmax);
    const double ls = sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    ok = ok && scale > 1e-9 * expected && ls > 0;
    double cmin = 1;
    for (int i = 0; ok && i < hu * hv; ++i) {
        const double *v = h + 3 * i, l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (l > 1e-12 * scale)
            cmin = fmin(cmin, (v[0] * sum[0] + v[1] * sum[1] + v[2] * sum[2]) / (l * ls));
    }
    free(h), free(Pu.c), free(Pv.c);
    if (!ok || !(cmin > 0)) /* 90 degrees or more: no cone narrower than a half-space */
        return false;
    for (int c = 0; c < 3; ++c)
        axis[c] = sum[c] / ls;
    *cos_half_angle = cmin;
    return true;
}

bool sc_patch_may_show_contour(const float axis_cos[4], const float centre[3], float radius,
                               const float eye[4])
{
    if (axis_cos[3] < -1)
        return true;
    double w[3], d = 0;
    for (int c = 0; c < 3; ++c) {
        w[c] = eye[3] != 0 ? eye[c] - centre[c] : eye[c];
        d += w[c] * w[c];
    }
    d = sqrt(d);
    if (!(d > 0) || (eye[3] != 0 && !(d > radius))) /* the eye inside the sphere */
        return true;
    const double phi = eye[3] != 0 ? asin(radius / d) : 0;
    const double theta = acos(fmin(1.0, (double)axis_cos[3]));
    const double cb = (axis_cos[0] * w[0] + axis_cos[1] * w[1] + axis_cos[2] * w[2]) / d;
    const double beta = acos(fmax(-1.0, fmin(1.0, cb)));
    return fabs(beta - 0.5 * 3.14159265358979323846) < theta + phi + SC_NORMAL_CONE_MARGIN;
}
