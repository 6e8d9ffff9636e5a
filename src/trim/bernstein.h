/* Allocation-free Bernstein-form helpers the trim preprocessing needs beyond math/bezier.h:
 * de Casteljau subdivision of k-component coefficient arrays on caller buffers (used for the
 * scalar derivative-numerator polynomials of segment.c and for the homogeneous control points
 * of the brute-force reference), and the Bernstein form of the numerator of a rational
 * derivative. Degrees are bounded by 2*SC_MAX_DEGREE (products of two curves). */
#ifndef SC_TRIM_BERNSTEIN_H
#define SC_TRIM_BERNSTEIN_H

#include "math/nurbs.h"

#define SC_BERNSTEIN_MAX_DEGREE (2 * SC_MAX_DEGREE)

/* Splits the degree-n polynomial with coefficients c (n+1 points of k doubles each) at t into
 * left (on [0,t]) and right (on [t,1]); left/right hold (n+1)*k doubles and may not alias c. */
void sc_bernstein_split(const double *c, int n, int k, double t, double *left, double *right);

/* Numerator of d/dt (X/W) = (X'W - XW') / W^2 for component `comp` of a homogeneous curve
 * (pw: degree+1 points of dim+1 doubles, weight last), in Bernstein form of degree 2*degree-1
 * (its true degree is 2*degree-2; the elevated form avoids a separate degree reduction).
 * out holds 2*degree doubles. Its sign is the sign of the derivative because W^2 > 0. */
void sc_bernstein_rational_deriv_numerator(const double *pw, int degree, int dim, int comp, double *out);

#endif
