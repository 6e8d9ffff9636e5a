/* In-search trim classification (thesis §3.5.3, Algorithm 3.1) on the serialised kd method
 * words. Float arithmetic throughout, like the GPU: shaders/trim/classify_kd.glsl mirrors every
 * function here with the same name and comments, so the two return the same answer for the same
 * words. Layout: docs/trim-layout.md, "kd method". The curves of a set are read through
 * curve_words.h's sc_trim_curve: the bisection inside one curve and the narrowing of the hit's
 * piece are the shared word-level ones the baseline methods use. */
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

/* GLSL's clamp() by comparisons: libm's fminf/fmaxf are calls here (curve_words.c). */
static float sc_trim_kd_clamp(float x, float lo, float hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* A curve set's header and where its vertices and inner control points start (layout:
 * docs/trim-layout.md, "Curve set"). */
typedef struct sc_trim_kd_set {
    int n;         /* curves */
    uint32_t kind; /* 0 rising, SC_TRIM_KD_SET_FALLING, SC_TRIM_KD_SET_HORIZONTAL */
    int degree;
    int inner_words; /* 2 (polynomial) or 3 (rational) per inner control point */
    uint32_t vert;   /* word of vertex 0; vertex k at vert + 2k */
    uint32_t inner;  /* word of curve 0's first inner control point */
} sc_trim_kd_set;

static sc_trim_kd_set sc_trim_kd_set_read(const uint32_t *w, uint32_t set)
{
    uint32_t head = w[set];
    sc_trim_kd_set s;
    s.n = (int)(head & SC_TRIM_KD_SET_MAX_CURVES);
    s.degree = (int)((head >> SC_TRIM_KD_SET_DEGREE_SHIFT) & 31u);
    s.inner_words = (head >> SC_TRIM_KD_SET_RATIONAL_SHIFT) & 1u ? 3 : 2;
    s.kind = head >> SC_TRIM_KD_SET_KIND_SHIFT;
    s.vert = set + 1;
    s.inner = s.vert + 2 * ((uint32_t)s.n + 1);
    return s;
}

/* Vertex k of the set: the lower end of curve k and the upper end of curve k-1 (v grows with
 * k; horizontal sets: u grows). */
static void sc_trim_kd_vertex(const uint32_t *w, const sc_trim_kd_set *s, int k, float out[2])
{
    out[0] = sc_trim_kd_word_f(w, s->vert + 2 * (uint32_t)k);
    out[1] = sc_trim_kd_word_f(w, s->vert + 2 * (uint32_t)k + 1);
}

/* Curve k of the set for the shared curve code (curve_words.h): its end points are vertices k
 * and k+1 (weight 1), its inner control points are its own. */
static sc_trim_curve sc_trim_kd_set_curve(const uint32_t *w, const sc_trim_kd_set *s, int k)
{
    const uint32_t *v = w + s->vert + 2 * (uint32_t)k;
    return (sc_trim_curve){
        v,         v + 2, w + s->inner + (uint32_t)k * (uint32_t)(s->degree - 1) * (uint32_t)s->inner_words,
        s->degree, 2,     s->inner_words};
}

/* BINSEARCHCURVESET (Algorithm 3.1) with the half-open v rule: returns the number of crossings
 * (0/1) of the +u ray from p with the set. Curve k spans vertices V_k (lower) to V_k+1 (upper)
 * and covers [V_k.v, V_k+1.v). The curves below curve c lie in u <= V_c.u (rising set) or
 * u >= V_c.u (falling set), those above in u >= V_c+1.u or u <= V_c+1.u, so p's side of the
 * centre's end points often decides for a whole subset; the subset's own outer end decides the
 * other way. */
static int sc_trim_kd_bin_search_curve_set(const uint32_t *w, uint32_t set, const float p[2], float eps,
                                           sc_trim_word_hit *h)
{
    const sc_trim_kd_set s = sc_trim_kd_set_read(w, set);
    const int falling = s.kind == SC_TRIM_KD_SET_FALLING;
    float first[2], last[2];
    sc_trim_kd_vertex(w, &s, 0, first);
    sc_trim_kd_vertex(w, &s, s.n, last);
    /* A horizontal line is never crossed; a set is not crossed outside its v-range. */
    if (s.kind == SC_TRIM_KD_SET_HORIZONTAL || p[1] < first[1] || p[1] >= last[1])
        return 0;
    int lo = 0, hi = s.n - 1;
    while (lo <= hi) {
        int c = (lo + hi) / 2;
        float a[2], b[2], outer[2];
        sc_trim_kd_vertex(w, &s, c, a);
        sc_trim_kd_vertex(w, &s, c + 1, b);
        if (p[1] < a[1]) {
            sc_trim_kd_vertex(w, &s, lo, outer);
            if (!falling) {
                if (p[0] >= a[0])
                    return 0;
                if (p[0] < outer[0])
                    return 1;
            } else {
                if (p[0] < a[0])
                    return 1;
                if (p[0] >= outer[0])
                    return 0;
            }
            hi = c - 1;
        } else if (p[1] >= b[1]) {
            sc_trim_kd_vertex(w, &s, hi + 1, outer);
            if (!falling) {
                if (p[0] < b[0])
                    return 1;
                if (p[0] >= outer[0])
                    return 0;
            } else {
                if (p[0] >= b[0])
                    return 0;
                if (p[0] < outer[0])
                    return 1;
            }
            lo = c + 1;
        } else {
            /* the set is monotone in u: its vertices' u are ordered by the slope */
            float umin = falling ? b[0] : a[0], umax = falling ? a[0] : b[0];
            if (p[0] < umin || p[0] >= umax)
                return p[0] < umin;
            const sc_trim_curve curve = sc_trim_kd_set_curve(w, &s, c);
            return sc_trim_curve_words_crosses(&curve, p, eps, h);
        }
    }
    return 0; /* only reachable across a gap between curves, which the build never leaves */
}

/* Offers the set's curves nearest to p to the hit (curve_words.h: each is narrowed towards p
 * when its box is nearer than the hit's piece). The curves are sorted along the set's axis (v,
 * or u for a horizontal set), so the curve whose range holds p's coordinate is found by binary
 * search on the vertices; its two neighbours are offered too, because under an anisotropic
 * Jacobian the nearest curve in pixels may be the next one along the axis. The search's last
 * bisection box is not used: it is often far from p (thesis §3.5.4 needs the curve near p). */
static void sc_trim_kd_offer_set(const uint32_t *w, uint32_t set, const float p[2], const float unit[2],
                                 float eps, sc_trim_word_hit *h)
{
    const sc_trim_kd_set s = sc_trim_kd_set_read(w, set);
    const int horizontal = s.kind == SC_TRIM_KD_SET_HORIZONTAL;
    /* A monotone set lies in the box of its first and last vertex: a set no nearer than the
     * hit's piece (or the search radius) has nothing to offer. */
    float first[2], last[2];
    sc_trim_kd_vertex(w, &s, 0, first);
    sc_trim_kd_vertex(w, &s, s.n, last);
    if (sc_trim_curve_words_box_dist(p, first, last, unit) >= h->dist)
        return;
    /* first curve whose upper end along the axis (v, or u) exceeds p's coordinate */
    float x = horizontal ? p[0] : p[1];
    int lo = 0, hi = s.n - 1;
    while (lo < hi) {
        int c = (lo + hi) / 2;
        float b[2];
        sc_trim_kd_vertex(w, &s, c + 1, b);
        if (x < (horizontal ? b[0] : b[1]))
            hi = c;
        else
            lo = c + 1;
    }
    for (int k = lo - 1; k <= lo + 1; ++k)
        if (k >= 0 && k < s.n) {
            const sc_trim_curve curve = sc_trim_kd_set_curve(w, &s, k);
            sc_trim_curve_words_offer(&curve, p, unit, eps, h);
        }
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
 * (h->dist == 0: nothing can be nearer) only the listed sets are searched, for the parity. The
 * crossings leave the hit's piece alone, so counting first and offering after gives what doing
 * both per set gives; as two loops whose trip count is 0 when not needed, neither costs anything
 * then even on llvmpipe, which runs an if body masked for the whole SIMD group but leaves a loop
 * once no lane is active (docs/trim-layout-baselines.md, Table 3.3 on the GPU). */
static int sc_trim_kd_leaf_sets(const uint32_t *w, uint32_t base, uint32_t leaf, int count, const float p[2],
                                const float unit[2], float eps, sc_trim_word_hit *h)
{
    int parity = 0;
    const uint32_t word = w[leaf], listed = (word >> 3) & SC_TRIM_KD_LEAF_MAX_COUNT;
    const uint32_t counted = count ? listed : 0u;
    const uint32_t offered = h->dist > 0.0f ? listed + (word >> SC_TRIM_KD_LEAF_NEAR_SHIFT) : 0u;
    for (uint32_t i = 0; i < counted; ++i)
        parity ^= sc_trim_kd_bin_search_curve_set(w, base + w[leaf + 1 + i], p, eps, h);
    for (uint32_t i = 0; i < offered; ++i)
        sc_trim_kd_offer_set(w, base + w[leaf + 1 + i], p, unit, eps, h);
    return parity;
}

/* Step across a lower cell side into the neighbour (normalised units). Cells thinner than this
 * are skipped over, which only costs the hit a candidate, never the classification. */
#define SC_TRIM_KD_PROBE_STEP 1e-6f

/* The curve nearest to p may lie in a neighbouring cell (p's leaf may even be empty), and the
 * coverage estimation needs it for pixels near a cell side: each side of the cell of q (p
 * clamped into the root cell) nearer to q than the hit's piece (than the search radius while
 * there is none) has its neighbour leaf, found at q moved just across the side, offered as
 * well. One ring of neighbours only: a curve two cells away lies beyond a whole cell. */
static void sc_trim_kd_offer_neighbours(const uint32_t *w, uint32_t base, uint32_t root,
                                        const float root_cell[4], const float cell[4], const float p[2],
                                        const float q[2], const float unit[2], float eps, sc_trim_word_hit *h)
{
    const int sides = h->dist > 0.0f ? 4 : 0; /* radius 0: none is nearer (a loop, not an if: above) */
    for (int side = 0; side < sides; ++side) {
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
    float q[2] = {sc_trim_kd_clamp(p[0], umin, umax), sc_trim_kd_clamp(p[1], vmin, vmax)};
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
