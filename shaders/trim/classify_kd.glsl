// In-search trim classification (thesis §3.5.3, Algorithm 3.1) on the serialised kd method
// words — GLSL mirror of src/trim/classify_kd.c: same function names, same comments, same
// float arithmetic, so the two return the same answer for the same words.
// Layout: docs/trim-layout.md, "kd method". Entry point: sc_trim_kd_classify(face_offset, p,
// radius). The curves of a set are read through curve_words.glsl's sc_trim_curve: the bisection
// inside one curve and the narrowing of the hit's piece are the shared word-level ones the
// baseline methods use.
#ifndef SC_TRIM_CLASSIFY_KD_GLSL
#define SC_TRIM_CLASSIFY_KD_GLSL

#include "trim/curve_words.glsl"

#define SC_TRIM_KD_HEAD_WORDS 6u      // payload head: eps, root node offset, root cell umin, vmin, umax, vmax
#define SC_TRIM_KD_LEAF 2u           // node tag in bits 0-1; 0/1 are the split axes
// Leaf word: tag | parity << 2 | listed sets << 3 (14 bits) | near sets << 17 (15 bits).
#define SC_TRIM_KD_LEAF_MAX_COUNT 0x3fffu
#define SC_TRIM_KD_LEAF_NEAR_SHIFT 17
// Curve set header: curves (bits 0-20) | degree << 21 (5 bits) | rational << 26 | kind << 28.
#define SC_TRIM_KD_SET_MAX_CURVES 0x1fffffu
#define SC_TRIM_KD_SET_DEGREE_SHIFT 21
#define SC_TRIM_KD_SET_RATIONAL_SHIFT 26
#define SC_TRIM_KD_SET_KIND_SHIFT 28
#define SC_TRIM_KD_SET_FALLING 1u    // set kind: u falls as v grows (0: rising or vertical)
#define SC_TRIM_KD_SET_HORIZONTAL 2u // never crossed; only gives the closest point
#define SC_TRIM_KD_MAX_DEPTH 24      // deepest leaf the build makes (src/trim/kdtree.h)

float sc_trim_kd_word_f(uint i) { return uintBitsToFloat(SC_TRIM_WORD(i)); }

// A curve set's header and where its vertices and inner control points start (layout:
// docs/trim-layout.md, "Curve set").
struct sc_trim_kd_set {
    int n;           // curves
    uint kind;       // 0 rising, SC_TRIM_KD_SET_FALLING, SC_TRIM_KD_SET_HORIZONTAL
    int degree;
    uint inner_words; // 2 (polynomial) or 3 (rational) per inner control point
    uint vert;        // word of vertex 0; vertex k at vert + 2k
    uint inner;       // word of curve 0's first inner control point
};

sc_trim_kd_set sc_trim_kd_set_read(uint set)
{
    uint head = SC_TRIM_WORD(set);
    sc_trim_kd_set s;
    s.n = int(head & SC_TRIM_KD_SET_MAX_CURVES);
    s.degree = int((head >> SC_TRIM_KD_SET_DEGREE_SHIFT) & 31u);
    s.inner_words = ((head >> SC_TRIM_KD_SET_RATIONAL_SHIFT) & 1u) != 0u ? 3u : 2u;
    s.kind = head >> SC_TRIM_KD_SET_KIND_SHIFT;
    s.vert = set + 1u;
    s.inner = s.vert + 2u * (uint(s.n) + 1u);
    return s;
}

// Vertex k of the set: the lower end of curve k and the upper end of curve k-1 (v grows with
// k; horizontal sets: u grows).
vec2 sc_trim_kd_vertex(sc_trim_kd_set s, int k)
{
    return vec2(sc_trim_kd_word_f(s.vert + 2u * uint(k)), sc_trim_kd_word_f(s.vert + 2u * uint(k) + 1u));
}

// Curve k of the set for the shared curve code (curve_words.glsl): its end points are vertices
// k and k+1 (weight 1), its inner control points are its own.
sc_trim_curve sc_trim_kd_set_curve(sc_trim_kd_set s, int k)
{
    uint v = s.vert + 2u * uint(k);
    return sc_trim_curve(v, v + 2u, s.inner + uint(k) * uint(s.degree - 1) * s.inner_words, s.degree, 2u, s.inner_words);
}

// BINSEARCHCURVESET (Algorithm 3.1) with the half-open v rule: returns the number of crossings
// (0/1) of the +u ray from p with the set. Curve k spans vertices V_k (lower) to V_k+1 (upper)
// and covers [V_k.v, V_k+1.v). The curves below curve c lie in u <= V_c.u (rising set) or
// u >= V_c.u (falling set), those above in u >= V_c+1.u or u <= V_c+1.u, so p's side of the
// centre's end points often decides for a whole subset; the subset's own outer end decides the
// other way.
int sc_trim_kd_bin_search_curve_set(uint set, vec2 p, float eps, inout sc_trim_word_hit h)
{
    sc_trim_kd_set s = sc_trim_kd_set_read(set);
    bool falling = s.kind == SC_TRIM_KD_SET_FALLING;
    vec2 first = sc_trim_kd_vertex(s, 0), last = sc_trim_kd_vertex(s, s.n);
    // A horizontal line is never crossed; a set is not crossed outside its v-range.
    if (s.kind == SC_TRIM_KD_SET_HORIZONTAL || p.y < first.y || p.y >= last.y)
        return 0;
    int lo = 0, hi = s.n - 1;
    while (lo <= hi) {
        int c = (lo + hi) / 2;
        vec2 a = sc_trim_kd_vertex(s, c), b = sc_trim_kd_vertex(s, c + 1);
        if (p.y < a.y) {
            vec2 outer = sc_trim_kd_vertex(s, lo);
            if (!falling) {
                if (p.x >= a.x)
                    return 0;
                if (p.x < outer.x)
                    return 1;
            } else {
                if (p.x < a.x)
                    return 1;
                if (p.x >= outer.x)
                    return 0;
            }
            hi = c - 1;
        } else if (p.y >= b.y) {
            vec2 outer = sc_trim_kd_vertex(s, hi + 1);
            if (!falling) {
                if (p.x < b.x)
                    return 1;
                if (p.x >= outer.x)
                    return 0;
            } else {
                if (p.x >= b.x)
                    return 0;
                if (p.x < outer.x)
                    return 1;
            }
            lo = c + 1;
        } else {
            // the set is monotone in u: its vertices' u are ordered by the slope
            float umin = falling ? b.x : a.x, umax = falling ? a.x : b.x;
            if (p.x < umin || p.x >= umax)
                return p.x < umin ? 1 : 0;
            return sc_trim_curve_words_crosses(sc_trim_kd_set_curve(s, c), p, eps, h) ? 1 : 0;
        }
    }
    return 0; // only reachable across a gap between curves, which the build never leaves
}

// Offers the set's curves nearest to p to the hit (curve_words.glsl: each is narrowed towards p
// when its box is nearer than the hit's piece). The curves are sorted along the set's axis (v,
// or u for a horizontal set), so the curve whose range holds p's coordinate is found by binary
// search on the vertices; its two neighbours are offered too, because under an anisotropic
// Jacobian the nearest curve in pixels may be the next one along the axis. The search's last
// bisection box is not used: it is often far from p (thesis §3.5.4 needs the curve near p).
void sc_trim_kd_offer_set(uint set, vec2 p, vec2 unit, float eps, inout sc_trim_word_hit h)
{
    sc_trim_kd_set s = sc_trim_kd_set_read(set);
    bool horizontal = s.kind == SC_TRIM_KD_SET_HORIZONTAL;
    // A monotone set lies in the box of its first and last vertex: a set no nearer than the
    // hit's piece (or the search radius) has nothing to offer.
    if (sc_trim_box_dist(p, sc_trim_kd_vertex(s, 0), sc_trim_kd_vertex(s, s.n), unit) >= h.dist)
        return;
    // first curve whose upper end along the axis (v, or u) exceeds p's coordinate
    float x = horizontal ? p.x : p.y;
    int lo = 0, hi = s.n - 1;
    while (lo < hi) {
        int c = (lo + hi) / 2;
        vec2 b = sc_trim_kd_vertex(s, c + 1);
        if (x < (horizontal ? b.x : b.y))
            hi = c;
        else
            lo = c + 1;
    }
    for (int k = lo - 1; k <= lo + 1; ++k)
        if (k >= 0 && k < s.n)
            sc_trim_curve_words_offer(sc_trim_kd_set_curve(s, k), p, unit, eps, h);
}

// Descends from the root to the leaf holding p (p < split goes to the first child, which
// directly follows its parent) and narrows cell (umin, vmin, umax, vmax; the root cell on
// entry) to the leaf's cell. The loop is bounded by the build's depth and leaves by an explicit
// break: with the leaf test as the loop condition, llvmpipe's fragment shaders ran this ~100x
// slower for points outside the root cell; the bound also keeps corrupt words from looping
// forever. The node word is read once per step and the axis picks p.x or p.y explicitly:
// indexing p[axis] in this loop miscompiled on Mesa 22.3 llvmpipe (the leaf word read after the
// loop came back 0).
uint sc_trim_kd_find_leaf(uint base, uint node, vec2 p, inout vec4 cell)
{
    for (int depth = 0; depth <= SC_TRIM_KD_MAX_DEPTH; ++depth) {
        uint w = SC_TRIM_WORD(node);
        if ((w & 3u) == SC_TRIM_KD_LEAF)
            break;
        float split = sc_trim_kd_word_f(node + 1u);
        bool along_u = (w & 3u) == 0u;
        bool first = (along_u ? p.x : p.y) < split;
        if (along_u && first)
            cell.z = split;
        else if (along_u)
            cell.x = split;
        else if (first)
            cell.w = split;
        else
            cell.y = split;
        node = first ? node + 2u : base + (w >> 2);
    }
    return node;
}

// Offers the sets of one leaf, listed and near ones (kdtree.h), to the hit; crossings of the
// listed ones are counted only when `count` is set, of the near ones never. With radius 0
// (h.dist == 0: nothing can be nearer) only the listed sets are searched, for the parity. The
// crossings leave the hit's piece alone, so counting first and offering after gives what
// doing both per set gives; as two loops whose trip count is 0 when not needed, neither costs
// anything then even on llvmpipe, which runs an if body masked for the whole SIMD group but
// leaves a loop once no lane is active (docs/trim-layout-baselines.md, Table 3.3 on the GPU).
int sc_trim_kd_leaf_sets(uint base, uint leaf, bool count, vec2 p, vec2 unit, float eps, inout sc_trim_word_hit h)
{
    int parity = 0;
    uint word = SC_TRIM_WORD(leaf), listed = (word >> 3) & SC_TRIM_KD_LEAF_MAX_COUNT;
    uint counted = count ? listed : 0u;
    uint offered = h.dist > 0.0 ? listed + (word >> SC_TRIM_KD_LEAF_NEAR_SHIFT) : 0u;
    for (uint i = 0u; i < counted; ++i)
        parity ^= sc_trim_kd_bin_search_curve_set(base + SC_TRIM_WORD(leaf + 1u + i), p, eps, h);
    for (uint i = 0u; i < offered; ++i)
        sc_trim_kd_offer_set(base + SC_TRIM_WORD(leaf + 1u + i), p, unit, eps, h);
    return parity;
}

// Step across a lower cell side into the neighbour (normalised units). Cells thinner than this
// are skipped over, which only costs the hit a candidate, never the classification.
#define SC_TRIM_KD_PROBE_STEP 1e-6

// The curve nearest to p may lie in a neighbouring cell (p's leaf may even be empty), and the
// coverage estimation needs it for pixels near a cell side: each side of the cell of q (p
// clamped into the root cell) nearer to q than the hit's piece (than the search radius while
// there is none) has its neighbour leaf, found at q moved just across the side, offered as
// well. One ring of neighbours only: a curve two cells away lies beyond a whole cell. The sides
// are picked with explicit branches (no dynamic vector indexing, see sc_trim_kd_find_leaf).
void sc_trim_kd_offer_neighbours(uint base, uint root, vec4 root_cell, vec4 cell, vec2 p, vec2 q, vec2 unit,
                                 float eps, inout sc_trim_word_hit h)
{
    int sides = h.dist > 0.0 ? 4 : 0; // radius 0: none is nearer (a loop, not an if: see above)
    for (int side = 0; side < sides; ++side) {
        bool along_u = side == 0 || side == 2;
        float x = along_u ? q.x : q.y;
        float edge, root_edge;
        if (side == 0) {
            edge = cell.x;
            root_edge = root_cell.x;
        } else if (side == 1) {
            edge = cell.y;
            root_edge = root_cell.y;
        } else if (side == 2) {
            edge = cell.z;
            root_edge = root_cell.z;
        } else {
            edge = cell.w;
            root_edge = root_cell.w;
        }
        if (edge == root_edge)
            continue; // the root cell's side: nothing beyond it
        float gap = abs(x - edge) * (along_u ? unit.x : unit.y);
        if (gap >= h.dist)
            continue; // beyond the hit's piece or the search radius
        vec2 r = q;
        float across = side < 2 ? edge - SC_TRIM_KD_PROBE_STEP : edge;
        if (along_u)
            r.x = across;
        else
            r.y = across;
        vec4 nc = root_cell;
        uint leaf = sc_trim_kd_find_leaf(base, root, r, nc);
        sc_trim_kd_leaf_sets(base, leaf, false, p, unit, eps, h);
    }
}

// Classifies p, given in the face's own (u,v), of the face record at word face_offset; boundary
// pieces are searched within `radius` face units of p (partition.h, sc_trim_classify_within).
sc_trim_hit sc_trim_kd_classify(uint face_offset, vec2 pt, float radius)
{
    sc_trim_face_header fh = sc_trim_face_header_read(face_offset);
    if ((fh.flags & SC_TRIM_FACE_UNTRIMMED) != 0u)
        return sc_trim_hit(true, false, vec2(0.0), vec2(0.0), vec2(0.0), 0);
    vec2 p = sc_trim_face_map_apply(fh, pt);
    uint pay = face_offset + fh.root;
    vec4 root_cell = vec4(sc_trim_kd_word_f(pay + 2u), sc_trim_kd_word_f(pay + 3u), sc_trim_kd_word_f(pay + 4u),
                          sc_trim_kd_word_f(pay + 5u));
    // Outside the trim curves' box every closed loop is crossed an even number of times; the
    // leaf of p clamped into the box still gives the coverage the curves nearest to p (a pixel
    // just outside the box may touch them).
    bool in_box = p.x >= root_cell.x && p.x < root_cell.z && p.y >= root_cell.y && p.y < root_cell.w;
    sc_trim_word_hit h = sc_trim_word_hit_start(radius);
    vec2 unit = 1.0 / fh.scale;
    if (!in_box && !(h.dist > 0.0)) // radius 0: parity only
        return sc_trim_word_hit_finish(h, fh, p, unit, false);
    vec2 q = clamp(p, root_cell.xy, root_cell.zw);
    float eps = sc_trim_kd_word_f(pay);
    vec4 cell = root_cell;
    uint root = face_offset + SC_TRIM_WORD(pay + 1u);
    uint leaf = sc_trim_kd_find_leaf(face_offset, root, q, cell);
    int parity = sc_trim_kd_leaf_sets(face_offset, leaf, in_box, p, unit, eps, h);
    if (in_box)
        parity ^= int((SC_TRIM_WORD(leaf) >> 2) & 1u);
    sc_trim_kd_offer_neighbours(face_offset, root, root_cell, cell, p, q, unit, eps, h);
    return sc_trim_word_hit_finish(h, fh, p, unit, parity != 0);
}

#endif
