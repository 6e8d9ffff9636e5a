#include "model/fit_lsq.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sc_fit_lsq_free(sc_fit_lsq *ls)
{
    free(ls->span), free(ls->basis), free(ls->factor);
    memset(ls, 0, sizeof *ls);
}

sc_status sc_fit_lsq_init(sc_fit_lsq *ls, int degree, int n_ctrl, const double *knots, int n_samples,
                          const double *t, sc_error *err)
{
    memset(ls, 0, sizeof *ls);
    const int p = degree, bw = degree + 1, m = n_ctrl - 2; /* m unknown (inner) control points */
    ls->degree = degree, ls->n_ctrl = n_ctrl, ls->n_samples = n_samples;
    ls->span = sc_calloc((size_t)n_samples, sizeof(int));
    ls->basis = sc_calloc((size_t)n_samples * (size_t)bw, sizeof(double));
    ls->factor = sc_calloc(m > 0 ? (size_t)m * (size_t)bw : 1, sizeof(double));
    if (!ls->span || !ls->basis || !ls->factor) {
        sc_fit_lsq_free(ls);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "least-squares fit: out of memory (%d samples)",
                            n_samples);
    }
    /* Band storage: factor[a * bw + (a - b)] holds entry (a, b), b in [a - p, a], of the
     * matrix over inner control points a = i - 1. */
    double *L = ls->factor;
    for (int k = 0; k < n_samples; ++k) {
        int s = sc_nurbs_find_span(p, n_ctrl, knots, t[k]);
        double *N = ls->basis + (size_t)k * (size_t)bw;
        ls->span[k] = s;
        sc_nurbs_basis(s, t[k], p, knots, N);
        for (int x = 0; x <= p; ++x) {
            int a = s - p + x - 1;
            if (a < 0 || a >= m)
                continue;
            for (int y = 0; y <= x; ++y) {
                int b = s - p + y - 1;
                if (b >= 0)
                    L[(size_t)a * (size_t)bw + (size_t)(a - b)] += N[x] * N[y];
            }
        }
    }
    double *diag = sc_calloc(m > 0 ? (size_t)m : 1, sizeof(double));
    if (!diag) {
        sc_fit_lsq_free(ls);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "least-squares fit: out of memory");
    }
    for (int a = 0; a < m; ++a)
        diag[a] = L[(size_t)a * (size_t)bw];
    for (int a = 0; a < m; ++a) {
        int lo = a - p > 0 ? a - p : 0;
        for (int b = lo; b <= a; ++b) {
            double sum = L[(size_t)a * (size_t)bw + (size_t)(a - b)];
            for (int c = lo; c < b; ++c)
                sum -=
                    L[(size_t)a * (size_t)bw + (size_t)(a - c)] * L[(size_t)b * (size_t)bw + (size_t)(b - c)];
            if (b < a) {
                L[(size_t)a * (size_t)bw + (size_t)(a - b)] = sum / L[(size_t)b * (size_t)bw];
                continue;
            }
            /* The diagonal entry is a sum of squared basis values; a pivot that collapses to
             * rounding level against it means a control point no sample constrains. */
            if (!(sum > 1e-12 * diag[a])) {
                free(diag);
                sc_fit_lsq_free(ls);
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                    "least-squares fit: singular system at control point %d of %d", a + 1,
                                    n_ctrl);
            }
            L[(size_t)a * (size_t)bw] = sqrt(sum);
        }
    }
    free(diag);
    return SC_OK;
}

void sc_fit_lsq_solve(const sc_fit_lsq *ls, int dim, const double *values, double *ctrl)
{
    const int p = ls->degree, bw = p + 1, n = ls->n_ctrl, m = n - 2, ns = ls->n_samples;
    const double *first = values, *last = values + (size_t)(ns - 1) * (size_t)dim;
    const double *L = ls->factor;
    memcpy(ctrl, first, sizeof(double) * (size_t)dim);
    memcpy(ctrl + (size_t)(n - 1) * (size_t)dim, last, sizeof(double) * (size_t)dim);
    /* Right-hand side N^T (R - N_0 Q_first - N_{n-1} Q_last), built in the inner rows of ctrl. */
    for (int a = 0; a < m; ++a)
        for (int d = 0; d < dim; ++d)
            ctrl[(size_t)(a + 1) * (size_t)dim + (size_t)d] = 0;
    for (int k = 0; k < ns; ++k) {
        const double *N = ls->basis + (size_t)k * (size_t)bw;
        int i0 = ls->span[k] - p;
        double r[SC_MAX_DIM];
        for (int d = 0; d < dim; ++d) {
            r[d] = values[(size_t)k * (size_t)dim + (size_t)d];
            if (i0 == 0)
                r[d] -= N[0] * first[d];
            if (i0 + p == n - 1)
                r[d] -= N[p] * last[d];
        }
        for (int x = 0; x <= p; ++x) {
            int i = i0 + x;
            if (i < 1 || i > n - 2)
                continue;
            for (int d = 0; d < dim; ++d)
                ctrl[(size_t)i * (size_t)dim + (size_t)d] += N[x] * r[d];
        }
    }
    /* Forward (L y = b) and backward (L^T x = y) substitution on the band. */
    double *x = ctrl + dim;
    for (int a = 0; a < m; ++a) {
        int lo = a - p > 0 ? a - p : 0;
        for (int d = 0; d < dim; ++d) {
            double v = x[(size_t)a * (size_t)dim + (size_t)d];
            for (int c = lo; c < a; ++c)
                v -= L[(size_t)a * (size_t)bw + (size_t)(a - c)] * x[(size_t)c * (size_t)dim + (size_t)d];
            x[(size_t)a * (size_t)dim + (size_t)d] = v / L[(size_t)a * (size_t)bw];
        }
    }
    for (int a = m - 1; a >= 0; --a) {
        int hi = a + p < m - 1 ? a + p : m - 1;
        for (int d = 0; d < dim; ++d) {
            double v = x[(size_t)a * (size_t)dim + (size_t)d];
            for (int c = a + 1; c <= hi; ++c)
                v -= L[(size_t)c * (size_t)bw + (size_t)(c - a)] * x[(size_t)c * (size_t)dim + (size_t)d];
            x[(size_t)a * (size_t)dim + (size_t)d] = v / L[(size_t)a * (size_t)bw];
        }
    }
}
