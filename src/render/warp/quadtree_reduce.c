#include "render/warp/warp_quadtree.h"

#include <math.h>

void sc_warp_reduce_level(sc_warp_pyramid *p, int level, sc_warp_reduction reduction,
                          const sc_warp_params *params)
{
    const int cw = p->dims[level][0], ch = p->dims[level][1];
    for (int y = 0; y < p->dims[level + 1][1]; ++y)
        for (int x = 0; x < p->dims[level + 1][0]; ++x) {
            const sc_warp_node *c[4];
            sc_warp_node *n = sc_warp_node_at(p, level + 1, x, y);
            n->error = 0, n->wmin = INFINITY, n->wmax = -INFINITY;
            for (int k = 0; k < 4; ++k) {
                const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
                c[k] = cx < cw && cy < ch ? sc_warp_node_at(p, level, cx, cy) : NULL;
                if (c[k]) {
                    n->error = fmaxf(n->error, c[k]->error);
                    n->wmin = fminf(n->wmin, c[k]->wmin), n->wmax = fmaxf(n->wmax, c[k]->wmax);
                }
            }
            n->flags = reduction == SC_WARP_REDUCTION_DIDYK   ? sc_warp_merge_didyk(n, params)
                       : reduction == SC_WARP_REDUCTION_CROSS ? sc_warp_merge_cross(c, level)
                                                              : sc_warp_merge_partial(c);
        }
}
