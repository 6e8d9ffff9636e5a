/* Ray-segment classification with adjacency (thesis §4.6.4). */
#include "volume/ray_segment.h"

#include <string.h>

/* Parameters of hit h in `cell` (one of the hit face's two cells), else the cell centre. */
static void hit_uvw(const sc_volume_faces *faces, const sc_face_hit *h, int cell, double uvw[3])
{
    const sc_volume_face *f = &faces->faces[h->face];
    if (cell == f->cell)
        memcpy(uvw, h->uvw, 3 * sizeof(double));
    else if (cell == f->neighbor)
        sc_volume_face_neighbor_uvw(f, h->uvw, uvw);
    else
        uvw[0] = uvw[1] = uvw[2] = 0.5;
}

int sc_volume_ray_segment(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                          const sc_face_hit *a, const sc_face_hit *b, sc_ray_segment *seg, long *point_evals)
{
    seg->t0 = a->t, seg->t1 = b->t, seg->cell = -1;
    if (!(b->t > a->t))
        return 0;
    int cell = a->cell_after;
    if (a->cell_after != b->cell_before) {
        cell = -1;
        const int cand[2] = {a->cell_after, b->cell_before};
        for (int k = 0; k < 2 && cell < 0; ++k) {
            if (cand[k] < 0)
                continue;
            double guess[3];
            hit_uvw(faces, k == 0 ? a : b, cand[k], guess);
            sc_point_eval pe;
            const sc_volume_cell *c = &cells->cells[cand[k]];
            const sc_point_eval_desc pd = {.eps = 1e-11 * c->size, .inside_tol = 1e-7};
            if (point_evals)
                ++*point_evals;
            if (sc_volume_point_eval(&c->geom, fr, 0.5 * (a->t + b->t), guess, &pd, &pe) && pe.inside)
                cell = cand[k];
        }
    }
    if (cell < 0)
        return 0;
    seg->cell = cell;
    hit_uvw(faces, a, cell, seg->uvw0);
    return 1;
}
