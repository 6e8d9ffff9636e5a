/* Attribute-range bins (thesis §4.6.1.1): the model's attribute range is split into n equal
 * subranges; bin k lists every transition face with an associated cell whose attribute bounds
 * overlap subrange k. For an isovalue, pass 1 draws the faces of the one bin containing it plus all
 * outer faces, instead of testing every face's bounds in the geometry stage. */
#ifndef SC_VOLUME_BINS_H
#define SC_VOLUME_BINS_H

#include "volume/faces.h"

typedef struct sc_volume_bins {
    int n_bins;
    double lo, hi;  /* attribute range covered; bin k = [lo + k*w, lo + (k+1)*w], w = (hi-lo)/n */
    int *offset;    /* n_bins + 1: faces of bin k are face_ids[offset[k] .. offset[k+1]) */
    int *face_ids;  /* transition faces, ascending within each bin */
    int *outer_ids; /* outer faces, always drawn */
    int n_outer;
} sc_volume_bins;

/* n_bins >= 1. */
sc_status sc_volume_bins_build(const sc_volume_cells *cells, const sc_volume_faces *faces, int n_bins,
                               sc_volume_bins **out, sc_error *err);
void sc_volume_bins_destroy(sc_volume_bins *b);
/* Bin holding isovalue iso (the last bin includes hi), -1 if iso is outside [lo, hi]. */
int sc_volume_bins_find(const sc_volume_bins *b, double iso);

#endif
