/* Exact rational NURBS of conics and surfaces of revolution (thesis §2.1.2: circles and
 * surfaces of revolution are rational quadratics), shared by the importers' analytic entities
 * (IGES 100/104/120, STEP CIRCLE, ELLIPSE, PARABOLA, HYPERBOLA,
 * CYLINDRICAL/CONICAL/SPHERICAL/TOROIDAL_SURFACE, SURFACE_OF_REVOLUTION). */
#ifndef SC_MATH_NURBS_CONIC_H
#define SC_MATH_NURBS_CONIC_H

#include "math/nurbs.h"

/* Elliptic arc centre + rx cos(a) ex + ry sin(a) ey for a in [a0, a1] (a1 > a0, sweep at most
 * 2 pi + 1e-9): n_seg = ceil(sweep / (pi/2)) rational quadratic segments of equal sweep with
 * middle weight cos(step/2), knots a0, a0 + step, ..., a1 (so the domain is the angle range;
 * the parameter is not the angle inside a segment). rx = ry gives a circle. *n_seg (may be
 * NULL) receives the segment count. SC_ERR_INVALID for a bad range; SC_ERR_NOMEM. */
sc_status sc_nurbs_arc(const double centre[3], const double ex[3], const double ey[3], double rx, double ry,
                       double a0, double a1, sc_nurbs_curve *out, int *n_seg);

/* Parabola centre + a (t^2 ex + 2 t ey) for t in [t0, t1] (STEP PARABOLA, a = focal distance):
 * one polynomial quadratic Bézier with knots t0, t1, so its parameter is t exactly.
 * SC_ERR_INVALID for t1 <= t0 or a non-finite range; SC_ERR_NOMEM. */
sc_status sc_nurbs_parabola(const double centre[3], const double ex[3], const double ey[3], double a,
                            double t0, double t1, sc_nurbs_curve *out);

/* Hyperbola branch centre + a cosh(t) ex + b sinh(t) ey for t in [t0, t1] (STEP HYPERBOLA):
 * rational quadratic segments of at most 1 in t, the hyperbolic counterpart of the circle's
 * (middle point (cosh m, sinh m) / cosh h at the tangents' intersection, weight cosh h, for a
 * segment m - h .. m + h), knots at the segment ends (the parameter is t there, not inside).
 * SC_ERR_INVALID for t1 <= t0 or a non-finite range; SC_ERR_NOMEM. */
sc_status sc_nurbs_hyperbola(const double centre[3], const double ex[3], const double ey[3], double a,
                             double b, double t0, double t1, sc_nurbs_curve *out);

/* Surface of revolution of profile (dim 3) about the axis through axis_pt with unit direction
 * axis_dir, by the angle range [a0, a1] (as sc_nurbs_arc, the angle measured from the
 * profile's own position). angle_in_u = 1: u is the angle (STEP's convention, normal = dS/du x
 * dS/dv points away from the axis for a profile running along +axis at positive distance);
 * 0: u is the profile parameter, v the angle (IGES 120). Exact: each profile control point
 * sweeps its own rational arc. */
sc_status sc_nurbs_revolve(const sc_nurbs_curve *profile, const double axis_pt[3], const double axis_dir[3],
                           double a0, double a1, int angle_in_u, sc_nurbs_surface *out);

#endif
