/* World boxes that enclose the isosurfaces of a cell (thesis ch. 4: the convex hull property of
 * §4.4, applied to subcells). A rational Bézier cell with positive weights lies in the convex
 * hull of its Euclidean control points, and its field takes values between the least and the
 * greatest field coefficient; both hold for every subcell cut out by de Casteljau subdivision.
 * So splitting a cell recursively and keeping the subcells whose field range contains an
 * isovalue leaves boxes (the control points' AABBs) whose union contains every point of the
 * cell where the field equals that isovalue. A ray that meets none of them cannot hit the
 * isosurface in this cell: no root isolation is needed to know it misses. */
#ifndef SC_VOLUME_ISO_BOXES_H
#define SC_VOLUME_ISO_BOXES_H

#include "volume/cells.h"

typedef void (*sc_iso_box_fn)(void *user, const sc_box3 *box);

typedef struct sc_iso_boxes_desc {
    const double *iso; /* n_iso isovalues */
    int n_iso;
    double min_size; /* world units: a subcell whose box diagonal is at most this is not split */
    int max_depth;   /* most binary splits from the cell (0 = 18) */
} sc_iso_boxes_desc;

/* Calls fn for the boxes of cell c (each split along the parametric direction in which the
 * control net is longest, at its middle). Returns the number of boxes, 0 when no subcell can
 * hold an isovalue, -1 when a weight is not positive (the hull property fails: the caller must
 * treat the whole view as a candidate) or on out of memory. */
long sc_volume_iso_boxes(const sc_volume_cell *c, const sc_iso_boxes_desc *desc, sc_iso_box_fn fn,
                         void *user);

#endif
