#include "render/warp/warp_grid.h"

#include <stdlib.h>

static int push(sc_warp_grid *g, int x, int y, int size)
{
    if (g->count == g->capacity) {
        const size_t cap = g->capacity ? 2 * g->capacity : 1024;
        sc_warp_cell *c = realloc(g->cells, cap * sizeof *c);
        if (!c)
            return -1;
        g->cells = c, g->capacity = cap;
    }
    g->cells[g->count++] = (sc_warp_cell){x, y, size};
    return 0;
}

typedef struct build_ctx {
    const sc_warp_pyramid *p;
    int didyk;
    float k, tolerance;
    sc_warp_grid *grid;
} build_ctx;

/* The refinement of §6.5.1.4 for one node, depth first (the GPU's iterations, one per level,
 * visit the same nodes breadth first and emit the same cells). */
static int refine(const build_ctx *b, int level, int x, int y)
{
    const sc_warp_node *n = sc_warp_node_at(b->p, level, x, y);
    const float s = (float)(1 << level);
    const int flat = b->didyk || b->k * n->error * s * s / 8.0f <= b->tolerance;
    if (level == 0 || ((n->flags & SC_WARP_SURFACE) && flat))
        return push(b->grid, x << level, y << level, 1 << level);
    for (int k = 0; k < 4; ++k) {
        const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
        if (cx < b->p->dims[level - 1][0] && cy < b->p->dims[level - 1][1] && refine(b, level - 1, cx, cy))
            return -1;
    }
    return 0;
}

int sc_warp_grid_build(const sc_warp_pyramid *p, sc_warp_reduction reduction, const sc_warp_params *params,
                       float tolerance, sc_warp_grid *grid)
{
    grid->count = 0;
    const build_ctx b = {p, reduction == SC_WARP_REDUCTION_DIDYK, params->k,
                         tolerance > 0 ? tolerance : 0.25f, grid};
    const int top = SC_WARP_TILE_LEVEL;
    for (int y = 0; y < p->dims[top][1]; ++y)
        for (int x = 0; x < p->dims[top][0]; ++x)
            if (refine(&b, top, x, y))
                return -1;
    return 0;
}

int sc_warp_grid_pixels(int width, int height, sc_warp_grid *grid)
{
    grid->count = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (push(grid, x, y, 1))
                return -1;
    return 0;
}

void sc_warp_grid_free(sc_warp_grid *grid)
{
    if (grid)
        free(grid->cells), grid->cells = NULL, grid->count = grid->capacity = 0;
}
