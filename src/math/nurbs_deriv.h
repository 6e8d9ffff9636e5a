/* Derivatives of NURBS curves and surfaces up to second order: B-spline basis derivatives
 * (Piegl & Tiller A2.3) combined with the rational quotient rule (P&T eq. 4.8 / 4.20, A4.2 /
 * A4.4) applied to the homogeneous form of the NURBS of thesis eq. 2.5–2.8.
 * Used by point inversion (Newton needs first and second derivatives) and by the offset fit
 * (surface normals). Parameters are clamped to the domain like sc_nurbs_*_eval; at an inner knot
 * the derivative of the span to the right is returned (left at the domain end). */
#ifndef SC_MATH_NURBS_DERIV_H
#define SC_MATH_NURBS_DERIV_H

#include "math/nurbs.h"

/* Highest derivative order these functions compute (larger requests are clamped to it). */
#define SC_NURBS_MAX_DERIV 2

/* ders[k][j] = k-th derivative of N_{span-degree+j}^degree at t, k = 0..n (n <= SC_NURBS_MAX_DERIV);
 * orders above the degree are zero. */
void sc_nurbs_basis_derivs(int span, double t, int degree, const double *knots, int n,
                           double ders[SC_NURBS_MAX_DERIV + 1][SC_MAX_DEGREE + 1]);

/* out[k * dim + d] = d-th coordinate of the k-th derivative C^(k)(t), k = 0..order
 * (order <= SC_NURBS_MAX_DERIV); out holds (order + 1) * dim values. */
void sc_nurbs_curve_derivs(const sc_nurbs_curve *c, double t, int order, double *out);

/* out[k][l] = d^(k+l) S / du^k dv^l at (u,v) for k + l <= order (order <= SC_NURBS_MAX_DERIV);
 * the other entries are left untouched. */
void sc_nurbs_surface_derivs(const sc_nurbs_surface *s, double u, double v, int order,
                             double out[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3]);

#endif
