/* Pass 3 for one ray: face hits, segment classification, isosurface search (thesis Fig. 4.3). */
#include "volume/raycast_cpu.h"

#include "volume/cell_eval.h"
#include "volume/ray_intervals.h"

#include <math.h>
#include <string.h>

typedef struct ray_state {
    sc_face_hit hits[SC_RAYCAST_MAX_FACE_HITS];
    int n_hits;
    int next; /* hits[next-1] .. are the segment start still to process */
} ray_state;

static void insert_hit(ray_state *s, const sc_face_hit *h, double pixel)
{
    for (int i = 0; i < s->n_hits; ++i)
        if (s->hits[i].face == h->face && fabs(s->hits[i].t - h->t) <= 1e-3 * pixel)
            return;
    if (s->n_hits >= SC_RAYCAST_MAX_FACE_HITS)
        return;
    int at = s->n_hits++;
    while (at > s->next && s->hits[at - 1].t > h->t) {
        s->hits[at] = s->hits[at - 1];
        --at;
    }
    s->hits[at] = *h;
}

static void add_transparent(sc_raycast_result *res, const sc_iso_hit *h, int layer, int face)
{
    if (res->n_transparent >= SC_RAYCAST_MAX_LAYERS)
        return;
    int at = res->n_transparent++;
    while (at > 0 && res->transparent[at - 1].t > h->t) {
        res->transparent[at] = res->transparent[at - 1];
        res->transparent_layer[at] = res->transparent_layer[at - 1];
        res->transparent_face[at] = res->transparent_face[at - 1];
        --at;
    }
    res->transparent[at] = *h;
    res->transparent_layer[at] = layer;
    res->transparent_face[at] = face;
}

void sc_volume_boundary_hit(const sc_volume_cells *cells, const sc_volume_faces *faces,
                            const sc_ray_frame *fr, const sc_face_hit *b, sc_iso_hit *out)
{
    const sc_volume_face *f = &faces->faces[b->face];
    const sc_volume_cell *c = &cells->cells[f->cell];
    double x[3], jac[9], grad[3];
    sc_volume_bezier_eval(&c->geom, b->uvw, x, jac);
    /* The face's tangents are the Jacobian columns of the two directions other than its own. */
    const int dir = f->side >> 1, ia = dir == 0 ? 1 : 0, ib = dir == 2 ? 1 : 2;
    const double ta[3] = {jac[ia], jac[3 + ia], jac[6 + ia]}, tb[3] = {jac[ib], jac[3 + ib], jac[6 + ib]};
    double n[3] = {ta[1] * tb[2] - ta[2] * tb[1], ta[2] * tb[0] - ta[0] * tb[2],
                   ta[0] * tb[1] - ta[1] * tb[0]};
    const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k)
        n[k] = len > 0 ? n[k] / len : -fr->d[k];
    const double s = n[0] * fr->d[0] + n[1] * fr->d[1] + n[2] * fr->d[2] > 0 ? -1 : 1;
    out->t = b->t, out->cell = f->cell;
    out->value = sc_volume_cell_attr(c, b->uvw, grad);
    for (int k = 0; k < 3; ++k)
        out->uvw[k] = b->uvw[k], out->normal[k] = s * n[k];
}

/* Processes the segments whose end hit lies before `limit`; returns 1 when an opaque hit ends the ray. */
static int process(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                   const sc_raycast_desc *desc, ray_state *s, double limit, sc_raycast_result *res)
{
    const sc_iso_desc idesc = {.t_min = desc->pixel, .t_max = desc->t_max, .step = desc->equidistant_step};
    for (; s->next < s->n_hits && s->hits[s->next].t < limit; ++s->next) {
        const sc_face_hit *b = &s->hits[s->next];
        if (b->cell_before < 0 && b->entering && faces->faces[b->face].neighbor < 0 &&
            !(res->boundary_t < INFINITY)) {
            res->boundary_t = b->t;
            if (desc->boundary != SC_RAYCAST_BOUNDARY_OFF) {
                sc_iso_hit bh;
                sc_volume_boundary_hit(cells, faces, fr, b, &bh);
                if (desc->boundary == SC_RAYCAST_BOUNDARY_OPAQUE) {
                    res->hit = 1, res->opaque_kind = 2, res->opaque = bh, res->opaque_face = b->face;
                    ++s->next;
                    return 1;
                }
                add_transparent(res, &bh, -1, b->face);
            }
        }
        if (s->next == 0)
            continue;
        sc_ray_segment seg;
        if (!sc_volume_ray_segment(cells, faces, fr, &s->hits[s->next - 1], b, &seg, &res->point_evals))
            continue;
        const sc_volume_cell *cell = &cells->cells[seg.cell];
        double best = INFINITY;
        for (int l = 0; l < desc->n_layers; ++l) {
            const double iso = desc->layers[l].value;
            if (iso < cell->attr_min || iso > cell->attr_max)
                continue; /* the cell cannot contain this isosurface */
            sc_iso_hit hits[SC_RAYCAST_MAX_LAYERS];
            sc_iso_stats st = {0};
            const int max = desc->layers[l].opaque ? 1 : SC_RAYCAST_MAX_LAYERS;
            const int n = desc->iso_method == SC_ISO_EQUIDISTANT
                              ? sc_volume_iso_search_equidistant(cell, fr, &seg, iso, &idesc, hits, max, &st)
                              : sc_volume_iso_search(cell, fr, &seg, iso, &idesc, hits, max, &st);
            res->point_evals += st.point_evals, res->iso_point_evals += st.point_evals;
            res->iso_bisect_evals += st.bisect_evals;
            for (int k = 0; k < n; ++k) {
                if (desc->layers[l].opaque) {
                    if (hits[k].t < best)
                        best = hits[k].t, res->opaque = hits[k];
                } else {
                    add_transparent(res, &hits[k], l, -1);
                }
            }
        }
        if (best < INFINITY) {
            res->hit = 1, res->opaque_kind = 1, res->opaque_face = -1;
            /* Transparent layers behind the opaque one are not seen. */
            while (res->n_transparent > 0 && res->transparent[res->n_transparent - 1].t > best)
                --res->n_transparent;
            return 1;
        }
    }
    return 0;
}

int sc_volume_raycast_cpu(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                          const sc_face_interval *intervals, int n_intervals, const sc_raycast_desc *desc,
                          sc_raycast_result *res)
{
    memset(res, 0, sizeof *res);
    res->boundary_t = INFINITY;
    res->opaque_face = -1;
    ray_state s;
    memset(&s, 0, sizeof s);
    const sc_ray_face_desc fdesc = {.pixel = desc->pixel};
    for (int i = 0; i < n_intervals; ++i) {
        /* Hits in front of this interval's entry are final (face hits lie inside their hull). */
        if (process(cells, faces, fr, desc, &s, intervals[i].t0, res))
            return 1;
        sc_face_hit hits[SC_RAYCAST_MAX_FACE_HITS];
        sc_ray_face_stats st = {0};
        const int n = desc->face_method == SC_FACE_TWO_HITS
                          ? sc_volume_ray_face_two(cells, faces, fr, &intervals[i], &fdesc, hits,
                                                   SC_RAYCAST_MAX_FACE_HITS, &st)
                          : sc_volume_ray_face(cells, faces, fr, &intervals[i], &fdesc, hits,
                                               SC_RAYCAST_MAX_FACE_HITS, &st);
        res->point_evals += st.point_evals;
        res->n_face_hits += n;
        for (int k = 0; k < n; ++k)
            insert_hit(&s, &hits[k], desc->pixel);
    }
    return process(cells, faces, fr, desc, &s, INFINITY, res);
}

double sc_volume_raycast_first_hit(const sc_volume_cells *cells, const sc_volume_faces *faces,
                                   const sc_volume_hull *hulls, const sc_ray_frame *fr, double iso,
                                   double pixel, sc_face_method face_method, sc_iso_method iso_method,
                                   sc_raycast_result *res)
{
    sc_face_interval iv[SC_RAYCAST_MAX_INTERVALS];
    const int n =
        sc_volume_ray_intervals(cells, faces, hulls, fr, &iso, 1, iv, SC_RAYCAST_MAX_INTERVALS, NULL);
    const sc_iso_layer layer = {.value = iso, .opaque = 1};
    const sc_raycast_desc d = {.pixel = pixel,
                               .layers = &layer,
                               .n_layers = 1,
                               .face_method = face_method,
                               .iso_method = iso_method};
    sc_raycast_result local;
    sc_raycast_result *r = res ? res : &local;
    sc_volume_raycast_cpu(cells, faces, fr, iv, n, &d, r);
    return r->hit ? r->opaque.t : INFINITY;
}
