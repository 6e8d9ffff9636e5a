/* Cone of normals of a rational Bézier patch, and the test whether the patch can show a
 * silhouette from an eye point (issue #13 §2: the geometry stage's silhouette fins only where a
 * contour n.v = 0 is possible). C reference of sc_patch_may_show_contour in
 * shaders/surface/estimate.comp.glsl.
 *
 * For S = P / w (P the homogeneous xyz, w the weight), S_u x S_v = H / w^3 with
 *   H = w (P_u x P_v) + w_v (P x P_u) + w_u (P_v x P),
 * a polynomial of degree (3p - 1, 3q - 1) whose Bézier coefficients follow from the products of
 * Bernstein polynomials, B_a^m B_b^n = C(m,a) C(n,b) / C(m+n,a+b) B_{a+b}^{m+n}, all with
 * positive weights. The normal is thus a non-negative combination of those coefficients and lies
 * in any cone that holds them (the classical normal-cone bound, cf. Sederberg and Meyers'
 * tangent cones). For equal weights H reduces to w^2 (P_u x P_v) (degree (2p - 1, 2q - 1)).
 *
 * The contour test: every view vector from the eye e to a point of the patch's bounding sphere
 * (centre c, radius r) lies within phi = asin(r / |e - c|) of e - c; every normal within theta of
 * the axis a. n.v = 0 is possible only when the angle beta between a and e - c is within
 * theta + phi of 90 degrees (an eye inside the sphere: always). An orthographic view has one
 * view direction (phi = 0). */
#ifndef SC_RENDER_SURFACE_NORMAL_CONE_H
#define SC_RENDER_SURFACE_NORMAL_CONE_H

#include "math/bezier.h"

#include <stdbool.h>

/* Margin added to theta + phi (radians): float rounding on the GPU, and the geometry stage
 * marks an edge within SC_SILHOUETTE_REACH pixels of a contour. */
#define SC_NORMAL_CONE_MARGIN 0.02

/* The cone (unit axis, cosine of the half-angle) holding every normal S_u x S_v of the patch.
 * Returns false when no cone narrower than a half-space holds them (the normals turn by 90
 * degrees or more, or the patch is degenerate): such a patch may always show a contour. */
bool sc_patch_normal_cone(const sc_bezier_surface *p, double axis[3], double *cos_half_angle);

/* Whether a patch with normal cone (axis, cos_half; cos_half < -1: no cone) and bounding sphere
 * (centre, radius) may show a contour from eye = (x, y, z, 1), or towards the viewer along
 * eye = (dx, dy, dz, 0) for an orthographic view. */
bool sc_patch_may_show_contour(const float axis_cos[4], const float centre[3], float radius,
                               const float eye[4]);

#endif
