/* Axis-aligned and oriented bounding boxes of control nets. The estimation pass of the surface
 * renderer (thesis §3.6.1) projects a patch's OBB to the screen (Schmalstieg–Tobler [117]), so the
 * OBB must enclose the patch: by the convex-hull property it suffices to enclose the Euclidean
 * control points (all weights are positive). */
#ifndef SC_MATH_BBOX_H
#define SC_MATH_BBOX_H

#include "math/vec.h"

typedef struct sc_obb {
    sc_vec3 center;
    sc_vec3 axis[3]; /* orthonormal, right-handed */
    double half[3];  /* half extents along axis[i] */
} sc_obb;

/* AABB of n homogeneous points (stride dim+1, w last) of Euclidean dimension 2 or 3. */
sc_box3 sc_aabb_homogeneous(const double *pw, int n, int dim);
/* OBB of n Euclidean 3D points: axes from the covariance (PCA), then the extents along them;
 * falls back to the AABB when that is smaller in volume. Degenerate (flat) input gives zero
 * extents along the missing axes, which is fine for projection. */
sc_obb sc_obb_fit(const sc_vec3 *pts, int n);
/* The 8 corners of the box (order: bit 0 → +axis0, bit 1 → +axis1, bit 2 → +axis2). */
void sc_obb_corners(const sc_obb *b, sc_vec3 out[8]);
/* True if p lies inside b, allowing eps of slack. */
int sc_obb_contains(const sc_obb *b, sc_vec3 p, double eps);

#endif
