/* SC_TRIM_DOUBLE_BINARY, the SF2009 partition of [123] (Schollmeyer & Fröhlich 2009), baseline
 * of thesis Table 3.3: the domain is cut into v-slabs at every segment end point's v; inside a
 * slab every segment that spans it is monotone and no two intersect, so they have one
 * left-to-right order. A point is classified by a binary search over the slabs in v, then a
 * binary search over the slab's segments in u for the first segment right of p; the segment
 * whose in-slab u-range holds p.u is decided by the curve bisection. The parity of the number of
 * segments right of p is the answer. Its weakness, which motivates the kd-tree of §3.5.2
 * (Fig. 3.3b), is visible in the size: a long segment is listed in every slab it spans.
 * Layout: docs/trim-layout-baselines.md. */
#include "trim/curve_words.h"
#include "trim/methods.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DB_HEAD_WORDS  2u /* n_v, eps */
#define DB_ENTRY_WORDS 3u /* umin, umax, record offset */
/* In-slab u-bounds come from float bisection on the stored curve; this pad (~8 float ulps at 1)
 * keeps them conservative, so a point outside them is certainly on that side of the curve. */
#define DB_BOUND_PAD 1e-6f

typedef struct db_entry {
    float umin, umax;
    float key;    /* u at the slab's mid-height (build only) */
    uint32_t rec; /* offset of the record in the scratch buffer */
} db_entry;

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Left-to-right order inside a slab: non-intersecting curves that both span the slab keep one
 * order at every height inside it, so u at mid-height sorts them. (The u-bounds alone do not:
 * two curves sharing both end points — an arc and its chord — have equal bounds.) */
static int cmp_entry(const void *a, const void *b)
{
    const db_entry *x = a, *y = b;
    return (x->key > y->key) - (x->key < y->key);
}

typedef struct db_rec {
    float lower, upper; /* v of the record's end points */
    uint32_t off;       /* in the scratch buffer */
} db_rec;

static int cmp_rec_lower(const void *a, const void *b)
{
    float x = ((const db_rec *)a)->lower, y = ((const db_rec *)b)->lower;
    return (x > y) - (x < y);
}

/* Parameter bracket of the crossing of height v on a record (v non-decreasing in t): returns t
 * with v(t) <= v when `below`, else with v(t) >= v, as close as float bisection gets. */
static float t_at_v(const sc_trim_curve *rec, float v, int below)
{
    float lo = 0.0f, hi = 1.0f, q[2];
    for (int it = 0; it < SC_TRIM_CURVE_MAX_STEPS; ++it) {
        float tm = 0.5f * (lo + hi);
        sc_trim_curve_words_eval(rec, tm, q);
        if (q[1] <= v)
            lo = tm;
        else
            hi = tm;
    }
    return below ? lo : hi;
}

sc_status sc_trim_double_binary_serialize(const sc_trim_segment *segs, int n, const sc_face *face,
                                          const sc_trim_build_desc *d, sc_trim_buffer *b, sc_error *err)
{
    size_t base = b->n_words;
    sc_error local = {0};
    sc_error *e = err ? err : &local;
    sc_box2 box = sc_box2_empty();
    for (int i = 0; i < n; ++i)
        sc_box2_add(&box, segs[i].box.min), sc_box2_add(&box, segs[i].box.max);
    sc_trim_face_map map = sc_trim_face_map_from_box(box);
    if (sc_trim_face_header_write(b, SC_TRIM_DOUBLE_BINARY, n > 0 ? 0u : SC_TRIM_FACE_UNTRIMMED, &map, e) !=
        SC_OK)
        return sc_trim_words_rollback(b, base, face, e, "double-binary");
    if (n == 0)
        return SC_OK;

    /* Records go to a scratch buffer first: the slab tables in front of them need their count
     * and offsets. Horizontal segments never cross a +u ray and span no slab: not stored. */
    sc_trim_buffer recs = {.method = SC_TRIM_DOUBLE_BINARY};
    uint32_t *rec_off = sc_calloc((size_t)n, sizeof *rec_off);
    float *vs = sc_calloc((size_t)n * 2, sizeof *vs);
    db_entry *ent = NULL;
    size_t n_ent = 0, cap_ent = 0;
    sc_status st = SC_OK;
    int n_rec = 0, n_v = 0;
    if (!rec_off || !vs) {
        st = sc_error_set(e, SC_ERR_NOMEM, NULL, 0, -1, "%d segments", n);
        goto done;
    }
    for (int i = 0; i < n; ++i) {
        if (segs[i].dir_v == 0)
            continue;
        uint32_t off;
        if ((st = sc_trim_curve_words_write(&segs[i], &map, &recs, 0, &off, e)) != SC_OK)
            goto done;
        float first[2], last[2];
        sc_trim_curve c = sc_trim_curve_record(recs.words + off);
        sc_trim_curve_words_ends(&c, first, last);
        if (!(first[1] < last[1])) { /* horizontal after rounding to float */
            recs.n_words = off;
            continue;
        }
        rec_off[n_rec++] = off;
        vs[n_v++] = first[1], vs[n_v++] = last[1];
    }
    qsort(vs, (size_t)n_v, sizeof *vs, cmp_float);
    int u = 0;
    for (int i = 0; i < n_v; ++i)
        if (u == 0 || vs[i] != vs[u - 1])
            vs[u++] = vs[i];
    n_v = u;

    /* Slab k = [vs[k], vs[k+1]) lists every record spanning it; start[k] indexes ent. A sweep
     * upwards keeps the records that span the current slab in `active` (added in order of their
     * lower end, dropped once their upper end is passed), so the build is O(E + n log n). */
    uint32_t *start = sc_calloc((size_t)n_v + 1, sizeof *start);
    db_rec *order = sc_calloc((size_t)n_rec + 1, sizeof *order),
           *active = sc_calloc((size_t)n_rec + 1, sizeof *active);
    if (!start || !order || !active) {
        free(start), free(order), free(active);
        st = sc_error_set(e, SC_ERR_NOMEM, NULL, 0, -1, "%d slabs", n_v);
        goto done;
    }
    for (int r = 0; r < n_rec; ++r) {
        float first[2], last[2];
        sc_trim_curve c = sc_trim_curve_record(recs.words + rec_off[r]);
        sc_trim_curve_words_ends(&c, first, last);
        order[r] = (db_rec){first[1], last[1], rec_off[r]};
    }
    qsort(order, (size_t)n_rec, sizeof *order, cmp_rec_lower);
    int n_act = 0, next = 0;
    for (int k = 0; k + 1 < n_v; ++k) {
        start[k] = (uint32_t)n_ent;
        for (; next < n_rec && order[next].lower <= vs[k]; ++next)
            active[n_act++] = order[next];
        int kept = 0;
        for (int a = 0; a < n_act; ++a) {
            db_rec r = active[a];
            const sc_trim_curve curve = sc_trim_curve_record(recs.words + r.off), *rec = &curve;
            if (r.upper <= vs[k])
                continue; /* ended below this slab: gone for good */
            active[kept++] = r;
            if (sc_grow((void **)&ent, &cap_ent, n_ent + 1, sizeof *ent) != 0) {
                free(start), free(order), free(active);
                st = sc_error_set(e, SC_ERR_NOMEM, NULL, 0, -1, "%zu slab entries", n_ent + 1);
                goto done;
            }
            /* vs holds every end point, so a record alive at vs[k] spans the whole slab */
            float t0 = r.lower == vs[k] ? 0.0f : t_at_v(rec, vs[k], 1);
            float t1 = r.upper == vs[k + 1] ? 1.0f : t_at_v(rec, vs[k + 1], 0);
            float q0[2], q1[2], qm[2];
            sc_trim_curve_words_eval(rec, t0, q0);
            sc_trim_curve_words_eval(rec, t1, q1);
            sc_trim_curve_words_eval(rec, t_at_v(rec, 0.5f * (vs[k] + vs[k + 1]), 1), qm);
            ent[n_ent++] = (db_entry){fminf(q0[0], q1[0]) - DB_BOUND_PAD, fmaxf(q0[0], q1[0]) + DB_BOUND_PAD,
                                      qm[0], r.off};
        }
        n_act = kept;
        qsort(ent + start[k], n_ent - start[k], sizeof *ent, cmp_entry);
    }
    free(order), free(active);
    start[n_v > 0 ? n_v - 1 : 0] = (uint32_t)n_ent;

    size_t head = DB_HEAD_WORDS + 2 * (size_t)n_v + DB_ENTRY_WORDS * n_ent;
    uint32_t *w = sc_trim_buffer_grow(b, head + recs.n_words, e);
    if (!w) {
        free(start);
        st = SC_ERR_NOMEM;
        goto done;
    }
    uint32_t rec_base = (uint32_t)(b->n_words - recs.n_words - base);
    w[0] = (uint32_t)n_v;
    w[1] = sc_trim_float_bits(sc_trim_curve_words_eps(d));
    for (int k = 0; k < n_v; ++k) {
        w[DB_HEAD_WORDS + k] = sc_trim_float_bits(vs[k]);
        w[DB_HEAD_WORDS + n_v + k] = start[k];
    }
    uint32_t *we = w + DB_HEAD_WORDS + 2 * n_v;
    for (size_t i = 0; i < n_ent; ++i) {
        we[DB_ENTRY_WORDS * i] = sc_trim_float_bits(ent[i].umin);
        we[DB_ENTRY_WORDS * i + 1] = sc_trim_float_bits(ent[i].umax);
        we[DB_ENTRY_WORDS * i + 2] = rec_base + ent[i].rec;
    }
    if (recs.n_words)
        memcpy(we + DB_ENTRY_WORDS * n_ent, recs.words, recs.n_words * sizeof(uint32_t));
    free(start);
done:
    free(rec_off);
    free(vs);
    free(ent);
    free(recs.words);
    return st == SC_OK ? SC_OK : sc_trim_words_rollback(b, base, face, e, "double-binary");
}

/* First index in [0, cnt) of the slab's entries whose curve is right of p (cnt if none). The
 * search is valid because the entries are in left-to-right order (see cmp_entry). */
static uint32_t first_right(const uint32_t *face, const uint32_t *ent, uint32_t cnt, const float p[2],
                            float eps, sc_trim_word_hit *hit)
{
    uint32_t lo = 0, hi = cnt;
    while (lo < hi) {
        uint32_t m = (lo + hi) / 2;
        const uint32_t *e = ent + DB_ENTRY_WORDS * m;
        int right;
        if (p[0] < sc_trim_bits_float(e[0]))
            right = 1;
        else if (p[0] >= sc_trim_bits_float(e[1]))
            right = 0;
        else {
            const sc_trim_curve c = sc_trim_curve_record(face + e[2]);
            right = sc_trim_curve_words_crosses(&c, p, eps, hit);
        }
        if (right)
            hi = m;
        else
            lo = m + 1;
    }
    return lo;
}

/* First entry whose in-slab bounds' midpoint is right of u: where p would sit in the slab's
 * order, from the bounds alone (used only to pick hit candidates). */
static uint32_t position_by_bounds(const uint32_t *ent, uint32_t cnt, float u)
{
    uint32_t lo = 0, hi = cnt;
    while (lo < hi) {
        uint32_t m = (lo + hi) / 2;
        const uint32_t *e = ent + DB_ENTRY_WORDS * m;
        if (u < 0.5f * (sc_trim_bits_float(e[0]) + sc_trim_bits_float(e[1])))
            hi = m;
        else
            lo = m + 1;
    }
    return lo;
}

/* The curves just left and right of position k of a slab are the candidates for p's nearest
 * piece. */
static void offer_around(const uint32_t *face, const uint32_t *ent, uint32_t cnt, uint32_t k,
                         const float p[2], const float unit[2], float eps, sc_trim_word_hit *hit)
{
    for (uint32_t i = k > 0 ? k - 1 : 0; i <= k && i < cnt; ++i) {
        const sc_trim_curve c = sc_trim_curve_record(face + ent[DB_ENTRY_WORDS * i + 2]);
        sc_trim_curve_words_offer(&c, p, unit, eps, hit);
    }
}

sc_trim_hit sc_trim_double_binary_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 pd,
                                           float radius)
{
    sc_trim_baseline_face f;
    if (!sc_trim_baseline_face_open(words, face_offset, pd, &f))
        return (sc_trim_hit){.inside = 1};
    const float *p = f.p, *unit = f.unit, eps = f.eps;
    const uint32_t *face = words + face_offset, *w = f.payload, n_v = f.count;
    const uint32_t *vs = w + DB_HEAD_WORDS, *start = vs + n_v, *ent = start + n_v;
    sc_trim_word_hit hit = sc_trim_word_hit_start(radius);
    if (n_v < 2)
        return sc_trim_word_hit_finish(&hit, &f.h.map, p, unit, 0);
    /* Slab k with vs[k] <= p.v < vs[k+1]; outside all slabs no ray crosses anything, but the
     * nearest slab still gives the coverage its boundary piece. */
    int in_range = sc_trim_bits_float(vs[0]) <= p[1] && p[1] < sc_trim_bits_float(vs[n_v - 1]);
    uint32_t lo = 0, hi = n_v - 1;
    while (hi - lo > 1) {
        uint32_t m = (lo + hi) / 2;
        if (p[1] < sc_trim_bits_float(vs[m]))
            hi = m;
        else
            lo = m;
    }
    const uint32_t *se = ent + DB_ENTRY_WORDS * start[lo];
    uint32_t cnt = start[lo + 1] - start[lo];
    uint32_t k = in_range ? first_right(face, se, cnt, p, eps, &hit) : cnt;
    const int inside = in_range && ((cnt - k) & 1u);
    if (!(hit.dist > 0.0f)) /* radius 0: parity only */
        return sc_trim_word_hit_finish(&hit, &f.h.map, p, unit, inside);
    if (!in_range)
        k = position_by_bounds(se, cnt, p[0]);
    offer_around(face, se, cnt, k, p, unit, eps, &hit);
    /* The nearest boundary piece may lie in another slab (thin slabs pile up near a loop's v
     * extrema): walk the slabs outwards on both sides while the slab's near boundary is closer
     * to p (in face units) than the hit's piece, or the search radius, offering each one's
     * curves around p. Offering only the slab beyond the nearer boundary left errors of 0.27 in
     * test_trim_coverage. */
    for (int side = 0; side < 2; ++side)
        for (uint32_t j = side ? lo + 1 : lo; side ? j + 1 < n_v : j > 0; j = side ? j + 1 : j - 1) {
            uint32_t s_j = side ? j : j - 1; /* the slab entered: above vs[j] or below vs[j] */
            float gap = fabsf(p[1] - sc_trim_bits_float(vs[j])) * unit[1];
            if (gap >= hit.dist)
                break;
            const uint32_t *sj = ent + DB_ENTRY_WORDS * start[s_j];
            uint32_t cj = start[s_j + 1] - start[s_j];
            offer_around(face, sj, cj, position_by_bounds(sj, cj, p[0]), p, unit, eps, &hit);
        }
    return sc_trim_word_hit_finish(&hit, &f.h.map, p, unit, inside);
}
