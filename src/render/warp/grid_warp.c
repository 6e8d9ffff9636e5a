/* Grid warping (thesis §6.6.1), the C reference: the adaptive grid's cells rasterised into the
 * target with the combined warp matrix, connectedness-aware corner depths and adaptive
 * nearest/linear texture filtering. */
#include "render/warp/warp_grid.h"

#include <math.h>
#include <string.h>

static int linked(const sc_warp_pyramid *p, int x, int y, int d)
{
    return (sc_warp_node_at(p, 0, x, y)->flags >> d) & 1u;
}

int sc_warp_corner_connected(const sc_warp_pyramid *p, int X, int Y)
{
    if (X < 1 || Y < 1 || X >= p->width || Y >= p->height)
        return 0;
    const int x = X - 1, y = Y - 1; /* the upper-left pixel of the four */
    return linked(p, x, y, SC_WARP_RIGHT) && linked(p, x, y + 1, SC_WARP_RIGHT) &&
           linked(p, x, y, SC_WARP_DOWN) && linked(p, x + 1, y, SC_WARP_DOWN) &&
           linked(p, x, y, SC_WARP_DOWN_RIGHT) && linked(p, x + 1, y, SC_WARP_DOWN_LEFT);
}

static float w_px(const sc_warp_source *s, int x, int y)
{
    return s->w[(size_t)y * (size_t)s->width + (size_t)x];
}

/* w at the lattice point (X, Y), a corner of the cell whose own pixel there is (cx, cy) and
 * whose interior lies in direction (ix, iy). */
static float corner_w(const sc_warp_source *s, const sc_warp_options *opt, int X, int Y, int cx, int cy,
                      int ix, int iy, int size)
{
    const int inside = X >= 1 && Y >= 1 && X < s->width && Y < s->height;
    if (inside && (opt->rubber_sheets || sc_warp_corner_connected(s->tree, X, Y)))
        return 0.25f * (w_px(s, X - 1, Y - 1) + w_px(s, X, Y - 1) + w_px(s, X - 1, Y) + w_px(s, X, Y));
    const float own = w_px(s, cx, cy);
    const int nx = cx + ix, ny = cy + iy;
    if (size > 1 && nx < s->width && ny < s->height &&
        linked(s->tree, cx, cy,
               ix > 0 ? (iy > 0 ? SC_WARP_DOWN_RIGHT : SC_WARP_UP_RIGHT)
                      : (iy > 0 ? SC_WARP_DOWN_LEFT : SC_WARP_UP_LEFT)))
        return own + 0.5f * (own - w_px(s, nx, ny));
    return own;
}

typedef struct vertex {
    double x, y, w; /* target pixel position and inverse depth */
    double u, v;    /* source pixel position */
} vertex;

static int warp_vertex(const double M[16], double u, double v, double w, vertex *out)
{
    const double in[4] = {u, v, 1.0, w};
    double o[4];
    for (int i = 0; i < 4; ++i)
        o[i] = M[4 * i] * in[0] + M[4 * i + 1] * in[1] + M[4 * i + 2] * in[2] + M[4 * i + 3] * in[3];
    if (!(o[2] > 0)) /* behind the target eye */
        return 0;
    *out = (vertex){o[0] / o[2], o[1] / o[2], o[3] / o[2], u, v};
    return 1;
}

/* The source colour at (u, v): bilinear where the four pixels of the footprint form one
 * connected surface, else the nearest pixel of the cell (so colours never bleed across a
 * discontinuity into the hole filling). */
static void sample(const sc_warp_source *s, const sc_warp_options *opt, const sc_warp_cell *c, double u,
                   double v, uint8_t out[4])
{
    const double fx = u - 0.5, fy = v - 0.5;
    const int x0 = (int)floor(fx), y0 = (int)floor(fy);
    const int lin = !opt->nearest_only && x0 >= 0 && y0 >= 0 && x0 + 1 < s->width && y0 + 1 < s->height &&
                    (opt->rubber_sheets || sc_warp_corner_connected(s->tree, x0 + 1, y0 + 1));
    if (lin) {
        const double ax = fx - x0, ay = fy - y0;
        const uint8_t *p = s->rgba + 4 * ((size_t)y0 * (size_t)s->width + (size_t)x0);
        const size_t row = 4 * (size_t)s->width;
        for (int ch = 0; ch < 3; ++ch) {
            const double top = (1 - ax) * p[ch] + ax * p[4 + ch],
                         bot = (1 - ax) * p[row + ch] + ax * p[row + 4 + ch];
            out[ch] = (uint8_t)lrint((1 - ay) * top + ay * bot);
        }
        out[3] = 255;
        return;
    }
    int x = (int)floor(u), y = (int)floor(v);
    const int x1 = c->x + c->w - 1, y1 = c->y + c->h - 1;
    x = x < c->x ? c->x : x > x1 ? x1 : x;
    y = y < c->y ? c->y : y > y1 ? y1 : y;
    memcpy(out, s->rgba + 4 * ((size_t)y * (size_t)s->width + (size_t)x), 3);
    out[3] = 255;
}

static void raster(const sc_warp_source *s, const sc_warp_options *opt, const sc_warp_cell *c,
                   const vertex *a, const vertex *b, const vertex *d, sc_warp_target *t)
{
    const double area = (b->x - a->x) * (d->y - a->y) - (b->y - a->y) * (d->x - a->x);
    if (fabs(area) < 1e-12)
        return;
    const double minx = fmin(a->x, fmin(b->x, d->x)), maxx = fmax(a->x, fmax(b->x, d->x));
    const double miny = fmin(a->y, fmin(b->y, d->y)), maxy = fmax(a->y, fmax(b->y, d->y));
    const int x0 = (int)fmax(0, ceil(minx - 0.5)), x1 = (int)fmin(t->width - 1, floor(maxx - 0.5));
    const int y0 = (int)fmax(0, ceil(miny - 0.5)), y1 = (int)fmin(t->height - 1, floor(maxy - 0.5));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const double px = x + 0.5, py = y + 0.5;
            /* barycentrics; edges are inclusive so that cells sharing an edge leave no gap */
            const double l1 = ((px - a->x) * (d->y - a->y) - (py - a->y) * (d->x - a->x)) / area;
            const double l2 = ((b->x - a->x) * (py - a->y) - (b->y - a->y) * (px - a->x)) / area;
            const double l0 = 1 - l1 - l2;
            if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9)
                continue;
            const double w = l0 * a->w + l1 * b->w + l2 * d->w;
            const size_t i = (size_t)y * (size_t)t->width + (size_t)x;
            if (w <= t->w[i])
                continue;
            t->w[i] = (float)w;
            sample(s, opt, c, l0 * a->u + l1 * b->u + l2 * d->u, l0 * a->v + l1 * b->v + l2 * d->v,
                   t->rgba + 4 * i);
        }
}

size_t sc_warp_grid_render(const sc_warp_source *src, const sc_warp_grid *grid, const double M[16],
                           const sc_warp_options *opt, sc_warp_target *dst)
{
    const size_t n = (size_t)dst->width * (size_t)dst->height;
    memset(dst->rgba, 0, 4 * n);
    for (size_t i = 0; i < n; ++i)
        dst->w[i] = -1.0f;
    size_t triangles = 0;
    for (size_t k = 0; k < grid->count; ++k) {
        const sc_warp_cell *c = &grid->cells[k];
        const int x1 = c->x + c->w, y1 = c->y + c->h;
        const int size = c->w < c->h ? c->w : c->h;
        /* corners TL, TR, BR, BL */
        const int X[4] = {c->x, x1, x1, c->x}, Y[4] = {c->y, c->y, y1, y1};
        const int ix[4] = {1, -1, -1, 1}, iy[4] = {1, 1, -1, -1};
        vertex v[4];
        int ok = 1;
        for (int j = 0; j < 4 && ok; ++j) {
            const int cx = ix[j] > 0 ? X[j] : X[j] - 1, cy = iy[j] > 0 ? Y[j] : Y[j] - 1;
            const float w = corner_w(src, opt, X[j], Y[j], cx, cy, ix[j], iy[j], size);
            ok = warp_vertex(M, X[j], Y[j], w, &v[j]);
        }
        if (!ok)
            continue;
        raster(src, opt, c, &v[0], &v[1], &v[2], dst);
        raster(src, opt, c, &v[0], &v[2], &v[3], dst);
        triangles += 2;
    }
    return triangles;
}
