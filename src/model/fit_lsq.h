/* Least-squares B-spline approximation with interpolated end points (P&T §9.4.1): the normal
 * equations (N^T N) P = N^T R of the inner control points, factored once by a banded Cholesky
 * decomposition (bandwidth = degree) and then solved for any number of right-hand sides, which
 * is what the tensor-product offset fit needs (one factorisation per direction). Internal to the
 * fitting tools. */
#ifndef SC_MODEL_FIT_LSQ_H
#define SC_MODEL_FIT_LSQ_H

#include "math/nurbs.h"

typedef struct sc_fit_lsq {
    int degree, n_ctrl, n_samples;
    int *span;      /* knot span of each sample */
    double *basis;  /* n_samples * (degree + 1) non-zero basis values */
    double *factor; /* lower band of the Cholesky factor, (n_ctrl - 2) rows of degree + 1 */
} sc_fit_lsq;

/* Factors the system for a clamped knot vector (n_ctrl + degree + 1 knots) and sample
 * parameters t[0..n_samples-1], increasing, with t[0] and t[n_samples-1] the domain ends.
 * SC_ERR_INVALID if the samples leave a control point undetermined (singular system:
 * Schoenberg–Whitney condition violated), SC_ERR_NOMEM on allocation failure. */
sc_status sc_fit_lsq_init(sc_fit_lsq *ls, int degree, int n_ctrl, const double *knots, int n_samples,
                          const double *t, sc_error *err);
/* values: n_samples points of dim doubles; writes n_ctrl points to ctrl: the first and last are
 * the first and last sample, the others minimise the squared distance to all samples. */
void sc_fit_lsq_solve(const sc_fit_lsq *ls, int dim, const double *values, double *ctrl);
void sc_fit_lsq_free(sc_fit_lsq *ls);

#endif
