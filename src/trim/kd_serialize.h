/* Serialisation of one face's curve sets and kd-tree into sc_trim_buffer words
 * (docs/trim-layout.md, "kd method"), and what it reports about the structure it built. */
#ifndef SC_TRIM_KD_SERIALIZE_H
#define SC_TRIM_KD_SERIALIZE_H

#include "trim/partition.h"

#include <stddef.h>

/* Word layout constants shared by kd_serialize.c and classify_kd.c (and classify_kd.glsl). */
#define SC_TRIM_KD_HEAD_WORDS 6u /* payload head: eps, root node, root cell umin, vmin, umax, vmax */
#define SC_TRIM_KD_LEAF       2u /* node tag in bits 0-1; 0/1 are the split axes */
/* Leaf word: tag | parity << 2 | listed sets << 3 (14 bits) | near sets << 17 (15 bits). */
#define SC_TRIM_KD_LEAF_MAX_COUNT  0x3fffu
#define SC_TRIM_KD_LEAF_NEAR_SHIFT 17
#define SC_TRIM_KD_LEAF_MAX_NEAR   0x7fffu
/* Curve set header: curves (bits 0-20) | degree << 21 (5 bits) | rational << 26 | kind << 28. */
#define SC_TRIM_KD_SET_MAX_CURVES     0x1fffffu
#define SC_TRIM_KD_SET_DEGREE_SHIFT   21
#define SC_TRIM_KD_SET_RATIONAL_SHIFT 26
#define SC_TRIM_KD_SET_KIND_SHIFT     28
#define SC_TRIM_KD_SET_FALLING        1u /* set kind: u falls as v grows (0: rising or vertical) */
#define SC_TRIM_KD_SET_HORIZONTAL     2u /* never crossed; only gives the closest point */

typedef struct sc_trim_kd_stats {
    int segments;                   /* bi-monotonic segments in (after optimisation splits) */
    int sets_before, sets_after;    /* curve sets before / after the optimisation of §3.5.2 */
    int curve_splits;               /* optimisation splits inside a curve */
    double cost_before, cost_after; /* eq. 3.2 */
    int kd_nodes, kd_leaves, kd_empty_leaves, kd_depth;
    size_t words; /* of the face record, header included */
} sc_trim_kd_stats;

/* sc_trim_kd_serialize (methods.h) with statistics; stats may be NULL. */
sc_status sc_trim_kd_serialize_stats(const sc_trim_segment *segs, int n, const sc_face *face,
                                     const sc_trim_build_desc *d, sc_trim_buffer *b, sc_trim_kd_stats *stats,
                                     sc_error *err);

#endif
