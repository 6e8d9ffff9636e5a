#include "math/nurbs_deriv.h"

#include <string.h>

static double clampd(double t, double a, double b)
{
    return t < a ? a : (t > b ? b : t);
}

/* Binomial coefficients for the quotient rule; orders stay <= SC_NURBS_MAX_DERIV. */
static const double binom[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1] = {{1, 0, 0}, {1, 1, 0}, {1, 2, 1}};

void sc_nurbs_basis_derivs(int span, double t, int degree, const double *knots, int n,
                           double ders[SC_NURBS_MAX_DERIV + 1][SC_MAX_DEGREE + 1])
{
    const int p = degree;
    n = n < 0 ? 0 : (n > SC_NURBS_MAX_DERIV ? SC_NURBS_MAX_DERIV : n);
    /* ndu: basis functions (upper triangle) and knot differences (lower triangle), P&T A2.3. */
    double ndu[SC_MAX_DEGREE + 1][SC_MAX_DEGREE + 1];
    double left[SC_MAX_DEGREE + 1], right[SC_MAX_DEGREE + 1], a[2][SC_MAX_DEGREE + 1];
    ndu[0][0] = 1.0;
    for (int j = 1; j <= p; ++j) {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            ndu[j][r] = right[r + 1] + left[j - r];
            /* Zero only for an empty span, which sc_nurbs_find_span never returns. */
            double tmp = ndu[j][r] != 0.0 ? ndu[r][j - 1] / ndu[j][r] : 0.0;
            ndu[r][j] = saved + right[r + 1] * tmp;
            saved = left[j - r] * tmp;
        }
        ndu[j][j] = saved;
    }
    for (int j = 0; j <= p; ++j)
        ders[0][j] = ndu[j][p];
    for (int k = 1; k <= n; ++k)
        for (int j = 0; j <= p; ++j)
            ders[k][j] = 0.0;
    const int nn = n < p ? n : p;
    for (int r = 0; r <= p; ++r) {
        int s1 = 0, s2 = 1;
        a[0][0] = 1.0;
        for (int k = 1; k <= nn; ++k) {
            double d = 0.0;
            int rk = r - k, pk = p - k;
            if (r >= k) {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            int j1 = rk >= -1 ? 1 : -rk;
            int j2 = (r - 1 <= pk) ? k - 1 : p - r;
            for (int j = j1; j <= j2; ++j) {
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
                d += a[s2][j] * ndu[rk + j][pk];
            }
            if (r <= pk) {
                a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                d += a[s2][k] * ndu[r][pk];
            }
            ders[k][r] = d;
            int tmp = s1;
            s1 = s2, s2 = tmp;
        }
    }
    double f = p;
    for (int k = 1; k <= nn; ++k) {
        for (int j = 0; j <= p; ++j)
            ders[k][j] *= f;
        f *= p - k;
    }
}

void sc_nurbs_curve_derivs(const sc_nurbs_curve *c, double t, int order, double *out)
{
    double nd[SC_NURBS_MAX_DERIV + 1][SC_MAX_DEGREE + 1];
    /* Homogeneous derivatives: A^(k) = sum N^(k) w P, w^(k) = sum N^(k) w. */
    double A[SC_NURBS_MAX_DERIV + 1][SC_MAX_DIM], W[SC_NURBS_MAX_DERIV + 1];
    const int dim = c->dim, p = c->degree;
    order = order < 0 ? 0 : (order > SC_NURBS_MAX_DERIV ? SC_NURBS_MAX_DERIV : order);
    t = clampd(t, c->knots[p], c->knots[c->n_ctrl]);
    int span = sc_nurbs_find_span(p, c->n_ctrl, c->knots, t);
    sc_nurbs_basis_derivs(span, t, p, c->knots, order, nd);
    memset(A, 0, sizeof A), memset(W, 0, sizeof W);
    for (int k = 0; k <= order; ++k)
        for (int j = 0; j <= p; ++j) {
            int i = span - p + j;
            double b = nd[k][j] * c->weights[i];
            for (int d = 0; d < dim; ++d)
                A[k][d] += b * c->ctrl[(size_t)i * (size_t)dim + (size_t)d];
            W[k] += b;
        }
    /* Quotient rule C^(k) = (A^(k) - sum_{i=1..k} binom(k,i) w^(i) C^(k-i)) / w (P&T eq. 4.8). */
    for (int k = 0; k <= order; ++k)
        for (int d = 0; d < dim; ++d) {
            double v = A[k][d];
            for (int i = 1; i <= k; ++i)
                v -= binom[k][i] * W[i] * out[(k - i) * dim + d];
            out[k * dim + d] = v / W[0];
        }
}

void sc_nurbs_surface_derivs(const sc_nurbs_surface *s, double u, double v, int order,
                             double out[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3])
{
    double nu[SC_NURBS_MAX_DERIV + 1][SC_MAX_DEGREE + 1], nv[SC_NURBS_MAX_DERIV + 1][SC_MAX_DEGREE + 1];
    double A[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3],
        W[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1];
    const int pu = s->degree_u, pv = s->degree_v;
    order = order < 0 ? 0 : (order > SC_NURBS_MAX_DERIV ? SC_NURBS_MAX_DERIV : order);
    u = clampd(u, s->knots_u[pu], s->knots_u[s->n_u]);
    v = clampd(v, s->knots_v[pv], s->knots_v[s->n_v]);
    int su = sc_nurbs_find_span(pu, s->n_u, s->knots_u, u);
    int sv = sc_nurbs_find_span(pv, s->n_v, s->knots_v, v);
    sc_nurbs_basis_derivs(su, u, pu, s->knots_u, order, nu);
    sc_nurbs_basis_derivs(sv, v, pv, s->knots_v, order, nv);
    memset(A, 0, sizeof A), memset(W, 0, sizeof W);
    for (int jv = 0; jv <= pv; ++jv)
        for (int iu = 0; iu <= pu; ++iu) {
            size_t idx = (size_t)(sv - pv + jv) * (size_t)s->n_u + (size_t)(su - pu + iu);
            double w = s->weights[idx];
            const double *P = s->ctrl + 3 * idx;
            for (int k = 0; k <= order; ++k)
                for (int l = 0; k + l <= order; ++l) {
                    double b = nu[k][iu] * nv[l][jv] * w;
                    A[k][l][0] += b * P[0], A[k][l][1] += b * P[1], A[k][l][2] += b * P[2];
                    W[k][l] += b;
                }
        }
    /* S^(k,l) = (A^(k,l) - sum_{(i,j) != (0,0)} binom(k,i) binom(l,j) w^(i,j) S^(k-i,l-j)) / w
     * (P&T eq. 4.20); every term on the right has a lower total order, so increasing k+l works. */
    for (int tot = 0; tot <= order; ++tot)
        for (int k = 0; k <= tot; ++k) {
            int l = tot - k;
            for (int d = 0; d < 3; ++d) {
                double val = A[k][l][d];
                for (int i = 0; i <= k; ++i)
                    for (int j = 0; j <= l; ++j)
                        if (i + j > 0)
                            val -= binom[k][i] * binom[l][j] * W[i][j] * out[k - i][l - j][d];
                out[k][l][d] = val / W[0][0];
            }
        }
}
