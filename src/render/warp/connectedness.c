#include "render/warp/warp_quadtree.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const int sc_warp_dx[SC_WARP_DIRECTIONS] = {-1, 1, 0, 0, -1, 1, -1, 1};
const int sc_warp_dy[SC_WARP_DIRECTIONS] = {0, 0, -1, 1, -1, -1, 1, 1};

int sc_warp_pyramid_init(sc_warp_pyramid *p, int width, int height)
{
    memset(p, 0, sizeof *p);
    p->width = width, p->height = height;
    for (int l = 0; l < SC_WARP_LEVELS; ++l) {
        p->dims[l][0] = (width + (1 << l) - 1) >> l;
        p->dims[l][1] = (height + (1 << l) - 1) >> l;
        p->offset[l] = p->count;
        p->count += (size_t)p->dims[l][0] * (size_t)p->dims[l][1];
    }
    p->nodes = calloc(p->count, sizeof *p->nodes);
    return p->nodes ? 0 : -1;
}

void sc_warp_pyramid_free(sc_warp_pyramid *p)
{
    if (p)
        free(p->nodes), memset(p, 0, sizeof *p);
}

static int inside(int width, int height, int x, int y)
{
    return x >= 0 && y >= 0 && x < width && y < height;
}

/* w at (x, y); outside the image the line through (x - dx, y - dy) and the pixel beyond it
 * continued, so that a test reaching over the border sees a collinear value. */
static float w_at(const float *w, int width, int height, int x, int y, int dx, int dy)
{
    if (inside(width, height, x, y))
        return w[(size_t)y * (size_t)width + (size_t)x];
    const float a = w[(size_t)(y - dy) * (size_t)width + (size_t)(x - dx)];
    const int bx = x - 2 * dx, by = y - 2 * dy;
    if (!inside(width, height, bx, by))
        return a;
    return 2.0f * a - w[(size_t)by * (size_t)width + (size_t)bx];
}

/* eq. 6.1: the change of differences of three consecutive values. */
static float second_difference(float a, float b, float c)
{
    return fabsf((a - b) - (b - c));
}

/* The partial kernel's link (Fig. 6.5b) of pixel (x, y) to its neighbour q in direction d: either
 * three-pixel line through both is collinear. Only lines inside the image count, or a border
 * pixel would link across any discontinuity next to it; a diagonal whose lines leave the image
 * (and pass no test inside) is linked when a two-step path of straight links joins the two. */
static int link(const float *w, int width, int height, int x, int y, int d, float k, float eps)
{
    const int dx = sc_warp_dx[d], dy = sc_warp_dy[d];
    if (!inside(width, height, x + dx, y + dy))
        return 0;
    const float c = w[(size_t)y * (size_t)width + (size_t)x],
                q = w[(size_t)(y + dy) * (size_t)width + (size_t)(x + dx)];
    const int has_before = inside(width, height, x - dx, y - dy);
    const int has_beyond = inside(width, height, x + 2 * dx, y + 2 * dy);
    if (has_before &&
        k * second_difference(w[(size_t)(y - dy) * (size_t)width + (size_t)(x - dx)], c, q) <= eps)
        return 1;
    if (has_beyond &&
        k * second_difference(c, q, w[(size_t)(y + 2 * dy) * (size_t)width + (size_t)(x + 2 * dx)]) <= eps)
        return 1;
    if (d < SC_WARP_UP_LEFT || (has_before && has_beyond))
        return 0;
    const int h = dx < 0 ? SC_WARP_LEFT : SC_WARP_RIGHT, v = dy < 0 ? SC_WARP_UP : SC_WARP_DOWN;
    return (link(w, width, height, x, y, h, k, eps) && link(w, width, height, x + dx, y, v, k, eps)) ||
           (link(w, width, height, x, y, v, k, eps) && link(w, width, height, x, y + dy, h, k, eps));
}

void sc_warp_connectedness(const float *w, const sc_warp_params *params, sc_warp_pyramid *p)
{
    const int width = p->width, height = p->height;
    const float eps = sc_warp_epsilon(params), k = params->k;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float c = w[(size_t)y * (size_t)width + (size_t)x];
            sc_warp_node *n = sc_warp_node_at(p, 0, x, y);
            n->flags = SC_WARP_SURFACE, n->error = 0, n->wmin = n->wmax = c;
            /* eq. 6.2 along the row and the column (the cross of Fig. 6.5a) */
            int cross = 1;
            for (int d = SC_WARP_RIGHT; d <= SC_WARP_DOWN; d += 2) {
                const int dx = sc_warp_dx[d], dy = sc_warp_dy[d];
                const float f = second_difference(w_at(w, width, height, x - dx, y - dy, -dx, -dy), c,
                                                  w_at(w, width, height, x + dx, y + dy, dx, dy));
                if (k * f <= eps)
                    n->error = fmaxf(n->error, f);
                else
                    cross = 0;
            }
            if (cross)
                n->flags |= SC_WARP_CROSS_OK;
            for (int d = 0; d < SC_WARP_DIRECTIONS; ++d)
                if (link(w, width, height, x, y, d, k, eps))
                    n->flags |= 1u << d;
        }
}

void sc_warp_build_quadtree(const float *w, const sc_warp_params *params, sc_warp_reduction reduction,
                            sc_warp_pyramid *p)
{
    sc_warp_connectedness(w, params, p);
    for (int l = 0; l < SC_WARP_TILE_LEVEL; ++l)
        sc_warp_reduce_level(p, l, reduction, params);
}

float sc_warp_epsilon(const sc_warp_params *params)
{
    return params->epsilon > 0 ? params->epsilon : 0.5f;
}

float sc_warp_didyk_range(const sc_warp_params *params)
{
    return params->didyk_range > 0 ? params->didyk_range : 1.0f;
}
