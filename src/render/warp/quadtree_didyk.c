/* The baseline of Didyk et al. [37] (thesis §6.5.1, Fig. 6.4a): a node stays one grid cell while
 * the disparities below it span at most a threshold. It needs only the min/max of w, which
 * sc_warp_reduce_level accumulates for every reduction; inclined surfaces split although they
 * are flat, which is what the cross kernels avoid. */
#include "render/warp/warp_quadtree.h"

uint32_t sc_warp_merge_didyk(const sc_warp_node *n, const sc_warp_params *params)
{
    return params->k * (n->wmax - n->wmin) <= sc_warp_didyk_range(params) ? SC_WARP_SURFACE : 0u;
}
