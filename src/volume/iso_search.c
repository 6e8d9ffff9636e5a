/* Adaptive isosurface sampling with bracketed refinement (thesis §4.6.5, eq. 4.9–4.15) and the equidistant
 * baseline (Fig. 4.15). */
#include "volume/iso_search.h"

#include "volume/cell_eval.h"
#include "volume/hermite.h"

#include <math.h>
#include <string.h>

typedef struct iso_sample {
    double t, f, df; /* f = Psi - rho0 and df/dt */
    double uvw[3];
    double dudt[3]; /* parameter velocity J^-1 d (eq. 4.13): predicts the next sample's guess */
    int valid;      /* converged inside the cell (with slack) */
} iso_sample;

typedef struct iso_ctx {
    const sc_volume_cell *cell;
    const sc_ray_frame *fr;
    double iso, eps;
    sc_iso_stats *stats;
} iso_ctx;

static void iso_eval(const iso_ctx *c, double t, const double guess[3], iso_sample *s)
{
    sc_point_eval pe;
    /* Slack 1e-6 in parameters: segment ends come from face hits accurate to ~1e-10. */
    const sc_point_eval_desc pd = {.eps = c->eps, .inside_tol = 1e-6};
    s->t = t, s->valid = 0;
    memcpy(s->uvw, guess, sizeof s->uvw);
    const int ok = sc_volume_point_eval(&c->cell->geom, c->fr, t, guess, &pd, &pe);
    if (c->stats)
        ++c->stats->point_evals, c->stats->newton += pe.iterations;
    if (!ok || !pe.inside)
        return;
    double grad[3], dudt[3];
    const double psi = sc_volume_cell_attr(c->cell, pe.uvw, grad);
    if (!sc_volume_param_velocity(pe.jac, c->fr->d, dudt))
        return;
    memcpy(s->uvw, pe.uvw, sizeof s->uvw);
    memcpy(s->dudt, dudt, sizeof s->dudt);
    s->f = psi - c->iso;
    s->df = dudt[0] * grad[0] + dudt[1] * grad[1] + dudt[2] * grad[2]; /* eq. 4.12 */
    s->valid = 1;
}

int sc_volume_iso_normal(const sc_volume_cell *cell, const double uvw[3], const double d[3], double n[3])
{
    double x[3], jac[9], grad[3], jt[9];
    sc_volume_bezier_eval(&cell->geom, uvw, x, jac);
    sc_volume_cell_attr(cell, uvw, grad);
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            jt[3 * r + k] = jac[3 * k + r];
    /* grad_u = J^T grad_x  =>  grad_x = J^-T grad_u. */
    if (!sc_volume_solve3(jt, grad, n))
        return 0;
    const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0))
        return 0;
    const double s = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) > 0 ? -1 / len : 1 / len;
    n[0] *= s, n[1] *= s, n[2] *= s;
    return 1;
}

/* Newton's initial guess for the sample at t after a: the first-order prediction
 * a.uvw + (t - a.t) a.dudt, clamped into the cell. a's own parameters are a poor guess an
 * adaptive step of up to t_max = S/2n ahead, where Newton may leave its basin. Where the
 * prediction fails, a's parameters are tried: next to a face where the Jacobian degenerates (a
 * pole's axis) du/dt is huge, the clamped prediction lands on the far side of the cell, and
 * every halved step failed until the search took the ray to have left the cell (pole_u2p.xml
 * lost plane-section pixels next to its axis). */
static void iso_eval_from(const iso_ctx *c, const iso_sample *a, double t, iso_sample *s)
{
    double guess[3];
    for (int k = 0; k < 3; ++k)
        guess[k] = sc_volume_clamp(a->uvw[k] + (t - a->t) * a->dudt[k], 0.0, 1.0);
    iso_eval(c, t, guess, s);
    if (!s->valid)
        iso_eval(c, t, a->uvw, s);
}

/* Refines a bracketed crossing (lo.f and hi.f of opposite signs) until the bracket is at most
 * eps_t wide, then takes the regula-falsi point of the last bracket. Each step is a Newton step on
 * f(t) from the bracket end with the smaller |f| (df from eq. 4.12), aimed eps_t / 4 past the
 * predicted root towards the other end: once Newton is that accurate, every sample lands across
 * the root and two steps close the bracket to about eps_t / 2, where bisection needs
 * log2(width / eps_t) ~ 7-10 halvings. A Newton point outside the bracket, or a step that did not
 * halve it after the previous one did not either, is replaced by the midpoint, so the bracket at
 * least halves every second step. The certificate is the bisection's: two evaluated samples of
 * opposite sign at most eps_t apart. One point evaluation per step. */
static void refine_crossing(const iso_ctx *c, iso_sample lo, iso_sample hi, double eps_t, sc_iso_hit *hit)
{
    int slow = 0; /* the previous step did not halve the bracket */
    for (int it = 0; it < 64 && hi.t - lo.t > eps_t; ++it) {
        const double width = hi.t - lo.t, mid = 0.5 * (lo.t + hi.t);
        const iso_sample *base = fabs(lo.f) <= fabs(hi.f) ? &lo : &hi;
        const double toward = base == &lo ? 1 : -1; /* from base towards the other end */
        double t = mid;
        if (!slow && base->df != 0) {
            const double tn = base->t - base->f / base->df + toward * 0.25 * eps_t;
            if (tn > lo.t && tn < hi.t)
                t = tn;
        }
        iso_sample m;
        iso_eval_from(c, base, t, &m);
        if (c->stats)
            ++c->stats->bisect_evals;
        if (!m.valid)
            break;
        if ((m.f > 0) == (lo.f > 0))
            lo = m;
        else
            hi = m;
        slow = t != mid && hi.t - lo.t > 0.5 * width;
    }
    const double lam = lo.f / (lo.f - hi.f);
    hit->t = lo.t + lam * (hi.t - lo.t);
    for (int k = 0; k < 3; ++k)
        hit->uvw[k] = lo.uvw[k] + lam * (hi.uvw[k] - lo.uvw[k]);
    hit->value = c->iso;
    if (!sc_volume_iso_normal(c->cell, hit->uvw, c->fr->d, hit->normal))
        hit->normal[0] = -c->fr->d[0], hit->normal[1] = -c->fr->d[1], hit->normal[2] = -c->fr->d[2];
}

/* The sample dt ahead of a (at most t_end). A step whose point evaluation fails is halved down
 * to t_min before the ray is taken to have left the cell: a failed long step must not skip what
 * short steps find (camembert.xml lost a crossing just before the segment end that way). */
static void iso_step(const iso_ctx *c, const iso_sample *a, double dt, double t_min, double t_end,
                     iso_sample *b, int *used)
{
    for (int it = 0; it < 64; ++it) { /* bounded like the GLSL; dt/t_min < 2^64 in practice */
        iso_eval_from(c, a, fmin(a->t + dt, t_end), b);
        ++*used;
        if (b->valid || !(0.5 * dt >= t_min))
            break;
        dt *= 0.5;
    }
}

/* Shared loop: adaptive (step from eq. 4.10) when equidistant == 0, else fixed steps. */
static int search(const sc_volume_cell *cell, const sc_ray_frame *fr, const sc_ray_segment *seg, double iso,
                  const sc_iso_desc *desc, int equidistant, sc_iso_hit *hits, int max_hits,
                  sc_iso_stats *stats)
{
    const iso_ctx c = {cell, fr, iso, 1e-11 * (cell->size > 0 ? cell->size : 1), stats};
    const double t_min = desc->t_min;
    const double t_max = desc->t_max > 0 ? desc->t_max : cell->size / (2.0 * cell->degree_max);
    const double step = desc->step > 0 ? desc->step : t_min;
    const double eps_t = desc->eps_t > 0 ? desc->eps_t : 1e-2 * t_min;
    const int max_samples = desc->max_samples > 0 ? desc->max_samples : 4096;
    if (!(t_min > 0))
        return 0;
    iso_sample a, b;
    iso_eval(&c, seg->t0, seg->uvw0, &a);
    if (!a.valid) {
        const double centre[3] = {0.5, 0.5, 0.5};
        iso_eval(&c, seg->t0, centre, &a);
        if (!a.valid)
            return 0;
    }
    int n = 0, used = 1;
    while (used < max_samples && a.t < seg->t1 && n < max_hits) {
        double dt = step;
        if (!equidistant) {
            const double delta = a.df != 0 ? -a.f / a.df : -1;             /* eq. 4.11 */
            dt = delta >= 0 && delta < t_max ? fmax(t_min, delta) : t_max; /* eq. 4.10 */
        }
        iso_step(&c, &a, dt, t_min, seg->t1, &b, &used);
        if (!b.valid)
            break; /* left the cell: the segment ends here */
        if (!equidistant && !desc->no_extremum && (a.f > 0) == (b.f > 0) && used < max_samples) {
            double s;
            if (sc_hermite_sign_extremum(a.f, a.df, b.f, b.df, b.t - a.t, &s) && s > 0.5 * t_min) {
                iso_sample e;
                iso_eval_from(&c, &a, a.t + s, &e);
                ++used;
                if (e.valid)
                    b = e;
            }
        }
        if ((a.f > 0) != (b.f > 0)) {
            refine_crossing(&c, a, b, eps_t, &hits[n]);
            hits[n].cell = seg->cell;
            ++n;
        }
        a = b;
    }
    return n;
}

int sc_volume_iso_search(const sc_volume_cell *cell, const sc_ray_frame *fr, const sc_ray_segment *seg,
                         double iso, const sc_iso_desc *desc, sc_iso_hit *hits, int max_hits,
                         sc_iso_stats *stats)
{
    return search(cell, fr, seg, iso, desc, 0, hits, max_hits, stats);
}

int sc_volume_iso_search_equidistant(const sc_volume_cell *cell, const sc_ray_frame *fr,
                                     const sc_ray_segment *seg, double iso, const sc_iso_desc *desc,
                                     sc_iso_hit *hits, int max_hits, sc_iso_stats *stats)
{
    return search(cell, fr, seg, iso, desc, 1, hits, max_hits, stats);
}
