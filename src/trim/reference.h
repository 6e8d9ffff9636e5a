/* Brute-force even-odd classifier for tests: works on the face's NURBS trim curves directly
 * (their Bézier pieces), independent of segment.c, curve sets and the kd-tree, so that a test
 * comparing the two can catch an error in any of them.
 *
 * Crossings are counted with the half-open convention of segment.h by recursive subdivision of
 * each piece's control polygon: a piece whose convex hull lies entirely right of p contributes
 * (v_start <= p.v) != (v_end <= p.v) crossings mod 2 (the half-open counts of its monotone
 * parts telescope to that); one entirely left, above or below contributes nothing; otherwise it
 * is halved until it is tiny and then decided by its chord. */
#ifndef SC_TRIM_REFERENCE_H
#define SC_TRIM_REFERENCE_H

#include "model/model.h"

typedef struct sc_trim_reference {
    int n_pieces;
    sc_bezier_curve *pieces; /* every Bézier piece of every trim curve, homogeneous dim 2 */
    double size;             /* diagonal of the control points' box: the domain size */
} sc_trim_reference;

sc_status sc_trim_reference_build(const sc_face *face, sc_trim_reference *ref, sc_error *err);
void sc_trim_reference_free(sc_trim_reference *ref);
/* 1 inside (odd number of +u ray crossings), 0 outside. */
int sc_trim_reference_classify(const sc_trim_reference *ref, sc_vec2 p);
/* Distance from p to the nearest trim curve, by branch and bound over subdivided hull boxes:
 * an upper bound within 1e-4 relative (or 1e-10 of the domain size) of the true distance. */
double sc_trim_reference_distance(const sc_trim_reference *ref, sc_vec2 p);

#endif
