/* Greedy overlap reduction of curve sets (thesis §3.5.2, eq. 3.1–3.2).
 *
 * Cost of a set S_i, in expected memory accesses (32-bit words) of one fragment drawn uniformly
 * from the face's domain of area A (eq. 3.1):
 *   C(S_i) = C_kd + P_bin C_bin(S_i) + P_eval C_eval(S_i) + sum_j P_ij own(S_j)
 *   P_bin = area(S_i)/A, P_eval = sum_k area(curve box k)/A, P_ij = area(S_i ∩ S_j)/A,
 *   own(S) = C_set + C_bin(S) + (sum_k area(curve k) / area(S)) C_eval(S)
 * (own is the cost of examining S once a fragment is known to be in its box; using it for the
 * overlapping sets instead of the recursive C(S_j) of eq. 3.1 keeps the sum finite).
 * Constants (docs/trim-layout.md gives the word counts they come from):
 *   C_set  = 1      the set's header word
 *   C_bin  = 5 (1 + floor(log2 n))  one 5-word curve record per binary search step
 *   C_eval = 2 (3 (d+1) + 1)        a mean of two curve evaluations inside a curve box [123],
 *                                   each reading the curve header and 3 words per control point
 *   C_kd   = 1      charged once per set, not weighted by area: every extra set costs at least one
 *                   more leaf-list word and kd node in the fragments' paths and memory; it is what
 *                   stops the greedy from cutting sets into single curves, which would give up
 *                   the implicit classification of §3.5.3.
 * Greedy (eq. 3.2): sets are queued by their overlap cost sum_j P_ij own(S_j); the most
 * expensive is tried at every curve bound it contains and at every bound of an overlapping set
 * that falls inside one of its curves (that curve is then split there); the cheapest total is
 * taken if it is lower than before, else the set is left as it is. */
#ifndef SC_TRIM_CURVESET_OPTIMIZE_H
#define SC_TRIM_CURVESET_OPTIMIZE_H

#include "trim/curveset.h"

#include <stddef.h>

typedef struct sc_trim_optimize_stats {
    int sets_before, sets_after;
    int splits, curve_splits;       /* accepted splits; of those, splits inside a curve */
    double cost_before, cost_after; /* total of eq. 3.2 */
} sc_trim_optimize_stats;

/* Total cost (eq. 3.2) of the sets over `domain`. */
double sc_trim_curve_sets_cost(const sc_trim_segment *segs, const sc_trim_curve_sets *sets, sc_box2 domain);

/* Optimises sets in place. Splitting inside a curve appends segments to *segs (growable, *cap
 * elements allocated) and frees the replaced control points. stats may be NULL. */
sc_status sc_trim_curve_sets_optimize(sc_trim_segment **segs, int *n_segs, size_t *cap,
                                      sc_trim_curve_sets *sets, sc_box2 domain, sc_trim_optimize_stats *stats,
                                      sc_error *err);

#endif
