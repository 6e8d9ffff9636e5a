/* In-search trim classification (thesis §3.5.3, Algorithm 3.1) on the serialised kd method
 * words. Float arithmetic throughout, like the GPU: shaders/trim/classify_kd.glsl mirrors every
 * function here with the same name and comments, so the two return the same answer for the same
 * words. Layout: docs/trim-layout.md, "kd method". The curves are curve records of
 * curve_words.h: the bisection inside one curve and the narrowing of the hit's piece are the
 * shared word-level ones the baseline methods use. */
#include "trim/curve_words.h"
#include "trim/face_header.h"
#include "trim/kd_serialize.h"
#include "trim/kdtree.h"
#include "trim/methods.h"

#include <math.h>

static float sc_trim_kd_word_f(const uint32_t *w, uint32_t i)
{
    return sc_trim_bits_float(w[i]);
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
                                           float eps, sc_trim_word_hit *h)
{
    uint32_t head = w[set];
    int n = (int)(head & 0x0fffffffu);
    uint32_t kind = head >> 28;
    int falling = kind == SC_TRIM_KD_SET_FALLING;
    const uint32_t rec0 = set + 1;
#define REC(k) (rec0 + SC_TRIM_KD_SET_RECORD * (uint32_t)(k))
    float first_lo[2], first_hi[2], last_lo[2], last_hi[2];
    (void)first_hi, (void)last_lo;
    sc_trim_kd_curve_ends(w, REC(0), falling, first_lo, first_hi);
    sc_trim_kd_curve_ends(w, REC(n - 1), falling, last_lo, last_hi);
    /* A horizontal line is never crossed; a set is not crossed outside its v-range. */
    if (kind == SC_TRIM_KD_SET_HORIZONTAL || p[1] < first_lo[1] || p[1] >= last_hi[1])
        return 0;
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int c = (lo + hi) / 2;
        const uint32_t r = REC(c);
        float umin = sc_trim_kd_word_f(w, r), vmin = sc_trim_kd_word_f(w, r + 1),
              umax = sc_trim_kd_word_f(w, r + 2), vmax = sc_trim_kd_word_f(w, r + 3);
        if (p[1] < vmin) {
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
            if (p[0] < umin || p[0] >= umax)
                return p[0] < umin;
            return sc_trim_curve_words_crosses(w + base + w[r + 4], p, eps, h);
        }
    }
#undef REC
    return 0; /* only reachable across a gap between curves, which the build never leaves */
}

/* Offers the set's curves nearest to p to the hit (curve_words.h: each is narrowed towards p
 * when its box is nearer than the hit's piece). The curves are sorted along the set's axis (v,
 * or u for a horizontal set), so the curve whose range holds p's coordinate is found by binary
 * search on the bounds; its two neighbours are offered too, because under an anisotropic
 * Jacobian the nearest curve in pixels may be the next one along the axis. The search's last
 * bisection box is not used: it is often far from p (thesis §3.5.4 needs the curve near p). */
static void sc_trim_kd_offer_set(const uint32_t *w, uint32_t base, uint32_t set, const float p[2],
                                 const float unit[2], float eps, sc_trim_word_hit *h)
{
    uint32_t head = w[set];
    int n = (int)(head & 0x0fffffffu);
    uint32_t kind = head >> 28;
    int horizontal = kind == SC_TRIM_KD_SET_HORIZONTAL;
    const uint32_t rec0 = set + 1;
    /* A monotone set lies in the box of its first curve's lower and last curve's upper end: a
     * set no nearer than the hit's piece (or the search radius) has nothing to offer. */
    float first_lo[2], first_hi[2], last_lo[2], last_hi[2];
    (void)first_hi, (void)last_lo;
    sc_trim_kd_curve_ends(w, rec0, kind == SC_TRIM_KD_SET_FALLING, first_lo, first_hi);
    sc_trim_kd_curve_ends(w, rec0 + SC_TRIM_KD_SET_RECORD * (uint32_t)(n - 1), kind == SC_TRIM_KD_SET_FALLING,
                          last_lo, last_hi);
    if (sc_trim_curve_words_box_dist(p, first_lo, last_hi, unit) >= h->dist)
        return;
    /* first curve whose upper bound along the axis (vmax, or umax) exceeds p's coordinate */
    float x = horizontal ? p[0] : p[1];
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int c = (lo + hi) / 2;
        if (x < sc_trim_kd_word_f(w, rec0 + SC_TRIM_KD_SET_RECORD * (uint32_t)c + (horizontal ? 2u : 3u)))
            hi = c;
        else
            lo = c + 1;
    }
    for (int k = lo - 1; k <= lo + 1; ++k)
        if (k >= 0 && k < n)
            sc_trim_curve_words_offer(w + base + w[rec0 + SC_TRIM_KD_SET_RECORD * (uint32_t)k + 4u], p, unit,
                                      eps, h);
}

/* Descends from the root to the leaf holding p (p < split goes to the first child, which
 * directly follows its parent) and narrows cell (umin, vmin, umax, vmax; the root cell on
 * entry) to the leaf's cell. The loop is bounded by the build's depth and leaves by an explicit
 * break: with the leaf test as the loop condition, llvmpipe's fragment shaders ran the GLSL
 * mirror ~100x slower for points outside the root cell (shaders/trim/classify_kd.glsl); the
 * bound also keeps corrupt words from looping forever. The node word is read once per step and
 * the axis picks p.x or p.y explicitly: indexing p[axis] in this loop miscompiled on Mesa 22.3
 * llvmpipe (the leaf word read after the loop came back 0). */
static uint32_t sc_trim_kd_find_leaf(const uint32_t *w, uint32_t base, uint32_t node, const float p[2],
                                     float cell[4])
{
    for (int depth = 0; depth <= SC_TRIM_KD_MAX_DEPTH; ++depth) {
        uint32_t word = w[node];
        if ((word & 3u) == SC_TRIM_KD_LEAF)
            break;
        float split = sc_trim_kd_word_f(w, node + 1);
        int along_u = (word & 3u) == 0u;
        int first = (along_u ? p[0] : p[1]) < split;
        if (along_u && first)
            cell[2] = split;
        else if (along_u)
            cell[0] = split;
        else if (first)
            cell[3] = split;
        else
            cell[1] = split;
        node = first ? node + 2 : base + (word >> 2);
    }
    return node;
}

/* Offers the sets of one leaf, listed and near ones (kdtree.h), to the hit; crossings of the
 * listed ones are counted only when `count` is set, of the near ones never. With radius 0
 * (h->dist == 0: nothing can be nearer) only the listed sets are searched, for the parity. */
static int sc_trim_kd_leaf_sets(const uint32_t *w, uint32_t base, uint32_t leaf, int count, const float p[2],
                                const float unit[2], float eps, sc_trim_word_hit *h)
{
    int parity = 0;
    const int search = h->dist > 0.0f;
    const uint32_t listed = w[leaf] >> 3, all = search ? listed + w[leaf + 1] : count ? listed : 0u;
    for (uint32_t i = 0; i < all; ++i) {
        uint32_t set = base + w[leaf + 2 + i];
        if (count && i < listed)
            parity ^= sc_trim_kd_bin_search_curve_set(w, base, set, p, eps, h);
        if (search)
            sc_trim_kd_offer_set(w, base, set, p, unit, eps, h);
    }
    return parity;
}

/* Step across a lower cell side into the neighbour (normalised units). Cells thinner than this
 * are skipped over, which only costs the hit a candidate, never the classification. */
#define SC_TRIM_KD_PROBE_STEP 1e-6f

/* The curve nearest to p may lie in a neighbouring cell (p's leaf may even be empty), and the
 * coverage estimation needs it for pixels near a cell side: each side of the cell of q (p
 * clamped into the root cell) nearer to q than the hit's piece (than the search radius while
 * there is none) has its neighbour leaf, found at q moved just across the side, offered as well. One
 * ring of neighbours only: a curve two cells away lies beyond a whole cell. */
static void sc_trim_kd_offer_neighbours(const uint32_t *w, uint32_t base, uint32_t root,
                                        const float root_cell[4], const float cell[4], const float p[2],
                                        const float q[2], const float unit[2], float eps, sc_trim_word_hit *h)
{
    for (int side = 0; side < 4; ++side) {
        int along_u = side == 0 || side == 2;
        float x = along_u ? q[0] : q[1], edge = cell[side];
        if (edge == root_cell[side])
            continue; /* the root cell's side: nothing beyond it */
        float gap = fabsf(x - edge) * (along_u ? unit[0] : unit[1]);
        if (gap >= h->dist)
            continue; /* beyond the hit's piece or the search radius */
        float r[2] = {q[0], q[1]};
        float across = side < 2 ? edge - SC_TRIM_KD_PROBE_STEP : edge;
        if (along_u)
            r[0] = across;
        else
            r[1] = across;
        float nc[4] = {root_cell[0], root_cell[1], root_cell[2], root_cell[3]};
        uint32_t leaf = sc_trim_kd_find_leaf(w, base, root, r, nc);
        sc_trim_kd_leaf_sets(w, base, leaf, 0, p, unit, eps, h);
    }
}

sc_trim_hit sc_trim_kd_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 pt, float radius)
{
    sc_trim_face_header fh = sc_trim_face_header_read(words, face_offset);
    if (fh.flags & SC_TRIM_FACE_UNTRIMMED)
        return (sc_trim_hit){.inside = 1};
    float p[2];
    sc_trim_face_map_apply(&fh.map, pt, p);
    const uint32_t pay = face_offset + fh.root;
    const float umin = sc_trim_kd_word_f(words, pay + 2), vmin = sc_trim_kd_word_f(words, pay + 3),
                umax = sc_trim_kd_word_f(words, pay + 4), vmax = sc_trim_kd_word_f(words, pay + 5);
    /* Outside the trim curves' box every closed loop is crossed an even number of times; the
     * leaf of p clamped into the box still gives the coverage the curves nearest to p (a pixel
     * just outside the box may touch them). */
    int in_box = p[0] >= umin && p[0] < umax && p[1] >= vmin && p[1] < vmax;
    sc_trim_word_hit h = sc_trim_word_hit_start(radius);
    const float unit[2] = {1.0f / fh.map.scale[0], 1.0f / fh.map.scale[1]};
    if (!in_box && !(h.dist > 0.0f)) /* radius 0: parity only */
        return sc_trim_word_hit_finish(&h, &fh.map, p, unit, 0);
    float q[2] = {fminf(fmaxf(p[0], umin), umax), fminf(fmaxf(p[1], vmin), vmax)};
    float eps = sc_trim_kd_word_f(words, pay);
    const float root_cell[4] = {umin, vmin, umax, vmax};
    float cell[4] = {umin, vmin, umax, vmax};
    const uint32_t root = face_offset + words[pay + 1];
    uint32_t leaf = sc_trim_kd_find_leaf(words, face_offset, root, q, cell);
    int parity = sc_trim_kd_leaf_sets(words, face_offset, leaf, in_box, p, unit, eps, &h);
    if (in_box)
        parity ^= (int)((words[leaf] >> 2) & 1u);
    sc_trim_kd_offer_neighbours(words, face_offset, root, root_cell, cell, p, q, unit, eps, &h);
    return sc_trim_word_hit_finish(&h, &fh.map, p, unit, parity);
}
