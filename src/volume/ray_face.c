/* Ray–face intersection by sampling-based root isolation (thesis §4.6.3, Figs. 4.5–4.6) and the
 * two-intersection heuristic it is compared with (Fig. 4.12). */
#include "volume/ray_face.h"

#include "volume/cell_eval.h"
#include "volume/hermite.h"

#include <math.h>
#include <string.h>

/* A sample of the signed distance g along the ray. */
typedef struct sample {
    double t, g, dg; /* g and dg/dt */
    double uvw[3];
    double dudt[3]; /* parameter velocity J^-1 d: predicts the next sample's parameters */
    int valid;      /* point evaluation converged and dg is defined */
} sample;

typedef struct face_ctx {
    const sc_volume_face *face;
    const sc_bezier_volume *geom;
    const sc_ray_frame *fr;
    int face_index, dir, value;
    double eps; /* world-space tolerance of the Newton iterations */
    double pixel;
    int max_newton;
    sc_ray_face_stats *stats;
} face_ctx;

static void take_sample(const face_ctx *c, double t, const double guess[3], sample *s)
{
    sc_point_eval pe;
    const sc_point_eval_desc pd = {.eps = c->eps};
    s->t = t, s->valid = 0;
    memcpy(s->uvw, guess, sizeof s->uvw);
    if (c->stats)
        ++c->stats->point_evals;
    if (!sc_volume_point_eval(c->geom, c->fr, t, guess, &pd, &pe))
        return;
    double dudt[3];
    if (!sc_volume_param_velocity(pe.jac, c->fr->d, dudt))
        return;
    memcpy(s->uvw, pe.uvw, sizeof s->uvw);
    memcpy(s->dudt, dudt, sizeof s->dudt);
    s->g = c->value ? 1 - pe.uvw[c->dir] : pe.uvw[c->dir];
    s->dg = c->value ? -dudt[c->dir] : dudt[c->dir];
    s->valid = 1;
}

/* The sample at t after a: Newton from the first-order prediction a.uvw + (t - a.t) a.dudt (as
 * the isosurface search's eq. 4.13 guess), else from a's parameters. a's parameters alone are a
 * poor guess a step of len / degree ahead: Newton took 6.6 iterations per sample on pole_u2p. */
static void take_sample_after(const face_ctx *c, const sample *a, double t, sample *s)
{
    if (a->valid) {
        double guess[3];
        for (int k = 0; k < 3; ++k)
            guess[k] = sc_volume_clamp(a->uvw[k] + (t - a->t) * a->dudt[k], -1.0, 2.0);
        take_sample(c, t, guess, s);
        if (s->valid)
            return;
    }
    take_sample(c, t, a->uvw, s);
}

static void fill_cells(const face_ctx *c, sc_face_hit *h)
{
    const int owner = c->face->cell, other = c->face->neighbor;
    h->cell_after = h->entering ? owner : other;
    h->cell_before = h->entering ? other : owner;
}

/* Newton on F(u,v,t) = S(u,v) - o - t d = 0 from (uv, t). Returns 1 with hit->t/uvw on
 * convergence inside the face (parameter slack 1e-7: a ray through an edge hits both faces). */
static int refine(const face_ctx *c, double uv[2], double t, sc_face_hit *hit)
{
    const double *o = c->fr->o, *d = c->fr->d;
    for (int it = 0; it <= c->max_newton; ++it) {
        double S[3], Su[3], Sv[3];
        sc_volume_surface_eval(&c->face->surf, uv[0], uv[1], S, Su, Sv);
        double F[3], J[9], step[3];
        for (int r = 0; r < 3; ++r) {
            F[r] = S[r] - o[r] - t * d[r];
            J[3 * r] = Su[r], J[3 * r + 1] = Sv[r], J[3 * r + 2] = -d[r];
        }
        if (!isfinite(F[0] + F[1] + F[2]))
            return 0;
        if (sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) <= c->eps) {
            const double tol = 1e-7;
            if (uv[0] < -tol || uv[0] > 1 + tol || uv[1] < -tol || uv[1] > 1 + tol)
                return 0;
            uv[0] = sc_volume_clamp(uv[0], 0, 1), uv[1] = sc_volume_clamp(uv[1], 0, 1);
            hit->t = t, hit->face = c->face_index;
            sc_volume_face_to_cell(c->face->side, uv, hit->uvw);
            return 1;
        }
        if (it == c->max_newton || !sc_volume_solve3(J, F, step))
            return 0;
        if (c->stats)
            ++c->stats->newton;
        uv[0] = sc_volume_clamp(uv[0] - sc_volume_clamp(step[0], -0.5, 0.5), -1.0, 2.0);
        uv[1] = sc_volume_clamp(uv[1] - sc_volume_clamp(step[1], -0.5, 0.5), -1.0, 2.0);
        t -= step[2];
    }
    return 0;
}

/* Entering the owner cell at a hit: g increases along the ray there. */
static int entering_at(const face_ctx *c, const double uvw[3])
{
    double x[3], jac[9], dudt[3];
    sc_volume_bezier_eval(c->geom, uvw, x, jac);
    if (!sc_volume_param_velocity(jac, c->fr->d, dudt))
        return 0;
    return c->value ? dudt[c->dir] < 0 : dudt[c->dir] > 0;
}

/* Appends h keeping the list sorted and free of duplicates (roots closer than 1e-3 pixel). */
static int add_hit(sc_face_hit *hits, int n, int max_hits, const sc_face_hit *h, double pixel)
{
    for (int i = 0; i < n; ++i)
        if (fabs(hits[i].t - h->t) <= 1e-3 * pixel)
            return n;
    if (n >= max_hits)
        return n;
    int at = n;
    while (at > 0 && hits[at - 1].t > h->t) {
        hits[at] = hits[at - 1];
        --at;
    }
    hits[at] = *h;
    return n + 1;
}

/* A root of g is bracketed by a and b: refine from the linear interpolation; if Newton lands
 * outside the bracket (another root), locate this one by bisection of g first. */
static int bracketed(const face_ctx *c, const sample *a, const sample *b, sc_face_hit *hit)
{
    const double lam = a->g / (a->g - b->g);
    double t = a->t + lam * (b->t - a->t), uvw[3], uv[2];
    for (int k = 0; k < 3; ++k)
        uvw[k] = a->uvw[k] + lam * (b->uvw[k] - a->uvw[k]);
    sc_volume_cell_to_face(c->face->side, uvw, uv);
    /* Only a root inside the bracket counts: next to a root just found, the interpolated guess
     * can slide back onto it and the bracketed one would be lost. */
    const double slack = 1e-9 * (b->t - a->t);
    if (refine(c, uv, t, hit) && hit->t >= a->t - slack && hit->t <= b->t + slack) {
        hit->entering = a->g < b->g;
        fill_cells(c, hit);
        return 1;
    }
    sample lo = *a, hi = *b;
    for (int it = 0; it < 48 && hi.t - lo.t > 1e-3 * c->pixel; ++it) {
        sample m;
        take_sample(c, 0.5 * (lo.t + hi.t), lo.uvw, &m);
        if (!m.valid)
            break;
        if ((m.g > 0) == (lo.g > 0))
            lo = m;
        else
            hi = m;
    }
    const double l2 = lo.g / (lo.g - hi.g);
    t = lo.t + l2 * (hi.t - lo.t);
    for (int k = 0; k < 3; ++k)
        uvw[k] = lo.uvw[k] + l2 * (hi.uvw[k] - lo.uvw[k]);
    sc_volume_cell_to_face(c->face->side, uvw, uv);
    if (!refine(c, uv, t, hit))
        return 0;
    hit->entering = a->g < b->g;
    fill_cells(c, hit);
    return 1;
}

/* The valid sample nearest to bad_t between `good` and bad_t, by bisection of the boundary
 * between converged and failed point evaluations, guessing from the valid side. Evaluations fail
 * where the ray is far outside the cell (the inverse of the polynomial extension leaves the
 * clamp box [-1, 2]^3) or the guess is poor; a root of g lies on the face, where they converge,
 * so a root between a failed and a valid sample is bracketed by the valid edge found here. Before
 * this, a hull entry far outside the cell (a rational quarter-cylinder's face seen across its
 * axis) failed, the step limit jumped past the root, and the boundary had holes. */
static sample valid_edge(const face_ctx *c, sample good, double bad_t, int *used, int max_samples)
{
    for (int it = 0; it < 8 && *used < max_samples && fabs(good.t - bad_t) > 0.5 * c->pixel; ++it) {
        sample m;
        take_sample(c, 0.5 * (good.t + bad_t), good.uvw, &m);
        ++*used;
        if (m.valid)
            good = m;
        else
            bad_t = m.t;
    }
    return good;
}

static void init_ctx(face_ctx *c, const sc_volume_cells *cells, const sc_volume_faces *faces,
                     const sc_ray_frame *fr, const sc_face_interval *iv, const sc_ray_face_desc *desc,
                     sc_ray_face_stats *stats)
{
    const sc_volume_face *f = &faces->faces[iv->face];
    const sc_volume_cell *cell = &cells->cells[f->cell];
    *c = (face_ctx){.face = f,
                    .geom = &cell->geom,
                    .fr = fr,
                    .face_index = iv->face,
                    .dir = SC_FACE_SIDE_DIR(f->side),
                    .value = SC_FACE_SIDE_VALUE(f->side),
                    .eps = 1e-11 * (cell->size > 0 ? cell->size : 1),
                    .pixel = desc->pixel,
                    .max_newton = desc->max_newton > 0 ? desc->max_newton : 16,
                    .stats = stats};
}

/* Newton on the face from the hull's entry and from its exit guess (the heuristic of Fig. 4.12);
 * adds what converges on the face to hits[0..n). */
static int two_starts(const face_ctx *c, const sc_face_interval *iv, sc_face_hit *hits, int n, int max_hits)
{
    for (int e = 0; e < 2; ++e) {
        double uv[2] = {e ? iv->uv1[0] : iv->uv0[0], e ? iv->uv1[1] : iv->uv0[1]};
        sc_face_hit h;
        if (!refine(c, uv, e ? iv->t1 : iv->t0, &h))
            continue;
        h.entering = entering_at(c, h.uvw);
        fill_cells(c, &h);
        n = add_hit(hits, n, max_hits, &h, c->pixel);
    }
    return n;
}

int sc_volume_ray_face(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                       const sc_face_interval *iv, const sc_ray_face_desc *desc, sc_face_hit *hits,
                       int max_hits, sc_ray_face_stats *stats)
{
    face_ctx c;
    init_ctx(&c, cells, faces, fr, iv, desc, stats);
    const double len = iv->t1 - iv->t0;
    int n = 0;
    if (len < desc->pixel) {
        /* Flat hull seen from the top: one hit at most (§4.6.3). */
        double uv[2] = {0.5 * (iv->uv0[0] + iv->uv1[0]), 0.5 * (iv->uv0[1] + iv->uv1[1])};
        sc_face_hit h;
        if (refine(&c, uv, 0.5 * (iv->t0 + iv->t1), &h)) {
            h.entering = entering_at(&c, h.uvw);
            fill_cells(&c, &h);
            n = add_hit(hits, n, max_hits, &h, c.pixel);
        }
        return n;
    }
    const int deg =
        c.face->surf.degree_u > c.face->surf.degree_v ? c.face->surf.degree_u : c.face->surf.degree_v;
    const double max_step = desc->max_step > 0 ? desc->max_step : len / deg;
    const int max_samples = desc->max_samples > 0 ? desc->max_samples : 64;
    double guess[3];
    sc_volume_face_to_cell(c.face->side, iv->uv0, guess);
    sample a, b;
    take_sample(&c, iv->t0, guess, &a);
    int used = 1;
    while (used < max_samples && a.t < iv->t1) {
        /* Next sample one pixel past the linearly extrapolated root, within the step limit. */
        double step = max_step;
        if (a.valid && a.dg != 0) {
            const double est = -a.g / a.dg;
            if (est >= 0 && est + c.pixel < max_step)
                step = est + c.pixel;
        }
        take_sample_after(&c, &a, fmin(a.t + step, iv->t1), &b);
        ++used;
        if (!a.valid && b.valid) {
            a = valid_edge(&c, b, a.t, &used, max_samples);
        } else if (a.valid && !b.valid) {
            const sample e = valid_edge(&c, a, b.t, &used, max_samples);
            sc_face_hit h;
            if ((a.g > 0) != (e.g > 0) && bracketed(&c, &a, &e, &h))
                n = add_hit(hits, n, max_hits, &h, c.pixel);
        }
        if (a.valid && b.valid && (a.g > 0) == (b.g > 0) && b.t > a.t && !desc->no_extremum &&
            used < max_samples) {
            double s;
            /* Fig. 4.6: the interpolant dips across zero between the samples; look there. */
            if (sc_hermite_sign_extremum(a.g, a.dg, b.g, b.dg, b.t - a.t, &s) && s > 0.5 * c.pixel) {
                take_sample_after(&c, &a, a.t + s, &b);
                ++used;
            }
        }
        if (a.valid && b.valid && (a.g > 0) != (b.g > 0)) {
            sc_face_hit h;
            if (bracketed(&c, &a, &b, &h))
                n = add_hit(hits, n, max_hits, &h, c.pixel);
        }
        if (!b.valid)
            memcpy(b.uvw, a.uvw, sizeof b.uvw); /* keep the last good guess */
        a = b;
    }
    /* Refinement converges only onto the face, so the two Newton starts of the heuristic can
     * only add true hits; they add those sampling misses where the point evaluation converges
     * to a spurious preimage of the cell's polynomial extension and g never changes sign (a
     * rational pole cell seen past its axis: a column of missing section pixels before). */
    return two_starts(&c, iv, hits, n, max_hits);
}

int sc_volume_ray_face_two(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                           const sc_face_interval *iv, const sc_ray_face_desc *desc, sc_face_hit *hits,
                           int max_hits, sc_ray_face_stats *stats)
{
    face_ctx c;
    init_ctx(&c, cells, faces, fr, iv, desc, stats);
    return two_starts(&c, iv, hits, 0, max_hits);
}
