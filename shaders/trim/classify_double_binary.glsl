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
        if (p.x < sc_trim_word_float(e))
            right = true;
        else if (p.x >= sc_trim_word_float(e + 1u))
            right = false;
        else
            right = sc_trim_curve_words_crosses(face + SC_TRIM_WORD(e + 2u), p, eps, hit);
        if (right)
            hi = m;
        else
            lo = m + 1u;
    }
    return lo;
}

// Classifies p, given in the face's own (u,v), of the face record at word `face`.
sc_trim_hit sc_trim_double_binary_classify(uint face, vec2 pd)
{
    sc_trim_face_header h = sc_trim_face_header_read(face);
    sc_trim_word_hit hit = sc_trim_word_hit(false, 0.0, vec2(0.0), vec2(0.0), 0);
    if ((h.flags & SC_TRIM_FACE_UNTRIMMED) != 0u)
        return sc_trim_hit(true, false, vec2(0.0), vec2(0.0), vec2(0.0), 0);
    vec2 p = pd * h.scale + h.offset, unit = 1.0 / h.scale;
    uint w = face + h.root;
    uint n_v = SC_TRIM_WORD(w);
    float eps = sc_trim_word_float(w + 1u);
    uint vs = w + SC_TRIM_DB_HEAD_WORDS, start = vs + n_v, ent = start + n_v;
    if (n_v < 2u)
        return sc_trim_word_hit_finish(hit, h, p, unit, false);
    // Slab k with vs[k] <= p.v < vs[k+1]; outside all slabs no ray crosses anything, but the
    // nearest slab still gives the coverage its boundary piece.
    bool in_range = sc_trim_word_float(vs) <= p.y && p.y < sc_trim_word_float(vs + n_v - 1u);
    uint lo = 0u, hi = n_v - 1u;
    while (hi - lo > 1u) {
        uint m = (lo + hi) / 2u;
        if (p.y < sc_trim_word_float(vs + m))
            hi = m;
        else
            lo = m;
    }
    uint se = ent + SC_TRIM_DB_ENTRY_WORDS * SC_TRIM_WORD(start + lo);
    uint cnt = SC_TRIM_WORD(start + lo + 1u) - SC_TRIM_WORD(start + lo);
    // outside: search at the slab's mid-height, which only positions the hit candidates
    vec2 q = vec2(p.x, 0.5 * (sc_trim_word_float(vs + lo) + sc_trim_word_float(vs + lo + 1u)));
    uint k = sc_trim_db_first_right(face, se, cnt, in_range ? p : q, eps, hit);
    // The curves just left and right of p in its slab are the candidates for its nearest piece.
    if (k > 0u)
        sc_trim_curve_words_offer(face + SC_TRIM_WORD(se + SC_TRIM_DB_ENTRY_WORDS * (k - 1u) + 2u), p, unit, eps, hit);
    if (k < cnt)
        sc_trim_curve_words_offer(face + SC_TRIM_WORD(se + SC_TRIM_DB_ENTRY_WORDS * k + 2u), p, unit, eps, hit);
    return sc_trim_word_hit_finish(hit, h, p, unit, in_range && ((cnt - k) & 1u) != 0u);
}

#endif
