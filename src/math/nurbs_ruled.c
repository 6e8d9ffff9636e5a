/* Ruled surfaces (nurbs_ruled.h). Compatibility by Bézier form: after inserting each curve's
 * breakpoints into the other, both have the same segment intervals; each homogeneous Bézier
 * segment is raised to the common degree (Q_i = i/(q+1) P_{i-1} + (1 - i/(q+1)) P_i, Piegl &
 * Tiller §5.5) and the segments are joined with knots of multiplicity p (C0 joins, exact). */
#include "math/nurbs_ruled.h"

#include "core/alloc.h"
#include "math/bezier.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Inserts (once) every breakpoint of `other` (given in c's parameter) that is not a knot of c. */
static sc_status insert_breaks(sc_nurbs_curve *c, const double *brk, int n_brk)
{
    double t0, t1;
    sc_nurbs_curve_domain(c, &t0, &t1);
    for (int i = 0; i < n_brk; ++i) {
        double t = brk[i];
        int known = 0;
        for (int k = 0; k < c->n_ctrl + c->degree + 1 && !known; ++k)
            known = c->knots[k] == t;
        if (known || !(t > t0 && t < t1))
            continue;
        sc_nurbs_curve d;
        sc_status st = sc_nurbs_curve_insert_knot(c, t, 1, &d);
        if (st != SC_OK)
            return st;
        sc_nurbs_curve_free(c);
        *c = d;
    }
    return SC_OK;
}

/* The curve as degree-p Bézier segments joined with knots of multiplicity p (homogeneous
 * control points pw, (n_seg * p + 1) of them, 4 doubles each). */
static sc_status elevated_segments(const sc_nurbs_curve *c, int p, double **pw, double **knots, int *n_seg)
{
    sc_bezier_curve *seg;
    int n;
    sc_status st = sc_nurbs_curve_to_bezier(c, &seg, &n);
    if (st != SC_OK)
        return st;
    double *out = sc_calloc((size_t)n * (size_t)p + 1, 4 * sizeof *out);
    double *kn = sc_calloc((size_t)n * (size_t)p + (size_t)p + 2, sizeof *kn);
    double *tmp = sc_calloc(2 * ((size_t)p + 1), 4 * sizeof *tmp);
    if (!out || !kn || !tmp) {
        free(out), free(kn), free(tmp);
        sc_bezier_curves_free(seg, n);
        return SC_ERR_NOMEM;
    }
    for (int s = 0; s < n; ++s) {
        int q = seg[s].degree;
        double *cur = tmp, *nxt = tmp + 4 * (p + 1);
        memcpy(cur, seg[s].pw, sizeof(double) * 4 * (size_t)(q + 1));
        for (; q < p; ++q) {
            memcpy(nxt, cur, 4 * sizeof *cur);
            memcpy(nxt + 4 * (q + 1), cur + 4 * q, 4 * sizeof *cur);
            for (int i = 1; i <= q; ++i) {
                double a = (double)i / (q + 1);
                for (int k = 0; k < 4; ++k)
                    nxt[4 * i + k] = a * cur[4 * (i - 1) + k] + (1 - a) * cur[4 * i + k];
            }
            double *x = cur;
            cur = nxt, nxt = x;
        }
        memcpy(out + 4 * (size_t)s * (size_t)p, cur, sizeof(double) * 4 * (size_t)(p + 1));
        for (int i = 0; i < p; ++i)
            kn[1 + (size_t)s * (size_t)p + (size_t)i] = seg[s].t0;
    }
    kn[0] = seg[0].t0;
    for (int i = 0; i <= p; ++i)
        kn[(size_t)n * (size_t)p + 1 + (size_t)i] = seg[n - 1].t1;
    free(tmp);
    sc_bezier_curves_free(seg, n);
    *pw = out, *knots = kn, *n_seg = n;
    return SC_OK;
}

sc_status sc_nurbs_ruled(const sc_nurbs_curve *a, const sc_nurbs_curve *b, sc_nurbs_surface *out)
{
    memset(out, 0, sizeof *out);
    if (a->dim != 3 || b->dim != 3 || sc_nurbs_curve_validate(a, NULL) != SC_OK ||
        sc_nurbs_curve_validate(b, NULL) != SC_OK)
        return SC_ERR_INVALID;
    double a0, a1, b0, b1;
    sc_nurbs_curve_domain(a, &a0, &a1);
    sc_nurbs_curve_domain(b, &b0, &b1);
    if (!(a1 > a0) || !(b1 > b0))
        return SC_ERR_INVALID;
    sc_nurbs_curve c[2] = {{0}, {0}};
    sc_status st = sc_nurbs_curve_copy(&c[0], a);
    if (st == SC_OK)
        st = sc_nurbs_curve_copy(&c[1], b);
    /* b in a's parameter; the ends are set exactly so that both domains are the same doubles. */
    for (int i = 0; st == SC_OK && i < c[1].n_ctrl + c[1].degree + 1; ++i) {
        double t = c[1].knots[i];
        c[1].knots[i] = t <= b0 ? a0 : t >= b1 ? a1 : a0 + (t - b0) * ((a1 - a0) / (b1 - b0));
    }
    for (int k = 0; st == SC_OK && k < 2; ++k) {
        const sc_nurbs_curve *o = &c[1 - k];
        double *brk = sc_calloc((size_t)(o->n_ctrl + o->degree + 1), sizeof *brk);
        if (!brk)
            st = SC_ERR_NOMEM;
        else {
            memcpy(brk, o->knots, sizeof *brk * (size_t)(o->n_ctrl + o->degree + 1));
            st = insert_breaks(&c[k], brk, o->n_ctrl + o->degree + 1);
            free(brk);
        }
    }
    const int p = a->degree > b->degree ? a->degree : b->degree;
    double *pw[2] = {NULL, NULL}, *kn[2] = {NULL, NULL};
    int ns[2] = {0, 0};
    for (int k = 0; st == SC_OK && k < 2; ++k)
        st = elevated_segments(&c[k], p, &pw[k], &kn[k], &ns[k]);
    if (st == SC_OK && ns[0] != ns[1])
        st = SC_ERR_INVALID; /* breakpoints that did not line up (cannot happen for valid input) */
    const int n = ns[0] * p + 1;
    /* Weights equal up to one factor: b's are scaled by it (the same curve). */
    double f = st == SC_OK ? pw[0][3] / pw[1][3] : 1;
    for (int i = 0; st == SC_OK && i < n; ++i)
        if (fabs(pw[1][4 * i + 3] * f - pw[0][4 * i + 3]) > 1e-12 * pw[0][4 * i + 3])
            st = SC_ERR_UNSUPPORTED;
    if (st == SC_OK)
        st = sc_nurbs_surface_init(out, p, 1, n, 2);
    if (st == SC_OK) {
        memcpy(out->knots_u, kn[0], sizeof(double) * (size_t)(n + p + 1));
        out->knots_v[0] = out->knots_v[1] = 0, out->knots_v[2] = out->knots_v[3] = 1;
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < n; ++i) {
                const double *h = pw[j] + 4 * i;
                for (int k = 0; k < 3; ++k)
                    out->ctrl[3 * (j * n + i) + k] = h[k] / h[3];
                out->weights[j * n + i] = j ? h[3] * f : h[3];
            }
    }
    for (int k = 0; k < 2; ++k)
        sc_nurbs_curve_free(&c[k]), free(pw[k]), free(kn[k]);
    return st;
}
