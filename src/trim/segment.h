/* Bi-monotonic trim segments and the curve bisection of [123] — the common ground of every
 * trimming method (kd-tree/curve sets, SF2009 double-binary partition, curve lists).
 *
 * Each trim curve of a face is extracted into rational Bézier segments and split at its u and v
 * extrema (thesis §3.5.1), so every segment is monotone in u and in v: its bounding box is
 * spanned by its end points, and a horizontal line meets it at most once. That is what lets a
 * classification decide "crossing / no crossing" from boxes alone for most points.
 *
 * Crossing convention (even-odd rule, §2.1.3): a point p is inside iff the ray from p in +u
 * direction crosses an odd number of segments. A segment counts when v0 <= p.v < v1 where
 * [v0,v1) is its half-open v-range, so a shared end point of two consecutive segments is
 * counted exactly once; horizontal segments (v0 == v1) never count. */
#ifndef SC_TRIM_SEGMENT_H
#define SC_TRIM_SEGMENT_H

#include "math/bezier.h"
#include "model/model.h"

typedef struct sc_trim_segment {
    sc_bezier_curve curve; /* dim 2, homogeneous [w*u, w*v, w], t in [0,1] */
    sc_vec2 p0, p1;        /* curve(0), curve(1) (exact end points) */
    sc_box2 box;           /* = box of p0, p1 by monotonicity */
    int dir_u, dir_v;      /* sign of du/dt and dv/dt over the segment: +1, -1 or 0 */
    int loop;              /* index of the face loop it came from */
    int curve_index;       /* index of the trim curve within that loop */
} sc_trim_segment;

/* What a classification knows when it stops (Alg. 3.1 + [123]): the even-odd answer, and for
 * the coverage estimation of §3.5.4 the closest known boundary point and the remaining part of
 * the curve as a box whose diagonal, oriented start → end, approximates the curve's tangent. */
typedef struct sc_trim_hit {
    int inside;        /* 1 inside (kept), 0 trimmed */
    int has_boundary;  /* 0: decided without touching a curve (empty kd leaf, far from curves) */
    sc_vec2 closest;   /* closest known point on the trim boundary */
    sc_vec2 seg_start; /* remaining curve piece: start and end point (its box is spanned by them) */
    sc_vec2 seg_end;
    int curve_evals; /* number of curve evaluations spent (for the benchmarks) */
} sc_trim_hit;

/* Splits every trim curve of the face into bi-monotonic rational Bézier segments, in loop
 * order. *out is allocated (free with sc_trim_segments_free). A face without loops yields 0
 * segments. Fails with SC_ERR_INVALID naming loop and curve for NaN or degenerate input. */
sc_status sc_trim_segments_build(const sc_face *face, sc_trim_segment **out, int *count, sc_error *err);
void sc_trim_segments_free(sc_trim_segment *segs, int count);

/* Does the +u ray from p cross the segment? (Curve bisection of [123].) Decides from the box
 * when p is outside it; otherwise bisects t on the monotone curve, narrowing the box to the half
 * whose v-range holds p.v, until p leaves the box in u (decided) or the box is smaller than
 * `eps` (decided by comparing p.u with the curve point). Updates hit->closest / seg_start /
 * seg_end / curve_evals with the last box it looked at when that is nearer to p than what hit
 * already holds (hit->has_boundary tells whether it holds anything). */
int sc_trim_segment_crosses(const sc_trim_segment *s, sc_vec2 p, double eps, sc_trim_hit *hit);

#endif
