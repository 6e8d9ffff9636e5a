/* Min-max depth quadtree of the A-buffer (thesis §6.5.2): per pixel the smallest and largest
 * inverse depth w of the fragments' boxes (warp_fragments.h), then bottom-up per level the
 * min and max of the four children — a mip pyramid whose level l has ceil(W / 2^l) x
 * ceil(H / 2^l) nodes of 2^l x 2^l pixels, up to the 32 x 32 tile level like the
 * surface-estimation quadtree (§6.7: both have a 32 x 32 maximum node size). An empty node has
 * lo > hi. Independent of the warp direction: one tree serves every warp of its source view.
 * Stored level by level in one array, as the GLSL ray caster reads it from a buffer. */
#ifndef SC_RENDER_WARP_MINMAX_TREE_H
#define SC_RENDER_WARP_MINMAX_TREE_H

#include "render/warp/warp_fragments.h"
#include "render/warp/warp_quadtree.h"

#define SC_MINMAX_EMPTY_LO 3.0e38f

typedef struct sc_minmax_tree {
    int width, height;
    int level_w[SC_WARP_LEVELS], level_h[SC_WARP_LEVELS];
    size_t offset[SC_WARP_LEVELS]; /* first node of each level */
    size_t count;                  /* nodes in all levels */
    float *range;                  /* 2 per node: lo, hi */
} sc_minmax_tree;

/* Builds the tree of f. -1 when out of memory. */
int sc_minmax_tree_build(const sc_warp_fragments *f, sc_minmax_tree *t);
void sc_minmax_tree_free(sc_minmax_tree *t);
static inline const float *sc_minmax_node(const sc_minmax_tree *t, int level, int x, int y)
{
    return t->range + 2 * (t->offset[level] + (size_t)y * (size_t)t->level_w[level] + (size_t)x);
}

#endif
