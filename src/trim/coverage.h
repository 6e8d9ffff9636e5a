/* Curve coverage estimation (thesis §3.5.4, eq. 3.3–3.5): the fraction of a pixel that the
 * INSIDE (kept) part of a trimmed face covers, estimated from what a classification already
 * knows — the closest known boundary point and the remaining curve piece of sc_trim_hit — and the
 * fragment's Jacobian, with one lookup into a prefiltered table after McNamara et al. [88].
 *
 * Filter: the box filter over the unit pixel. The coverage of a pixel by a half-plane is then the
 * exact area of the half-plane inside the square [-1/2,1/2]^2 — the same quantity that
 * supersampling the pixel footprint estimates, so the table carries no filter bias against the
 * ground truth of the tests (a radially symmetric filter would make the table depend on d only,
 * but would systematically disagree with box-filtered MSAA / supersampling near 45° edges).
 * The integral has a closed form (the half-plane area is the CDF of a sum of two uniform
 * variables: quadratic - linear - quadratic in d), so the table is exact at its nodes.
 *
 * Table parametrisation. The line's unit normal n in pixel coordinates is reduced by the eight
 * symmetries of the square to a = max(|n.x|,|n.y|), b = min(|n.x|,|n.y|), and
 *     alpha = atan(b / a)  in [0, pi/4]   (0: axis-aligned edge, pi/4: diagonal edge),
 *     d     = signed distance of the pixel centre to the line, in pixels, > 0 when the centre is
 *             on the inside; coverage = area of {q in pixel : n.q < d} with n pointing outward.
 * Coverage is 0 for d <= -(a+b)/2 and 1 for d >= (a+b)/2 (|d| <= sqrt(2)/2 matters), so
 * the distance axis spans [-d_max, d_max] with d_max = 1 and clamps outside.
 *
 * Storage: data[ia * n_dist + id] (distance fastest, one row per angle), node ia at
 * alpha = ia * (pi/4) / (n_angles-1), node id at d = -d_max + id * 2 d_max / (n_dist-1).
 * Uploaded as a GL_R32F texture of width n_dist and height n_angles with GL_LINEAR filtering and
 * GL_CLAMP_TO_EDGE, the texture coordinates that reproduce sc_coverage_table_lookup are
 *     s = (clamp(d, -d_max, d_max) + d_max) / (2 d_max) * (n_dist-1) / n_dist + 0.5 / n_dist
 *     t = alpha / (pi/4) * (n_angles-1) / n_angles + 0.5 / n_angles
 * (texel centres sit at (i + 0.5) / size). shaders/trim/coverage.glsl uses exactly this map. */
#ifndef SC_TRIM_COVERAGE_H
#define SC_TRIM_COVERAGE_H

#include "trim/segment.h"

/* Default sizes: 65 distance nodes put d = 0 and d = +-1/2 (the kinks of an axis-aligned edge)
 * on nodes; 64 angle nodes over [0, pi/4] keep the angular interpolation error below 1e-3. */
#define SC_COVERAGE_DEFAULT_ANGLES    64
#define SC_COVERAGE_DEFAULT_DISTANCES 65
/* Half-range of the distance axis in pixels (every table's d_max; coverage.glsl mirrors it). */
#define SC_COVERAGE_D_MAX 1.0f

typedef struct sc_coverage_table_desc {
    int n_angles; /* angle nodes over [0, pi/4]; 0 means SC_COVERAGE_DEFAULT_ANGLES, else >= 2 */
    int n_dist;   /* distance nodes over [-1, 1] px; 0 means SC_COVERAGE_DEFAULT_DISTANCES, else >= 2 */
} sc_coverage_table_desc;

typedef struct sc_coverage_table {
    int n_angles, n_dist;
    float d_max; /* distance axis covers [-d_max, d_max] pixels */
    float *data; /* n_angles * n_dist, distance fastest (see the header comment) */
} sc_coverage_table;

/* Fills the table (desc may be NULL for the defaults). Fails with SC_ERR_INVALID for sizes < 2
 * or > 4096 and SC_ERR_NOMEM when allocation fails; t is then zeroed. */
sc_status sc_coverage_table_init(sc_coverage_table *t, const sc_coverage_table_desc *desc, sc_error *err);
void sc_coverage_table_free(sc_coverage_table *t); /* accepts NULL and a zeroed table */

/* Exact box-filtered coverage of the unit pixel by the half-plane {q : n.q < d} for a normal at
 * angle alpha (any real value; reduced by symmetry) — the function the table samples. */
double sc_coverage_exact(double d, double alpha);
/* Bilinear lookup, clamped at the table's edges, alpha in [0, pi/4]. */
double sc_coverage_table_lookup(const sc_coverage_table *t, double d, double alpha);

/* Coverage in [0,1] of pixel centre p (domain coordinates) by the inside region, eq. 3.3–3.5:
 * J = [du/dx du/dy; dv/dx dv/dy] row-major (columns dp/dx, dp/dy: domain units per pixel),
 * c' = J^-1 (c - p), s' = J^-1 s (s = normalised seg_end - seg_start), d = distance of the pixel
 * centre to the line through c' along s' with the sign of hit->inside, then one table lookup.
 * Binary (hit->inside) when the hit holds no boundary, J is singular or not finite, or no line
 * can be formed. */
double sc_trim_coverage(const sc_trim_hit *hit, sc_vec2 p, const double J[4], const sc_coverage_table *t);

/* Search radius, in face units, that the coverage of a pixel with Jacobian J needs
 * (sc_trim_classify_within, partition.h): (d_max + 1) * |J|_F, with |J|_F the Frobenius norm.
 * Why nothing farther matters: sc_trim_coverage's distance is
 *     dist = max(|n.c'|, |pixel distance from the centre to the piece| - 1),
 * so a piece at pixel distance D gives dist >= D - 1, and a lookup at |dist| >= d_max returns
 * the table's edge nodes, which are exactly 0 or 1 (fractional coverage needs |d| < (a+b)/2
 * <= sqrt(2)/2 < d_max = 1, and every node beyond sqrt(2)/2 holds 0 or 1 exactly): the same as
 * the binary answer of a hit without boundary. A face-space offset v is D = |J^-1 v| >=
 * |v| / sigma_max(J) >= |v| / |J|_F pixels away, so a piece farther than the radius in face
 * units (its box, which holds every chord of it, farther still) cannot make the coverage
 * fractional. Since the classifiers keep the nearest piece they are offered, leaving out the
 * pieces beyond the radius changes the result only where the unlimited hit was beyond it too,
 * i.e. binary either way. The margin (fractional only below 1 + sqrt(2)/2 ~ 1.71 px, radius
 * 2 px) absorbs the float rounding of the distances. Returns 0 for a non-finite J. */
double sc_trim_coverage_radius(const double J[4]);

#endif
