/* Restricting a NURBS to a sub-range of its domain (IGES 126's V0, V1 and 128's U0..V1: the
 * entity is only that part of the spline). The range ends are raised to multiplicity degree by
 * Boehm insertion, which keeps the shape, and the control points outside them are dropped, so
 * the result is exactly the original over the sub-range, with the same parameterisation. */
#ifndef SC_MATH_NURBS_RESTRICT_H
#define SC_MATH_NURBS_RESTRICT_H

#include "math/nurbs.h"

/* Restricts c in place to [a, b] intersected with its domain (nothing to do when that is the
 * whole domain). SC_ERR_INVALID when b <= a or c is invalid; SC_ERR_NOMEM; c is unchanged then. */
sc_status sc_nurbs_curve_restrict(sc_nurbs_curve *c, double a, double b);
/* The same for a surface over [u0, u1] x [v0, v1], direction by direction (row by row). */
sc_status sc_nurbs_surface_restrict(sc_nurbs_surface *s, double u0, double u1, double v0, double v1);

#endif
