/* sc_pcurve_fit: the parameter-space image of a model-space curve lying on a surface.
 * A dense table of inverted samples (continuation from the previous parameter, unwrapped across
 * seams, free parameter at poles interpolated) gives every later inversion a start close to the
 * right branch, so the function handed to sc_fit_curve is single-valued and continuous. The fit
 * measures its deviation in model space, |S(fit(t)) - S(sample(t))| (pcurve_metric): a uniform
 * 2D tolerance would have to be the 3D one divided by the surface's largest parametric speed,
 * which near a pole (where u barely moves the point and the inverted u turns fast) asks for a
 * precision no cubic reaches, so such fits ran to their control-point limit (bug33398.step:
 * 160 failed fits of about 1000 control points, 11 of its 12 s). The fit tolerance is
 * tightened until the deviation from the curve itself, |S(pcurve(t)) - c3(t)|, meets tol. */
#include "model/fit.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/nurbs_deriv.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define PCURVE_DEGREE 3
/* Table samples per knot span of c3, within bounds. The table only gives starting points (the
 * fit inverts every sample itself, from the table's interpolated guess) and keeps consecutive
 * inversions on one branch, so it needs to resolve the curve's turns, not the tolerance: with 16
 * per span every corpus fit still meets its tolerance (checked by deviation_3d), at a quarter of
 * the inversions (PRO20358-X28.igs: 49 -> 18 ms import). */
#define TABLE_PER_SPAN 16
#define TABLE_MIN      65
#define TABLE_MAX      8193
/* Refits with a tighter 2D tolerance before giving up. */
#define MAX_REFITS 8
/* Looser tolerances sc_pcurve_fit_loosened tries after the first. */
#define MAX_LOOSENINGS 4
/* Global restarts (a grid search over the whole surface, hundreds of evaluations) one fit may
 * make where the continuation misses the tolerance. A curve on its surface needs a few (the
 * IGES corpus at most 2 per fit); a curve that wanders off it can ask for one at nearly every
 * sample of every refinement (a fuzzed file: 7399 in one fit, 12 s under ASan; with this budget
 * 0.1 s, 1 s CPU in the -O0 ASan build). Past the budget a missed continuation is a miss: the
 * fit fails with the distance found. */
#define MAX_GRID_RESTARTS 16

/* The inversions of one fit sample, kept for every later request of its parameter. The
 * continuation does not depend on the tolerance; the grid restart is decided per tolerance
 * tried, where the continuation misses it and the restart budget allows, once per try (as a
 * fit from scratch at that tolerance decides it on its first request), and computed once. So
 * every try sees the samples a fit from scratch would. */
typedef struct memo_entry {
    uint64_t key;      /* the bits of t */
    double uv0[2], d0; /* continuation from the table's guess, unwrapped against it */
    double uvr[2], dr; /* grid restart, unwrapped likewise (restarted) */
    double g[2];       /* the guess (a pole sample's free parameter) */
    int try_;          /* the try whose restart decision `allow` is (-1: none yet) */
    unsigned char used, restarted, allow;
} memo_entry;

typedef struct pcurve_ctx {
    const sc_nurbs_surface *s;
    const sc_nurbs_curve *c3;
    sc_surface_topology topo;
    double lo[2], hi[2], t0, t1;
    double tol;
    int n;                  /* table size */
    double *uv;             /* n unwrapped parameter pairs, at t0 + (t1 - t0) * i / (n - 1) */
    int table_ok;           /* uv holds a table built at a tolerance <= tol */
    int table_restarts;     /* grid restarts its building made */
    double table_restart_d; /* the least continuation distance among them (INFINITY: none) */
    int try_;               /* tolerances tried so far */
    double fail_t;          /* first parameter where an inversion missed tol (NaN if none) */
    double fail_d;
    int grid_restarts; /* made so far at this tolerance (MAX_GRID_RESTARTS) */
    /* Every sample pcurve_fn inverted, by the bits of t: the fit re-samples the same parameters
     * in every refinement round (the spans it did not split), every refit starts from the same
     * breakpoints, and every loosened tolerance from the same table, so most samples are asked
     * for many times. Open addressing, load <= 1/2; cap 0 while nothing is stored (or memory
     * ran out: then nothing is cached). Valid for one table: cleared when it is rebuilt. */
    size_t memo_cap, memo_n;
    memo_entry *memo;
} pcurve_ctx;

static double period(const pcurve_ctx *pc, int d)
{
    return pc->hi[d] - pc->lo[d];
}

/* x shifted by whole periods (in closed directions) to be nearest to ref. */
static double unwrap(const pcurve_ctx *pc, int d, double x, double ref)
{
    if (!pc->topo.closed[d])
        return x;
    double per = period(pc, d);
    return x + per * nearbyint((ref - x) / per);
}

/* x back into the domain in a closed direction (where S repeats with the period). */
static double wrap(const pcurve_ctx *pc, int d, double x)
{
    if (!pc->topo.closed[d])
        return x;
    double r = fmod(x - pc->lo[d], period(pc, d));
    return pc->lo[d] + (r < 0 ? r + period(pc, d) : r);
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* The parameter left free at uv when S(uv) is a pole: 1 (v free, on a u edge), 0 (u free, on
 * a v edge), -1 if uv is not at a pole. */
static int free_param(const pcurve_ctx *pc, const double uv[2])
{
    static const int dir_of_edge[4] = {0, 0, 1, 1};
    for (int e = 0; e < 4; ++e) {
        if (!pc->topo.degenerate[e])
            continue;
        int d = dir_of_edge[e];
        double edge = (e % 2) ? pc->hi[d] : pc->lo[d];
        double q[3];
        sc_nurbs_surface_eval(pc->s, uv[0], uv[1], q);
        double dq = dist3(q, pc->topo.pole[e]);
        if (fabs(uv[d] - edge) <= 1e-9 * period(pc, d) || dq <= pc->topo.eps)
            return 1 - d;
    }
    return -1;
}

/* Inverts p starting from guess (NULL: from the grid); writes the result unwrapped against ref
 * (NULL: as found). */
static double invert_from(const pcurve_ctx *pc, const double p[3], const double *guess, const double *ref,
                          double uv[2])
{
    double d = INFINITY;
    if (sc_surface_invert_topo(pc->s, &pc->topo, p, guess, uv, &d) != SC_OK)
        return INFINITY;
    if (ref)
        for (int k = 0; k < 2; ++k)
            uv[k] = unwrap(pc, k, uv[k], ref[k]);
    return d;
}

/* Whether a continuation that missed tol may restart from the grid (it lost the branch, or
 * never had it). */
static int may_restart(pcurve_ctx *pc)
{
    return pc->grid_restarts++ < MAX_GRID_RESTARTS;
}

/* Inverts c3(t) starting from the unwrapped guess g; writes the unwrapped result. */
static double invert_near(pcurve_ctx *pc, const double p[3], const double *g, double uv[2])
{
    double d = invert_from(pc, p, g, g, uv);
    if (g && isfinite(d) && !(d <= pc->tol) && may_restart(pc)) {
        pc->table_restart_d = fmin(pc->table_restart_d, d);
        double uv2[2], d2 = invert_from(pc, p, NULL, g, uv2);
        if (d2 < d)
            uv[0] = uv2[0], uv[1] = uv2[1], d = d2;
    }
    return d;
}

static void table_guess(const pcurve_ctx *pc, double t, double g[2])
{
    double x = (t - pc->t0) / (pc->t1 - pc->t0) * (pc->n - 1);
    int i = (int)floor(x);
    i = i < 0 ? 0 : (i > pc->n - 2 ? pc->n - 2 : i);
    double f = x - i;
    for (int k = 0; k < 2; ++k)
        g[k] = (1 - f) * pc->uv[2 * i + k] + f * pc->uv[2 * (i + 1) + k];
}

static size_t memo_slot(const pcurve_ctx *pc, uint64_t key)
{
    /* splitmix64's finaliser: parameters differ in their low mantissa bits */
    uint64_t h = key;
    h ^= h >> 30, h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27, h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
    size_t i = (size_t)h & (pc->memo_cap - 1);
    while (pc->memo[i].used && pc->memo[i].key != key)
        i = (i + 1) & (pc->memo_cap - 1);
    return i;
}

static uint64_t memo_key(double t)
{
    uint64_t k;
    memcpy(&k, &t, sizeof k);
    return k;
}

static void memo_free(pcurve_ctx *pc)
{
    free(pc->memo);
    pc->memo = NULL;
    pc->memo_cap = pc->memo_n = 0;
}

/* Doubles the table (first use: 1024 slots); on failure the cache is dropped, not an error. */
static int memo_grow(pcurve_ctx *pc)
{
    pcurve_ctx old = *pc;
    pc->memo_cap = old.memo_cap ? 2 * old.memo_cap : 1024;
    pc->memo_n = 0;
    pc->memo = sc_calloc(pc->memo_cap, sizeof *pc->memo);
    if (!pc->memo) {
        memo_free(pc);
        memo_free(&old);
        return -1;
    }
    for (size_t i = 0; i < old.memo_cap; ++i) {
        if (!old.memo[i].used)
            continue;
        pc->memo[memo_slot(pc, old.memo[i].key)] = old.memo[i];
        pc->memo_n++;
    }
    memo_free(&old);
    return 0;
}

/* The entry of sample t, inverted (continuation only) on first use; scratch holds it where
 * nothing can be cached. */
static memo_entry *sample_at(pcurve_ctx *pc, double t, memo_entry *scratch)
{
    const uint64_t key = memo_key(t);
    if (pc->memo_cap) {
        size_t i = memo_slot(pc, key);
        if (pc->memo[i].used)
            return &pc->memo[i];
    }
    double p[3];
    *scratch = (memo_entry){.key = key, .used = 1, .try_ = -1};
    sc_nurbs_curve_eval(pc->c3, t, p);
    table_guess(pc, t, scratch->g);
    scratch->d0 = invert_from(pc, p, scratch->g, scratch->g, scratch->uv0);
    if ((2 * (pc->memo_n + 1) > pc->memo_cap && memo_grow(pc) != 0) || !pc->memo_cap)
        return scratch;
    size_t i = memo_slot(pc, key);
    pc->memo[i] = *scratch, pc->memo_n++;
    return &pc->memo[i];
}

/* The fit's deviation in model space: how far the fitted (u,v) puts the surface point from the
 * sample's. */
static double pcurve_metric(void *vctx, double t, const double *want, const double *got)
{
    (void)t;
    const pcurve_ctx *pc = vctx;
    double p[3], q[3];
    sc_nurbs_surface_eval(pc->s, wrap(pc, 0, want[0]), wrap(pc, 1, want[1]), p);
    sc_nurbs_surface_eval(pc->s, wrap(pc, 0, got[0]), wrap(pc, 1, got[1]), q);
    return dist3(p, q);
}

/* The function sc_fit_curve approximates: the inversion of c3(t) from the table's interpolated
 * guess, through the cache. A sample that cannot be inverted within tol becomes NaN, which
 * makes the fit fail; pcurve_ctx keeps where and by how much for the message. */
static void pcurve_fn(void *vctx, double t, double *out)
{
    pcurve_ctx *pc = vctx;
    memo_entry scratch, *e = sample_at(pc, t, &scratch);
    const int missed = !(e->d0 <= pc->tol);
    if (missed && e->try_ != pc->try_)
        e->try_ = pc->try_, e->allow = isfinite(e->d0) && may_restart(pc);
    if (missed && e->allow && !e->restarted) {
        double p[3];
        sc_nurbs_curve_eval(pc->c3, t, p);
        e->dr = invert_from(pc, p, NULL, e->g, e->uvr);
        e->restarted = 1;
    }
    double d = e->d0;
    memcpy(out, e->uv0, 2 * sizeof(double));
    if (missed && e->allow && e->dr < d)
        d = e->dr, memcpy(out, e->uvr, 2 * sizeof(double));
    int fp = free_param(pc, out);
    if (fp >= 0)
        out[fp] = e->g[fp];
    if (!(d <= pc->tol)) {
        if (isnan(pc->fail_t))
            pc->fail_t = t, pc->fail_d = d;
        out[0] = out[1] = NAN;
    }
}

/* Fills the table; the free parameter of pole samples is interpolated afterwards from the
 * nearest regular samples on either side, then whole periods are shifted to centre the curve. */
static sc_status build_table(pcurve_ctx *pc, sc_error *err)
{
    int *pole = sc_calloc((size_t)pc->n, sizeof(int));
    if (!pole)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "pcurve: out of memory");
    int last_regular = -1;
    for (int i = 0; i < pc->n; ++i) {
        double t = pc->t0 + (pc->t1 - pc->t0) * i / (pc->n - 1), p[3];
        sc_nurbs_curve_eval(pc->c3, t, p);
        double *uv = pc->uv + 2 * i;
        const double *g = i > 0 ? uv - 2 : NULL;
        double d = invert_near(pc, p, g, uv);
        if (!(d <= pc->tol)) {
            free(pole);
            pc->fail_d = d;
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "pcurve: curve is %.3g from the surface at t=%.9g (tolerance %.3g)", d, t,
                                pc->tol);
        }
        int fp = free_param(pc, uv);
        pole[i] = fp + 1; /* 0: regular, 1: u free, 2: v free */
        if (fp < 0) {
            /* Unwrap against the last regular sample: a pole sample's free value is arbitrary. */
            if (last_regular >= 0)
                for (int k = 0; k < 2; ++k)
                    uv[k] = unwrap(pc, k, uv[k], pc->uv[2 * last_regular + k]);
            last_regular = i;
        }
    }
    for (int i = 0; i < pc->n; ++i) {
        if (!pole[i])
            continue;
        int k = pole[i] - 1, a = i, b = i;
        while (a >= 0 && pole[a])
            --a;
        while (b < pc->n && pole[b])
            ++b;
        if (a < 0 && b >= pc->n)
            break; /* the whole curve sits at a pole: nothing to interpolate from */
        for (int j = i; j < b; ++j) {
            if (a < 0)
                pc->uv[2 * j + k] = pc->uv[2 * b + k];
            else if (b >= pc->n)
                pc->uv[2 * j + k] = pc->uv[2 * a + k];
            else
                pc->uv[2 * j + k] =
                    pc->uv[2 * a + k] + (pc->uv[2 * b + k] - pc->uv[2 * a + k]) * (j - a) / (b - a);
        }
        i = b - 1;
    }
    free(pole);
    for (int k = 0; k < 2; ++k) {
        if (!pc->topo.closed[k])
            continue;
        double mn = INFINITY, mx = -INFINITY;
        for (int i = 0; i < pc->n; ++i)
            mn = fmin(mn, pc->uv[2 * i + k]), mx = fmax(mx, pc->uv[2 * i + k]);
        double shift =
            period(pc, k) * nearbyint((0.5 * (pc->lo[k] + pc->hi[k]) - 0.5 * (mn + mx)) / period(pc, k));
        for (int i = 0; i < pc->n; ++i)
            pc->uv[2 * i + k] += shift;
    }
    return SC_OK;
}

/* Largest parametric speed sqrt(|Su|^2 + |Sv|^2) over the table; zero where the surface is a
 * point, where no trim curve means anything. */
static double max_speed(const pcurve_ctx *pc)
{
    double L = 0;
    for (int i = 0; i < pc->n; ++i) {
        double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3];
        sc_nurbs_surface_derivs(pc->s, wrap(pc, 0, pc->uv[2 * i]), wrap(pc, 1, pc->uv[2 * i + 1]), 1, D);
        double su = sqrt(D[1][0][0] * D[1][0][0] + D[1][0][1] * D[1][0][1] + D[1][0][2] * D[1][0][2]);
        double sv = sqrt(D[0][1][0] * D[0][1][0] + D[0][1][1] * D[0][1][1] + D[0][1][2] * D[0][1][2]);
        L = fmax(L, hypot(su, sv));
    }
    return L;
}

/* 3D deviation max |S(pcurve(t)) - c3(t)| on n_check uniform parameters. */
static double deviation_3d(const pcurve_ctx *pc, const sc_nurbs_curve *pcurve, int n_check)
{
    double e = 0;
    for (int i = 0; i < n_check; ++i) {
        double t = pc->t0 + (pc->t1 - pc->t0) * i / (n_check - 1), p[3], uv[2], q[3];
        sc_nurbs_curve_eval(pc->c3, t, p);
        sc_nurbs_curve_eval(pcurve, t, uv);
        sc_nurbs_surface_eval(pc->s, wrap(pc, 0, uv[0]), wrap(pc, 1, uv[1]), q);
        e = fmax(e, dist3(p, q));
    }
    return e;
}

/* Breakpoints of the pcurve: parameters where it is known to be less smooth than a cubic's C2,
 * with the knot multiplicity that allows the continuity it has there. */
typedef struct brk_pt {
    double t;
    int mult;
} brk_pt;

typedef struct brk_list {
    brk_pt *p;
    size_t n, cap;
} brk_list;

static int brk_add(brk_list *bl, double t, int cont)
{
    /* A cubic is C^(3-m) at a knot of multiplicity m. */
    int m = PCURVE_DEGREE - (cont < 0 ? 0 : cont);
    if (m < 1)
        return 0;
    if (sc_grow((void **)&bl->p, &bl->cap, bl->n + 1, sizeof *bl->p))
        return -1;
    bl->p[bl->n++] = (brk_pt){t, m};
    return 0;
}

static int by_t(const void *a, const void *b)
{
    const brk_pt *x = a, *y = b;
    return x->t < y->t ? -1 : (x->t > y->t ? 1 : y->mult - x->mult);
}

/* Distinct inner knot values of a knot vector with the continuity C^(p-m) the B-spline has
 * there; calls fn for those below C2 (a cubic follows smoother joints without help). */
typedef int (*knot_fn)(void *ctx, double k, int cont);
static int for_rough_knots(const double *knots, int p, int n, knot_fn fn, void *ctx)
{
    for (int i = p + 1; i < n; ++i) {
        if (knots[i] == knots[i - 1] || knots[i] <= knots[p] || knots[i] >= knots[n])
            continue;
        int m = 1;
        while (i + m < n && knots[i + m] == knots[i])
            ++m;
        if (p - m < 2 && fn(ctx, knots[i], p - m))
            return -1;
    }
    return 0;
}

static int add_c3_knot(void *ctx, double k, int cont)
{
    return brk_add(ctx, k, cont);
}

/* Where the pcurve crosses a knot line u = k or v = k of the surface, S is only C^(p-m), and so
 * is the inverse map the pcurve samples. The crossing is located between table samples and
 * then bisected on the exact inversion. */
typedef struct crossing_ctx {
    pcurve_ctx *pc;
    brk_list *bl;
    int dir;
} crossing_ctx;

static double wrapped_at(pcurve_ctx *pc, double t, int d)
{
    double uv[2];
    pcurve_fn(pc, t, uv);
    return wrap(pc, d, uv[d]);
}

static int add_crossings(void *vctx, double k, int cont)
{
    crossing_ctx *cc = vctx;
    pcurve_ctx *pc = cc->pc;
    const int d = cc->dir;
    const double dt = (pc->t1 - pc->t0) / (pc->n - 1);
    for (int i = 0; i + 1 < pc->n; ++i) {
        double a = wrap(pc, d, pc->uv[2 * i + d]), b = wrap(pc, d, pc->uv[2 * (i + 1) + d]);
        if (fabs(a - b) > 0.5 * period(pc, d) || !((a - k) * (b - k) < 0))
            continue; /* no crossing, or the step across the seam */
        double lo = pc->t0 + dt * i, hi = lo + dt, flo = a - k;
        for (int it = 0; it < 60 && hi - lo > 1e-15 * (pc->t1 - pc->t0); ++it) {
            double mid = 0.5 * (lo + hi), fm = wrapped_at(pc, mid, d) - k;
            if (!isfinite(fm))
                break;
            if ((fm < 0) == (flo < 0))
                lo = mid, flo = fm;
            else
                hi = mid;
        }
        if (brk_add(cc->bl, 0.5 * (lo + hi), cont))
            return -1;
    }
    return 0;
}

/* All breakpoints, sorted, merged when closer than a rounding-level distance (keeping the
 * higher multiplicity), strictly inside the domain. */
static sc_status collect_breaks(pcurve_ctx *pc, double **t_out, int **m_out, int *n_out, sc_error *err)
{
    brk_list bl = {0};
    int fail = for_rough_knots(pc->c3->knots, pc->c3->degree, pc->c3->n_ctrl, add_c3_knot, &bl);
    crossing_ctx cu = {pc, &bl, 0}, cv = {pc, &bl, 1};
    if (!fail)
        fail = for_rough_knots(pc->s->knots_u, pc->s->degree_u, pc->s->n_u, add_crossings, &cu);
    if (!fail)
        fail = for_rough_knots(pc->s->knots_v, pc->s->degree_v, pc->s->n_v, add_crossings, &cv);
    if (bl.n > 0)
        qsort(bl.p, bl.n, sizeof *bl.p, by_t);
    double *t = sc_calloc(bl.n + 1, sizeof(double));
    int *m = sc_calloc(bl.n + 1, sizeof(int)), n = 0;
    if (fail || !t || !m) {
        free(bl.p), free(t), free(m);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "pcurve: out of memory");
    }
    const double eps = 1e-9 * (pc->t1 - pc->t0);
    for (size_t i = 0; i < bl.n; ++i) {
        if (!(bl.p[i].t > pc->t0 + eps && bl.p[i].t < pc->t1 - eps))
            continue;
        if (n > 0 && bl.p[i].t - t[n - 1] <= eps) {
            m[n - 1] = m[n - 1] > bl.p[i].mult ? m[n - 1] : bl.p[i].mult;
            continue;
        }
        t[n] = bl.p[i].t, m[n++] = bl.p[i].mult;
    }
    free(bl.p);
    *t_out = t, *m_out = m, *n_out = n;
    return SC_OK;
}

/* One attempt at pc->tol: the table (kept from a tighter tolerance where that one was built,
 * since its samples meet this one too), the breakpoints, the fit and its refits into out2d.
 * Writes the deviation reached: the 3D one of the last refit, or the distance of the sample that
 * missed tol; INFINITY where the fit itself failed. */
static sc_status fit_at_tol(pcurve_ctx *pc, sc_nurbs_curve *out2d, double *dev_out, sc_error *err)
{
    const double tol = pc->tol;
    pc->fail_t = NAN;
    *dev_out = INFINITY;
    sc_status st;
    /* The table is the one a build at this tolerance would make unless one of its restarts
     * replaced a continuation that meets this tolerance: a build here keeps that continuation
     * (stagnant-deviation.igs: the restart at the tighter tolerance went to another branch,
     * and only the loosened table's continuous one can be fitted). */
    if (!(pc->table_ok && tol < pc->table_restart_d)) {
        memo_free(pc); /* its guesses came from another table */
        pc->grid_restarts = 0, pc->table_ok = 0, pc->table_restart_d = INFINITY;
        if ((st = build_table(pc, err)) != SC_OK) {
            *dev_out = pc->fail_d;
            return st;
        }
        if (!(max_speed(pc) > 0))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "pcurve: surface has no parametric extent");
        pc->table_ok = 1, pc->table_restarts = pc->grid_restarts;
    }
    pc->grid_restarts = pc->table_restarts; /* the budget of a fit from scratch */
    pc->try_++;
    /* Half the budget for the fit: the samples themselves may sit up to tol off the surface
     * only if c3 does, which the refits below then expose. */
    double tol_fit = 0.5 * tol, dev = INFINITY;
    int max_ctrl = 8 * pc->c3->n_ctrl < 1024 ? 1024 : 8 * pc->c3->n_ctrl;
    double *brk = NULL;
    int *mult = NULL, n_brk = 0;
    if ((st = collect_breaks(pc, &brk, &mult, &n_brk, err)) != SC_OK)
        return st;
    /* A curve across a dense net of surface knot lines starts with many breakpoints (a
     * trj10_b2-oc-214.stp edge: 1244 control points' worth); the limit leaves them room to refine. */
    int need = PCURVE_DEGREE + 1;
    for (int i = 0; i < n_brk; ++i)
        need += mult[i];
    max_ctrl = max_ctrl < 2 * need ? 2 * need : max_ctrl;
    for (int attempt = 0; attempt < MAX_REFITS; ++attempt) {
        double fit_err;
        sc_nurbs_curve_free(out2d);
        st = sc_fit_curve_metric(pcurve_fn, pcurve_metric, pc, 2, pc->t0, pc->t1, PCURVE_DEGREE, brk, mult,
                                 n_brk, tol_fit, max_ctrl, out2d, &fit_err, err);
        if (st != SC_OK) {
            if (!isnan(pc->fail_t))
                st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                  "pcurve: curve is %.3g from the surface at t=%.9g (tolerance %.3g)",
                                  pc->fail_d, pc->fail_t, tol);
            else
                sc_error_prefix(err, "pcurve");
            break;
        }
        /* Ten times the fit's own sampling density (it fits PCURVE_DEGREE + 2 points per span). */
        int n_check = 10 * (PCURVE_DEGREE + 2) * out2d->n_ctrl;
        n_check = n_check < 4 * pc->n ? 4 * pc->n : n_check;
        dev = deviation_3d(pc, out2d, n_check);
        if (dev <= tol)
            break;
        tol_fit *= fmin(0.5, 0.8 * tol / dev);
    }
    if (st == SC_OK && !(dev <= tol))
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                          "pcurve: 3D deviation %.3g > tolerance %.3g after %d refits", dev, tol, MAX_REFITS);
    if (st != SC_OK && !isnan(pc->fail_t))
        dev = pc->fail_d;
    if (st != SC_OK)
        sc_nurbs_curve_free(out2d);
    free(brk), free(mult);
    *dev_out = dev;
    return st;
}

sc_status sc_pcurve_fit(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, double tol,
                        sc_nurbs_curve *out2d, double *max_err, sc_error *err)
{
    return sc_pcurve_fit_loosened(s, c3, tol, tol, out2d, max_err, NULL, err);
}

sc_status sc_pcurve_fit_loosened(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, double tol,
                                 double loosest, sc_nurbs_curve *out2d, double *max_err, double *tol_met,
                                 sc_error *err)
{
    if (out2d)
        memset(out2d, 0, sizeof *out2d);
    if (max_err)
        *max_err = INFINITY;
    if (tol_met)
        *tol_met = INFINITY;
    if (!s || !c3 || !out2d)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "pcurve: missing surface, curve or output");
    if (!(tol > 0) || !isfinite(tol) || !(loosest >= tol) || !isfinite(loosest))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "pcurve: tolerance %g (loosest %g) must be positive and finite", tol, loosest);
    if (c3->dim != 3)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "pcurve: model-space curve has dim %d, not 3",
                            c3->dim);
    sc_status st = sc_nurbs_surface_validate(s, err);
    if (st == SC_OK)
        st = sc_nurbs_curve_validate(c3, err);
    if (st != SC_OK) {
        sc_error_prefix(err, "pcurve");
        return st;
    }
    pcurve_ctx pc = {.s = s, .c3 = c3, .tol = tol, .fail_t = NAN};
    sc_surface_detect_topology(s, &pc.topo);
    sc_nurbs_surface_domain(s, &pc.lo[0], &pc.hi[0], &pc.lo[1], &pc.hi[1]);
    sc_nurbs_curve_domain(c3, &pc.t0, &pc.t1);
    long n = (long)TABLE_PER_SPAN * (c3->n_ctrl - c3->degree) + 1;
    pc.n = (int)(n < TABLE_MIN ? TABLE_MIN : (n > TABLE_MAX ? TABLE_MAX : n));
    pc.uv = sc_calloc(2 * (size_t)pc.n, sizeof(double));
    if (!pc.uv)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "pcurve: out of memory");
    double dev = INFINITY;
    for (int step = 0; step <= MAX_LOOSENINGS; ++step) {
        st = fit_at_tol(&pc, out2d, &dev, err);
        if (st == SC_OK || st == SC_ERR_NOMEM || !(pc.tol < loosest))
            break;
        /* The next try starts where this one got stuck. */
        double next = isfinite(dev) ? fmax(10 * pc.tol, 2 * dev) : 10 * pc.tol;
        pc.tol = fmin(next, loosest);
    }
    if (st == SC_OK && tol_met)
        *tol_met = pc.tol;
    if (max_err)
        *max_err = dev;
    free(pc.uv);
    memo_free(&pc);
    return st;
}
