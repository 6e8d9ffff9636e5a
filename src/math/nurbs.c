#include "math/nurbs.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void fill_ones(double *w, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        w[i] = 1.0;
}

sc_status sc_nurbs_curve_init(sc_nurbs_curve *c, int degree, int n_ctrl, int dim)
{
    memset(c, 0, sizeof *c);
    if (degree < 1 || degree > SC_MAX_DEGREE || n_ctrl <= degree || dim < 1 || dim > SC_MAX_DIM)
        return SC_ERR_INVALID;
    c->degree = degree, c->n_ctrl = n_ctrl, c->dim = dim;
    c->knots = sc_calloc((size_t)n_ctrl + (size_t)degree + 1, sizeof(double));
    c->ctrl = sc_calloc((size_t)n_ctrl * (size_t)dim, sizeof(double));
    c->weights = sc_calloc((size_t)n_ctrl, sizeof(double));
    if (!c->knots || !c->ctrl || !c->weights) {
        sc_nurbs_curve_free(c);
        return SC_ERR_NOMEM;
    }
    fill_ones(c->weights, (size_t)n_ctrl);
    return SC_OK;
}

sc_status sc_nurbs_surface_init(sc_nurbs_surface *s, int degree_u, int degree_v, int n_u, int n_v)
{
    memset(s, 0, sizeof *s);
    if (degree_u < 1 || degree_v < 1 || degree_u > SC_MAX_DEGREE || degree_v > SC_MAX_DEGREE ||
        n_u <= degree_u || n_v <= degree_v)
        return SC_ERR_INVALID;
    size_t n = (size_t)n_u * (size_t)n_v;
    s->degree_u = degree_u, s->degree_v = degree_v, s->n_u = n_u, s->n_v = n_v, s->dim = 3;
    s->knots_u = sc_calloc((size_t)n_u + (size_t)degree_u + 1, sizeof(double));
    s->knots_v = sc_calloc((size_t)n_v + (size_t)degree_v + 1, sizeof(double));
    s->ctrl = sc_calloc(n, 3 * sizeof(double));
    s->weights = sc_calloc(n, sizeof(double));
    if (!s->knots_u || !s->knots_v || !s->ctrl || !s->weights) {
        sc_nurbs_surface_free(s);
        return SC_ERR_NOMEM;
    }
    fill_ones(s->weights, n);
    return SC_OK;
}

sc_status sc_nurbs_volume_init(sc_nurbs_volume *v, const int degree[3], const int n[3], int dim)
{
    memset(v, 0, sizeof *v);
    if (dim < 1 || dim > SC_MAX_DIM)
        return SC_ERR_INVALID;
    size_t total = 1;
    for (int d = 0; d < 3; ++d) {
        if (degree[d] < 1 || degree[d] > SC_MAX_DEGREE || n[d] <= degree[d])
            return SC_ERR_INVALID;
        v->degree[d] = degree[d], v->n[d] = n[d];
        total *= (size_t)n[d];
    }
    v->dim = dim;
    for (int d = 0; d < 3; ++d)
        v->knots[d] = sc_calloc((size_t)n[d] + (size_t)degree[d] + 1, sizeof(double));
    v->ctrl = sc_calloc(total, (size_t)dim * sizeof(double));
    v->weights = sc_calloc(total, sizeof(double));
    if (!v->knots[0] || !v->knots[1] || !v->knots[2] || !v->ctrl || !v->weights) {
        sc_nurbs_volume_free(v);
        return SC_ERR_NOMEM;
    }
    fill_ones(v->weights, total);
    return SC_OK;
}

sc_status sc_nurbs_line(const double *a, const double *b, int dim, sc_nurbs_curve *out)
{
    sc_status st = sc_nurbs_curve_init(out, 1, 2, dim);
    if (st != SC_OK)
        return st;
    memcpy(out->ctrl, a, sizeof(double) * (size_t)dim);
    memcpy(out->ctrl + dim, b, sizeof(double) * (size_t)dim);
    out->knots[0] = out->knots[1] = 0, out->knots[2] = out->knots[3] = 1;
    return SC_OK;
}

sc_status sc_nurbs_curve_copy(sc_nurbs_curve *dst, const sc_nurbs_curve *src)
{
    sc_status st = sc_nurbs_curve_init(dst, src->degree, src->n_ctrl, src->dim);
    if (st != SC_OK)
        return st;
    memcpy(dst->knots, src->knots, sizeof(double) * (size_t)(src->n_ctrl + src->degree + 1));
    memcpy(dst->ctrl, src->ctrl, sizeof(double) * (size_t)src->n_ctrl * (size_t)src->dim);
    memcpy(dst->weights, src->weights, sizeof(double) * (size_t)src->n_ctrl);
    return SC_OK;
}

sc_status sc_nurbs_surface_copy(sc_nurbs_surface *dst, const sc_nurbs_surface *src)
{
    sc_status st = sc_nurbs_surface_init(dst, src->degree_u, src->degree_v, src->n_u, src->n_v);
    if (st != SC_OK)
        return st;
    size_t n = (size_t)src->n_u * (size_t)src->n_v;
    memcpy(dst->knots_u, src->knots_u, sizeof(double) * (size_t)(src->n_u + src->degree_u + 1));
    memcpy(dst->knots_v, src->knots_v, sizeof(double) * (size_t)(src->n_v + src->degree_v + 1));
    memcpy(dst->ctrl, src->ctrl, sizeof(double) * n * 3);
    memcpy(dst->weights, src->weights, sizeof(double) * n);
    return SC_OK;
}

void sc_nurbs_curve_free(sc_nurbs_curve *c)
{
    if (!c)
        return;
    free(c->knots), free(c->ctrl), free(c->weights);
    memset(c, 0, sizeof *c);
}

void sc_nurbs_surface_free(sc_nurbs_surface *s)
{
    if (!s)
        return;
    free(s->knots_u), free(s->knots_v), free(s->ctrl), free(s->weights);
    memset(s, 0, sizeof *s);
}

void sc_nurbs_volume_free(sc_nurbs_volume *v)
{
    if (!v)
        return;
    for (int d = 0; d < 3; ++d)
        free(v->knots[d]);
    free(v->ctrl), free(v->weights);
    memset(v, 0, sizeof *v);
}

/* Shared check of one knot vector; `what` names it in the message. */
static sc_status check_knots(const double *k, int degree, int n_ctrl, const char *what, sc_error *err)
{
    int m = n_ctrl + degree + 1;
    for (int i = 0; i < m; ++i) {
        if (!(fabs(k[i]) <= SC_COORD_MAX))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "%s knot %d is %g (not finite or beyond %g)", what, i, k[i], SC_COORD_MAX);
        if (i > 0 && k[i] < k[i - 1])
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "%s knots decrease at index %d (%g < %g)",
                                what, i, k[i], k[i - 1]);
    }
    if (!(k[n_ctrl] > k[degree]))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "%s knot vector has an empty domain", what);
    for (int i = 0; i + degree + 1 < m; ++i)
        if (k[i + degree + 1] == k[i] && i > 0 && i + degree + 1 < m - 1)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "%s knot %g has multiplicity above degree+1", what, k[i]);
    return SC_OK;
}

static sc_status check_points(const double *ctrl, const double *w, size_t n, int dim, sc_error *err)
{
    for (size_t i = 0; i < n; ++i) {
        if (!(w[i] >= 1 / SC_WEIGHT_MAX && w[i] <= SC_WEIGHT_MAX))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "weight %zu is %g (must be in [%g, %g])", i,
                                w[i], 1 / SC_WEIGHT_MAX, SC_WEIGHT_MAX);
        for (int d = 0; d < dim; ++d) {
            double x = ctrl[i * (size_t)dim + (size_t)d];
            if (!(fabs(x) <= SC_COORD_MAX))
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                    "control point %zu coordinate %d is %g (not finite or beyond %g)", i, d,
                                    x, SC_COORD_MAX);
        }
    }
    return SC_OK;
}

sc_status sc_nurbs_check_shape(int degree, long long n_ctrl, long long n_knots, const char *what,
                               sc_error *err)
{
    if (degree < 1 || degree > SC_MAX_DEGREE)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "%s degree %d is outside the supported range 1..%d", what, degree, SC_MAX_DEGREE);
    if (n_ctrl <= degree)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "%s has %lld control points, degree %d needs at least %d", what, n_ctrl, degree,
                            degree + 1);
    if (n_knots >= 0 && n_knots != n_ctrl + degree + 1)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "%s has %lld knots, degree %d with %lld control points needs %lld", what, n_knots,
                            degree, n_ctrl, n_ctrl + degree + 1);
    return SC_OK;
}

sc_status sc_nurbs_curve_validate(const sc_nurbs_curve *c, sc_error *err)
{
    sc_status st = check_knots(c->knots, c->degree, c->n_ctrl, "curve", err);
    return st != SC_OK ? st : check_points(c->ctrl, c->weights, (size_t)c->n_ctrl, c->dim, err);
}

sc_status sc_nurbs_surface_validate(const sc_nurbs_surface *s, sc_error *err)
{
    sc_status st = check_knots(s->knots_u, s->degree_u, s->n_u, "surface u", err);
    if (st == SC_OK)
        st = check_knots(s->knots_v, s->degree_v, s->n_v, "surface v", err);
    return st != SC_OK ? st : check_points(s->ctrl, s->weights, (size_t)s->n_u * (size_t)s->n_v, 3, err);
}

sc_status sc_nurbs_volume_validate(const sc_nurbs_volume *v, sc_error *err)
{
    static const char *names[3] = {"volume u", "volume v", "volume w"};
    for (int d = 0; d < 3; ++d) {
        sc_status st = check_knots(v->knots[d], v->degree[d], v->n[d], names[d], err);
        if (st != SC_OK)
            return st;
    }
    return check_points(v->ctrl, v->weights, (size_t)v->n[0] * (size_t)v->n[1] * (size_t)v->n[2], v->dim,
                        err);
}

int sc_nurbs_find_span(int degree, int n_ctrl, const double *knots, double t)
{
    if (t >= knots[n_ctrl]) {
        /* Last non-empty span, so that the domain end evaluates (eq. 2.6 closes the last span). */
        int i = n_ctrl - 1;
        while (i > degree && knots[i] >= knots[n_ctrl])
            --i;
        return i;
    }
    if (t <= knots[degree]) {
        int i = degree;
        while (i < n_ctrl - 1 && knots[i + 1] <= knots[degree])
            ++i;
        return i;
    }
    int lo = degree, hi = n_ctrl;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (t < knots[mid])
            hi = mid;
        else
            lo = mid;
    }
    return lo;
}

void sc_nurbs_basis(int span, double t, int degree, const double *knots, double *out)
{
    double left[SC_MAX_DEGREE + 1], right[SC_MAX_DEGREE + 1];
    out[0] = 1.0;
    for (int j = 1; j <= degree; ++j) {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            double denom = right[r + 1] + left[j - r];
            double tmp = denom != 0.0 ? out[r] / denom : 0.0;
            out[r] = saved + right[r + 1] * tmp;
            saved = left[j - r] * tmp;
        }
        out[j] = saved;
    }
}

static double clampd(double t, double a, double b)
{
    return t < a ? a : (t > b ? b : t);
}

void sc_nurbs_curve_reverse(sc_nurbs_curve *c)
{
    int n = c->n_ctrl, d = c->dim, m = c->n_ctrl + c->degree + 1;
    for (int i = 0; i < n / 2; ++i) {
        int j = n - 1 - i;
        double w = c->weights[i];
        c->weights[i] = c->weights[j], c->weights[j] = w;
        for (int k = 0; k < d; ++k) {
            double t = c->ctrl[i * d + k];
            c->ctrl[i * d + k] = c->ctrl[j * d + k], c->ctrl[j * d + k] = t;
        }
    }
    /* t -> a + b - t keeps the domain [a, b] and reverses the knot sequence. */
    double a = c->knots[c->degree], b = c->knots[c->n_ctrl];
    for (int i = 0; i < m / 2; ++i) {
        double t = c->knots[i];
        c->knots[i] = a + b - c->knots[m - 1 - i], c->knots[m - 1 - i] = a + b - t;
    }
    if (m % 2)
        c->knots[m / 2] = a + b - c->knots[m / 2];
}

void sc_nurbs_curve_domain(const sc_nurbs_curve *c, double *t0, double *t1)
{
    *t0 = c->knots[c->degree];
    *t1 = c->knots[c->n_ctrl];
}

void sc_nurbs_curve_eval(const sc_nurbs_curve *c, double t, double *out)
{
    double b[SC_MAX_DEGREE + 1], acc[SC_MAX_DIM + 1] = {0};
    t = clampd(t, c->knots[c->degree], c->knots[c->n_ctrl]);
    int span = sc_nurbs_find_span(c->degree, c->n_ctrl, c->knots, t);
    sc_nurbs_basis(span, t, c->degree, c->knots, b);
    for (int i = 0; i <= c->degree; ++i) {
        int k = span - c->degree + i;
        double w = b[i] * c->weights[k];
        for (int d = 0; d < c->dim; ++d)
            acc[d] += w * c->ctrl[(size_t)k * (size_t)c->dim + (size_t)d];
        acc[c->dim] += w;
    }
    for (int d = 0; d < c->dim; ++d)
        out[d] = acc[d] / acc[c->dim];
}

void sc_nurbs_surface_domain(const sc_nurbs_surface *s, double *u0, double *u1, double *v0, double *v1)
{
    *u0 = s->knots_u[s->degree_u], *u1 = s->knots_u[s->n_u];
    *v0 = s->knots_v[s->degree_v], *v1 = s->knots_v[s->n_v];
}

void sc_nurbs_surface_eval(const sc_nurbs_surface *s, double u, double v, double *out)
{
    double bu[SC_MAX_DEGREE + 1], bv[SC_MAX_DEGREE + 1], acc[4] = {0};
    u = clampd(u, s->knots_u[s->degree_u], s->knots_u[s->n_u]);
    v = clampd(v, s->knots_v[s->degree_v], s->knots_v[s->n_v]);
    int su = sc_nurbs_find_span(s->degree_u, s->n_u, s->knots_u, u);
    int sv = sc_nurbs_find_span(s->degree_v, s->n_v, s->knots_v, v);
    sc_nurbs_basis(su, u, s->degree_u, s->knots_u, bu);
    sc_nurbs_basis(sv, v, s->degree_v, s->knots_v, bv);
    for (int j = 0; j <= s->degree_v; ++j)
        for (int i = 0; i <= s->degree_u; ++i) {
            size_t k = (size_t)(sv - s->degree_v + j) * (size_t)s->n_u + (size_t)(su - s->degree_u + i);
            double w = bu[i] * bv[j] * s->weights[k];
            acc[0] += w * s->ctrl[3 * k], acc[1] += w * s->ctrl[3 * k + 1], acc[2] += w * s->ctrl[3 * k + 2];
            acc[3] += w;
        }
    for (int d = 0; d < 3; ++d)
        out[d] = acc[d] / acc[3];
}

void sc_nurbs_volume_eval(const sc_nurbs_volume *vol, const double uvw[3], double *out)
{
    double b[3][SC_MAX_DEGREE + 1], acc[SC_MAX_DIM + 1] = {0};
    int span[3];
    for (int d = 0; d < 3; ++d) {
        double t = clampd(uvw[d], vol->knots[d][vol->degree[d]], vol->knots[d][vol->n[d]]);
        span[d] = sc_nurbs_find_span(vol->degree[d], vol->n[d], vol->knots[d], t);
        sc_nurbs_basis(span[d], t, vol->degree[d], vol->knots[d], b[d]);
    }
    for (int k = 0; k <= vol->degree[2]; ++k)
        for (int j = 0; j <= vol->degree[1]; ++j)
            for (int i = 0; i <= vol->degree[0]; ++i) {
                size_t idx = ((size_t)(span[2] - vol->degree[2] + k) * (size_t)vol->n[1] +
                              (size_t)(span[1] - vol->degree[1] + j)) *
                                 (size_t)vol->n[0] +
                             (size_t)(span[0] - vol->degree[0] + i);
                double w = b[0][i] * b[1][j] * b[2][k] * vol->weights[idx];
                for (int d = 0; d < vol->dim; ++d)
                    acc[d] += w * vol->ctrl[idx * (size_t)vol->dim + (size_t)d];
                acc[vol->dim] += w;
            }
    for (int d = 0; d < vol->dim; ++d)
        out[d] = acc[d] / acc[vol->dim];
}
