/* Knot insertion (Boehm; Piegl & Tiller §5.2, A5.1 done one knot at a time) in homogeneous
 * space, where it is linear: the rational curve is preserved exactly up to rounding. */
#include "math/bezier.h"

#include "core/alloc.h"

#include <stdlib.h>
#include <string.h>

void sc_knot_insert_once(double *pts, size_t stride, double *knots, int n_ctrl, int degree, int span,
                         double x)
{
    const int p = degree, k = span;
    /* Q_{k+1..n} = P_{k..n-1}: shift the tail up by one point. */
    memmove(pts + (size_t)(k + 1) * stride, pts + (size_t)k * stride,
            sizeof(double) * (size_t)(n_ctrl - k) * stride);
    /* Q_i = a_i P_i + (1 - a_i) P_{i-1}, a_i = (x - U_i) / (U_{i+p} - U_i) for i = k-p+1..k.
     * Descending, so P_{i-1} is still unmodified when Q_i is formed. The denominator is > 0
     * because U_{i+p} >= U_{k+1} > U_k >= U_i. */
    for (int i = k; i >= k - p + 1; --i) {
        const double a = (x - knots[i]) / (knots[i + p] - knots[i]);
        double *q = pts + (size_t)i * stride;
        const double *prev = q - stride;
        for (size_t c = 0; c < stride; ++c)
            q[c] = a * q[c] + (1.0 - a) * prev[c];
    }
    const int m = n_ctrl + p + 1;
    memmove(knots + k + 2, knots + k + 1, sizeof(double) * (size_t)(m - k - 1));
    knots[k + 1] = x;
}

/* Structural checks the NURBS validator assumes already hold (it is written for initialised
 * objects); a caller may hand us anything. */
static int curve_shape_ok(const sc_nurbs_curve *c)
{
    return c && c->degree >= 1 && c->degree <= SC_MAX_DEGREE && c->n_ctrl > c->degree && c->dim >= 1 &&
           c->dim <= SC_MAX_DIM && c->knots && c->ctrl && c->weights;
}

sc_status sc_nurbs_curve_insert_knot(const sc_nurbs_curve *src, double t, int r, sc_nurbs_curve *dst)
{
    if (!dst || !curve_shape_ok(src) || sc_nurbs_curve_validate(src, NULL) != SC_OK || r < 0 || !isfinite(t))
        return SC_ERR_INVALID;
    const int p = src->degree, n = src->n_ctrl, dim = src->dim, nc = dim + 1;
    if (t < src->knots[p] || t > src->knots[n])
        return SC_ERR_INVALID;
    int s = 0;
    for (int i = 0; i < n + p + 1; ++i)
        s += src->knots[i] == t;
    if (r > 0 && s + r > p)
        return SC_ERR_INVALID;
    if (r > n) /* s + r <= p < n, so this only guards the int sums below */
        return SC_ERR_INVALID;

    double *pw = sc_calloc((size_t)(n + r) * (size_t)nc, sizeof(double));
    double *kn = sc_calloc((size_t)(n + p + 1 + r), sizeof(double));
    sc_nurbs_curve out;
    sc_status st = pw && kn ? sc_nurbs_curve_init(&out, p, n + r, dim) : SC_ERR_NOMEM;
    if (st != SC_OK) {
        free(pw), free(kn);
        return st;
    }
    for (int i = 0; i < n; ++i) {
        const double w = src->weights[i];
        for (int c = 0; c < dim; ++c)
            pw[(size_t)i * (size_t)nc + (size_t)c] = w * src->ctrl[(size_t)i * (size_t)dim + (size_t)c];
        pw[(size_t)i * (size_t)nc + (size_t)dim] = w;
    }
    memcpy(kn, src->knots, sizeof(double) * (size_t)(n + p + 1));
    for (int j = 0; j < r; ++j) {
        /* The closed span [U_k, U_k+1] holding t (the last non-empty one at the domain end). */
        int k = sc_nurbs_find_span(p, n + j, kn, t);
        sc_knot_insert_once(pw, (size_t)nc, kn, n + j, p, k, t);
    }
    memcpy(out.knots, kn, sizeof(double) * (size_t)(n + r + p + 1));
    for (int i = 0; i < n + r; ++i) {
        const double w = pw[(size_t)i * (size_t)nc + (size_t)dim];
        out.weights[i] = w;
        for (int c = 0; c < dim; ++c)
            out.ctrl[(size_t)i * (size_t)dim + (size_t)c] = pw[(size_t)i * (size_t)nc + (size_t)c] / w;
    }
    free(pw), free(kn);
    /* Assign last so that dst may be src. */
    if (dst == src)
        sc_nurbs_curve_free(dst);
    *dst = out;
    return SC_OK;
}
