/* Rational Bézier curves, surfaces and volumes in homogeneous form, evaluated by Horner's method
 * in Bernstein basis (thesis §2.1.4.1, Fig. 2.2) and its adaptation with derivatives
 * (§2.1.4.2, Fig. 2.5, Floater's formula eq. 2.10). De Casteljau is kept as the independent
 * reference the tests compare Horner against.
 *
 * Homogeneous layout: each control point is dim+1 doubles [w*x, w*y, (w*z,) w] — the thesis's
 * pre-transformed form, which is also what the GPU buffers hold (as float). Surfaces and volumes
 * are u fastest, like math/nurbs.h. */
#ifndef SC_MATH_BEZIER_H
#define SC_MATH_BEZIER_H

#include "math/nurbs.h"

#include <stddef.h>

/* One Bézier segment of a NURBS curve: the homogeneous control points and the knot interval of
 * the source curve that it covers (t in [t0,t1] maps to the Bézier parameter (t-t0)/(t1-t0)). */
typedef struct sc_bezier_curve {
    int degree;
    int dim;    /* Euclidean dimension; pw holds (degree+1)*(dim+1) doubles */
    double *pw; /* homogeneous control points */
    double t0, t1;
} sc_bezier_curve;

/* One Bézier patch of a NURBS surface (dim 3, 4 doubles per point) and its domain rectangle. */
typedef struct sc_bezier_surface {
    int degree_u, degree_v;
    double *pw; /* (degree_u+1)*(degree_v+1)*4, u fastest */
    double u0, u1, v0, v1;
} sc_bezier_surface;

/* One Bézier cell of a NURBS volume; dim is the Euclidean dimension (3 geometry, k field). */
typedef struct sc_bezier_volume {
    int degree[3];
    int dim;
    double *pw; /* (d0+1)(d1+1)(d2+1)*(dim+1), index ((k*(d1+1)+j)*(d0+1)+i) */
    double lo[3], hi[3];
} sc_bezier_volume;

void sc_bezier_curve_free(sc_bezier_curve *c);
void sc_bezier_surface_free(sc_bezier_surface *s);
void sc_bezier_volume_free(sc_bezier_volume *v);
/* Free every element of an array returned by sc_nurbs_*_to_bezier, then the array (NULL ok). */
void sc_bezier_curves_free(sc_bezier_curve *arr, int count);
void sc_bezier_surfaces_free(sc_bezier_surface *arr, int count);
void sc_bezier_volumes_free(sc_bezier_volume *arr, int count);

/* --- Raw evaluators on homogeneous arrays (no allocation; t in [0,1]) --------------------- */

/* Horner in Bernstein basis (Fig. 2.2): out = Euclidean point (dim values). */
void sc_bezier_horner(const double *pw, int degree, int dim, double t, double *out);
/* Horner with derivative (Fig. 2.5, eq. 2.10): Euclidean point and dC/dt (dim values each).
 * Degree 1 is handled as well (both auxiliary points are the control points). */
void sc_bezier_horner_deriv(const double *pw, int degree, int dim, double t, double *out, double *dt);
/* Its first half, for evaluators that reduce tensor products themselves (volume/cell_eval.c): the
 * last two de Casteljau points b0 = C[p_0..p_{p-1}](t), b1 = C[p_1..p_p](t) of the homogeneous
 * curve pw[i*stride], i = 0..p, nc components each, by an interleaved Horner pass (Fig. 2.5).
 * p = 0 gives p_0 twice. The point is (1-t) b0 + t b1, the homogeneous derivative p (b1 - b0). */
void sc_bezier_last_two(const double *pw, size_t stride, int p, int nc, double t, double *b0, double *b1);
/* De Casteljau reference: point and derivative from the last two auxiliary points. */
void sc_bezier_decasteljau(const double *pw, int degree, int dim, double t, double *out, double *dt);

/* Surface: point, dS/du, dS/dv (3 values each; du/dv may be NULL). Tensor-product nesting as
 * §2.1.4.2 describes: Horner over rows, then the derivative adaptation in the other direction.
 * u, v are the patch's own parameters in [0,1] and the derivatives are taken with respect to
 * them; for the source surface's parameters divide by (u1-u0) resp. (v1-v0). */
void sc_bezier_surface_eval(const sc_bezier_surface *s, double u, double v, double *out, double *du,
                            double *dv);
/* Volume: point (dim values) and the dim x 3 Jacobian d/du,d/dv,d/dw (jac may be NULL),
 * jac[c*3 + d] = d out[c] / d uvw[d]. uvw are the cell's own parameters in [0,1] (derivatives
 * likewise; divide column d by hi[d]-lo[d] for the source volume's parameters).
 * The raw evaluators write NaN when degree or dim is outside [1, SC_MAX_DEGREE] / [1, SC_MAX_DIM]. */
void sc_bezier_volume_eval(const sc_bezier_volume *v, const double uvw[3], double *out, double *jac);

/* --- Knot insertion and Bézier extraction ------------------------------------------------ */

/* Inserts knot t r times (Boehm / Piegl & Tiller A5.1) into a copy: dst gets the refined curve.
 * dst must be uninitialised or freed, or equal to src (then src is replaced). SC_ERR_INVALID for
 * an invalid curve, r < 0, t outside the domain, or a resulting multiplicity above the degree
 * (r = 0 always succeeds with a copy). */
sc_status sc_nurbs_curve_insert_knot(const sc_nurbs_curve *src, double t, int r, sc_nurbs_curve *dst);
/* Raw single Boehm insertion of x into the closed span [knots[span], knots[span+1]] (non-empty,
 * degree <= span < n_ctrl) of a B-spline whose n_ctrl points are `stride` doubles each (any
 * linear data: homogeneous points, whole rows of a grid). pts must have room for n_ctrl+1 points
 * and knots for n_ctrl+degree+2 values; the new knot lands at index span+1. No checks. */
void sc_knot_insert_once(double *pts, size_t stride, double *knots, int n_ctrl, int degree, int span,
                         double x);

/* Complete Bézier extraction by knot insertion (every interior knot raised to multiplicity
 * degree); one segment per non-empty knot span, in increasing t. *out is allocated. */
sc_status sc_nurbs_curve_to_bezier(const sc_nurbs_curve *c, sc_bezier_curve **out, int *count);
/* Patches ordered v-major (all u spans of the first v span first). */
sc_status sc_nurbs_surface_to_bezier(const sc_nurbs_surface *s, sc_bezier_surface **out, int *count);
/* Cells ordered w, v, u (u fastest). */
sc_status sc_nurbs_volume_to_bezier(const sc_nurbs_volume *v, sc_bezier_volume **out, int *count);

/* Splits a Bézier curve at parameter t in (0,1) into left and right halves (de Casteljau);
 * left/right pw arrays are allocated, t0/t1 are mapped. */
sc_status sc_bezier_curve_split(const sc_bezier_curve *c, double t, sc_bezier_curve *left,
                                sc_bezier_curve *right);

#endif
