/* One-pass evaluation of a rational Bézier cell with its full Jacobian, for the hot loops of
 * pass 3's C reference (point evaluation §4.5, the field and its gradient §4.6.5).
 *
 * sc_bezier_volume_eval (math/bezier.h) runs the whole tensor reduction once per partial
 * derivative (§2.1.4.2), three reductions for a Jacobian. Here the homogeneous net is reduced
 * once, carrying value and derivative: along w every curve gives its last two de Casteljau
 * points b0, b1 (Horner form, as Fig. 2.5), hence the value u b0 + t b1 and the derivative
 * n (b1 - b0); the v and u reductions do the same for the values and reduce the derivatives
 * already taken as plain values. The Euclidean partials follow from the quotient rule
 * dx/du = (dH/du - x dW/du) / W. Same results as sc_bezier_volume_eval up to rounding
 * (test_volume_cell_eval), about 2.5x fewer operations for degree (2,2,1). */
#ifndef SC_VOLUME_CELL_EVAL_H
#define SC_VOLUME_CELL_EVAL_H

#include "math/bezier.h"

/* Point x (v->dim values) and, if jac is not NULL, jac[c*3 + d] = dx_c / du_d. Degrees and dim as
 * sc_bezier_volume_eval accepts them (NaN outside). */
void sc_volume_bezier_eval(const sc_bezier_volume *v, const double uvw[3], double *x, double *jac);

/* The same for a face surface (rational, 3D): S(u, v) and its partials, for the (u, v, t) Newton of
 * ray-face refinement (sc_bezier_surface_eval takes one reduction per partial). */
void sc_volume_surface_eval(const sc_bezier_surface *s, double u, double v, double S[3], double Su[3],
                            double Sv[3]);

#endif
