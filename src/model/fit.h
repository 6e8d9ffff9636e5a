/* Approximation tools the importers need where the source has no exact NURBS form:
 * fitting a B-spline curve to a function within a tolerance, point inversion on a surface,
 * parameter-space trim curves from model-space ones, and offset surfaces.
 * Every result reports the maximal deviation it measured (dense sampling), so callers can state
 * the tolerance they met. */
#ifndef SC_MODEL_FIT_H
#define SC_MODEL_FIT_H

#include "math/nurbs.h"

/* A curve given as a function: writes dim values for parameter t. */
typedef void (*sc_curve_fn)(void *ctx, double t, double *out);

/* Fits a non-rational B-spline of the given degree to f over [t0,t1] (the fitted curve is
 * parametrised over the same interval), refining knots until the sampled maximal deviation is
 * <= tol or max_ctrl control points are reached. End points are interpolated exactly.
 * Returns SC_ERR_INVALID if tol cannot be met (max_err then tells what was reached). */
sc_status sc_fit_curve(sc_curve_fn f, void *ctx, int dim, double t0, double t1, int degree, double tol,
                       int max_ctrl, sc_nurbs_curve *out, double *max_err, sc_error *err);

/* Closest point on the surface to p: Newton iteration from `guess` (or from the best point of
 * a coarse grid when guess is NULL), clamped to the domain. Writes uv and the distance. */
sc_status sc_surface_invert(const sc_nurbs_surface *s, const double p[3], const double *guess, double uv[2],
                            double *dist);

/* Parameter-space trim curve of a model-space curve c3 (dim 3) lying on surface s: point
 * inversion along the curve, continuation from the previous parameter, then sc_fit_curve within
 * tol (model units, measured as the 3D distance between S(pcurve(t)) and c3(t)). Handles seams
 * of closed surfaces by unwrapping consecutive parameters. */
sc_status sc_pcurve_fit(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, double tol,
                        sc_nurbs_curve *out2d, double *max_err, sc_error *err);

/* Offset surface S(u,v) + d * N(u,v) (IGES 140) as a fitted B-spline surface over the same
 * domain, within tol (model units). */
sc_status sc_offset_surface_fit(const sc_nurbs_surface *base, double d, double tol, sc_nurbs_surface *out,
                                double *max_err, sc_error *err);

#endif
