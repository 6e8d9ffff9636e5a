/* Attribute-range bins of transition faces (thesis §4.6.1.1). */
#include "volume/bins.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdlib.h>

/* Bins [first, last] that cell range [a, b] overlaps (closed intervals, so a bin boundary value
 * lands in both neighbours and sc_volume_bins_find may pick either). */
static void bin_span(const sc_volume_bins *b, double a, double c, int *first, int *last)
{
    const double w = (b->hi - b->lo) / b->n_bins;
    if (!(w > 0)) {
        *first = 0, *last = b->n_bins - 1;
        return;
    }
    int f = (int)floor((a - b->lo) / w), l = (int)floor((c - b->lo) / w);
    /* A range ending exactly on a boundary also touches the bin below it. */
    if (f > 0 && b->lo + f * w >= a)
        --f;
    f = f < 0 ? 0 : f >= b->n_bins ? b->n_bins - 1 : f;
    l = l < 0 ? 0 : l >= b->n_bins ? b->n_bins - 1 : l;
    *first = f, *last = l;
}

sc_status sc_volume_bins_build(const sc_volume_cells *cells, const sc_volume_faces *faces, int n_bins,
                               sc_volume_bins **out, sc_error *err)
{
    if (!cells || !faces || !out || n_bins < 1 || n_bins > (1 << 20))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_volume_bins_build: bad arguments (%d bins)",
                            n_bins);
    *out = NULL;
    sc_volume_bins *b = sc_calloc(1, sizeof *b);
    if (!b)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for bins");
    b->n_bins = n_bins, b->lo = cells->attr_min, b->hi = cells->attr_max;
    if (!(b->lo <= b->hi))
        b->lo = b->hi = 0;
    b->offset = sc_calloc((size_t)n_bins + 1, sizeof *b->offset);
    b->outer_ids = sc_calloc((size_t)faces->n_faces + 1, sizeof *b->outer_ids);
    /* Two passes (count, fill) so the bins are one contiguous array, as uploaded to the GPU. */
    for (int pass = 0; pass < 2 && b->offset && b->outer_ids; ++pass) {
        int *fill = pass ? sc_calloc((size_t)n_bins, sizeof *fill) : NULL;
        if (pass && !fill)
            break;
        for (int i = 0; i < faces->n_faces; ++i) {
            const sc_volume_face *f = &faces->faces[i];
            if (f->neighbor < 0) {
                if (pass)
                    b->outer_ids[b->n_outer++] = i;
                continue;
            }
            const sc_volume_cell *ca = &cells->cells[f->cell], *cb = &cells->cells[f->neighbor];
            int a0, a1, b0, b1;
            bin_span(b, ca->attr_min, ca->attr_max, &a0, &a1);
            bin_span(b, cb->attr_min, cb->attr_max, &b0, &b1);
            for (int k = 0; k < n_bins; ++k) {
                if (!((k >= a0 && k <= a1) || (k >= b0 && k <= b1)))
                    continue;
                if (pass)
                    b->face_ids[b->offset[k] + fill[k]++] = i;
                else
                    ++b->offset[k + 1];
            }
        }
        if (!pass) {
            for (int k = 0; k < n_bins; ++k)
                b->offset[k + 1] += b->offset[k];
            b->face_ids = sc_calloc((size_t)b->offset[n_bins] + 1, sizeof *b->face_ids);
            if (!b->face_ids)
                break;
        }
        free(fill);
        if (pass) {
            *out = b;
            return SC_OK;
        }
    }
    sc_volume_bins_destroy(b);
    return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %d bins", n_bins);
}

void sc_volume_bins_destroy(sc_volume_bins *b)
{
    if (!b)
        return;
    free(b->offset), free(b->face_ids), free(b->outer_ids);
    free(b);
}

int sc_volume_bins_find(const sc_volume_bins *b, double iso)
{
    if (!(iso >= b->lo && iso <= b->hi))
        return -1;
    const double w = (b->hi - b->lo) / b->n_bins;
    int k = w > 0 ? (int)floor((iso - b->lo) / w) : 0;
    return k >= b->n_bins ? b->n_bins - 1 : k < 0 ? 0 : k;
}
