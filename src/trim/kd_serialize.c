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

/* Whether g runs against its set's order (increasing v; horizontal sets: increasing u) and is
 * stored reversed, so that the GPU bisection needs no direction flag. */
static int runs_backwards(const sc_trim_segment *g)
{
    return g->dir_v != 0 ? g->dir_v < 0 : g->dir_u < 0;
}

static sc_vec2 lower_end(const sc_trim_segment *g)
{
    return runs_backwards(g) ? g->p1 : g->p0;
}

static sc_vec2 upper_end(const sc_trim_segment *g)
{
    return runs_backwards(g) ? g->p0 : g->p1;
}

/* A stored set shares each vertex between consecutive curves and has one degree (the readers
 * find curve k's words from k alone, docs/trim-layout.md): a set whose curves change degree
 * (13 of 2939 sets on the IGES corpus), or whose consecutive curves do not meet bit for bit
 * after the rounding (the gap closing of normalise() should leave none), is cut there. */
static sc_status split_chains(const sc_trim_segment *s, sc_trim_curve_sets *sets, sc_error *err)
{
    sc_trim_curve_sets out = {0};
    sc_status st = SC_OK;
    for (int i = 0; i < sets->n && st == SC_OK; ++i) {
        const sc_trim_curve_set *c = &sets->sets[i];
        for (int a = 0, z; a < c->n && st == SC_OK; a = z) {
            for (z = a + 1; z < c->n && (uint32_t)(z - a) < SC_TRIM_KD_SET_MAX_CURVES; ++z) {
                const sc_trim_segment *g = &s[c->seg[z - 1]], *h = &s[c->seg[z]];
                sc_vec2 top = upper_end(g), bottom = lower_end(h);
                if (h->curve.degree != g->curve.degree || top.x != bottom.x || top.y != bottom.y)
                    break;
            }
            st = sc_trim_curve_sets_append(&out, c, s, c->seg + a, z - a, err);
        }
    }
    if (st != SC_OK) {
        sc_trim_curve_sets_free(&out);
        return st;
    }
    sc_trim_curve_sets_free(sets);
    *sets = out;
    return SC_OK;
}

/* Weight scale of g's control point i (in the set's order) that makes both end weights 1: a
 * rational Bézier curve keeps its shape under w_i -> w_i rho^i / w_0 (a Möbius
 * reparametrisation, then a common factor) with rho = (w_0 / w_n)^(1/n), so its end points are
 * stored as the shared vertices of weight 1. Polynomial curves get factor 1 exactly. */
static double weight_factor(const sc_trim_segment *g, int i)
{
    int n = g->curve.degree, rev = runs_backwards(g);
    double w0 = g->curve.pw[3 * (rev ? n : 0) + 2], wn = g->curve.pw[3 * (rev ? 0 : n) + 2];
    return w0 == wn ? 1.0 / w0 : pow(w0 / wn, (double)i / n) / w0;
}

/* Whether some curve of the set keeps a weight other than 1 after weight_factor: its inner
 * control points then carry their weights (3 words instead of 2). */
static int set_is_rational(const sc_trim_segment *ns, const sc_trim_curve_set *s)
{
    for (int k = 0; k < s->n; ++k) {
        const sc_trim_segment *g = &ns[s->seg[k]];
        int n = g->curve.degree, rev = runs_backwards(g);
        for (int i = 1; i < n; ++i)
            if (g->curve.pw[3 * (rev ? n - i : i) + 2] * weight_factor(g, i) != 1.0)
                return 1;
    }
    return 0;
}

static uint32_t set_words(const sc_trim_segment *ns, const sc_trim_curve_set *s, int rational)
{
    uint32_t inner = (uint32_t)(ns[s->seg[0]].curve.degree - 1) * (rational ? 3u : 2u);
    return 1u + 2u * ((uint32_t)s->n + 1u) + (uint32_t)s->n * inner;
}

/* Writes the set record (docs/trim-layout.md, "Curve set"): header, the n+1 vertices, then
 * each curve's inner control points. Fails with SC_ERR_INVALID for a weight that is not finite
 * and positive, or a control point that does not fit a float. */
static sc_status store_set(const sc_trim_segment *ns, const sc_trim_curve_set *s, int rational, uint32_t *o,
                           sc_error *err)
{
    const int d = ns[s->seg[0]].curve.degree;
    const uint32_t kind =
        s->dir_v == 0 ? SC_TRIM_KD_SET_HORIZONTAL : (s->du < 0 ? SC_TRIM_KD_SET_FALLING : 0u);
    o[0] = (uint32_t)s->n | (uint32_t)d << SC_TRIM_KD_SET_DEGREE_SHIFT |
           (uint32_t)rational << SC_TRIM_KD_SET_RATIONAL_SHIFT | kind << SC_TRIM_KD_SET_KIND_SHIFT;
    uint32_t *vert = o + 1, *inner = vert + 2 * (s->n + 1);
    sc_vec2 v0 = lower_end(&ns[s->seg[0]]);
    vert[0] = sc_trim_float_bits((float)v0.x), vert[1] = sc_trim_float_bits((float)v0.y);
    for (int k = 0; k < s->n; ++k) {
        const sc_trim_segment *g = &ns[s->seg[k]];
        sc_vec2 top = upper_end(g);
        vert[2 * k + 2] = sc_trim_float_bits((float)top.x),
                     vert[2 * k + 3] = sc_trim_float_bits((float)top.y);
        for (int i = 0; i <= d; ++i) {
            const double *q = g->curve.pw + 3 * (runs_backwards(g) ? d - i : i);
            double f = weight_factor(g, i);
            float c[3] = {(float)(q[0] * f), (float)(q[1] * f), (float)(q[2] * f)};
            if (!(q[2] > 0) || !isfinite(f) || !isfinite(c[0]) || !isfinite(c[1]) || !(c[2] > 0) ||
                !isfinite(c[2]))
                return sc_error_set(
                    err, SC_ERR_INVALID, NULL, 0, -1,
                    "trim segment (loop %d, curve %d): control point %d is not finite or has weight <= 0",
                    g->loop, g->curve_index, i);
            if (i == 0 || i == d)
                continue; /* the shared vertices, weight 1 */
            for (int a = 0; a < (rational ? 3 : 2); ++a)
                *inner++ = sc_trim_float_bits(c[a]);
        }
    }
    return SC_OK;
}

/* Leaf: one word (tag, parity, counts), then the set references. */
static uint32_t node_words(const sc_trim_kdtree *t, int i)
{
    return t->nodes[i].axis < 0 ? 1u + (uint32_t)t->nodes[i].count + (uint32_t)t->nodes[i].near : 2u;
}

typedef struct layout {
    uint32_t *node_off, *set_off; /* relative to the face header */
    int *rational;                /* per set */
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
        st = split_chains(ns, &sets, err);
    }
    if (st == SC_OK) {
        if (nn > 0)
            root = sc_box2_empty();
        for (int i = 0; i < nn; ++i)
            sc_box2_add(&root, ns[i].box.min), sc_box2_add(&root, ns[i].box.max);
        st = sc_trim_kdtree_build(&sets, root, &tree, err);
    }
    if (st == SC_OK) {
        L.node_off = sc_calloc((size_t)tree.n_nodes, sizeof(uint32_t));
        L.set_off = sc_calloc((size_t)sets.n + 1, sizeof(uint32_t));
        L.rational = sc_calloc((size_t)sets.n + 1, sizeof(int));
        if (!L.node_off || !L.set_off || !L.rational)
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "kd: out of memory");
    }
    for (int i = 0; st == SC_OK && i < tree.n_nodes; ++i)
        if (tree.nodes[i].axis < 0 && ((uint32_t)tree.nodes[i].count > SC_TRIM_KD_LEAF_MAX_COUNT ||
                                       (uint32_t)tree.nodes[i].near > SC_TRIM_KD_LEAF_MAX_NEAR))
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "kd: leaf of %d + %d sets is too large",
                              tree.nodes[i].count, tree.nodes[i].near);
    if (st == SC_OK) {
        /* Sizes first (offsets are relative to the face header), then one pass of writes. */
        uint64_t at = SC_TRIM_FACE_HEADER_WORDS + SC_TRIM_KD_HEAD_WORDS;
        at = place_nodes(&tree, 0, (uint32_t)at, L.node_off);
        for (int i = 0; i < sets.n && at <= (1u << 29); ++i) {
            L.set_off[i] = (uint32_t)at;
            L.rational[i] = set_is_rational(ns, &sets.sets[i]);
            at += set_words(ns, &sets.sets[i], L.rational[i]);
        }
        if (at > (1u << 29)) /* node words keep offsets in 30 bits */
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
                o[0] = SC_TRIM_KD_LEAF | ((uint32_t)nd->parity << 2) | ((uint32_t)nd->count << 3) |
                       ((uint32_t)nd->near << SC_TRIM_KD_LEAF_NEAR_SHIFT);
                for (int k = 0; k < nd->count + nd->near; ++k)
                    o[1 + k] = L.set_off[tree.items[nd->first + k]];
            }
        }
        for (int i = 0; i < sets.n && st == SC_OK; ++i)
            st = store_set(ns, &sets.sets[i], L.rational[i], w + L.set_off[i], err);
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
    free(L.rational);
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
