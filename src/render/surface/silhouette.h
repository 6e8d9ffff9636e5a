/* Silhouette coverage (issue #12 §1; beyond the thesis, whose coverage AA treats trim curves only
 * and lists silhouettes as a limitation, §3.7.1). C reference of shaders/surface/silhouette.glsl,
 * same names, same formulas.
 *
 * On a smooth surface the contour is where the view ray grazes the surface, n.v = 0. The
 * tessellation's outline lies within a fraction of a pixel of it (vertices are on the surface,
 * and near the contour the surface runs along the view ray, so a chord's screen offset is tiny),
 * but rasterisation only makes fragments whose centre is inside a triangle: the pixels the
 * surface covers by less than half stay background, and those covered by more than half are
 * fully covered — the staircase. So, per triangle (the geometry stage, surface.geom.glsl):
 *  - the vertex cosines c = n.v / (|n| |v|) (v towards the eye) from the evaluator's normals
 *    give an affine cosine field over the screen triangle; an edge is a contour edge when it is
 *    an outer edge (c grows towards the third vertex) and a Newton step on c |c| puts the
 *    contour within SC_SILHOUETTE_REACH pixels of both its ends. (Near a fold c grows like the
 *    square root of the screen distance delta, c^2 ~ 2 delta / rho, so c |c| is the quantity
 *    linear in delta and its first-order distance c / (2 |grad c|) the Newton estimate.)
 *  - the triangle carries that edge's pixel-space line, and a fin one pixel wide is added
 *    outside it, so that the pixels just outside get fragments too;
 *  - every fragment of the triangle or fin finds the exact contour on its patch and the screen
 *    tangent at its pixel's foot point (contour.h), and gets the box-filtered coverage of its pixel
 *    by that line's inside, the trim edges' prefiltered table (trim/coverage.h); partially covered
 *    fragments go to the A-buffer, and the composite merges partial fragments of one face as
 *    correlated coverage (composite.glsl), since fins overlap and the sheets before and behind
 *    the contour share it. Where the search fails the triangle's fragments count as covered and
 *    the fin's as not (no silhouette AA there, never a wrong edge).
 * The triangle's own edge line (sc_silhouette_contour_edge) only selects the triangles and
 * orients their fins: as the coverage edge it was a chord inside the true contour (contour.h).

 * Orientation. The fragment stage makes normals face the eye per fragment (two-sided CAD data),
 * which would make c >= 0 everywhere. The contour needs one orientation across it: the normal is
 * oriented by the side of the triangle that faces the eye (its geometric normal), so the
 * interpolated normal keeps its orientation where it turns past grazing.
 *
 * Shading. Beyond the contour (where the tessellation's chord overshoots it) the oriented normal
 * faces away; flipping it would shade with a mirrored normal (dark specks just outside
 * silhouettes). It is bent instead to face the eye by SC_SILHOUETTE_MIN_COSINE. */
#ifndef SC_RENDER_SURFACE_SILHOUETTE_H
#define SC_RENDER_SURFACE_SILHOUETTE_H

#include "math/vec.h"
#include "trim/coverage.h"

#include <stdbool.h>

#define SC_SILHOUETTE_MIN_COSINE 1e-3
#define SC_SILHOUETTE_REACH      1.0

/* n flipped, if needed, to the side of the triangle (geometric normal g, any orientation) that
 * faces the eye; p is the eye-space position (eye at the origin). g = 0 leaves n unchanged. */
sc_vec3 sc_silhouette_orient(sc_vec3 n, sc_vec3 p, sc_vec3 g);
/* c = n.(-p) / (|n| |p|); 1 where n or p is zero. */
double sc_silhouette_cosine(sc_vec3 p, sc_vec3 n);
/* Edge i (vertex i to i + 1) of the screen triangle s (pixels, 2 per vertex) with vertex cosines
 * c: whether it is a contour edge (see above). line = (n, -n.s_i) with n the edge's unit normal
 * towards the triangle, so that line.x q.x + line.y q.y + line.z is the signed pixel distance of
 * q to the edge, positive inside; (0, 0, 1) when it is not a contour edge. */
bool sc_silhouette_contour_edge(const double s[6], const double c[3], int i, double line[3]);
/* Box-filtered coverage of the pixel centred at q by the inside of the line; 1 a pixel or more
 * inside. */
double sc_silhouette_coverage(const double line[3], double qx, double qy, const sc_coverage_table *t);
/* n flipped, if needed, so that its screen trace points away from the covered side of the contour
 * line (n, -n.w) (contour.h: line[0..1] points towards the covered side); pixel_scale =
 * (P00 W, P11 H), the projection's x and y scale times the viewport (the screen trace of a
 * tangent plane with eye-space normal n has pixel-space normal (n.x / P00 W, n.y / P11 H)).
 * Why: both sheets of the fold are rasterised, and orienting by the triangle's eye-facing side
 * gives the sheet beyond the contour the inward normal; its fragment can lie in front of the
 * near sheet's in the contour's partially covered pixels and shaded the silhouette like the
 * inside (the torus of bench aa: 6 of its 10 worst pixels). At the contour the normal lies in
 * the screen plane's direction away from the surface, so that is the sign both sheets share. */
sc_vec3 sc_silhouette_outward(sc_vec3 n, const double line[3], const double pixel_scale[2]);
/* The cosine a partially covered silhouette pixel is shaded with: the mean of c over the covered
 * part, not c at the pixel centre (near 0 at the contour, and bent to the minimum beyond it,
 * which shaded silhouette pixels as grazing as the contour itself). Near a fold c^2 grows
 * linearly with the distance delta inside, c^2 = r delta (r = fold_rate, contour.h), and the
 * covered part of a pixel of coverage a reaches about a pixels inside, so the mean is
 * (2/3) sqrt(r a). Clamped to [SC_SILHOUETTE_MIN_COSINE, SC_SILHOUETTE_MAX_SHADE_COSINE]: above
 * it the curvature radius is a few pixels, where the fold model says little. bench aa (128²,
 * against 16x16 supersampling): sphere 56.26 -> 57.66 dB, torus 46.78 -> 48.05, hammer
 * 42.15 -> 42.93. */
#define SC_SILHOUETTE_MAX_SHADE_COSINE 0.5
double sc_silhouette_covered_cosine(double fold_rate, double coverage);
/* Unit shading normal: n normalised and bent towards v = -p until n.v >= min_cosine. */
sc_vec3 sc_silhouette_shading_normal(sc_vec3 n, sc_vec3 p, double min_cosine);

#endif
