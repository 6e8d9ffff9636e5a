#include "render/warp/hole_fill.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_LEVELS = 16 };

typedef struct level {
    int w, h;
    float *rgb; /* sRGB values 0..255 */
    float *inv; /* inverse depth; < 0 = hole */
} level;

static int is_hole(const sc_warp_target *t, int x, int y)
{
    return t->w[(size_t)y * (size_t)t->width + (size_t)x] < 0;
}

/* The distance (a power of two) to the first non-hole pixel from (x, y) along step direction
 * (sx, sy), searched with exponentially growing steps, and that pixel's w; 0 when none lies
 * within limit. */
static int border_distance(const sc_warp_target *t, int x, int y, double sx, double sy, int limit, float *w)
{
    for (int s = 1; s <= limit; s *= 2) {
        const int qx = (int)floor(x + 0.5 + s * sx), qy = (int)floor(y + 0.5 + s * sy);
        if (qx < 0 || qy < 0 || qx >= t->width || qy >= t->height)
            return 0;
        if (!is_hole(t, qx, qy))
            return *w = t->w[(size_t)qy * (size_t)t->width + (size_t)qx], s;
    }
    return 0;
}

/* Stretch inpainting: the first non-hole pixel from (x, y) along (sx, sy); where the image border
 * comes first (a hole at the border the background left), the other way. */
static void stretch(sc_warp_target *t, const uint8_t *rgba, const float *w, int x, int y, double sx,
                    double sy)
{
    const int limit = t->width + t->height;
    for (int side = 1; side >= -1; side -= 2)
        for (int s = 1; s <= limit; ++s) {
            const int qx = (int)floor(x + 0.5 + side * s * sx), qy = (int)floor(y + 0.5 + side * s * sy);
            if (qx < 0 || qy < 0 || qx >= t->width || qy >= t->height)
                break;
            const size_t q = (size_t)qy * (size_t)t->width + (size_t)qx;
            if (w[q] >= 0) {
                memcpy(t->rgba + 4 * ((size_t)y * (size_t)t->width + (size_t)x), rgba + 4 * q, 4);
                return;
            }
        }
    /* a whole line of holes: leave the pixel black but opaque */
    t->rgba[4 * ((size_t)y * (size_t)t->width + (size_t)x) + 3] = 255;
}

/* Level l + 1 of the depth-aware pyramid from level l. */
static void reduce(const level *a, level *b)
{
    for (int y = 0; y < b->h; ++y)
        for (int x = 0; x < b->w; ++x) {
            double mean = 0;
            int n = 0;
            for (int k = 0; k < 4; ++k) {
                const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
                if (cx < a->w && cy < a->h && a->inv[(size_t)cy * (size_t)a->w + (size_t)cx] >= 0)
                    mean += a->inv[(size_t)cy * (size_t)a->w + (size_t)cx], ++n;
            }
            const size_t o = (size_t)y * (size_t)b->w + (size_t)x;
            b->inv[o] = -1;
            if (!n)
                continue;
            mean /= n;
            double rgb[3] = {0, 0, 0}, inv = 0;
            int m = 0;
            for (int k = 0; k < 4; ++k) {
                const int cx = 2 * x + (k & 1), cy = 2 * y + (k >> 1);
                if (cx >= a->w || cy >= a->h)
                    continue;
                const size_t i = (size_t)cy * (size_t)a->w + (size_t)cx;
                if (a->inv[i] < 0 || a->inv[i] > mean * (1 + 1e-6))
                    continue; /* a hole, or nearer than the mean */
                for (int ch = 0; ch < 3; ++ch)
                    rgb[ch] += a->rgb[3 * i + ch];
                inv += a->inv[i], ++m;
            }
            for (int ch = 0; ch < 3; ++ch)
                b->rgb[3 * o + ch] = (float)(rgb[ch] / m);
            b->inv[o] = (float)(inv / m);
        }
}

/* Level l at the level-0 pixel centre (x + 0.5, y + 0.5), bilinear over its valid texels that
 * are not nearer than max_w (the background border's w: a texel of the foreground that made the
 * hole must not bleed into it); 0 when none of the four qualifies. */
static int lookup(const level *lv, int l, int x, int y, float max_w, float out[3])
{
    const double s = (double)(1 << l), fx = (x + 0.5) / s - 0.5, fy = (y + 0.5) / s - 0.5;
    const int x0 = (int)floor(fx), y0 = (int)floor(fy);
    double acc[3] = {0, 0, 0}, wsum = 0;
    for (int k = 0; k < 4; ++k) {
        const int tx = x0 + (k & 1), ty = y0 + (k >> 1);
        if (tx < 0 || ty < 0 || tx >= lv->w || ty >= lv->h)
            continue;
        const size_t i = (size_t)ty * (size_t)lv->w + (size_t)tx;
        if (lv->inv[i] < 0 || lv->inv[i] > max_w)
            continue;
        const double wt = ((k & 1) ? fx - x0 : 1 - (fx - x0)) * ((k >> 1) ? fy - y0 : 1 - (fy - y0)) + 1e-9;
        for (int ch = 0; ch < 3; ++ch)
            acc[ch] += wt * lv->rgb[3 * i + ch];
        wsum += wt;
    }
    if (wsum <= 0)
        return 0;
    for (int ch = 0; ch < 3; ++ch)
        out[ch] = (float)(acc[ch] / wsum);
    return 1;
}

static void free_levels(level *lv, int n)
{
    for (int l = 0; l < n; ++l)
        free(lv[l].rgb), free(lv[l].inv);
}

static long pyramid_fill(sc_warp_target *t, double sx, double sy)
{
    level lv[MAX_LEVELS] = {{0}};
    int n = 0;
    for (int w = t->width, h = t->height; n < MAX_LEVELS; w = (w + 1) / 2, h = (h + 1) / 2) {
        lv[n].w = w, lv[n].h = h;
        lv[n].rgb = malloc(3 * sizeof(float) * (size_t)w * (size_t)h);
        lv[n].inv = malloc(sizeof(float) * (size_t)w * (size_t)h);
        if (!lv[n++].rgb || !lv[n - 1].inv)
            return free_levels(lv, n), -1;
        if (w == 1 && h == 1)
            break;
    }
    const size_t np = (size_t)t->width * (size_t)t->height;
    for (size_t i = 0; i < np; ++i) {
        for (int ch = 0; ch < 3; ++ch)
            lv[0].rgb[3 * i + ch] = t->rgba[4 * i + ch];
        lv[0].inv[i] = t->w[i];
    }
    for (int l = 0; l + 1 < n; ++l)
        reduce(&lv[l], &lv[l + 1]);
    long holes = 0;
    for (int y = 0; y < t->height; ++y)
        for (int x = 0; x < t->width; ++x) {
            if (!is_hole(t, x, y))
                continue;
            ++holes;
            float wb = INFINITY;
            const int d = border_distance(t, x, y, sx, sy, 1 << (n - 1), &wb);
            uint8_t *p = t->rgba + 4 * ((size_t)y * (size_t)t->width + (size_t)x);
            if (!d) {
                /* The strip a warp uncovers at the image border: no occluder to dissolve and nothing
                 * beyond the border to average, so the row is extrapolated (the nearest pixel the
                 * other way, as stretch inpainting does); the pyramid's coarse levels blurred it
                 * (bench warp, gallery: 31.3 dB against 32.5). */
                stretch(t, t->rgba, t->w, x, y, -sx, -sy);
                continue;
            }
            if (d == 1) { /* level 0: the border pixel itself, no blur for a hole one pixel deep */
                const int qx = (int)floor(x + 0.5 + sx), qy = (int)floor(y + 0.5 + sy);
                memcpy(p, t->rgba + 4 * ((size_t)qy * (size_t)t->width + (size_t)qx), 3);
                p[3] = 255;
                continue;
            }
            int l = 1;
            while ((1 << (l - 1)) < d && l + 1 < n)
                ++l; /* the first level whose texels are at least as wide as the hole's depth */
            const float max_w = wb * 1.05f + 1e-12f; /* 5 %: the background may recede a little */
            float rgb[3] = {0, 0, 0};
            while (!lookup(&lv[l], l, x, y, max_w, rgb) && l + 1 < n)
                ++l;
            if (!lookup(&lv[l], l, x, y, max_w, rgb))
                lookup(&lv[l], l, x, y, INFINITY, rgb);
            for (int ch = 0; ch < 3; ++ch)
                p[ch] = (uint8_t)lrintf(fminf(255, fmaxf(0, rgb[ch])));
            p[3] = 255;
        }
    free_levels(lv, n);
    return holes;
}

long sc_hole_fill_run(sc_warp_target *t, sc_hole_fill method, const double dir[2])
{
    const double sx = -dir[0], sy = -dir[1]; /* towards the background side */
    if (method == SC_HOLE_FILL_PYRAMID)
        return pyramid_fill(t, sx, sy);
    const size_t np = (size_t)t->width * (size_t)t->height;
    long holes = 0;
    for (size_t i = 0; i < np; ++i)
        holes += t->w[i] < 0;
    if (method == SC_HOLE_FILL_NONE || !holes)
        return holes;
    /* stretch reads the unfilled image so that a filled pixel never feeds the next */
    uint8_t *rgba = malloc(4 * np);
    float *w = malloc(sizeof(float) * np);
    if (!rgba || !w)
        return free(rgba), free(w), -1;
    memcpy(rgba, t->rgba, 4 * np), memcpy(w, t->w, sizeof(float) * np);
    for (int y = 0; y < t->height; ++y)
        for (int x = 0; x < t->width; ++x)
            if (w[(size_t)y * (size_t)t->width + (size_t)x] < 0)
                stretch(t, rgba, w, x, y, sx, sy);
    free(rgba), free(w);
    return holes;
}
