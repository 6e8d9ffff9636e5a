/* Ruled surfaces between two NURBS curves (IGES 118), exactly: both curves are brought to one
 * degree and one knot vector (knots inserted, Bézier segments degree-elevated) and joined by
 * lines. */
#ifndef SC_MATH_NURBS_RULED_H
#define SC_MATH_NURBS_RULED_H

#include "math/nurbs.h"

/* S(u, v) = (1 - v) a(u) + v b(t(u)), v in [0, 1], u over a's domain, t the affine map of a's
 * domain onto b's (dim 3 both). The surface has degree max(a, b) in u and 1 in v. The blend of
 * homogeneous points is the Euclidean blend only where the two compatible curves have the
 * same weights (up to a common factor): otherwise SC_ERR_UNSUPPORTED. SC_ERR_INVALID for an
 * invalid curve, SC_ERR_NOMEM. */
sc_status sc_nurbs_ruled(const sc_nurbs_curve *a, const sc_nurbs_curve *b, sc_nurbs_surface *out);

#endif
