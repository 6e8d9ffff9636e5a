// SC_TRIM_DOUBLE_BINARY, the SF2009 partition of [123] — GLSL mirror of
// src/trim/double_binary.c: binary search over the v-slabs, then over the slab's segments in u
// for the first segment right of p; the segment whose in-slab u-range holds p.u is decided by
// the curve bisection; the parity of the segments right of p is the answer.
// Layout: docs/trim-layout-baselines.md.
#ifndef SC_TRIM_CLASSIFY_DOUBLE_BINARY_GLSL
#define SC_TRIM_CLASSIFY_DOUBLE_BINARY_GLSL

#include "trim/curve_words.glsl"

#define SC_TRIM_DB_HEAD_WORDS 2u  // n_v, eps
#define SC_TRIM_DB_ENTRY_WORDS 3u // umin, umax, record offset

// First index in [0, cnt) of the slab's entries whose curve is right of p (cnt if none). The
// search is valid because the entries are in left-to-right order (see cmp_entry in the C file).
uint sc_trim_db_first_right(uint face, uint ent, uint cnt, vec2 p, float eps, inout sc_trim_word_hit hit)
{
    uint lo = 0u, hi = cnt;
    while (lo < hi) {
        uint m = (lo + hi) / 2u;
        uint e = ent + SC_TRIM_DB_ENTRY_WORDS * m;
        bool right;
        if (p.x < sc_trim_bits_float(e))
            right = true;
        else if (p.x >= sc_trim_bits_float(e + 1u))
            right = false;
        else
            right = sc_trim_curve_words_crosses(sc_trim_curve_record(face + SC_TRIM_WORD(e + 2u)), p, eps, hit);
        if (right)
            hi = m;
        else
            lo = m + 1u;
    }
    return lo;
}

// First entry whose in-slab bounds' midpoint is right of u: where p would sit in the slab's
// order, from the bounds alone (used only to pick hit candidates).
uint sc_trim_db_position_by_bounds(uint ent, uint cnt, float u)
{
    uint lo = 0u, hi = cnt;
    while (lo < hi) {
        uint m = (lo + hi) / 2u;
        uint e = ent + SC_TRIM_DB_ENTRY_WORDS * m;
        if (u < 0.5 * (sc_trim_bits_float(e) + sc_trim_bits_float(e + 1u)))
            hi = m;
        else
            lo = m + 1u;
    }
    return lo;
}

// The curves just left and right of position k of a slab are the candidates for p's nearest
// piece.
void sc_trim_db_offer_around(uint face, uint ent, uint cnt, uint k, vec2 p, vec2 unit, float eps,
                             inout sc_trim_word_hit hit)
{
    for (uint i = k > 0u ? k - 1u : 0u; i <= k && i < cnt; ++i)
        sc_trim_curve_words_offer(sc_trim_curve_record(face + SC_TRIM_WORD(ent + SC_TRIM_DB_ENTRY_WORDS * i + 2u)), p, unit, eps, hit);
}

// Classifies p, given in the face's own (u,v), of the face record at word `face`; boundary
// pieces are searched within `radius` face units of p (partition.h, sc_trim_classify_within).
sc_trim_hit sc_trim_double_binary_classify(uint face, vec2 pd, float radius)
{
    sc_trim_baseline_face f;
    sc_trim_word_hit hit = sc_trim_word_hit_start(radius);
    if (!sc_trim_baseline_face_open(face, pd, f))
        return sc_trim_hit(true, false, vec2(0.0), vec2(0.0), vec2(0.0), 0);
    vec2 p = f.p, unit = f.unit;
    uint w = f.payload, n_v = f.count;
    float eps = f.eps;
    uint vs = w + SC_TRIM_DB_HEAD_WORDS, start = vs + n_v, ent = start + n_v;
    if (n_v < 2u)
        return sc_trim_word_hit_finish(hit, f.h, p, unit, false);
    // Slab k with vs[k] <= p.v < vs[k+1]; outside all slabs no ray crosses anything, but the
    // nearest slab still gives the coverage its boundary piece.
    bool in_range = sc_trim_bits_float(vs) <= p.y && p.y < sc_trim_bits_float(vs + n_v - 1u);
    uint lo = 0u, hi = n_v - 1u;
    while (hi - lo > 1u) {
        uint m = (lo + hi) / 2u;
        if (p.y < sc_trim_bits_float(vs + m))
            hi = m;
        else
            lo = m;
    }
    uint se = ent + SC_TRIM_DB_ENTRY_WORDS * SC_TRIM_WORD(start + lo);
    uint cnt = SC_TRIM_WORD(start + lo + 1u) - SC_TRIM_WORD(start + lo);
    uint k = in_range ? sc_trim_db_first_right(face, se, cnt, p, eps, hit) : cnt;
    bool inside = in_range && ((cnt - k) & 1u) != 0u;
    if (!(hit.dist > 0.0)) // radius 0: parity only
        return sc_trim_word_hit_finish(hit, f.h, p, unit, inside);
    if (!in_range)
        k = sc_trim_db_position_by_bounds(se, cnt, p.x);
    sc_trim_db_offer_around(face, se, cnt, k, p, unit, eps, hit);
    // The nearest boundary piece may lie in another slab (thin slabs pile up near a loop's v
    // extrema): walk the slabs outwards on both sides while the slab's near boundary is closer
    // to p (in face units) than the hit's piece, or the search radius, offering each one's
    // curves around p. The walk is a bounded loop left by explicit breaks (llvmpipe, see
    // classify_kd.glsl's descent).
    for (int side = 0; side < 2; ++side) {
        uint j = side == 1 ? lo + 1u : lo;
        for (uint it = 0u; it < n_v; ++it) {
            if (side == 1 ? j + 1u >= n_v : j == 0u)
                break;
            uint s_j = side == 1 ? j : j - 1u; // the slab entered: above vs[j] or below vs[j]
            float gap = abs(p.y - sc_trim_bits_float(vs + j)) * unit.y;
            if (gap >= hit.dist)
                break;
            uint sj = ent + SC_TRIM_DB_ENTRY_WORDS * SC_TRIM_WORD(start + s_j);
            uint cj = SC_TRIM_WORD(start + s_j + 1u) - SC_TRIM_WORD(start + s_j);
            sc_trim_db_offer_around(face, sj, cj, sc_trim_db_position_by_bounds(sj, cj, p.x), p, unit, eps, hit);
            j = side == 1 ? j + 1u : j - 1u;
        }
    }
    return sc_trim_word_hit_finish(hit, f.h, p, unit, inside);
}

#endif
