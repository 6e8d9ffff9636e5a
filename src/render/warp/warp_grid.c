#include "render/warp/warp_grid.h"

#include <stdlib.h>

static int push(sc_warp_grid *g, int x, int y, int w, int h)
{
    if (g->count == g->capacity) {
        const size_t cap = g->capacity ? 2 * g->capacity : 1024;
        sc_warp_cell *c = realloc(g->cells, cap * sizeof *c);
        if (!c)
            return -1;
        g->cells = c, g->capacity = cap;
    }
    g->cells[g->count++] = (sc_warp_cell){x, y, w, h};
    return 0;
}

typedef struct build_ctx {
    const sc_warp_pyramid *p;
    int didyk, irregular;
    float k, tolerance;
    sc_warp_grid *grid;
} build_ctx;

/* A node (or a w x h rectangle with this error) passes as one cell: a SURFACE whose bending
 * k * error * (w^2 + h^2) / 8 is within tolerance (warp_grid.h; Didyk: the range test made
 * SURFACE). */
static int passes(const build_ctx *b, const sc_warp_node *n, float w, float h)
{
    return (n->flags & SC_WARP_SURFACE) &&
           (b->didyk || b->k * n->error * (w * w + h * h) / 8.0f <= b->tolerance);
}

/* Emits the cell of the node at (level, x, y), clipped to the image. */
static int emit(const build_ctx *b, int level, int x, int y, int nx, int ny)
{
    const int x0 = x << level, y0 = y << level;
    int w = nx << level, h = ny << level;
    w = x0 + w > b->p->width ? b->p->width - x0 : w;
    h = y0 + h > b->p->height ? b->p->height - y0 : h;
    return push(b->grid, x0, y0, w, h);
}

static int refine(const build_ctx *b, int level, int x, int y);

/* Children a, b (level l, indices ka, kb of the parent's four) merge into one 2:1 cell. */
static int pair_passes(const build_ctx *b, int level, const sc_warp_node *c[4], int ka, int kb, int da,
                       int db)
{
    if (!c[ka] || !c[kb])
        return 0;
    const sc_warp_node *u = c[ka], *v = c[kb];
    const sc_warp_node both = {u->flags & v->flags, u->error > v->error ? u->error : v->error, 0, 0};
    const float s = (float)(1 << level);
    return ((u->flags >> da) & (v->flags >> db) & 1u) && passes(b, &both, 2 * s, s);
}

/* The irregular grid's merge types (Fig. 6.6) for a node that does not pass as a whole. */
static int refine_irregular(const build_ctx *b, int level, int x, int y)
{
    const int l = level - 1;
    const sc_warp_node *c[4];
    for (int k = 0; k < 4; ++k) {
        const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
        c[k] = cx < b->p->dims[l][0] && cy < b->p->dims[l][1] ? sc_warp_node_at(b->p, l, cx, cy) : NULL;
    }
    const int top = pair_passes(b, l, c, SC_WARP_TL, SC_WARP_TR, SC_WARP_RIGHT, SC_WARP_LEFT);
    const int bottom = pair_passes(b, l, c, SC_WARP_BL, SC_WARP_BR, SC_WARP_RIGHT, SC_WARP_LEFT);
    const int left = pair_passes(b, l, c, SC_WARP_TL, SC_WARP_BL, SC_WARP_DOWN, SC_WARP_UP);
    const int right = pair_passes(b, l, c, SC_WARP_TR, SC_WARP_BR, SC_WARP_DOWN, SC_WARP_UP);
    int rows = top + bottom, cols = left + right;
    if (rows >= cols && rows) { /* one or both rows as 2:1 cells */
        for (int r = 0; r < 2; ++r)
            if (r ? bottom : top) {
                if (emit(b, l, 2 * x, 2 * y + r, 2, 1))
                    return -1;
            } else
                for (int k = 2 * r; k < 2 * r + 2; ++k)
                    if (c[k] && refine(b, l, 2 * x + (k & 1), 2 * y + (k >> 1)))
                        return -1;
        return 0;
    }
    if (cols) {
        for (int s = 0; s < 2; ++s)
            if (s ? right : left) {
                if (emit(b, l, 2 * x + s, 2 * y, 1, 2))
                    return -1;
            } else
                for (int k = s; k < 4; k += 2)
                    if (c[k] && refine(b, l, 2 * x + (k & 1), 2 * y + (k >> 1)))
                        return -1;
        return 0;
    }
    for (int k = 0; k < 4; ++k)
        if (c[k] && refine(b, l, 2 * x + (k & 1), 2 * y + (k >> 1)))
            return -1;
    return 0;
}

/* The refinement of §6.5.1.4 for one node, depth first (the GPU's iterations, one per level,
 * would visit the same nodes breadth first and emit the same cells). */
static int refine(const build_ctx *b, int level, int x, int y)
{
    const sc_warp_node *n = sc_warp_node_at(b->p, level, x, y);
    if (level == 0 || passes(b, n, (float)(1 << level), (float)(1 << level)))
        return emit(b, level, x, y, 1, 1);
    if (b->irregular)
        return refine_irregular(b, level, x, y);
    for (int k = 0; k < 4; ++k) {
        const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
        if (cx < b->p->dims[level - 1][0] && cy < b->p->dims[level - 1][1] && refine(b, level - 1, cx, cy))
            return -1;
    }
    return 0;
}

int sc_warp_grid_build(const sc_warp_pyramid *p, sc_warp_reduction reduction, bool irregular,
                       const sc_warp_params *params, float tolerance, sc_warp_grid *grid)
{
    grid->count = 0;
    const build_ctx b = {p,         reduction == SC_WARP_REDUCTION_DIDYK, irregular,
                         params->k, tolerance > 0 ? tolerance : 0.25f,    grid};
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
            if (push(grid, x, y, 1, 1))
                return -1;
    return 0;
}

void sc_warp_grid_classify(const sc_warp_grid *grid, const float *w, int width,
                           size_t out[SC_WARP_CELL_KINDS])
{
    for (int k = 0; k < SC_WARP_CELL_KINDS; ++k)
        out[k] = 0;
    const int tile = 1 << SC_WARP_TILE_LEVEL;
    for (size_t i = 0; i < grid->count; ++i) {
        const sc_warp_cell *c = &grid->cells[i];
        int background = 1;
        for (int y = c->y; background && y < c->y + c->h; ++y)
            for (int x = c->x; background && x < c->x + c->w; ++x)
                background = w[(size_t)y * (size_t)width + (size_t)x] == 0;
        out[c->w == tile && c->h == tile ? SC_WARP_CELL_TILE
            : background                 ? SC_WARP_CELL_BACKGROUND
            : c->w * c->h <= 2           ? SC_WARP_CELL_PIXELS
                                         : SC_WARP_CELL_OTHER]++;
    }
}

void sc_warp_grid_free(sc_warp_grid *grid)
{
    if (grid)
        free(grid->cells), grid->cells = NULL, grid->count = grid->capacity = 0;
}
