/* SAH kd-tree over the boxes of the curve sets (thesis §3.5.2), in normalised domain
 * coordinates ([0,1]^2 is the root cell).
 *
 * A point p belongs to the cell [u0,u1) x [v0,v1) (descent: p < split goes to child 0). For a
 * leaf, every set falls in one of three classes with respect to the cell (sc_trim_kd_relation):
 *   IGNORE  it cannot be crossed by the +u ray of any point of the cell (left of it, or its
 *           half-open v-range misses the cell's);
 *   FLIP    it lies entirely right of the cell and its v-range covers the cell's: it is crossed
 *           exactly once by every ray of the cell, so it is folded into the leaf's parity bit;
 *   LIST    anything else: the leaf stores it and Algorithm 3.1 searches it.
 * The classification of a point is then parity XOR the crossings of the listed sets; an empty
 * leaf is its parity bit alone (the thesis's precomputed classification). docs/trim-layout.md
 * explains why this is our reading of §3.5.2.
 *
 * Besides its LIST sets a leaf keeps "near" sets: IGNORE/FLIP sets whose box touches the cell
 * (closed: a set on a side of the cell is near). They never count for the parity; the hit
 * search offers them for the coverage estimate (§3.5.4), which needs the boundary nearest to
 * p even when that boundary does not cross p's ray (e.g. a horizontal edge on a split line or
 * on the root cell's side, which no leaf lists). */
#ifndef SC_TRIM_KDTREE_H
#define SC_TRIM_KDTREE_H

#include "trim/curveset.h"

#include <stddef.h>

/* Deepest leaf the build makes (root = 0); the classifiers' descent loops are bounded by it. */
#define SC_TRIM_KD_MAX_DEPTH 24

enum { SC_TRIM_KD_IGNORE = 0, SC_TRIM_KD_FLIP = 1, SC_TRIM_KD_LIST = 2 };

typedef struct sc_trim_kd_node {
    int axis;         /* 0 split in u, 1 split in v, -1 leaf */
    double split;     /* inner node: points with p[axis] < split go to child[0] */
    int child[2];     /* inner node: node indices */
    int parity;       /* leaf: crossings of the folded FLIP sets, mod 2 */
    int first, count; /* leaf: its LIST sets are items[first .. first+count) */
    int near;         /* leaf: its near sets follow them, items[first+count .. +near) */
} sc_trim_kd_node;

typedef struct sc_trim_kdtree {
    int n_nodes;
    size_t cap_nodes;
    sc_trim_kd_node *nodes; /* nodes[0] is the root */
    int n_items;
    size_t cap_items;
    int *items; /* set indices of the leaves' lists (LIST, then near) */
    int depth;  /* of the deepest leaf (root = 0) */
    int n_leaves, n_empty_leaves;
} sc_trim_kdtree;

int sc_trim_kd_relation(const sc_trim_curve_set *s, sc_box2 cell);
/* Builds the tree over all sets; the root cell is `root` (normally [0,1]^2). */
sc_status sc_trim_kdtree_build(const sc_trim_curve_sets *sets, sc_box2 root, sc_trim_kdtree *out,
                               sc_error *err);
void sc_trim_kdtree_free(sc_trim_kdtree *t);

#endif
