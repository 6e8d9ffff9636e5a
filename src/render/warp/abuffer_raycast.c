#include "render/warp/abuffer_raycast.h"

#include <math.h>
#include <string.h>

int sc_raycast_inverse(const double M[16], float inv[16])
{
    double a[4][8];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 8; ++c)
            a[r][c] = c < 4 ? M[4 * r + c] : (c - 4 == r);
    for (int c = 0; c < 4; ++c) { /* Gauss-Jordan with partial pivoting */
        int p = c;
        for (int r = c + 1; r < 4; ++r)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        if (!(fabs(a[p][c]) > 1e-300))
            return -1;
        for (int k = 0; k < 8; ++k) {
            const double s = a[c][k];
            a[c][k] = a[p][k], a[p][k] = s;
        }
        const double d = a[c][c];
        for (int k = 0; k < 8; ++k)
            a[c][k] /= d;
        for (int r = 0; r < 4; ++r)
            if (r != c) {
                const double s = a[r][c];
                for (int k = 0; k < 8; ++k)
                    a[r][k] -= s * a[c][k];
            }
    }
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            inv[4 * r + c] = (float)a[r][c + 4];
    return 0;
}

/* The source point (px, py, w) of target (x, y, w'). */
static void to_source(const float m[16], float x, float y, float w, float out[3])
{
    float o[4];
    for (int r = 0; r < 4; ++r)
        o[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] + m[4 * r + 3] * w;
    out[0] = o[0] / o[2], out[1] = o[1] / o[2], out[2] = o[3] / o[2];
}

/* Clips the segment p + s d, s in [*s0, *s1], to lo <= p + s d <= hi (one axis). */
static void clip_axis(float p, float d, float lo, float hi, float *s0, float *s1)
{
    if (d == 0.0f) {
        if (p < lo || p > hi)
            *s1 = -1.0f;
        return;
    }
    float a = (lo - p) / d, b = (hi - p) / d;
    if (a > b) {
        const float s = a;
        a = b, b = s;
    }
    *s0 = fmaxf(*s0, a), *s1 = fminf(*s1, b);
}

float sc_minmax_tree_front(const sc_minmax_tree *t)
{
    float front = -SC_MINMAX_EMPTY_LO;
    for (size_t i = t->offset[SC_WARP_TILE_LEVEL]; i < t->count; ++i)
        front = fmaxf(front, t->range[2 * i + 1]);
    return front;
}

/* Blends, front to back, the fragments of pixel p in front of we whose box (k = 1) or depth
 * (k = 0) meets [lo, hi], skipping a box that overlaps the one hit last (*limit: the same
 * surface one pixel on). */
static void blend_pixel(const sc_warp_fragments *f, size_t p, float lo, float hi, float k, float we,
                        float *limit, sc_warp_blend *b, sc_raycast_stats *stats)
{
    for (uint32_t i = f->first[p]; i < f->first[p + 1] && !b->done; ++i) {
        const sc_warp_fragment *g = &f->frags[i];
        if (!(g->w > we) || g->w - k * g->extent > hi || g->w + k * g->extent < lo)
            continue;
        if (g->w + g->extent >= *limit) {
            *limit = fminf(*limit, g->w - g->extent);
            continue;
        }
        sc_warp_blend_add(b, g->rgb, g->alpha, f->rule);
        *limit = g->w - g->extent;
        if (stats)
            stats->blends++;
    }
}

/* The part of a ray outside the image, w in [lo, hi]: the fragments of the border pixel nearest
 * to (px, py). */
static void blend_clamped(const sc_warp_fragments *f, float px, float py, float lo, float hi, float we,
                          float *limit, sc_warp_blend *b, sc_raycast_stats *stats)
{
    int x = (int)floorf(px), y = (int)floorf(py);
    x = x < 0 ? 0 : x >= f->width ? f->width - 1 : x;
    y = y < 0 ? 0 : y >= f->height ? f->height - 1 : y;
    blend_pixel(f, (size_t)y * (size_t)f->width + (size_t)x, lo, hi, 0.0f, we, limit, b, stats);
}

void sc_abuffer_raycast_pixel(const sc_warp_fragments *f, const sc_minmax_tree *t, const float inv[16],
                              float front, int x, int y, float w_end, const float back[3], uint8_t out[3],
                              sc_raycast_stats *stats)
{
    enum { TOP = SC_WARP_TILE_LEVEL };
    sc_warp_blend b = {.transmittance = 1.0f};
    const float we = fmaxf(w_end, 0.0f);
    if (front > we) {
        float p0[3], p1[3];
        to_source(inv, (float)x + 0.5f, (float)y + 0.5f, front, p0);
        to_source(inv, (float)x + 0.5f, (float)y + 0.5f, we, p1);
        const float dx = p1[0] - p0[0], dy = p1[1] - p0[1], dw = p1[2] - p0[2];
        /* s in [0, 1] along the segment; clipped to the image */
        float s0 = 0.0f, s1 = 1.0f;
        clip_axis(p0[0], dx, 0.0f, (float)t->width, &s0, &s1);
        clip_axis(p0[1], dy, 0.0f, (float)t->height, &s0, &s1);
        /* Outside the image the source is extended by its border pixels (clamp to edge, as the
         * hole filling extrapolates the strip a warp uncovers there): the parts of the ray before
         * s0 and after s1 meet the border pixel's fragments where they leave or enter it. */
        s0 = fminf(fmaxf(s0, 0.0f), 1.0f), s1 = fmaxf(fminf(s1, 1.0f), s0);
        const float len = fmaxf(fabsf(dx), fabsf(dy));
        /* a nudge past a node boundary: 1/1024 pixel */
        const float nudge = len > 0.0f ? (1.0f / 1024.0f) / len : 1.0f;
        int level = TOP;
        float s = s0, limit = INFINITY;
        const long bound = 4L * (TOP + 1) * (long)(len + 2.0f) + 64;
        long steps = 0;
        if (s0 < s1 && stats)
            stats->rays++;
        if (s0 > 0.0f)
            blend_clamped(f, p0[0] + s0 * dx, p0[1] + s0 * dy, p0[2] + s0 * dw, front, we, &limit, &b, stats);
        while (s < s1 && !b.done && steps++ < bound) {
            const float cs = fminf(s + nudge, s1);
            const int size = 1 << level;
            int cx = (int)floorf((p0[0] + cs * dx) / (float)size),
                cy = (int)floorf((p0[1] + cs * dy) / (float)size);
            cx = cx < 0 ? 0 : cx >= t->level_w[level] ? t->level_w[level] - 1 : cx;
            cy = cy < 0 ? 0 : cy >= t->level_h[level] ? t->level_h[level] - 1 : cy;
            float se = s1;
            if (dx > 0.0f)
                se = fminf(se, ((float)((cx + 1) * size) - p0[0]) / dx);
            else if (dx < 0.0f)
                se = fminf(se, ((float)(cx * size) - p0[0]) / dx);
            if (dy > 0.0f)
                se = fminf(se, ((float)((cy + 1) * size) - p0[1]) / dy);
            else if (dy < 0.0f)
                se = fminf(se, ((float)(cy * size) - p0[1]) / dy);
            se = fmaxf(se, cs);
            const float wa = p0[2] + s * dw, wb = p0[2] + se * dw;
            const float rlo = fminf(wa, wb), rhi = fmaxf(wa, wb);
            const float *node = sc_minmax_node(t, level, cx, cy);
            if (node[0] <= rhi && node[1] >= rlo) {
                if (level > 0) {
                    --level;
                    continue;
                }
                blend_pixel(f, (size_t)cy * (size_t)f->width + (size_t)cx, rlo, rhi, 1.0f, we, &limit, &b,
                            stats);
            }
            s = se;
            /* Tevs et al.: ascend when the step left the parent node too */
            if (level < TOP) {
                const float ns = fminf(s + nudge, s1);
                const int nx = (int)floorf((p0[0] + ns * dx) / (float)size),
                          ny = (int)floorf((p0[1] + ns * dy) / (float)size);
                if ((nx >> 1) != (cx >> 1) || (ny >> 1) != (cy >> 1))
                    ++level;
            }
        }
        if (s1 < 1.0f)
            blend_clamped(f, p0[0] + s1 * dx, p0[1] + s1 * dy, we, p0[2] + s1 * dw, we, &limit, &b, stats);
        if (stats)
            stats->steps += steps;
    }
    sc_warp_blend_finish(&b, back, out);
}

void sc_abuffer_raycast(const sc_warp_fragments *f, const sc_minmax_tree *t, const float inv[16],
                        sc_warp_target *dst, sc_raycast_stats *stats)
{
    const float front = sc_minmax_tree_front(t);
    for (int y = 0; y < dst->height; ++y)
        for (int x = 0; x < dst->width; ++x) {
            const size_t p = (size_t)y * (size_t)dst->width + (size_t)x;
            uint8_t *px = dst->rgba + 4 * p;
            const float back[3] = {sc_warp_srgb_decode(px[0]), sc_warp_srgb_decode(px[1]),
                                   sc_warp_srgb_decode(px[2])};
            sc_abuffer_raycast_pixel(f, t, inv, front, x, y, dst->w[p], back, px, stats);
            px[3] = 255;
        }
}
