#include "render/warp/minmax_tree.h"

#include "core/alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int sc_minmax_tree_build(const sc_warp_fragments *f, sc_minmax_tree *t)
{
    memset(t, 0, sizeof *t);
    t->width = f->width, t->height = f->height;
    for (int l = 0; l < SC_WARP_LEVELS; ++l) {
        t->level_w[l] = (f->width + (1 << l) - 1) >> l;
        t->level_h[l] = (f->height + (1 << l) - 1) >> l;
        t->offset[l] = t->count;
        t->count += (size_t)t->level_w[l] * (size_t)t->level_h[l];
    }
    t->range = sc_calloc(2 * (t->count ? t->count : 1), sizeof(float));
    if (!t->range)
        return -1;
    for (int y = 0; y < f->height; ++y)
        for (int x = 0; x < f->width; ++x) {
            const size_t p = (size_t)y * (size_t)f->width + (size_t)x;
            float lo = SC_MINMAX_EMPTY_LO, hi = -SC_MINMAX_EMPTY_LO;
            for (uint32_t i = f->first[p]; i < f->first[p + 1]; ++i) {
                lo = fminf(lo, f->frags[i].w - f->frags[i].extent);
                hi = fmaxf(hi, f->frags[i].w + f->frags[i].extent);
            }
            t->range[2 * p] = lo, t->range[2 * p + 1] = hi;
        }
    /* One parallel reduction per level (a compute pass each on the GPU). */
    for (int l = 1; l < SC_WARP_LEVELS; ++l)
        for (int y = 0; y < t->level_h[l]; ++y)
            for (int x = 0; x < t->level_w[l]; ++x) {
                float lo = SC_MINMAX_EMPTY_LO, hi = -SC_MINMAX_EMPTY_LO;
                for (int c = 0; c < 4; ++c) {
                    const int cx = 2 * x + (c & 1), cy = 2 * y + (c >> 1);
                    if (cx >= t->level_w[l - 1] || cy >= t->level_h[l - 1])
                        continue;
                    const float *r = sc_minmax_node(t, l - 1, cx, cy);
                    lo = fminf(lo, r[0]), hi = fmaxf(hi, r[1]);
                }
                float *r = (float *)sc_minmax_node(t, l, x, y);
                r[0] = lo, r[1] = hi;
            }
    return 0;
}

void sc_minmax_tree_free(sc_minmax_tree *t)
{
    if (t)
        free(t->range), memset(t, 0, sizeof *t);
}
