/* sc_offset_surface_fit: the offset S + d N of a NURBS surface (IGES 140) as a tensor-product
 * B-spline over the base's domain. The fit is the separable least-squares solution on a
 * parameter grid (P&T §9.4.3's scheme with least squares in place of interpolation): every
 * row of samples is fitted in u with one factorisation, then every column of the row fits in
 * v. Where the result misses tol, knots are inserted in the direction that causes it: the
 * error of the u-only (row) fits and of the v-only (column) fits is measured per knot span, and
 * the full surface is checked on a denser grid at the end of each round. */
#include "model/fit.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/nurbs_deriv.h"
#include "model/fit_lsq.h"

#include <stdlib.h>
#include <string.h>

#define OFFSET_MIN_DEGREE 3
/* Fit samples per span (as in fit_curve.c) and check points per fit sample and direction. */
#define SAMPLES_PER_SPAN(q) ((q) + 2)
#define CHECK_PER_SAMPLE    4
#define MAX_CTRL_PER_DIR    512
/* Total control points: a check round then costs about 10^7 offset evaluations at most. */
#define MAX_CTRL_TOTAL 16384
#define MAX_ROUNDS     24
/* Rounds without a 10 % improvement after which the tolerance is taken as out of reach
 * (rounding level, or a crease the fit cannot follow). */
#define MAX_STALLED 2

/* Breakpoints of one direction: bp[0..n_spans], with the multiplicity of each inner one. */
typedef struct dir_knots {
    int q, n_spans;
    double *bp;
    int *mult;
} dir_knots;

static void dir_free(dir_knots *dk)
{
    free(dk->bp), free(dk->mult);
    memset(dk, 0, sizeof *dk);
}

static int dir_n_ctrl(const dir_knots *dk)
{
    int n = dk->q + 1;
    for (int s = 1; s < dk->n_spans; ++s)
        n += dk->mult[s];
    return n;
}

/* The base's distinct knots in its domain. A base knot of multiplicity m leaves the surface
 * C^(p-m) and its normal, hence the offset, C^(p-m-1); the fit gets the multiplicity that
 * allows exactly that (at least 1, so the base's breakpoints stay breakpoints). */
static sc_status dir_from_base(const double *k, int p, int n, int q, dir_knots *dk)
{
    memset(dk, 0, sizeof *dk);
    dk->q = q;
    dk->bp = sc_calloc((size_t)n + 2, sizeof(double));
    dk->mult = sc_calloc((size_t)n + 2, sizeof(int));
    if (!dk->bp || !dk->mult)
        return SC_ERR_NOMEM;
    double lo = k[p], hi = k[n];
    dk->bp[0] = lo;
    int ns = 0;
    for (int i = p + 1; i < n; ++i) {
        if (k[i] <= dk->bp[ns] || k[i] >= hi)
            continue;
        int m = 1;
        while (i + m < n && k[i + m] == k[i])
            ++m;
        int fm = q - (p - m - 1);
        dk->bp[++ns] = k[i], dk->mult[ns] = fm < 1 ? 1 : (fm > q ? q : fm);
    }
    dk->bp[++ns] = hi;
    dk->n_spans = ns;
    return SC_OK;
}

/* Clamped knot vector (n_ctrl + q + 1 values). */
static double *dir_knot_vector(const dir_knots *dk)
{
    int n = dir_n_ctrl(dk), k = 0;
    double *kv = sc_calloc((size_t)n + (size_t)dk->q + 1, sizeof(double));
    if (!kv)
        return NULL;
    for (int i = 0; i <= dk->q; ++i)
        kv[k++] = dk->bp[0];
    for (int s = 1; s < dk->n_spans; ++s)
        for (int m = 0; m < dk->mult[s]; ++m)
            kv[k++] = dk->bp[s];
    for (int i = 0; i <= dk->q; ++i)
        kv[k++] = dk->bp[dk->n_spans];
    return kv;
}

/* Fit parameters: both ends and SAMPLES_PER_SPAN midpoints per span. */
static double *dir_params(const dir_knots *dk, int *n_out)
{
    const int per = SAMPLES_PER_SPAN(dk->q);
    double *t = sc_calloc((size_t)dk->n_spans * (size_t)per + 2, sizeof(double));
    if (!t)
        return NULL;
    int k = 0;
    t[k++] = dk->bp[0];
    for (int s = 0; s < dk->n_spans; ++s)
        for (int j = 0; j < per; ++j)
            t[k++] = dk->bp[s] + (dk->bp[s + 1] - dk->bp[s]) * (j + 0.5) / per;
    t[k++] = dk->bp[dk->n_spans];
    *n_out = k;
    return t;
}

/* Check parameter j (0..n_check) of span s. */
static double dir_check_param(const dir_knots *dk, int s, int j, int n_check)
{
    return dk->bp[s] + (dk->bp[s + 1] - dk->bp[s]) * j / n_check;
}

/* Pieces a span with error e should be cut into to get below thresh, assuming the smooth-case
 * rate e ~ h^(q+1) (a kink converges slower and just takes more rounds); at least 2 (halving)
 * and at most MAX_PIECES, so one bad estimate cannot explode the knot count. */
#define MAX_PIECES 8
static int pieces(double e, double thresh, int q)
{
    double k = ceil(pow(e / thresh, 1.0 / (q + 1)));
    return !(k >= 2) ? 2 : (k > MAX_PIECES ? MAX_PIECES : (int)k);
}

/* Splits every span whose error exceeds thresh into equal pieces, within the control-point
 * limit. Returns the number of knots inserted. Predicting the pieces instead of halving saves
 * rounds, and each round costs a full evaluation of the offset on the grid. */
static int dir_refine(dir_knots *dk, const double *span_err, double thresh)
{
    int room = MAX_CTRL_PER_DIR - dir_n_ctrl(dk), n_new = 0;
    for (int s = 0; s < dk->n_spans; ++s)
        if (span_err[s] > thresh)
            n_new += pieces(span_err[s], thresh, dk->q) - 1;
    if (n_new == 0 || room <= 0)
        return 0;
    double *bp = sc_calloc((size_t)(dk->n_spans + n_new) + 1, sizeof(double));
    int *mult = sc_calloc((size_t)(dk->n_spans + n_new) + 1, sizeof(int));
    if (!bp || !mult) {
        free(bp), free(mult);
        return 0;
    }
    int k = 0, done = 0;
    for (int s = 0; s < dk->n_spans; ++s) {
        bp[k] = dk->bp[s], mult[k] = dk->mult[s], ++k;
        if (!(span_err[s] > thresh))
            continue;
        int np = pieces(span_err[s], thresh, dk->q);
        for (int j = 1; j < np && done < room; ++j, ++done)
            bp[k] = dk->bp[s] + (dk->bp[s + 1] - dk->bp[s]) * j / np, mult[k] = 1, ++k;
    }
    bp[k] = dk->bp[dk->n_spans];
    free(dk->bp), free(dk->mult);
    dk->bp = bp, dk->mult = mult, dk->n_spans = k;
    return done;
}

typedef struct offset_ctx {
    const sc_nurbs_surface *base;
    double d, lo[2], hi[2];
} offset_ctx;

/* S(u,v) + d N(u,v). Where dS/du x dS/dv vanishes (a pole, a collapsed edge) the normal is
 * taken at a point moved slightly towards the domain centre: it converges to the limit normal
 * as the shift shrinks, and 1e-7 of the domain keeps the angle error near 1e-7. Returns 0 when
 * no usable normal exists nearby. */
static int offset_point(const offset_ctx *oc, double u, double v, double out[3])
{
    double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3];
    sc_nurbs_surface_derivs(oc->base, u, v, 1, D);
    double P[3] = {D[0][0][0], D[0][0][1], D[0][0][2]};
    double h = 1e-7;
    for (int attempt = 0; attempt < 5; ++attempt, h *= 10) {
        const double *a = D[1][0], *b = D[0][1];
        double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double scale = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) + (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        if (len > 1e-14 * scale && isfinite(len)) {
            for (int k = 0; k < 3; ++k)
                out[k] = P[k] + oc->d * n[k] / len;
            return 1;
        }
        double mu = 0.5 * (oc->lo[0] + oc->hi[0]), mv = 0.5 * (oc->lo[1] + oc->hi[1]);
        double su = u + (u < mu ? 1 : -1) * h * (oc->hi[0] - oc->lo[0]);
        double sv = v + (v < mv ? 1 : -1) * h * (oc->hi[1] - oc->lo[1]);
        sc_nurbs_surface_derivs(oc->base, su, sv, 1, D);
    }
    return 0;
}

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* Everything one fitting round allocates. */
typedef struct round_buf {
    double *ku, *kv, *us, *vs, *Q, *R, *col_in, *col_out, *ones;
    sc_fit_lsq lu, lv;
} round_buf;

static void round_free(round_buf *rb)
{
    free(rb->ku), free(rb->kv), free(rb->us), free(rb->vs), free(rb->Q), free(rb->R);
    free(rb->col_in), free(rb->col_out), free(rb->ones);
    sc_fit_lsq_free(&rb->lu), sc_fit_lsq_free(&rb->lv);
}

/* Result of a round: per-span errors of the one-directional fits, and the full check. */
typedef struct round_err {
    double *u, *v; /* per span of du / dv */
    double max;
    int worst_su, worst_sv;
    int full; /* max is from the full check (else the largest one-directional error) */
} round_err;

/* Max deviation over span s of a fitted curve (one row or column) against the offset along it. */
static sc_status line_errors(const offset_ctx *oc, const dir_knots *dk, const sc_nurbs_curve *c, int along_u,
                             double fixed, double *span_err, sc_error *err)
{
    const int n_check = CHECK_PER_SAMPLE * SAMPLES_PER_SPAN(dk->q);
    for (int s = 0; s < dk->n_spans; ++s)
        for (int j = 0; j <= n_check; ++j) {
            double t = dir_check_param(dk, s, j, n_check), want[3], got[3];
            if (!offset_point(oc, along_u ? t : fixed, along_u ? fixed : t, want))
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                    "offset: no surface normal near (%g, %g)", along_u ? t : fixed,
                                    along_u ? fixed : t);
            sc_nurbs_curve_eval(c, t, got);
            span_err[s] = fmax(span_err[s], dist3(want, got));
        }
    return SC_OK;
}

static sc_status fit_round(const offset_ctx *oc, const dir_knots *du, const dir_knots *dv, double tol,
                           sc_nurbs_surface *fit, round_err *re, sc_error *err)
{
    round_buf rb = {0};
    const int qu = du->q, qv = dv->q, nu = dir_n_ctrl(du), nv = dir_n_ctrl(dv);
    int nus = 0, nvs = 0;
    sc_status st = SC_ERR_NOMEM;
    rb.ku = dir_knot_vector(du), rb.kv = dir_knot_vector(dv);
    rb.us = dir_params(du, &nus), rb.vs = dir_params(dv, &nvs);
    if (rb.us && rb.vs) {
        rb.Q = sc_calloc((size_t)nus * (size_t)nvs, 3 * sizeof(double));
        rb.R = sc_calloc((size_t)nvs * (size_t)nu, 3 * sizeof(double));
        rb.col_in = sc_calloc((size_t)nvs, 3 * sizeof(double));
        rb.col_out = sc_calloc((size_t)nv, 3 * sizeof(double));
        rb.ones = sc_calloc((size_t)(nu > nv ? nu : nv), sizeof(double));
    }
    if (!rb.ku || !rb.kv || !rb.us || !rb.vs || !rb.Q || !rb.R || !rb.col_in || !rb.col_out || !rb.ones ||
        sc_nurbs_surface_init(fit, qu, qv, nu, nv) != SC_OK) {
        round_free(&rb);
        return sc_error_set(err, st, NULL, 0, -1, "offset: out of memory for %d x %d control points", nu, nv);
    }
    for (int i = 0; i < (nu > nv ? nu : nv); ++i)
        rb.ones[i] = 1.0;
    st = SC_OK;
    for (int b = 0; b < nvs && st == SC_OK; ++b)
        for (int a = 0; a < nus && st == SC_OK; ++a)
            if (!offset_point(oc, rb.us[a], rb.vs[b], rb.Q + 3 * ((size_t)b * (size_t)nus + (size_t)a)))
                st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "offset: no surface normal near (%g, %g)",
                                  rb.us[a], rb.vs[b]);
    if (st == SC_OK)
        st = sc_fit_lsq_init(&rb.lu, qu, nu, rb.ku, nus, rb.us, err);
    if (st == SC_OK)
        st = sc_fit_lsq_init(&rb.lv, qv, nv, rb.kv, nvs, rb.vs, err);
    if (st != SC_OK) {
        round_free(&rb);
        sc_nurbs_surface_free(fit);
        return st;
    }
    memcpy(fit->knots_u, rb.ku, sizeof(double) * (size_t)(nu + qu + 1));
    memcpy(fit->knots_v, rb.kv, sizeof(double) * (size_t)(nv + qv + 1));
    /* Rows in u (one factorisation for all), then the columns of the row control points in v. */
    sc_nurbs_curve row = {.degree = qu, .n_ctrl = nu, .dim = 3, .knots = rb.ku, .weights = rb.ones};
    for (int b = 0; b < nvs && st == SC_OK; ++b) {
        row.ctrl = rb.R + 3 * (size_t)b * (size_t)nu;
        sc_fit_lsq_solve(&rb.lu, 3, rb.Q + 3 * (size_t)b * (size_t)nus, row.ctrl);
        st = line_errors(oc, du, &row, 1, rb.vs[b], re->u, err);
    }
    for (int i = 0; i < nu && st == SC_OK; ++i) {
        for (int b = 0; b < nvs; ++b)
            memcpy(rb.col_in + 3 * b, rb.R + 3 * ((size_t)b * (size_t)nu + (size_t)i), 3 * sizeof(double));
        sc_fit_lsq_solve(&rb.lv, 3, rb.col_in, rb.col_out);
        for (int j = 0; j < nv; ++j)
            memcpy(fit->ctrl + 3 * ((size_t)j * (size_t)nu + (size_t)i), rb.col_out + 3 * j,
                   3 * sizeof(double));
    }
    /* The v-only error: columns of samples fitted in v alone. */
    sc_nurbs_curve col = {
        .degree = qv, .n_ctrl = nv, .dim = 3, .knots = rb.kv, .weights = rb.ones, .ctrl = rb.col_out};
    for (int a = 0; a < nus && st == SC_OK; ++a) {
        for (int b = 0; b < nvs; ++b)
            memcpy(rb.col_in + 3 * b, rb.Q + 3 * ((size_t)b * (size_t)nus + (size_t)a), 3 * sizeof(double));
        sc_fit_lsq_solve(&rb.lv, 3, rb.col_in, rb.col_out);
        st = line_errors(oc, dv, &col, 0, rb.us[a], re->v, err);
    }
    /* The full check, CHECK_PER_SAMPLE times denser than the fit grid in each direction. It is
     * the expensive part, so it is skipped while a one-directional fit already misses tol / 2
     * (that direction is refined anyway); re->max is then that lower estimate (re->full = 0). */
    const int cu = CHECK_PER_SAMPLE * SAMPLES_PER_SPAN(qu), cv = CHECK_PER_SAMPLE * SAMPLES_PER_SPAN(qv);
    re->max = 0, re->worst_su = re->worst_sv = 0, re->full = 1;
    for (int k = 0; k < du->n_spans; ++k)
        re->max = fmax(re->max, re->u[k]);
    for (int k = 0; k < dv->n_spans; ++k)
        re->max = fmax(re->max, re->v[k]);
    if (re->max > 0.5 * tol) {
        re->full = 0;
        round_free(&rb);
        return st;
    }
    re->max = 0;
    for (int sv = 0; sv < dv->n_spans && st == SC_OK; ++sv)
        for (int su = 0; su < du->n_spans && st == SC_OK; ++su)
            for (int j = 0; j <= cv && st == SC_OK; ++j)
                for (int i = 0; i <= cu; ++i) {
                    double u = dir_check_param(du, su, i, cu), v = dir_check_param(dv, sv, j, cv), want[3],
                           got[3];
                    if (!offset_point(oc, u, v, want)) {
                        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                          "offset: no surface normal near (%g, %g)", u, v);
                        break;
                    }
                    sc_nurbs_surface_eval(fit, u, v, got);
                    double e = dist3(want, got);
                    if (e > re->max)
                        re->max = e, re->worst_su = su, re->worst_sv = sv;
                }
    round_free(&rb);
    if (st != SC_OK)
        sc_nurbs_surface_free(fit);
    return st;
}

sc_status sc_offset_surface_fit(const sc_nurbs_surface *base, double d, double tol, sc_nurbs_surface *out,
                                double *max_err, sc_error *err)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (max_err)
        *max_err = INFINITY;
    if (!base || !out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "offset: missing surface or output");
    if (!isfinite(d))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "offset: distance %g is not finite", d);
    if (!(tol > 0) || !isfinite(tol))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "offset: tolerance %g must be positive", tol);
    sc_status st = sc_nurbs_surface_validate(base, err);
    if (st != SC_OK) {
        sc_error_prefix(err, "offset: ");
        return st;
    }
    offset_ctx oc = {.base = base, .d = d};
    sc_nurbs_surface_domain(base, &oc.lo[0], &oc.hi[0], &oc.lo[1], &oc.hi[1]);
    int qu = base->degree_u > OFFSET_MIN_DEGREE ? base->degree_u : OFFSET_MIN_DEGREE;
    int qv = base->degree_v > OFFSET_MIN_DEGREE ? base->degree_v : OFFSET_MIN_DEGREE;
    dir_knots du, dv;
    st = dir_from_base(base->knots_u, base->degree_u, base->n_u, qu, &du);
    if (st == SC_OK)
        st = dir_from_base(base->knots_v, base->degree_v, base->n_v, qv, &dv);
    else
        memset(&dv, 0, sizeof dv);
    if (st != SC_OK) {
        dir_free(&du), dir_free(&dv);
        return sc_error_set(err, st, NULL, 0, -1, "offset: out of memory");
    }
    double dev = INFINITY, best = INFINITY;
    int stalled = 0;
    for (int round = 0; round < MAX_ROUNDS; ++round) {
        round_err re = {.u = sc_calloc((size_t)du.n_spans, sizeof(double)),
                        .v = sc_calloc((size_t)dv.n_spans, sizeof(double))};
        if (!re.u || !re.v) {
            free(re.u), free(re.v);
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "offset: out of memory");
            break;
        }
        st = fit_round(&oc, &du, &dv, tol, out, &re, err);
        if (st == SC_OK)
            dev = re.max;
        int done = st == SC_OK && re.full && dev <= tol, split = 0;
        if (st == SC_OK && !done) {
            /* The tensor-product error is about the sum of the two one-directional ones. */
            split = dir_refine(&du, re.u, 0.5 * tol) + dir_refine(&dv, re.v, 0.5 * tol);
            if (split == 0 && re.full) {
                /* Both directions look fine alone, the mix is not: refine the worst cell. */
                memset(re.u, 0, sizeof(double) * (size_t)du.n_spans);
                memset(re.v, 0, sizeof(double) * (size_t)dv.n_spans);
                re.u[re.worst_su] = re.v[re.worst_sv] = INFINITY;
                split = dir_refine(&du, re.u, tol) + dir_refine(&dv, re.v, tol);
            }
        }
        free(re.u), free(re.v);
        if (st != SC_OK || done)
            break;
        sc_nurbs_surface_free(out);
        stalled = dev < 0.9 * best ? 0 : stalled + 1;
        best = fmin(best, dev);
        if (split == 0 || round == MAX_ROUNDS - 1 || stalled >= MAX_STALLED ||
            (long)dir_n_ctrl(&du) * dir_n_ctrl(&dv) > MAX_CTRL_TOTAL) {
            st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                              "offset: deviation %.3g > tolerance %.3g with %d x %d control points", dev, tol,
                              dir_n_ctrl(&du), dir_n_ctrl(&dv));
            break;
        }
    }
    dir_free(&du), dir_free(&dv);
    if (max_err)
        *max_err = dev;
    return st;
}
