/* Small NURBS-volume generators for the volume tests: warped box grids, fields sampled at the
 * control points, the strongly curved tricubic cell of thesis Fig. 4.12 and quarter cylinders
 * whose inner face collapses to the axis (§4.8). */
#ifndef SC_TEST_VOLUME_GEN_H
#define SC_TEST_VOLUME_GEN_H

#include "math/nurbs.h"

typedef void (*gen_warp_fn)(const double p[3], double out[3], void *ud);
typedef double (*gen_field_fn)(const double x[3], void *ud);

/* Clamped uniform B-spline volume of degree deg with spans[d] spans on the box [lo, hi], control
 * points at the Greville abscissae mapped through warp (identity if NULL: then the volume is the
 * box exactly, by linear precision). flip_u reverses the u direction of the parameterisation. */
int gen_box_volume(sc_nurbs_volume *v, const int deg[3], const int spans[3], const double lo[3],
                   const double hi[3], int flip_u, gen_warp_fn warp, void *ud);
/* Scalar field on g's basis with coefficient f(P_ijk) at control point P_ijk. */
int gen_field_at_ctrl(const sc_nurbs_volume *g, gen_field_fn f, void *ud, sc_nurbs_volume *out);
/* Tricubic Bézier cell on [0,1]^3 whose top face (w = 1) is z = 1 + A g(u) g(v) with
 * g(s) = 3 s (1-s) (1-2s): coefficients A c_i c_j, c = (0, 1, -1, 0). x = u and y = v exactly. */
int gen_curved_tricubic(sc_nurbs_volume *v, double A);
/* g(s) of gen_curved_tricubic, for closed-form references. */
double gen_curved_g(double s);
/* Quarter cylinder (radius R, height H) in quadrant q (0..3): u radial from the axis (so the u = 0
 * face collapses onto the axis), v the rational quadratic quarter arc, w the height. */
int gen_quarter_cylinder(sc_nurbs_volume *v, int q, double R, double H);

#endif
