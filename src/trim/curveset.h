/* Piecewise monotonic curve sets (thesis §3.5.1): per trim loop, the maximal runs of connected
 * bi-monotonic segments with the same (dir_u, dir_v), stored in increasing v so that
 * Algorithm 3.1 can binary-search their bounds.
 *
 * Every set is monotone in both directions, so its curves' boxes form a staircase: curve k
 * spans [v_k, v_{k+1}] and consecutive curves share their end point. du tells which way the
 * staircase goes: +1 u grows with v, -1 u falls as v grows, 0 vertical. Horizontal sets
 * (dir_v == 0, never crossed by the +u ray) are kept for the coverage estimate's closest point;
 * their curves are stored in increasing u. */
#ifndef SC_TRIM_CURVESET_H
#define SC_TRIM_CURVESET_H

#include "trim/segment.h"

typedef struct sc_trim_curve_set {
    int loop;
    int dir_u, dir_v; /* common directions of its segments (in loop order) */
    int du;           /* sign of du/dv along increasing v; horizontal sets: dir_u */
    int n;            /* number of segments */
    int *seg;         /* segment indices in increasing v (horizontal: increasing u) */
    sc_box2 box;
} sc_trim_curve_set;

typedef struct sc_trim_curve_sets {
    int n, cap;
    sc_trim_curve_set *sets;
} sc_trim_curve_sets;

/* Builds the sets of all loops. Segments with p0 == p1 are left out (they are never crossed
 * and carry no boundary). Consecutive segments belong to one run only when they are connected
 * within `connect_tol` (absolute), so a loop with gaps is still split correctly. */
sc_status sc_trim_curve_sets_build(const sc_trim_segment *segs, int n_segs, double connect_tol,
                                   sc_trim_curve_sets *out, sc_error *err);
void sc_trim_curve_sets_free(sc_trim_curve_sets *sets);
/* Box of n segments given by index. */
sc_box2 sc_trim_curve_set_box(const sc_trim_segment *segs, const int *idx, int n);
/* Appends a set holding segments idx[0..n) (copied), taking loop and directions from proto. */
sc_status sc_trim_curve_sets_append(sc_trim_curve_sets *sets, const sc_trim_curve_set *proto,
                                    const sc_trim_segment *segs, const int *idx, int n, sc_error *err);

#endif
