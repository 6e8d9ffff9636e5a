/* Preprocessing of the kd method: normalise, curve sets (§3.5.1), optimisation and kd-tree
 * (§3.5.2), then a depth-first serialisation that Algorithm 3.1 walks (classify_kd.c). */
#include "trim/kd_serialize.h"

#include "core/alloc.h"
#include "core/error.h"
#include "trim/curve_words.h"
#include "trim/curveset_optimize.h"
#include "trim/face_header.h"
#include "trim/kdtree.h"
#include "trim/methods.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Segments whose end points are this close (normalised units) continue one curve set; well
 * below the 1e-7 classification eps, so a gap that matters for the half-open rule breaks the
 * set instead of hiding inside it. */
#define CONNECT_TOL 1e-9

static double round_f(double x)
{
    return (double)(float)x;
}

/* Normalised copy of the segments: control points through the face map (in homogeneous form,
 * w*(u*s+o) = s*(w*u) + o*w). */
static sc_status normalise(const sc_trim_segment *segs, int n, const sc_trim_face_map *map,
                           sc_trim_segment **out, sc_error *err)
{
    sc_trim_segment *c = sc_calloc((size_t)n + 1, sizeof(sc_trim_segment));
    if (!c)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "kd: out of memory");
    for (int i = 0; i < n; ++i) {
        c[i] = segs[i];
        int np = segs[i].curve.degree + 1;
        c[i].curve.pw = sc_calloc((size_t)np * 3, sizeof(double));
        if (!c[i].curve.pw) {
            sc_trim_segments_free(c, i);
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "kd: out of memory");
        }
        for (int k = 0; k < np; ++k) {
            const double *q = segs[i].curve.pw + 3 * k;
            for (int a = 0; a < 2; ++a)
                c[i].curve.pw[3 * k + a] = map->scale[a] * q[a] + map->offset[a] * q[2];
            c[i].curve.pw[3 * k + 2] = q[2];
        }
        c[i].p0 = sc_trim_face_map_apply_d(map, segs[i].p0);
        c[i].p1 = sc_trim_face_map_apply_d(map, segs[i].p1);
    }
    /* Close the tiny gaps the import tolerance leaves between consecutive curves, so that the
     * half-open v rule sees one exact shared point (docs/trim-layout.md, "Precision"). */
    for (int i = 0; i < n; ++i) {
        int first = i, last = i;
        while (last + 1 < n && c[last + 1].loop == c[first].loop)
            ++last;
        for (int k = first; k <= last; ++k) {
            sc_trim_segment *prev = &c[k == first ? last : k - 1];
            if (fabs(prev->p1.x - c[k].p0.x) <= CONNECT_TOL && fabs(prev->p1.y - c[k].p0.y) <= CONNECT_TOL)
                c[k].p0 = prev->p1;
        }
        i = last;
    }
    for (int i = 0; i < n; ++i) {
        c[i].box = sc_box2_empty();
        sc_box2_add(&c[i].box, c[i].p0);
        sc_box2_add(&c[i].box, c[i].p1);
    }
    *out = c;
    return SC_OK;
}

/* Everything the kd-tree and the classifier compare is rounded to float once, here, so that
 * the parity bits, the splits and the stored bounds are the very numbers the float classifier
 * compares the point with (docs/trim-layout.md, "Precision"). Equal doubles round to equal
 * floats, so connected segments stay connected. */
static void round_to_float(sc_trim_segment *s, int n, sc_trim_curve_sets *sets)
{
    for (int i = 0; i < n; ++i) {
        s[i].p0 = sc_v2(round_f(s[i].p0.x), round_f(s[i].p0.y));
        s[i].p1 = sc_v2(round_f(s[i].p1.x), round_f(s[i].p1.y));
        s[i].box = sc_box2_empty();
        sc_box2_add(&s[i].box, s[i].p0);
        sc_box2_add(&s[i].box, s[i].p1);
    }
    for (int i = 0; i < sets->n; ++i)
        sets->sets[i].box = sc_trim_curve_set_box(s, sets->sets[i].seg, sets->sets[i].n);
}

static uint32_t node_words(const sc_trim_kdtree *t, int i)
{
    return t->nodes[i].axis < 0 ? 2u + (uint32_t)t->nodes[i].count + (uint32_t)t->nodes[i].near : 2u;
}

typedef struct layout {
    uint32_t *node_off, *set_off, *curve_off; /* relative to the face header */
    uint32_t total;
} layout;

/* Depth-first order: child 0 directly after its parent, child 1 after child 0's subtree. */
static uint32_t place_nodes(const sc_trim_kdtree *t, int i, uint32_t at, uint32_t *off)
{
    off[i] = at;
    at += node_words(t, i);
    if (t->nodes[i].axis >= 0) {
        at = place_nodes(t, t->nodes[i].child[0], at, off);
        at = place_nodes(t, t->nodes[i].child[1], at, off);
    }
    return at;
}

sc_status sc_trim_kd_serialize_stats(const sc_trim_segment *segs, int n, const sc_face *face,
                                     const sc_trim_build_desc *d, sc_trim_buffer *b, sc_trim_kd_stats *stats,
                                     sc_error *err)
{
    (void)face;
    sc_box2 bbox = sc_box2_empty();
    for (int i = 0; i < n; ++i)
        sc_box2_add(&bbox, segs[i].box.min), sc_box2_add(&bbox, segs[i].box.max);
    sc_trim_face_map map = sc_trim_face_map_from_box(bbox);
    const sc_box2 unit = {{0, 0}, {1, 1}};
    sc_trim_segment *ns = NULL;
    int nn = n;
    size_t cap = (size_t)n + 1;
    sc_trim_curve_sets sets = {0};
    sc_trim_kdtree tree = {0};
    sc_trim_optimize_stats os = {0};
    layout L = {0};
    const size_t face_start = b->n_words;
    sc_status st = normalise(segs, n, &map, &ns, err);
    if (st == SC_OK)
        st = sc_trim_curve_sets_build(ns, nn, CONNECT_TOL, &sets, err);
    if (st == SC_OK)
        st = sc_trim_curve_sets_optimize(&ns, &nn, &cap, &sets, unit, &os, err);
    /* The root cell is the box of the rounded data, not [0,1]^2: the float map's offset is
     * itself rounded, so for a domain far from the origin the data can sit slightly off the
     * unit square, and the classifier must reject exactly what lies outside the data. */
    sc_box2 root = {{0, 0}, {0, 0}};
    if (st == SC_OK) {
        round_to_float(ns, nn, &sets);
        if (nn > 0)
            root = sc_box2_empty();
        for (int i = 0; i < nn; ++i)
            sc_box2_add(&root, ns[i].box.min), sc_box2_add(&root, ns[i].box.max);
        st = sc_trim_kdtree_build(&sets, root, &tree, err);
    }
    if (st == SC_OK) {
        L.node_off = sc_calloc((size_t)tree.n_nodes, sizeof(uint32_t));
        L.set_off = sc_calloc((size_t)sets.n + 1, sizeof(uint32_t));
        L.curve_off = sc_calloc((size_t)nn + 1, sizeof(uint32_t));
        if (!L.node_off || !L.set_off || !L.curve_off)
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "kd: out of memory");
    }
    if (st == SC_OK) {
        /* Sizes first (offsets are relative to the face header), then one pass of writes. */
        uint64_t at = SC_TRIM_FACE_HEADER_WORDS + SC_TRIM_KD_HEAD_WORDS;
        at = place_nodes(&tree, 0, (uint32_t)at, L.node_off);
        for (int i = 0; i < sets.n; ++i) {
            L.set_off[i] = (uint32_t)at;
            at += 1 + SC_TRIM_KD_SET_RECORD * (uint64_t)sets.sets[i].n;
        }
        for (int i = 0; i < nn; ++i) {
            L.curve_off[i] = (uint32_t)at;
            at += SC_TRIM_CURVE_WORDS(ns[i].curve.degree);
        }
        if (at > (1u << 29)) /* node words keep offsets in 30 bits, leaf counts in 29 */
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "kd: face record of %llu words is too large",
                              (unsigned long long)at);
        L.total = (uint32_t)at;
    }
    if (st == SC_OK)
        st = sc_trim_face_header_write(b, SC_TRIM_KD, 0, &map, err);
    uint32_t *w = NULL;
    if (st == SC_OK && !(w = sc_trim_buffer_grow(b, L.total - SC_TRIM_FACE_HEADER_WORDS, err)))
        st = SC_ERR_NOMEM;
    if (st == SC_OK) {
        w = b->words + face_start; /* the whole record, header at w[0] */
        double eps = (d && d->eps > 0) ? d->eps : 1e-7;
        w[SC_TRIM_FACE_HEADER_WORDS] = sc_trim_float_bits((float)eps);
        w[SC_TRIM_FACE_HEADER_WORDS + 1] = L.node_off[0];
        w[SC_TRIM_FACE_HEADER_WORDS + 2] = sc_trim_float_bits((float)root.min.x);
        w[SC_TRIM_FACE_HEADER_WORDS + 3] = sc_trim_float_bits((float)root.min.y);
        w[SC_TRIM_FACE_HEADER_WORDS + 4] = sc_trim_float_bits((float)root.max.x);
        w[SC_TRIM_FACE_HEADER_WORDS + 5] = sc_trim_float_bits((float)root.max.y);
        for (int i = 0; i < tree.n_nodes; ++i) {
            const sc_trim_kd_node *nd = &tree.nodes[i];
            uint32_t *o = w + L.node_off[i];
            if (nd->axis >= 0) {
                o[0] = (uint32_t)nd->axis | (L.node_off[nd->child[1]] << 2);
                o[1] = sc_trim_float_bits((float)nd->split);
            } else {
                o[0] = SC_TRIM_KD_LEAF | ((uint32_t)nd->parity << 2) | ((uint32_t)nd->count << 3);
                o[1] = (uint32_t)nd->near;
                for (int k = 0; k < nd->count + nd->near; ++k)
                    o[2 + k] = L.set_off[tree.items[nd->first + k]];
            }
        }
        for (int i = 0; i < sets.n; ++i) {
            const sc_trim_curve_set *s = &sets.sets[i];
            uint32_t kind =
                s->dir_v == 0 ? SC_TRIM_KD_SET_HORIZONTAL : (s->du < 0 ? SC_TRIM_KD_SET_FALLING : 0u);
            uint32_t *o = w + L.set_off[i];
            o[0] = (uint32_t)s->n | (kind << 28);
            for (int k = 0; k < s->n; ++k) {
                const sc_trim_segment *g = &ns[s->seg[k]];
                uint32_t *r = o + 1 + SC_TRIM_KD_SET_RECORD * (uint32_t)k;
                r[0] = sc_trim_float_bits((float)g->box.min.x);
                r[1] = sc_trim_float_bits((float)g->box.min.y);
                r[2] = sc_trim_float_bits((float)g->box.max.x);
                r[3] = sc_trim_float_bits((float)g->box.max.y);
                r[4] = L.curve_off[s->seg[k]];
                /* Stored curves run in the set's order (increasing v, or u when horizontal),
                 * so that the GPU bisection needs no direction flag. */
                int reverse = g->dir_v != 0 ? g->dir_v < 0 : g->dir_u < 0;
                if (st == SC_OK)
                    st = sc_trim_curve_words_store(g, NULL, reverse, w + L.curve_off[s->seg[k]], err);
            }
        }
    }
    if (stats && st == SC_OK) {
        stats->segments = nn;
        stats->sets_before = os.sets_before;
        stats->sets_after = os.sets_after;
        stats->curve_splits = os.curve_splits;
        stats->cost_before = os.cost_before;
        stats->cost_after = os.cost_after;
        stats->kd_nodes = tree.n_nodes;
        stats->kd_leaves = tree.n_leaves;
        stats->kd_empty_leaves = tree.n_empty_leaves;
        stats->kd_depth = tree.depth;
        stats->words = L.total;
    }
    if (st != SC_OK)
        b->n_words = face_start; /* leave no half-written record behind */
    free(L.node_off);
    free(L.set_off);
    free(L.curve_off);
    sc_trim_kdtree_free(&tree);
    sc_trim_curve_sets_free(&sets);
    sc_trim_segments_free(ns, ns ? nn : 0);
    return st;
}

sc_status sc_trim_kd_serialize(const sc_trim_segment *segs, int n, const sc_face *face,
                               const sc_trim_build_desc *d, sc_trim_buffer *b, sc_error *err)
{
    sc_trim_kd_stats ks = {0};
    sc_status st = sc_trim_kd_serialize_stats(segs, n, face, d, b, &ks, err);
    if (st == SC_OK) {
        b->stats.curve_sets += ks.sets_after;
        b->stats.kd_nodes += ks.kd_nodes;
        b->stats.kd_leaves += ks.kd_leaves;
    }
    return st;
}
