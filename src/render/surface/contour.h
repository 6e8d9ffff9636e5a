/* Distance to a surface's true contour (issue #12 §1, beyond the thesis §3.7.1): C reference of
 * shaders/surface/contour.glsl, same names, same formulas.
 *
 * Silhouette coverage (silhouette.h) first took the contour to be the tessellated outline: the
 * outer edge of the triangle that holds the contour. That edge is a chord between surface
 * points on either side of the contour, and such points project inside the true contour by
 * about rho (1 - cos delta) — a few tenths of a pixel on the 36-pixel sphere of bench aa at the
 * estimation pass's segment length — so the coverage was biased low along the whole silhouette
 * and misplaced wherever the chord's end was far from the contour (measured: band alpha against
 * the exact disc coverage, mean -0.044, rms 0.12).
 *
 * Here the fragment finds the contour on the exact patch, from its own (s,t) (a fin fragment:
 * its edge vertex's), by a 2 x 2 Newton on F(s,t) = (c, tau.(w - q)): the cosine
 * c = n.v / (|n| |v|) (v towards the eye) and the offset of the point's window position w from
 * the pixel centre q along the contour's screen tangent tau, with the Jacobian by forward
 * differences (the evaluator gives first derivatives of the surface only). c is smooth in (s,t)
 * — the square-root fold is a screen-space effect — so Newton converges quadratically (3 steps:
 * 3e-7 px on the sphere). At the contour point S* the tangent plane contains the eye ray, so it
 * projects to a line, the contour's screen tangent, with pixel-space normal (n*.x / a, n*.y / b),
 * a = P00 W / 2 and b = P11 H / 2 for perspective and orthographic projections alike; S* is the
 * foot of q on the contour, so q's distance to that line is its distance to the contour up to
 * third order. The covered side is where the fold puts the surface on both sides of S*. The
 * fragment's coverage is the box-filtered coverage of its pixel by the line's covered side
 * (the trim edges' table), as for trim curves: on the sphere of tests/test_silhouette.c the
 * rendered alpha is the exact disc coverage within mean 1e-4, rms 0.01 (8-bit output).  */
#ifndef SC_RENDER_SURFACE_CONTOUR_H
#define SC_RENDER_SURFACE_CONTOUR_H

#include "math/bezier.h"

#include <stdbool.h>

#define SC_CONTOUR_NEWTON_STEPS 3
/* forward-difference step in the patch parameters (patches are [0,1]^2) */
#define SC_CONTOUR_STEP 2e-3
/* |c| accepted at the end: near a fold c^2 ~ 2 delta / rho, so 1e-3 is delta ~ 1e-6 rho */
#define SC_CONTOUR_TOLERANCE 1e-3
/* how far outside [0,1]^2 Newton may go (the patch continues smoothly; its neighbour agrees
 * to first order) before the search counts as lost */
#define SC_CONTOUR_MARGIN 0.5
/* Newton also finds c = 0 where a degenerate normal flips (a pole, where S_u ~ t changes sign
 * with t, so n and c do too): there |n| -> 0, while along a true contour it stays near its size
 * at the start. Solutions whose |n| is below this fraction of the start's are rejected. */
#define SC_CONTOUR_MIN_NORMAL 0.1
/* The covered side is where the surface S(st* +- delta g), g the unit gradient of c in (s,t),
 * projects: both to the same side (the fold), by a second-order offset; delta in the patch
 * parameters, and the smallest offset (pixels) that counts as a side. */
#define SC_CONTOUR_SIDE_STEP 0.02
#define SC_CONTOUR_MIN_FOLD  1e-4

typedef struct sc_contour_view {
    double model_view[16]; /* column-major: eye space from the patch points' space */
    double projection[16]; /* column-major GL projection, perspective or orthographic */
    double viewport[2];    /* width, height in pixels */
} sc_contour_view;

/* Cosine c(s,t) of the patch at (s,t) seen from the view; 1 where the normal is degenerate
 * (poles), which no contour has. */
double sc_contour_cosine(const sc_bezier_surface *patch, const sc_contour_view *view, double s, double t);
/* Newton from (s,t) to the contour point whose screen position is the foot of the pixel centre q
 * (GL window coordinates: y up) on the contour: a 2 x 2 Newton on (c, tau.(w - q)), w the point's
 * window position and tau the screen tangent, frozen per step. On success `line` is the contour's
 * screen tangent there in silhouette.h's form (n, -n.w), n the unit normal towards the covered
 * side, so that n.q + line[2] is q's signed distance to the contour, and *fold_rate the rate
 * c^2 / delta (per pixel) at which the squared cosine grows with the distance delta inside the
 * contour (a fold: c^2 ~ 2 delta / rho; from the covered-side samples, no extra evaluation; 0
 * where a side sample does not lie inside). False (line untouched) when
 * Newton leaves the patch's margin, meets a degenerate normal, finds no fold (SC_CONTOUR_MIN_FOLD), ends with
 * |c| above the tolerance or at a vanishing normal (SC_CONTOUR_MIN_NORMAL). */
bool sc_contour_line(const sc_bezier_surface *patch, const sc_contour_view *view, double s, double t,
                     const double q[2], double line[3], double *fold_rate);

#endif
