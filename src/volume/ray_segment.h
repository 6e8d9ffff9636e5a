/* Ray-segment classification with adjacency (thesis §4.6.4): which cell the part of a ray
 * between two consecutive face hits lies in.
 *
 * Every hit says, from the face's adjacency, which cell the ray is in before and after it: an
 * outer face switches between outside (-1) and its cell, a transition face always leaves one cell
 * for the other (the ray stays inside the model). When the hit after a segment disagrees with the
 * hit before it (a missed or doubled hit, a culled face between non-candidate cells, a ray through
 * an edge), a point evaluation at the segment's midpoint decides between the two candidate cells.
 * C reference of the pass-3 GLSL function of the same name. */
#ifndef SC_VOLUME_RAY_SEGMENT_H
#define SC_VOLUME_RAY_SEGMENT_H

#include "volume/ray_face.h"

typedef struct sc_ray_segment {
    double t0, t1;
    int cell;       /* -1: outside the model (or undecided) */
    double uvw0[3]; /* cell parameters at t0 (initial guess for the first point evaluation) */
} sc_ray_segment;

/* Classifies [a->t, b->t] (a->t <= b->t). Returns 1 if it lies in a cell (seg->cell >= 0).
 * point_evals (may be NULL) counts the midpoint tests. */
int sc_volume_ray_segment(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                          const sc_face_hit *a, const sc_face_hit *b, sc_ray_segment *seg, long *point_evals);

#endif
