// SC_TRIM_CURVE_LIST, the plain baseline of thesis Table 3.3 — GLSL mirror of
// src/trim/curve_list.c: every bi-monotonic segment of the face in one list (bounds + curve
// record), tested one after the other with the crossing rule of segment.h.
// Layout: docs/trim-layout-baselines.md.
#ifndef SC_TRIM_CLASSIFY_CURVE_LIST_GLSL
#define SC_TRIM_CLASSIFY_CURVE_LIST_GLSL

#include "trim/curve_words.glsl"

// Payload words before the first segment: count, eps. Each segment: 4 bound words + record.
#define SC_TRIM_LIST_HEAD_WORDS 2u
#define SC_TRIM_LIST_BOUND_WORDS 4u

// Classifies p, given in the face's own (u,v), of the face record at word `face`; boundary
// pieces are searched within `radius` face units of p (partition.h, sc_trim_classify_within).
sc_trim_hit sc_trim_curve_list_classify(uint face, vec2 pd, float radius)
{
    sc_trim_baseline_face f;
    sc_trim_word_hit hit = sc_trim_word_hit_start(radius);
    if (!sc_trim_baseline_face_open(face, pd, f))
        return sc_trim_hit(true, false, vec2(0.0), vec2(0.0), vec2(0.0), 0);
    vec2 p = f.p, unit = f.unit;
    uint w = f.payload, n = f.count;
    float eps = f.eps;
    bool parity = false;
    uint s = w + SC_TRIM_LIST_HEAD_WORDS;
    for (uint i = 0u; i < n; ++i) {
        uint rec = s + SC_TRIM_LIST_BOUND_WORDS;
        sc_trim_curve c = sc_trim_curve_record(rec);
        // half-open v-range [vmin, vmax): shared end points count once, horizontals never
        if (sc_trim_bits_float(s + 2u) <= p.y && p.y < sc_trim_bits_float(s + 3u))
            parity = parity != sc_trim_curve_words_crosses(c, p, eps, hit);
        if (hit.dist > 0.0) // radius 0, or a piece through p: nothing can be nearer
            sc_trim_curve_words_offer(c, p, unit, eps, hit);
        s = rec + sc_trim_curve_words_size(rec);
    }
    return sc_trim_word_hit_finish(hit, f.h, p, unit, parity);
}

#endif
