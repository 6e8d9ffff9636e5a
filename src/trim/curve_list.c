/* SC_TRIM_CURVE_LIST, the plain baseline of thesis Table 3.3: every bi-monotonic segment of the
 * face in one list (bounds + curve record), tested one after the other with the crossing rule of
 * segment.h. No partition at all, so it is what the kd-tree and the double-binary partition are
 * measured against. Layout: docs/trim-layout-baselines.md. */
#include "trim/curve_words.h"
#include "trim/methods.h"

#include "core/error.h"

#include <math.h>

/* Payload words before the first segment: count, eps. Each segment: 4 bound words + record. */
#define LIST_HEAD_WORDS  2u
#define LIST_BOUND_WORDS 4u

sc_status sc_trim_curve_list_serialize(const sc_trim_segment *segs, int n, const sc_face *face,
                                       const sc_trim_build_desc *d, sc_trim_buffer *b, sc_error *err)
{
    size_t base = b->n_words;
    sc_box2 box = sc_box2_empty();
    for (int i = 0; i < n; ++i)
        sc_box2_add(&box, segs[i].box.min), sc_box2_add(&box, segs[i].box.max);
    sc_trim_face_map map = sc_trim_face_map_from_box(box);
    sc_error local = {0};
    sc_error *e = err ? err : &local;
    if (sc_trim_face_header_write(b, SC_TRIM_CURVE_LIST, n > 0 ? 0u : SC_TRIM_FACE_UNTRIMMED, &map, e) !=
        SC_OK)
        return sc_trim_words_rollback(b, base, face, e, "curve-list");
    if (n == 0)
        return SC_OK;
    uint32_t *head = sc_trim_buffer_grow(b, LIST_HEAD_WORDS, e);
    if (!head)
        return sc_trim_words_rollback(b, base, face, e, "curve-list");
    head[0] = (uint32_t)n;
    head[1] = sc_trim_float_bits(sc_trim_curve_words_eps(d));
    for (int i = 0; i < n; ++i) {
        size_t at = b->n_words;
        uint32_t off;
        if (!sc_trim_buffer_grow(b, LIST_BOUND_WORDS, e) ||
            sc_trim_curve_words_write(&segs[i], &map, b, base, &off, e) != SC_OK)
            return sc_trim_words_rollback(b, base, face, e, "curve-list");
        /* Bounds from the stored record's own end points, so that the v-range test and the
         * bisection see the same numbers. */
        float first[2], last[2];
        sc_trim_curve c = sc_trim_curve_record(b->words + at + LIST_BOUND_WORDS);
        sc_trim_curve_words_ends(&c, first, last);
        uint32_t *w = b->words + at;
        w[0] = sc_trim_float_bits(fminf(first[0], last[0]));
        w[1] = sc_trim_float_bits(fmaxf(first[0], last[0]));
        w[2] = sc_trim_float_bits(first[1]);
        w[3] = sc_trim_float_bits(last[1]);
    }
    return SC_OK;
}

sc_trim_hit sc_trim_curve_list_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 pd, float radius)
{
    sc_trim_baseline_face f;
    if (!sc_trim_baseline_face_open(words, face_offset, pd, &f))
        return (sc_trim_hit){.inside = 1};
    const float *p = f.p, *unit = f.unit, eps = f.eps;
    const uint32_t *w = f.payload, n = f.count;
    sc_trim_word_hit hit = sc_trim_word_hit_start(radius);
    int parity = 0;
    const uint32_t *s = w + LIST_HEAD_WORDS;
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t *rec = s + LIST_BOUND_WORDS;
        const sc_trim_curve c = sc_trim_curve_record(rec);
        /* half-open v-range [vmin, vmax): shared end points count once, horizontals never */
        if (sc_trim_bits_float(s[2]) <= p[1] && p[1] < sc_trim_bits_float(s[3]))
            parity ^= sc_trim_curve_words_crosses(&c, p, eps, &hit);
        if (hit.dist > 0.0f) /* radius 0, or a piece through p: nothing can be nearer */
            sc_trim_curve_words_offer(&c, p, unit, eps, &hit);
        s = rec + SC_TRIM_CURVE_WORDS(rec[0] & 0xffu);
    }
    return sc_trim_word_hit_finish(&hit, &f.h.map, p, unit, parity);
}
