/* Independent reference: dense ray marching with point location by Newton inversion. */
#include "volume/iso_reference.h"

#include "volume/point_eval.h"

#include <math.h>
#include <string.h>

/* Plain Newton on C(u) - x (not the plane form of §4.5), unlimited steps clamped to [-1,2]. */
static int invert(const sc_volume_cell *c, const double x[3], const double u0[3], double u[3])
{
    memcpy(u, u0, 3 * sizeof(double));
    const double eps = 1e-11 * (c->size > 0 ? c->size : 1);
    for (int it = 0; it < 40; ++it) {
        double p[3], jac[9], r[3], du[3];
        sc_bezier_volume_eval(&c->geom, u, p, jac);
        for (int k = 0; k < 3; ++k)
            r[k] = p[k] - x[k];
        if (sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) <= eps)
            return u[0] >= -1e-9 && u[0] <= 1 + 1e-9 && u[1] >= -1e-9 && u[1] <= 1 + 1e-9 && u[2] >= -1e-9 &&
                   u[2] <= 1 + 1e-9;
        if (!sc_volume_solve3(jac, r, du))
            return 0;
        for (int k = 0; k < 3; ++k)
            u[k] = fmin(fmax(u[k] - du[k], -1.0), 2.0);
    }
    return 0;
}

int sc_volume_reference_locate(const sc_volume_cells *cells, const double x[3], int cell_hint,
                               const double uvw_hint[3], int *cell, double uvw[3], double *value)
{
    if (cell_hint >= 0 && invert(&cells->cells[cell_hint], x, uvw_hint, uvw)) {
        *cell = cell_hint;
        *value = sc_volume_cell_attr(&cells->cells[cell_hint], uvw, NULL);
        return 1;
    }
    const double slack = 1e-9 * sc_box3_diag(cells->aabb);
    for (int i = 0; i < cells->n_cells; ++i) {
        const sc_volume_cell *c = &cells->cells[i];
        if (x[0] < c->aabb.min.x - slack || x[0] > c->aabb.max.x + slack || x[1] < c->aabb.min.y - slack ||
            x[1] > c->aabb.max.y + slack || x[2] < c->aabb.min.z - slack || x[2] > c->aabb.max.z + slack)
            continue;
        for (int s = 0; s < 9; ++s) {
            const double g[3] = {s == 0    ? 0.5
                                 : (s & 1) ? 0.25
                                           : 0.75,
                                 s == 0    ? 0.5
                                 : (s & 2) ? 0.25
                                           : 0.75,
                                 s == 0    ? 0.5
                                 : (s & 4) ? 0.25
                                           : 0.75};
            if (invert(c, x, g, uvw)) {
                *cell = i;
                *value = sc_volume_cell_attr(c, uvw, NULL);
                return 1;
            }
        }
    }
    return 0;
}

typedef struct sample {
    double t, v, uvw[3];
    int in, cell;
} sample;

static void sample_at(const sc_volume_cells *cells, const double o[3], const double d[3], double t, int hint,
                      const double uvw_hint[3], sample *s)
{
    const double x[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
    s->t = t, s->cell = -1, s->v = 0;
    s->in = sc_volume_reference_locate(cells, x, hint, uvw_hint, &s->cell, s->uvw, &s->v);
}

/* Bisects a crossing between located samples (lo, flo) and hi to 1e-9 of the model size. */
static void bisect(const sc_volume_cells *cells, const double o[3], const double d[3], double iso,
                   double diag, double lo, double flo, int c_lo, const double uvw_lo[3], double hi,
                   double *t_hit, int *cell_hit)
{
    double u_lo[3];
    memcpy(u_lo, uvw_lo, sizeof u_lo);
    while (hi - lo > 1e-9 * diag) {
        sample m;
        sample_at(cells, o, d, 0.5 * (lo + hi), c_lo, u_lo, &m);
        if (!m.in)
            break; /* a tangential graze of the boundary: keep the bracket */
        if ((m.v - iso > 0) == (flo > 0))
            lo = m.t, flo = m.v - iso, c_lo = m.cell, memcpy(u_lo, m.uvw, sizeof u_lo);
        else
            hi = m.t;
    }
    *t_hit = 0.5 * (lo + hi);
    *cell_hit = c_lo;
}

int sc_volume_iso_reference_all(const sc_volume_cells *cells, const double o[3], const double d[3],
                                double iso, const sc_iso_reference_desc *desc, double *t_hits, int *cell_hits,
                                int max_hits)
{
    int found = 0;
    if (max_hits <= 0)
        return 0;
    const double diag = sc_box3_diag(cells->aabb);
    const double step = desc && desc->step > 0 ? desc->step : diag / 4000;
    double t0 = desc ? desc->t_start : 0, t1 = desc ? desc->t_end : 0;
    if (t0 == 0 && t1 == 0) {
        /* Slab test against the model AABB. */
        const double lo[3] = {cells->aabb.min.x, cells->aabb.min.y, cells->aabb.min.z};
        const double hi[3] = {cells->aabb.max.x, cells->aabb.max.y, cells->aabb.max.z};
        t0 = -INFINITY, t1 = INFINITY;
        for (int k = 0; k < 3; ++k) {
            if (d[k] == 0) {
                if (o[k] < lo[k] || o[k] > hi[k])
                    return 0;
                continue;
            }
            double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
            t0 = fmax(t0, fmin(a, b)), t1 = fmin(t1, fmax(a, b));
        }
        if (!(t0 <= t1))
            return 0;
    }
    /* Samples: the march points plus, where the ray enters or leaves the model between two of
     * them, the boundary point (bisection on located / not located), so that a crossing within
     * one step of the boundary is not lost. */
    int prev_in = 0, prev_cell = -1;
    double prev_t = t0, prev_f = 0, prev_uvw[3] = {0.5, 0.5, 0.5};
    const long n = (long)ceil((t1 - t0) / step);
    for (long i = 0; i <= n; ++i) {
        const double t = fmin(t0 + (double)i * step, t1);
        sample cur;
        sample_at(cells, o, d, t, prev_cell, prev_uvw, &cur);
        sample pts[2];
        int np = 0;
        if (i > 0 && cur.in != prev_in) {
            double a = prev_t, b = t; /* a: state of prev, b: state of cur */
            sample edge = {0};
            for (int it = 0; it < 60 && b - a > 1e-10 * diag; ++it) {
                sample m;
                const double mt = 0.5 * (a + b);
                sample_at(cells, o, d, mt, prev_in ? prev_cell : cur.cell, prev_in ? prev_uvw : cur.uvw, &m);
                if (m.in == prev_in)
                    a = mt;
                else
                    b = mt;
                if (m.in)
                    edge = m;
            }
            if (edge.in)
                pts[np++] = edge;
        }
        pts[np++] = cur;
        for (int k = 0; k < np; ++k) {
            const sample *q = &pts[k];
            if (q->in && prev_in && (q->v - iso > 0) != (prev_f > 0)) {
                bisect(cells, o, d, iso, diag, prev_t, prev_f, prev_cell, prev_uvw, q->t, &t_hits[found],
                       &cell_hits[found]);
                if (++found == max_hits)
                    return found;
            }
            prev_in = q->in, prev_t = q->t;
            if (q->in) {
                prev_f = q->v - iso, prev_cell = q->cell;
                memcpy(prev_uvw, q->uvw, sizeof prev_uvw);
            } else {
                prev_cell = -1;
            }
        }
    }
    return found;
}

int sc_volume_iso_reference(const sc_volume_cells *cells, const double o[3], const double d[3], double iso,
                            const sc_iso_reference_desc *desc, double *t_hit, int *cell_hit)
{
    return sc_volume_iso_reference_all(cells, o, d, iso, desc, t_hit, cell_hit, 1);
}
