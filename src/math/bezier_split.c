/* Subdivision of a rational Bézier curve by de Casteljau: the left and right edges of the
 * triangle of auxiliary points are the control points of the two halves (in homogeneous space,
 * where the split is exact). */
#include "math/bezier.h"

#include "core/alloc.h"

#include <stdlib.h>
#include <string.h>

sc_status sc_bezier_curve_split(const sc_bezier_curve *c, double t, sc_bezier_curve *left,
                                sc_bezier_curve *right)
{
    if (!c || !left || !right || !c->pw || c->degree < 1 || c->degree > SC_MAX_DEGREE || c->dim < 1 ||
        c->dim > SC_MAX_DIM || !(t > 0.0 && t < 1.0))
        return SC_ERR_INVALID;
    const int p = c->degree, nc = c->dim + 1;
    double *lp = sc_calloc((size_t)(p + 1) * (size_t)nc, sizeof(double));
    double *rp = sc_calloc((size_t)(p + 1) * (size_t)nc, sizeof(double));
    if (!lp || !rp) {
        free(lp), free(rp);
        return SC_ERR_NOMEM;
    }
    /* rp holds the working row; after level r its point 0 is the left half's point r and its
     * point p-r is the right half's point p-r. */
    memcpy(rp, c->pw, sizeof(double) * (size_t)(p + 1) * (size_t)nc);
    memcpy(lp, rp, sizeof(double) * (size_t)nc);
    for (int r = 1; r <= p; ++r) {
        for (int i = 0; i <= p - r; ++i)
            for (int k = 0; k < nc; ++k)
                rp[i * nc + k] = (1.0 - t) * rp[i * nc + k] + t * rp[(i + 1) * nc + k];
        memcpy(lp + r * nc, rp, sizeof(double) * (size_t)nc);
    }
    const double tm = c->t0 + t * (c->t1 - c->t0);
    *left = (sc_bezier_curve){.degree = p, .dim = c->dim, .pw = lp, .t0 = c->t0, .t1 = tm};
    *right = (sc_bezier_curve){.degree = p, .dim = c->dim, .pw = rp, .t0 = tm, .t1 = c->t1};
    return SC_OK;
}
