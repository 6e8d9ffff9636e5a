#include "math/nurbs_restrict.h"

#include "core/alloc.h"
#include "math/bezier.h"

#include <stdlib.h>
#include <string.h>

/* Multiplicity of knot value t and the index of its first occurrence (-1 if absent). */
static int multiplicity(const sc_nurbs_curve *c, double t, int *first)
{
    int m = 0;
    *first = -1;
    for (int i = 0; i < c->n_ctrl + c->degree + 1; ++i)
        if (c->knots[i] == t) {
            if (*first < 0)
                *first = i;
            ++m;
        }
    return m;
}

sc_status sc_nurbs_curve_restrict(sc_nurbs_curve *c, double a, double b)
{
    double t0, t1;
    sc_nurbs_curve_domain(c, &t0, &t1);
    const int cut_a = a > t0, cut_b = b < t1, p = c->degree;
    if (!cut_a && !cut_b)
        return SC_OK;
    if (!((cut_b ? b : t1) > (cut_a ? a : t0)))
        return SC_ERR_INVALID;
    /* Work on a copy so that a failure leaves c as it was. */
    sc_nurbs_curve w;
    if (sc_nurbs_curve_insert_knot(c, t0, 0, &w) != SC_OK)
        return SC_ERR_INVALID;
    int first;
    for (int end = 0; end < 2; ++end) {
        const double t = end ? b : a;
        if (!(end ? cut_b : cut_a))
            continue;
        const int r = p - multiplicity(&w, t, &first);
        if (r > 0 && sc_nurbs_curve_insert_knot(&w, t, r, &w) != SC_OK) {
            sc_nurbs_curve_free(&w);
            return SC_ERR_INVALID;
        }
    }
    int lo = 0, hi = w.n_ctrl + p;
    if (cut_a) {
        const int m = multiplicity(&w, a, &first);
        lo = first + m - p - 1;
    }
    if (cut_b) {
        multiplicity(&w, b, &first);
        hi = first + p;
    }
    sc_nurbs_curve r;
    if (lo < 0 || hi - lo - p <= p || sc_nurbs_curve_init(&r, p, hi - lo - p, w.dim) != SC_OK) {
        sc_nurbs_curve_free(&w);
        return lo < 0 || hi - lo - p <= p ? SC_ERR_INVALID : SC_ERR_NOMEM;
    }
    memcpy(r.knots, w.knots + lo, sizeof(double) * (size_t)(hi - lo + 1));
    r.knots[0] = cut_a ? a : r.knots[0];
    r.knots[hi - lo] = cut_b ? b : r.knots[hi - lo];
    memcpy(r.ctrl, w.ctrl + (size_t)lo * (size_t)w.dim, sizeof(double) * (size_t)r.n_ctrl * (size_t)w.dim);
    memcpy(r.weights, w.weights + lo, sizeof(double) * (size_t)r.n_ctrl);
    sc_nurbs_curve_free(&w);
    sc_nurbs_curve_free(c);
    *c = r;
    return SC_OK;
}

/* Restricts s in direction dir (0 u, 1 v) to [a, b]: every row along dir is a curve of the same
 * knots, restricted alike, so the rows keep one knot vector. */
static sc_status restrict_direction(sc_nurbs_surface *s, int dir, double a, double b)
{
    const int len = dir ? s->n_v : s->n_u, rows = dir ? s->n_u : s->n_v;
    const int deg = dir ? s->degree_v : s->degree_u;
    const double *knots = dir ? s->knots_v : s->knots_u;
    if (!(a > knots[deg]) && !(b < knots[len]))
        return SC_OK; /* the whole domain in this direction */
    sc_nurbs_curve *c = sc_calloc((size_t)rows, sizeof *c);
    if (!c)
        return SC_ERR_NOMEM;
    sc_status st = SC_OK;
    int done = 0;
    for (; done < rows && st == SC_OK; ++done) {
        st = sc_nurbs_curve_init(&c[done], deg, len, 3);
        if (st != SC_OK)
            break;
        memcpy(c[done].knots, knots, sizeof(double) * (size_t)(len + deg + 1));
        for (int i = 0; i < len; ++i) {
            const size_t k =
                dir ? (size_t)i * (size_t)s->n_u + (size_t)done : (size_t)done * (size_t)s->n_u + (size_t)i;
            memcpy(c[done].ctrl + 3 * i, s->ctrl + 3 * k, 3 * sizeof(double));
            c[done].weights[i] = s->weights[k];
        }
        st = sc_nurbs_curve_restrict(&c[done], a, b);
    }
    sc_nurbs_surface r = {0};
    if (st == SC_OK) {
        const int n = c[0].n_ctrl;
        st = sc_nurbs_surface_init(&r, s->degree_u, s->degree_v, dir ? s->n_u : n, dir ? n : s->n_v);
        if (st == SC_OK) {
            memcpy(r.knots_u, dir ? s->knots_u : c[0].knots,
                   sizeof(double) * (size_t)(r.n_u + r.degree_u + 1));
            memcpy(r.knots_v, dir ? c[0].knots : s->knots_v,
                   sizeof(double) * (size_t)(r.n_v + r.degree_v + 1));
            for (int j = 0; j < rows; ++j)
                for (int i = 0; i < n; ++i) {
                    const size_t k =
                        dir ? (size_t)i * (size_t)r.n_u + (size_t)j : (size_t)j * (size_t)r.n_u + (size_t)i;
                    memcpy(r.ctrl + 3 * k, c[j].ctrl + 3 * i, 3 * sizeof(double));
                    r.weights[k] = c[j].weights[i];
                }
        }
    }
    for (int j = 0; j < done && j < rows; ++j)
        sc_nurbs_curve_free(&c[j]);
    free(c);
    if (st == SC_OK) {
        sc_nurbs_surface_free(s);
        *s = r;
    }
    return st;
}

sc_status sc_nurbs_surface_restrict(sc_nurbs_surface *s, double u0, double u1, double v0, double v1)
{
    if (!s || s->dim != 3)
        return SC_ERR_INVALID;
    sc_status st = restrict_direction(s, 0, u0, u1);
    return st == SC_OK ? restrict_direction(s, 1, v0, v1) : st;
}
