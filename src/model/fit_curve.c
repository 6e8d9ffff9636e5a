/* sc_fit_curve: least-squares B-spline approximation of a function with adaptive knot insertion
 * (P&T §9.4.1 for the fit; the refinement loop is the usual "split the spans that miss the
 * tolerance" strategy of P&T §9.5). */
#include "model/fit.h"

#include "core/alloc.h"
#include "core/error.h"
#include "model/fit_lsq.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Fit samples per knot span. More than degree + 1 keeps the system well determined
 * (Schoenberg–Whitney holds span by span); the error check uses SC_FIT_CHECK_FACTOR times as
 * many points per span. */
#define FIT_SAMPLES_PER_SPAN(degree) ((degree) + 2)
#define SC_FIT_CHECK_FACTOR          10
/* Spans the first fit starts with (before refinement) when max_ctrl allows. */
#define INITIAL_SPANS 4
/* Points of the chord-length pre-sampling that places the initial knots. */
#define CHORD_SAMPLES 64

typedef struct fit_target {
    sc_curve_fn f;
    sc_fit_metric metric; /* NULL: Euclidean distance in dim dimensions */
    void *ctx;
    int dim;
} fit_target;

static sc_status eval_target(const fit_target *tg, double t, double *out, sc_error *err)
{
    tg->f(tg->ctx, t, out);
    for (int d = 0; d < tg->dim; ++d)
        if (!isfinite(out[d]))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "fit: function value %d is not finite at t=%.17g", d, t);
    return SC_OK;
}

static double dist_n(const double *a, const double *b, int dim)
{
    double s = 0;
    for (int d = 0; d < dim; ++d)
        s += (a[d] - b[d]) * (a[d] - b[d]);
    return sqrt(s);
}

/* Initial breakpoints: the average of equal chord-length and equal parameter spacing. Chord
 * length concentrates knots where the curve moves fast; the parameter part keeps every span
 * non-empty where the function is (nearly) constant. */
static sc_status initial_breaks(const fit_target *tg, double t0, double t1, int n_spans, double *bp,
                                sc_error *err)
{
    double len[CHORD_SAMPLES + 1], prev[SC_MAX_DIM] = {0}, cur[SC_MAX_DIM] = {0};
    sc_status st = eval_target(tg, t0, prev, err);
    len[0] = 0;
    for (int k = 1; k <= CHORD_SAMPLES && st == SC_OK; ++k) {
        st = eval_target(tg, t0 + (t1 - t0) * k / CHORD_SAMPLES, cur, err);
        len[k] = len[k - 1] + dist_n(prev, cur, tg->dim);
        memcpy(prev, cur, sizeof cur);
    }
    if (st != SC_OK)
        return st;
    bp[0] = t0, bp[n_spans] = t1;
    for (int s = 1; s < n_spans; ++s) {
        double frac = (double)s / n_spans, chord = frac;
        if (len[CHORD_SAMPLES] > 0) {
            double target = frac * len[CHORD_SAMPLES];
            int k = 1;
            while (k < CHORD_SAMPLES && len[k] < target)
                ++k;
            double seg = len[k] - len[k - 1];
            double local = seg > 0 ? (target - len[k - 1]) / seg : 0;
            chord = (k - 1 + local) / CHORD_SAMPLES;
        }
        bp[s] = t0 + (t1 - t0) * 0.5 * (frac + chord);
    }
    return SC_OK;
}

/* Breakpoints bp[0..n_spans] and the multiplicity of each inner one (mult[0], mult[n_spans]
 * unused). */
typedef struct breaks {
    int n_spans;
    double *bp;
    int *mult;
} breaks;

static int breaks_n_ctrl(const breaks *b, int degree)
{
    int n = degree + 1;
    for (int s = 1; s < b->n_spans; ++s)
        n += b->mult[s];
    return n;
}

static sc_status breaks_alloc(breaks *b, int n_spans)
{
    b->n_spans = n_spans;
    b->bp = sc_calloc((size_t)n_spans + 1, sizeof(double));
    b->mult = sc_calloc((size_t)n_spans + 1, sizeof(int));
    return b->bp && b->mult ? SC_OK : SC_ERR_NOMEM;
}

static void breaks_free(breaks *b)
{
    free(b->bp), free(b->mult);
    memset(b, 0, sizeof *b);
}

/* Clamped knot vector. */
static void make_knots(const breaks *b, int degree, double *knots)
{
    int k = 0;
    for (int i = 0; i <= degree; ++i)
        knots[k++] = b->bp[0];
    for (int s = 1; s < b->n_spans; ++s)
        for (int m = 0; m < b->mult[s]; ++m)
            knots[k++] = b->bp[s];
    for (int i = 0; i <= degree; ++i)
        knots[k++] = b->bp[b->n_spans];
}

/* Fit parameters: both ends, then FIT_SAMPLES_PER_SPAN midpoints of equal sub-intervals of
 * every span. */
static int fit_params(const breaks *b, int degree, double *t)
{
    const int per = FIT_SAMPLES_PER_SPAN(degree);
    int k = 0;
    t[k++] = b->bp[0];
    for (int s = 0; s < b->n_spans; ++s)
        for (int j = 0; j < per; ++j)
            t[k++] = b->bp[s] + (b->bp[s + 1] - b->bp[s]) * (j + 0.5) / per;
    t[k++] = b->bp[b->n_spans];
    return k;
}

typedef struct span_err {
    double err;
    int span;
} span_err;

static int by_err_desc(const void *a, const void *b)
{
    const span_err *x = a, *y = b;
    if (x->err != y->err)
        return x->err < y->err ? 1 : -1;
    return x->span - y->span; /* ties in span order: deterministic */
}

/* Buffers of one fit, sized per fit. */
typedef struct fit_work {
    double *knots, *t, *vals, *ctrl, *weights;
    span_err *serr;
} fit_work;

static void work_free(fit_work *w)
{
    free(w->knots), free(w->t), free(w->vals), free(w->ctrl), free(w->weights), free(w->serr);
    memset(w, 0, sizeof *w);
}

static sc_status work_alloc(fit_work *w, const breaks *b, int degree, int dim, sc_error *err)
{
    work_free(w);
    size_t n_ctrl = (size_t)breaks_n_ctrl(b, degree);
    size_t ns = (size_t)b->n_spans * FIT_SAMPLES_PER_SPAN(degree) + 2;
    w->knots = sc_calloc(n_ctrl + (size_t)degree + 1, sizeof(double));
    w->t = sc_calloc(ns, sizeof(double));
    w->vals = sc_calloc(ns * (size_t)dim, sizeof(double));
    w->ctrl = sc_calloc(n_ctrl * (size_t)dim, sizeof(double));
    w->weights = sc_calloc(n_ctrl, sizeof(double));
    w->serr = sc_calloc((size_t)b->n_spans, sizeof(span_err));
    if (!w->knots || !w->t || !w->vals || !w->ctrl || !w->weights || !w->serr)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "fit: out of memory for %d spans", b->n_spans);
    for (size_t i = 0; i < n_ctrl; ++i)
        w->weights[i] = 1.0;
    return SC_OK;
}

/* One least-squares fit for the current breakpoints, then the maximal deviation of every span
 * on the dense check sampling. */
static sc_status fit_once(const fit_target *tg, int degree, const breaks *b, fit_work *w, double *max_dev,
                          sc_error *err)
{
    const int dim = tg->dim, n_ctrl = breaks_n_ctrl(b, degree);
    make_knots(b, degree, w->knots);
    int ns = fit_params(b, degree, w->t);
    sc_status st = SC_OK;
    for (int k = 0; k < ns && st == SC_OK; ++k)
        st = eval_target(tg, w->t[k], w->vals + (size_t)k * (size_t)dim, err);
    if (st != SC_OK)
        return st;
    sc_fit_lsq ls;
    st = sc_fit_lsq_init(&ls, degree, n_ctrl, w->knots, ns, w->t, err);
    if (st != SC_OK)
        return st;
    sc_fit_lsq_solve(&ls, dim, w->vals, w->ctrl);
    sc_fit_lsq_free(&ls);
    sc_nurbs_curve c = {.degree = degree,
                        .n_ctrl = n_ctrl,
                        .dim = dim,
                        .knots = w->knots,
                        .ctrl = w->ctrl,
                        .weights = w->weights};
    const int n_check = SC_FIT_CHECK_FACTOR * FIT_SAMPLES_PER_SPAN(degree);
    *max_dev = 0;
    for (int s = 0; s < b->n_spans; ++s) {
        double e = 0;
        for (int j = 0; j <= n_check; ++j) {
            double t = b->bp[s] + (b->bp[s + 1] - b->bp[s]) * j / n_check;
            double want[SC_MAX_DIM], got[SC_MAX_DIM];
            st = eval_target(tg, t, want, err);
            if (st != SC_OK)
                return st;
            sc_nurbs_curve_eval(&c, t, got);
            e = fmax(e, tg->metric ? tg->metric(tg->ctx, t, want, got) : dist_n(want, got, dim));
        }
        w->serr[s] = (span_err){e, s};
        *max_dev = fmax(*max_dev, e);
    }
    return SC_OK;
}

/* Splits (at the midpoint, a simple knot) the spans that miss tol, worst first, as far as the
 * control-point budget allows, into nb. Returns the number of spans split. Spans narrower than
 * min_width are not split: the function is then not approximable at this tolerance (a jump),
 * and splitting forever would not help. */
static int refine(fit_work *w, const breaks *b, int budget, double tol, double min_width, breaks *nb)
{
    qsort(w->serr, (size_t)b->n_spans, sizeof *w->serr, by_err_desc);
    int n_split = 0;
    for (int k = 0; k < b->n_spans && n_split < budget && w->serr[k].err > tol; ++k) {
        int s = w->serr[k].span;
        if (b->bp[s + 1] - b->bp[s] > min_width)
            w->serr[n_split++].span = s;
    }
    if (n_split == 0 || breaks_alloc(nb, b->n_spans + n_split) != SC_OK)
        return 0;
    /* The chosen spans are serr[0..n_split-1].span; put them in increasing order. */
    for (int k = 0; k < n_split; ++k)
        w->serr[k].err = -(double)w->serr[k].span;
    qsort(w->serr, (size_t)n_split, sizeof *w->serr, by_err_desc);
    int out = 0, next = 0;
    for (int s = 0; s < b->n_spans; ++s) {
        nb->bp[out] = b->bp[s], nb->mult[out] = b->mult[s], ++out;
        if (next < n_split && w->serr[next].span == s) {
            nb->bp[out] = 0.5 * (b->bp[s] + b->bp[s + 1]), nb->mult[out] = 1, ++out;
            ++next;
        }
    }
    nb->bp[out] = b->bp[b->n_spans];
    return n_split;
}

static sc_status check_args(sc_curve_fn f, int dim, double t0, double t1, int degree, double tol,
                            int max_ctrl, sc_nurbs_curve *out, double *max_err, sc_error *err)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (max_err)
        *max_err = INFINITY;
    if (!f || !out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fit: no function or no output");
    if (dim < 1 || dim > SC_MAX_DIM || degree < 1 || degree > SC_MAX_DEGREE)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fit: dim %d / degree %d out of range", dim,
                            degree);
    if (!isfinite(t0) || !isfinite(t1) || !(t1 > t0))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fit: bad interval [%g, %g]", t0, t1);
    if (!(tol > 0) || !isfinite(tol))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fit: tolerance %g must be positive", tol);
    if (max_ctrl < degree + 1)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fit: max_ctrl %d below degree + 1 = %d",
                            max_ctrl, degree + 1);
    return SC_OK;
}

/* Refinement rounds over which the convergence rate is measured. The rate is trusted only once
 * the fit uses an eighth of its span budget: coarser fits may not resolve the function's turns
 * yet (40 periods of sin on 64 spans: the error stays at the amplitude; a curve near a pole: it
 * halves while every span splits), so their error need not fall at its final rate. */
#define RATE_ROUNDS 3

/* Whether the refinement, at the rate it made over the last RATE_ROUNDS rounds, would run out of
 * its span budget before bringing dev under tol. The error is extrapolated geometrically, the span
 * count linearly (the lenient choice: a smooth function's error falls by about 2^(degree+1) per
 * halving of its spans, a kink's by about 2 while only the spans around it split). A sampled
 * function that jumps between branches (a fuzzed curve off its surface) does not converge at
 * all; without this test every such fit ran to its control-point limit: 28 rounds and 57 000
 * samples, each a surface inversion, for nothing. */
static int converging_too_slowly(const double *dev_hist, const int *spans_hist, int rounds, double tol,
                                 int max_spans)
{
    if (rounds < RATE_ROUNDS)
        return 0;
    const double dev = dev_hist[rounds % (RATE_ROUNDS + 1)],
                 dev0 = dev_hist[(rounds - RATE_ROUNDS) % (RATE_ROUNDS + 1)];
    const int spans = spans_hist[rounds % (RATE_ROUNDS + 1)],
              spans0 = spans_hist[(rounds - RATE_ROUNDS) % (RATE_ROUNDS + 1)];
    if (spans < max_spans / 8 || !(dev > tol))
        return 0;
    const double rate = pow(dev0 / dev, 1.0 / RATE_ROUNDS);
    if (!(rate > 1.01))
        return 1; /* NaN included: not converging */
    const double rounds_left = log(dev / tol) / log(rate);
    return spans + rounds_left * (spans - spans0) / RATE_ROUNDS > max_spans;
}

/* The refinement loop from the initial breakpoints b (consumed). */
static sc_status fit_refine(const fit_target *tg, int degree, double tol, int max_ctrl, breaks *b,
                            sc_nurbs_curve *out, double *max_err, sc_error *err)
{
    /* Relative to the interval, below which splitting no longer changes anything in double. */
    const double min_width = 1e-12 * (b->bp[b->n_spans] - b->bp[0]);
    fit_work w = {0};
    double dev = INFINITY, dev_hist[RATE_ROUNDS + 1];
    int spans_hist[RATE_ROUNDS + 1];
    sc_status st = SC_OK;
    for (int round = 0;; ++round) {
        st = work_alloc(&w, b, degree, tg->dim, err);
        if (st == SC_OK)
            st = fit_once(tg, degree, b, &w, &dev, err);
        if (st != SC_OK || dev <= tol)
            break;
        dev_hist[round % (RATE_ROUNDS + 1)] = dev, spans_hist[round % (RATE_ROUNDS + 1)] = b->n_spans;
        int n_ctrl = breaks_n_ctrl(b, degree);
        if (converging_too_slowly(dev_hist, spans_hist, round, tol, max_ctrl - degree)) {
            st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                              "fit: deviation %.3g > tolerance %.3g with %d control points, falling too "
                              "slowly to meet it within %d",
                              dev, tol, n_ctrl, max_ctrl);
            break;
        }
        breaks nb = {0};
        if (refine(&w, b, max_ctrl - n_ctrl, tol, min_width, &nb) == 0) {
            breaks_free(&nb);
            st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                              "fit: deviation %.3g > tolerance %.3g with %d control points (limit %d)", dev,
                              tol, n_ctrl, max_ctrl);
            break;
        }
        breaks_free(b);
        *b = nb;
    }
    if (max_err)
        *max_err = dev;
    if (st == SC_OK) {
        int n_ctrl = breaks_n_ctrl(b, degree);
        st = sc_nurbs_curve_init(out, degree, n_ctrl, tg->dim);
        if (st == SC_OK) {
            memcpy(out->knots, w.knots, sizeof(double) * (size_t)(n_ctrl + degree + 1));
            memcpy(out->ctrl, w.ctrl, sizeof(double) * (size_t)n_ctrl * (size_t)tg->dim);
        } else {
            sc_error_set(err, st, NULL, 0, -1, "fit: out of memory for the result");
        }
    }
    breaks_free(b);
    work_free(&w);
    return st;
}

sc_status sc_fit_curve(sc_curve_fn f, void *ctx, int dim, double t0, double t1, int degree, double tol,
                       int max_ctrl, sc_nurbs_curve *out, double *max_err, sc_error *err)
{
    sc_status st = check_args(f, dim, t0, t1, degree, tol, max_ctrl, out, max_err, err);
    if (st != SC_OK)
        return st;
    const fit_target tg = {f, NULL, ctx, dim};
    int n_spans = max_ctrl - degree < INITIAL_SPANS ? max_ctrl - degree : INITIAL_SPANS;
    breaks b = {0};
    if (breaks_alloc(&b, n_spans) != SC_OK) {
        breaks_free(&b);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "fit: out of memory");
    }
    for (int s = 1; s < n_spans; ++s)
        b.mult[s] = 1;
    st = initial_breaks(&tg, t0, t1, n_spans, b.bp, err);
    if (st != SC_OK) {
        breaks_free(&b);
        return st;
    }
    return fit_refine(&tg, degree, tol, max_ctrl, &b, out, max_err, err);
}

sc_status sc_fit_curve_breaks(sc_curve_fn f, void *ctx, int dim, double t0, double t1, int degree,
                              const double *breaks_t, const int *mult, int n_breaks, double tol, int max_ctrl,
                              sc_nurbs_curve *out, double *max_err, sc_error *err)
{
    return sc_fit_curve_metric(f, NULL, ctx, dim, t0, t1, degree, breaks_t, mult, n_breaks, tol, max_ctrl,
                               out, max_err, err);
}

sc_status sc_fit_curve_metric(sc_curve_fn f, sc_fit_metric metric, void *ctx, int dim, double t0, double t1,
                              int degree, const double *breaks_t, const int *mult, int n_breaks, double tol,
                              int max_ctrl, sc_nurbs_curve *out, double *max_err, sc_error *err)
{
    sc_status st = check_args(f, dim, t0, t1, degree, tol, max_ctrl, out, max_err, err);
    if (st != SC_OK)
        return st;
    if (n_breaks < 0 || (n_breaks > 0 && (!breaks_t || !mult)))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fit: %d breakpoints without data", n_breaks);
    int n_ctrl = degree + 1;
    for (int i = 0; i < n_breaks; ++i) {
        double prev = i > 0 ? breaks_t[i - 1] : t0;
        if (!(breaks_t[i] > prev && breaks_t[i] < t1) || mult[i] < 1 || mult[i] > degree)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "fit: breakpoint %d (%g, multiplicity %d) not increasing inside (%g, %g)", i,
                                breaks_t[i], mult[i], t0, t1);
        n_ctrl += mult[i];
    }
    if (n_ctrl > max_ctrl)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "fit: breakpoints need %d > max_ctrl %d control points", n_ctrl, max_ctrl);
    const fit_target tg = {f, metric, ctx, dim};
    breaks b = {0};
    if (breaks_alloc(&b, n_breaks + 1) != SC_OK) {
        breaks_free(&b);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "fit: out of memory");
    }
    b.bp[0] = t0, b.bp[n_breaks + 1] = t1;
    for (int i = 0; i < n_breaks; ++i)
        b.bp[i + 1] = breaks_t[i], b.mult[i + 1] = mult[i];
    return fit_refine(&tg, degree, tol, max_ctrl, &b, out, max_err, err);
}
