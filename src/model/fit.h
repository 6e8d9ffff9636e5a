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
 * Returns SC_ERR_INVALID if tol cannot be met (max_err then tells what was reached) or f returns
 * a non-finite value; out is left empty (zeroed) on any failure. The deviation is the Euclidean
 * distance in dim dimensions, measured on SC_FIT_CHECK_FACTOR (10) times as many points per knot
 * span as the least-squares fit used. */
sc_status sc_fit_curve(sc_curve_fn f, void *ctx, int dim, double t0, double t1, int degree, double tol,
                       int max_ctrl, sc_nurbs_curve *out, double *max_err, sc_error *err);

/* sc_fit_curve starting from given inner breakpoints breaks_t[0..n_breaks-1] (increasing, inside
 * (t0,t1)) with multiplicities mult[i] in 1..degree, which the result keeps: a kink of f at a
 * known parameter then costs no refinement (pcurves of polylines and composite curves). */
sc_status sc_fit_curve_breaks(sc_curve_fn f, void *ctx, int dim, double t0, double t1, int degree,
                              const double *breaks_t, const int *mult, int n_breaks, double tol, int max_ctrl,
                              sc_nurbs_curve *out, double *max_err, sc_error *err);

/* The deviation of a fitted value `got` from the function's value `want` at t, where the
 * tolerance is not a Euclidean distance in the fitted coordinates (a pcurve's tolerance is the
 * distance of the two surface points in model space). */
typedef double (*sc_fit_metric)(void *ctx, double t, const double *want, const double *got);

/* sc_fit_curve_breaks measuring the deviation with metric (NULL: Euclidean); f and metric share
 * ctx. The spans refined are the ones where metric exceeds tol. */
sc_status sc_fit_curve_metric(sc_curve_fn f, sc_fit_metric metric, void *ctx, int dim, double t0, double t1,
                              int degree, const double *breaks_t, const int *mult, int n_breaks, double tol,
                              int max_ctrl, sc_nurbs_curve *out, double *max_err, sc_error *err);

/* Closest point on the surface to p: Newton iteration from `guess` (or from the best point of
 * a coarse grid when guess is NULL), clamped to the domain (wrapped across a seam). Writes uv and
 * the distance. s must be valid (sc_nurbs_surface_validate); SC_ERR_INVALID for a non-finite p
 * or guess. A local minimum: with a guess, the one Newton reaches from it. */
sc_status sc_surface_invert(const sc_nurbs_surface *s, const double p[3], const double *guess, double uv[2],
                            double *dist);

/* Seams and poles of a surface, from its boundary rows of control points (clamped knot vectors)
 * or from sampled boundary curves (unclamped ones). Point inversion wraps across a seam instead
 * of clamping; pcurves unwrap across it and treat the free parameter at a pole specially. */
typedef struct sc_surface_topology {
    int closed[2];     /* closed[0]: S(u0,v) = S(u1,v) for all v (seam in u); closed[1]: same in v */
    int degenerate[4]; /* edges u=u0, u=u1, v=v0, v=v1 collapsed to a single point (a pole) */
    double pole[4][3]; /* that point, for each degenerate edge */
    double eps;        /* model-space tolerance the comparisons used (relative to the net's size) */
} sc_surface_topology;
void sc_surface_detect_topology(const sc_nurbs_surface *s, sc_surface_topology *out);

/* sc_surface_invert with the topology already known (it is otherwise detected per call). */
sc_status sc_surface_invert_topo(const sc_nurbs_surface *s, const sc_surface_topology *topo,
                                 const double p[3], const double *guess, double uv[2], double *dist);

/* Parameter-space trim curve of a model-space curve c3 (dim 3) lying on surface s: point
 * inversion along the curve, continuation from the previous parameter, then sc_fit_curve_breaks
 * (breakpoints at c3's knots below C2 and where the curve crosses the surface's knot lines below
 * C2) within tol (model units, measured as the 3D distance between S(pcurve(t)) and c3(t)). Handles seams
 * of closed surfaces by unwrapping consecutive parameters, so the result is continuous and may
 * leave the domain by less than one period across a seam (shifted by whole periods so that its
 * parameter range is as centred in the domain as possible; a consumer that needs the domain
 * wraps u or v modulo the period, or splits the curve at the seam). A curve running along the
 * seam itself gets the side (u0 or u1) the first inversion found; a loop builder that needs
 * the other one shifts it by one period. At a pole the free
 * parameter is interpolated from the neighbouring samples. The pcurve is cubic, parametrised
 * over c3's domain. SC_ERR_INVALID when c3 is farther than tol from s, or tol cannot be met. */
sc_status sc_pcurve_fit(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, double tol,
                        sc_nurbs_curve *out2d, double *max_err, sc_error *err);

/* sc_pcurve_fit at tol, or where tol cannot be met, at looser tolerances up to loosest: each
 * try starts where the last got stuck (10 x its tolerance, or twice the deviation it reached),
 * at most 4 more. The inverted samples are kept from one try to the next (a continuation that
 * meets the looser tolerance is what a fit from scratch would use), so a loosened try costs
 * the samples it adds. Writes the tolerance met to tol_met (INFINITY on failure); err and
 * max_err are those of the last try. */
sc_status sc_pcurve_fit_loosened(const sc_nurbs_surface *s, const sc_nurbs_curve *c3, double tol,
                                 double loosest, sc_nurbs_curve *out2d, double *max_err, double *tol_met,
                                 sc_error *err);

/* Offset surface S(u,v) + d * N(u,v) (IGES 140) as a fitted B-spline surface over the same
 * domain, within tol (model units). N = dS/du x dS/dv normalised (IGES 140's sense; flip d for
 * a reversed face); where it vanishes (a pole) the normal of a neighbouring point is used.
 * Bicubic (or of the base degree if higher), knots refined from the base's breakpoints.
 * max_err is measured on a grid 4x denser per direction than the fit samples (on failure it
 * may be the largest error of the one-directional row/column fits, a lower estimate). */
sc_status sc_offset_surface_fit(const sc_nurbs_surface *base, double d, double tol, sc_nurbs_surface *out,
                                double *max_err, sc_error *err);

#endif
