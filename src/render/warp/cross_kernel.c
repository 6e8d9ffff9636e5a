/* Cross-kernel (§6.5.1.1) and partial cross-kernel (§6.5.1.2) surface reductions: one level of
 * the surface-estimation quadtree from its children. Level 0 (sc_warp_connectedness) holds the
 * per-pixel collinearity tests of eq. 6.1-6.2. */
#include "render/warp/warp_quadtree.h"

/* Four pixels form a surface when all eight tests of their crosses pass (Fig. 6.5a); higher
 * nodes when all children do: neighbouring blocks' tests overlap, so surfaces that pass meet
 * without a step. */
uint32_t sc_warp_merge_cross(const sc_warp_node *const c[4], int child_level)
{
    const uint32_t need = child_level == 0 ? SC_WARP_CROSS_OK : SC_WARP_SURFACE;
    for (int k = 0; k < 4; ++k)
        if (c[k] && !(c[k]->flags & need))
            return 0;
    return SC_WARP_SURFACE;
}

/* 1 when a and b (either may be missing) are linked both ways along the directions da / db. */
static int linked(const sc_warp_node *a, int da, const sc_warp_node *b, int db)
{
    return !a || !b || ((a->flags >> da) & (b->flags >> db) & 1u);
}

/* The AND of a link bit over the present children of one side; 0 when none is present. */
static uint32_t side(const sc_warp_node *a, const sc_warp_node *b, int d)
{
    if (!a && !b)
        return 0;
    const uint32_t bit = 1u << d;
    return (!a || (a->flags & bit)) && (!b || (b->flags & bit)) ? bit : 0u;
}

uint32_t sc_warp_merge_partial(const sc_warp_node *const c[4])
{
    const sc_warp_node *tl = c[SC_WARP_TL], *tr = c[SC_WARP_TR], *bl = c[SC_WARP_BL], *br = c[SC_WARP_BR];
    uint32_t links = side(tl, bl, SC_WARP_LEFT) | side(tr, br, SC_WARP_RIGHT) | side(tl, tr, SC_WARP_UP) |
                     side(bl, br, SC_WARP_DOWN);
    links |= (tl ? tl->flags & (1u << SC_WARP_UP_LEFT) : 0u) |
             (tr ? tr->flags & (1u << SC_WARP_UP_RIGHT) : 0u) |
             (bl ? bl->flags & (1u << SC_WARP_DOWN_LEFT) : 0u) |
             (br ? br->flags & (1u << SC_WARP_DOWN_RIGHT) : 0u);
    for (int k = 0; k < 4; ++k)
        if (c[k] && !(c[k]->flags & SC_WARP_SURFACE))
            return links;
    const int connected =
        linked(tl, SC_WARP_RIGHT, tr, SC_WARP_LEFT) && linked(bl, SC_WARP_RIGHT, br, SC_WARP_LEFT) &&
        linked(tl, SC_WARP_DOWN, bl, SC_WARP_UP) && linked(tr, SC_WARP_DOWN, br, SC_WARP_UP) &&
        linked(tl, SC_WARP_DOWN_RIGHT, br, SC_WARP_UP_LEFT) &&
        linked(tr, SC_WARP_DOWN_LEFT, bl, SC_WARP_UP_RIGHT);
    return links | (connected ? SC_WARP_SURFACE : 0u);
}
