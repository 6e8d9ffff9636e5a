/* In-search trim classification (thesis §3.5.3, Algorithm 3.1) on the serialised kd method
 * words. Float arithmetic throughout, like the GPU: shaders/trim/classify_kd.glsl mirrors every
 * function here with the same name and comments, so the two return the same answer for the same
 * words. Layout: docs/trim-layout.md, "kd method". */
#include "trim/face_header.h"
#include "trim/kd_serialize.h"
#include "trim/methods.h"

#include <math.h>

/* What the search knows about the boundary, in normalised coordinates (float, as on the GPU). */
typedef struct sc_trim_kd_hit {
    int has_boundary;
    float closest[2], start[2], end[2];
    float dist2;
    int curve_evals;
} sc_trim_kd_hit;

static float sc_trim_kd_word_f(const uint32_t *w, uint32_t i)
{
    return sc_trim_bits_float(w[i]);
}

/* Offers the boundary piece from a to b (both on the curve, in increasing v) to the hit record:
 * kept when its nearer end is closer to p than the closest point known so far. */
static void sc_trim_kd_offer_piece(sc_trim_kd_hit *h, const float p[2], const float a[2], const float b[2])
{
    float da = (a[0] - p[0]) * (a[0] - p[0]) + (a[1] - p[1]) * (a[1] - p[1]);
    float db = (b[0] - p[0]) * (b[0] - p[0]) + (b[1] - p[1]) * (b[1] - p[1]);
    float d = fminf(da, db);
    if (h->has_boundary && h->dist2 <= d)
        return;
    const float *c = da <= db ? a : b;
    h->has_boundary = 1;
    h->dist2 = d;
    h->closest[0] = c[0], h->closest[1] = c[1];
    h->start[0] = a[0], h->start[1] = a[1];
    h->end[0] = b[0], h->end[1] = b[1];
}

/* Rational Bézier point by Horner's scheme in Bernstein basis (thesis Fig. 2.2) on the stored
 * homogeneous control points [w*u, w*v, w]. */
static void sc_trim_kd_curve_eval(const uint32_t *w, uint32_t curve, float t, float out[2])
{
    int n = (int)(w[curve] & 0xffu);
    const uint32_t cp = curve + 1;
    float s = 1.0f - t, tn = 1.0f, bc = 1.0f;
    float acc[3];
    for (int a = 0; a < 3; ++a)
        acc[a] = sc_trim_kd_word_f(w, cp + (uint32_t)a) * s;
    for (int i = 1; i < n; ++i) {
        tn *= t;
        bc = bc * (float)(n - i + 1) / (float)i;
        for (int a = 0; a < 3; ++a)
            acc[a] = (acc[a] + tn * bc * sc_trim_kd_word_f(w, cp + 3u * (uint32_t)i + (uint32_t)a)) * s;
    }
    for (int a = 0; a < 3; ++a)
        acc[a] += tn * t * sc_trim_kd_word_f(w, cp + 3u * (uint32_t)n + (uint32_t)a);
    out[0] = acc[0] / acc[2];
    out[1] = acc[1] / acc[2];
}

/* BINSEARCHCURVE: the curve bisection of [123] on one monotone curve stored in increasing v,
 * entered with p inside the curve's bounds (lo = its lower end point, hi = its upper one).
 * Each step halves t and keeps the half whose half-open v-range [v(a), v(b)) holds p.v; the
 * piece's box is spanned by its ends, so p left of it means a crossing, right of it none. */
static int sc_trim_kd_bin_search_curve(const uint32_t *w, uint32_t curve, const float lo[2],
                                       const float hi[2], const float p[2], float eps, sc_trim_kd_hit *h)
{
    float a[2] = {lo[0], lo[1]}, b[2] = {hi[0], hi[1]};
    float ta = 0.0f, tb = 1.0f;
    int result = -1;
    /* 40 halvings exhaust float's parameter resolution; the chord decides what is left. */
    for (int it = 0; it < 40 && result < 0; ++it) {
        float tm = 0.5f * (ta + tb), m[2];
        sc_trim_kd_curve_eval(w, curve, tm, m);
        h->curve_evals++;
        if (p[1] < m[1])
            tb = tm, b[0] = m[0], b[1] = m[1];
        else
            ta = tm, a[0] = m[0], a[1] = m[1];
        float umin = fminf(a[0], b[0]), umax = fmaxf(a[0], b[0]);
        if (p[0] < umin)
            result = 1;
        else if (p[0] >= umax)
            result = 0;
        else if (umax - umin < eps && b[1] - a[1] < eps)
            result = p[0] < 0.5f * (a[0] + b[0]);
    }
    if (result < 0)
        result = p[0] < 0.5f * (a[0] + b[0]);
    sc_trim_kd_offer_piece(h, p, a, b);
    return result;
}

/* Lower and upper end point of curve k of a set (its bounds' corners, by the set's slope). */
static void sc_trim_kd_curve_ends(const uint32_t *w, uint32_t rec, int falling, float lo[2], float hi[2])
{
    float umin = sc_trim_kd_word_f(w, rec), vmin = sc_trim_kd_word_f(w, rec + 1),
          umax = sc_trim_kd_word_f(w, rec + 2), vmax = sc_trim_kd_word_f(w, rec + 3);
    lo[0] = falling ? umax : umin, lo[1] = vmin;
    hi[0] = falling ? umin : umax, hi[1] = vmax;
}

/* BINSEARCHCURVESET (Algorithm 3.1) with the half-open v rule: returns the number of crossings
 * (0/1) of the +u ray from p with the set. Curve k covers [vmin_k, vmax_k); the curves below
 * the centre lie in u <= umin_c (rising set) or u >= umax_c (falling set), those above in
 * u >= umax_c or u <= umin_c, so p's side of the centre's bounds often decides for a whole
 * subset; the subset's own outer bound decides the other way. */
static int sc_trim_kd_bin_search_curve_set(const uint32_t *w, uint32_t base, uint32_t set, const float p[2],
                                           float eps, sc_trim_kd_hit *h)
{
    uint32_t head = w[set];
    int n = (int)(head & 0x0fffffffu);
    uint32_t kind = head >> 28;
    int falling = kind == SC_TRIM_KD_SET_FALLING;
    const uint32_t rec0 = set + 1;
#define REC(k) (rec0 + SC_TRIM_KD_SET_RECORD * (uint32_t)(k))
    float first_lo[2], first_hi[2], last_lo[2], last_hi[2];
    sc_trim_kd_curve_ends(w, REC(0), falling, first_lo, first_hi);
    sc_trim_kd_curve_ends(w, REC(n - 1), falling, last_lo, last_hi);
    if (kind == SC_TRIM_KD_SET_HORIZONTAL) {
        /* A horizontal line: never crossed, and its point above or below p is exact. */
        float c[2] = {fminf(fmaxf(p[0], first_lo[0]), last_hi[0]), first_lo[1]};
        sc_trim_kd_offer_piece(h, p, c, c);
        return 0;
    }
    if (p[1] < first_lo[1] || p[1] >= last_hi[1]) {
        sc_trim_kd_offer_piece(h, p, first_lo, last_hi);
        return 0;
    }
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int c = (lo + hi) / 2;
        const uint32_t r = REC(c);
        float umin = sc_trim_kd_word_f(w, r), vmin = sc_trim_kd_word_f(w, r + 1),
              umax = sc_trim_kd_word_f(w, r + 2), vmax = sc_trim_kd_word_f(w, r + 3);
        float c_lo[2], c_hi[2];
        sc_trim_kd_curve_ends(w, r, falling, c_lo, c_hi);
        if (p[1] < vmin) {
            float s_lo[2], s_hi[2];
            sc_trim_kd_curve_ends(w, REC(lo), falling, s_lo, s_hi);
            sc_trim_kd_offer_piece(h, p, s_lo, c_lo);
            if (!falling) {
                if (p[0] >= umin)
                    return 0;
                if (p[0] < sc_trim_kd_word_f(w, REC(lo)))
                    return 1;
            } else {
                if (p[0] < umax)
                    return 1;
                if (p[0] >= sc_trim_kd_word_f(w, REC(lo) + 2))
                    return 0;
            }
            hi = c - 1;
        } else if (p[1] >= vmax) {
            float s_lo[2], s_hi[2];
            sc_trim_kd_curve_ends(w, REC(hi), falling, s_lo, s_hi);
            sc_trim_kd_offer_piece(h, p, c_hi, s_hi);
            if (!falling) {
                if (p[0] < umax)
                    return 1;
                if (p[0] >= sc_trim_kd_word_f(w, REC(hi) + 2))
                    return 0;
            } else {
                if (p[0] >= umin)
                    return 0;
                if (p[0] < sc_trim_kd_word_f(w, REC(hi)))
                    return 1;
            }
            lo = c + 1;
        } else {
            if (p[0] < umin || p[0] >= umax) {
                sc_trim_kd_offer_piece(h, p, c_lo, c_hi);
                return p[0] < umin;
            }
            return sc_trim_kd_bin_search_curve(w, base + w[r + 4], c_lo, c_hi, p, eps, h);
        }
    }
#undef REC
    return 0; /* only reachable across a gap between curves, which the build never leaves */
}

/* Descends from the root to the leaf holding p (p < split goes to the first child, which
 * directly follows its parent). The node word is read once per step and the axis picks p.x or
 * p.y explicitly: indexing p[axis] in this loop miscompiled on Mesa 22.3 llvmpipe (the leaf word
 * read after the loop came back 0). */
static uint32_t sc_trim_kd_find_leaf(const uint32_t *w, uint32_t base, uint32_t node, const float p[2])
{
    for (uint32_t word = w[node]; (word & 3u) != SC_TRIM_KD_LEAF; word = w[node]) {
        float x = (word & 3u) == 0u ? p[0] : p[1];
        node = x < sc_trim_kd_word_f(w, node + 1) ? node + 2 : base + (word >> 2);
    }
    return node;
}

sc_trim_hit sc_trim_kd_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 pt)
{
    sc_trim_hit out = {0};
    sc_trim_face_header fh = sc_trim_face_header_read(words, face_offset);
    if (fh.flags & SC_TRIM_FACE_UNTRIMMED) {
        out.inside = 1;
        return out;
    }
    float p[2];
    sc_trim_face_map_apply(&fh.map, pt, p);
    /* Outside the trim curves' box every closed loop is crossed an even number of times. */
    if (!(p[0] >= 0.0f && p[0] < 1.0f && p[1] >= 0.0f && p[1] < 1.0f))
        return out;
    const uint32_t pay = face_offset + fh.root;
    float eps = sc_trim_kd_word_f(words, pay);
    uint32_t leaf = sc_trim_kd_find_leaf(words, face_offset, face_offset + words[pay + 1], p);
    uint32_t count = words[leaf] >> 3;
    int parity = (int)((words[leaf] >> 2) & 1u);
    sc_trim_kd_hit h = {0};
    for (uint32_t i = 0; i < count; ++i)
        parity ^= sc_trim_kd_bin_search_curve_set(words, face_offset, face_offset + words[leaf + 1 + i], p,
                                                  eps, &h);
    out.inside = parity;
    out.has_boundary = h.has_boundary;
    out.curve_evals = h.curve_evals;
    if (h.has_boundary) {
        out.closest = sc_trim_face_map_inverse(&fh.map, h.closest[0], h.closest[1]);
        out.seg_start = sc_trim_face_map_inverse(&fh.map, h.start[0], h.start[1]);
        out.seg_end = sc_trim_face_map_inverse(&fh.map, h.end[0], h.end[1]);
    }
    return out;
}
