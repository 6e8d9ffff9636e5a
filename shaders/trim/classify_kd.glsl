// In-search trim classification (thesis §3.5.3, Algorithm 3.1) on the serialised kd method
// words — GLSL mirror of src/trim/classify_kd.c: same function names, same comments, same
// float arithmetic, so the two return the same answer for the same words.
// Layout: docs/trim-layout.md, "kd method". Entry point: sc_trim_kd_classify(face_offset, p).
#ifndef SC_TRIM_CLASSIFY_KD_GLSL
#define SC_TRIM_CLASSIFY_KD_GLSL

#include "trim/face_header.glsl"
#include "trim/hit.glsl"

#define SC_TRIM_KD_LEAF 2u           // node tag in bits 0-1; 0/1 are the split axes
#define SC_TRIM_KD_SET_RECORD 5u     // words per curve in a set: umin, vmin, umax, vmax, curve
#define SC_TRIM_KD_SET_FALLING 1u    // set kind (bits 28-31 of its header): u falls as v grows
#define SC_TRIM_KD_SET_HORIZONTAL 2u // never crossed; only gives the closest point

// What the search knows about the boundary, in normalised coordinates (float, as on the GPU).
struct sc_trim_kd_hit {
    bool has_boundary;
    vec2 closest, start, end;
    float dist2;
    int curve_evals;
};

float sc_trim_kd_word_f(uint i) { return uintBitsToFloat(SC_TRIM_WORD(i)); }

// Offers the boundary piece from a to b (both on the curve, in increasing v) to the hit record:
// kept when its nearer end is closer to p than the closest point known so far.
void sc_trim_kd_offer_piece(inout sc_trim_kd_hit h, vec2 p, vec2 a, vec2 b)
{
    float da = dot(a - p, a - p), db = dot(b - p, b - p);
    float d = min(da, db);
    if (h.has_boundary && h.dist2 <= d)
        return;
    h.has_boundary = true;
    h.dist2 = d;
    h.closest = da <= db ? a : b;
    h.start = a;
    h.end = b;
}

// Rational Bézier point by Horner's scheme in Bernstein basis (thesis Fig. 2.2) on the stored
// homogeneous control points [w*u, w*v, w].
vec2 sc_trim_kd_curve_eval(uint curve, float t)
{
    int n = int(SC_TRIM_WORD(curve) & 0xffu);
    uint cp = curve + 1u;
    float s = 1.0 - t, tn = 1.0, bc = 1.0;
    vec3 acc = vec3(sc_trim_kd_word_f(cp), sc_trim_kd_word_f(cp + 1u), sc_trim_kd_word_f(cp + 2u)) * s;
    for (int i = 1; i < n; ++i) {
        tn *= t;
        bc = bc * float(n - i + 1) / float(i);
        uint q = cp + 3u * uint(i);
        acc = (acc + tn * bc * vec3(sc_trim_kd_word_f(q), sc_trim_kd_word_f(q + 1u), sc_trim_kd_word_f(q + 2u))) * s;
    }
    uint q = cp + 3u * uint(n);
    acc += tn * t * vec3(sc_trim_kd_word_f(q), sc_trim_kd_word_f(q + 1u), sc_trim_kd_word_f(q + 2u));
    return acc.xy / acc.z;
}

// BINSEARCHCURVE: the curve bisection of [123] on one monotone curve stored in increasing v,
// entered with p inside the curve's bounds (lo = its lower end point, hi = its upper one).
// Each step halves t and keeps the half whose half-open v-range [v(a), v(b)) holds p.v; the
// piece's box is spanned by its ends, so p left of it means a crossing, right of it none.
int sc_trim_kd_bin_search_curve(uint curve, vec2 lo, vec2 hi, vec2 p, float eps, inout sc_trim_kd_hit h)
{
    vec2 a = lo, b = hi;
    float ta = 0.0, tb = 1.0;
    int result = -1;
    // 40 halvings exhaust float's parameter resolution; the chord decides what is left.
    for (int it = 0; it < 40 && result < 0; ++it) {
        float tm = 0.5 * (ta + tb);
        vec2 m = sc_trim_kd_curve_eval(curve, tm);
        h.curve_evals++;
        if (p.y < m.y) {
            tb = tm;
            b = m;
        } else {
            ta = tm;
            a = m;
        }
        float umin = min(a.x, b.x), umax = max(a.x, b.x);
        if (p.x < umin)
            result = 1;
        else if (p.x >= umax)
            result = 0;
        else if (umax - umin < eps && b.y - a.y < eps)
            result = p.x < 0.5 * (a.x + b.x) ? 1 : 0;
    }
    if (result < 0)
        result = p.x < 0.5 * (a.x + b.x) ? 1 : 0;
    sc_trim_kd_offer_piece(h, p, a, b);
    return result;
}

// Lower and upper end point of curve k of a set (its bounds' corners, by the set's slope).
void sc_trim_kd_curve_ends(uint rec, bool falling, out vec2 lo, out vec2 hi)
{
    float umin = sc_trim_kd_word_f(rec), vmin = sc_trim_kd_word_f(rec + 1u), umax = sc_trim_kd_word_f(rec + 2u), vmax = sc_trim_kd_word_f(rec + 3u);
    lo = vec2(falling ? umax : umin, vmin);
    hi = vec2(falling ? umin : umax, vmax);
}

// BINSEARCHCURVESET (Algorithm 3.1) with the half-open v rule: returns the number of crossings
// (0/1) of the +u ray from p with the set. Curve k covers [vmin_k, vmax_k); the curves below
// the centre lie in u <= umin_c (rising set) or u >= umax_c (falling set), those above in
// u >= umax_c or u <= umin_c, so p's side of the centre's bounds often decides for a whole
// subset; the subset's own outer bound decides the other way.
#define REC(k) (rec0 + SC_TRIM_KD_SET_RECORD * uint(k))
int sc_trim_kd_bin_search_curve_set(uint base, uint set, vec2 p, float eps, inout sc_trim_kd_hit h)
{
    uint head = SC_TRIM_WORD(set);
    int n = int(head & 0x0fffffffu);
    uint kind = head >> 28;
    bool falling = kind == SC_TRIM_KD_SET_FALLING;
    uint rec0 = set + 1u;
    vec2 first_lo, first_hi, last_lo, last_hi;
    sc_trim_kd_curve_ends(REC(0), falling, first_lo, first_hi);
    sc_trim_kd_curve_ends(REC(n - 1), falling, last_lo, last_hi);
    if (kind == SC_TRIM_KD_SET_HORIZONTAL) {
        // A horizontal line: never crossed, and its point above or below p is exact.
        vec2 c = vec2(min(max(p.x, first_lo.x), last_hi.x), first_lo.y);
        sc_trim_kd_offer_piece(h, p, c, c);
        return 0;
    }
    if (p.y < first_lo.y || p.y >= last_hi.y) {
        sc_trim_kd_offer_piece(h, p, first_lo, last_hi);
        return 0;
    }
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int c = (lo + hi) / 2;
        uint r = REC(c);
        float umin = sc_trim_kd_word_f(r), vmin = sc_trim_kd_word_f(r + 1u), umax = sc_trim_kd_word_f(r + 2u), vmax = sc_trim_kd_word_f(r + 3u);
        vec2 c_lo, c_hi, s_lo, s_hi;
        sc_trim_kd_curve_ends(r, falling, c_lo, c_hi);
        if (p.y < vmin) {
            sc_trim_kd_curve_ends(REC(lo), falling, s_lo, s_hi);
            sc_trim_kd_offer_piece(h, p, s_lo, c_lo);
            if (!falling) {
                if (p.x >= umin)
                    return 0;
                if (p.x < sc_trim_kd_word_f(REC(lo)))
                    return 1;
            } else {
                if (p.x < umax)
                    return 1;
                if (p.x >= sc_trim_kd_word_f(REC(lo) + 2u))
                    return 0;
            }
            hi = c - 1;
        } else if (p.y >= vmax) {
            sc_trim_kd_curve_ends(REC(hi), falling, s_lo, s_hi);
            sc_trim_kd_offer_piece(h, p, c_hi, s_hi);
            if (!falling) {
                if (p.x < umax)
                    return 1;
                if (p.x >= sc_trim_kd_word_f(REC(hi) + 2u))
                    return 0;
            } else {
                if (p.x >= umin)
                    return 0;
                if (p.x < sc_trim_kd_word_f(REC(hi)))
                    return 1;
            }
            lo = c + 1;
        } else {
            if (p.x < umin || p.x >= umax) {
                sc_trim_kd_offer_piece(h, p, c_lo, c_hi);
                return p.x < umin ? 1 : 0;
            }
            return sc_trim_kd_bin_search_curve(base + SC_TRIM_WORD(r + 4u), c_lo, c_hi, p, eps, h);
        }
    }
    return 0; // only reachable across a gap between curves, which the build never leaves
}
#undef REC

// Descends from the root to the leaf holding p (p < split goes to the first child, which
// directly follows its parent). The node word is read once per step and the axis picks p.x or
// p.y explicitly: indexing p[axis] in this loop miscompiled on Mesa 22.3 llvmpipe (the leaf word
// read after the loop came back 0).
uint sc_trim_kd_find_leaf(uint base, uint node, vec2 p)
{
    for (uint w = SC_TRIM_WORD(node); (w & 3u) != SC_TRIM_KD_LEAF; w = SC_TRIM_WORD(node)) {
        float x = (w & 3u) == 0u ? p.x : p.y;
        node = x < sc_trim_kd_word_f(node + 1u) ? node + 2u : base + (w >> 2);
    }
    return node;
}

// Classifies p, given in the face's own (u,v), of the face record at word face_offset.
sc_trim_hit sc_trim_kd_classify(uint face_offset, vec2 pt)
{
    sc_trim_hit outh = sc_trim_hit(false, false, vec2(0.0), vec2(0.0), vec2(0.0), 0);
    sc_trim_face_header fh = sc_trim_face_header_read(face_offset);
    if ((fh.flags & SC_TRIM_FACE_UNTRIMMED) != 0u) {
        outh.inside = true;
        return outh;
    }
    vec2 p = sc_trim_face_map_apply(fh, pt);
    // Outside the trim curves' box every closed loop is crossed an even number of times.
    if (!(p.x >= 0.0 && p.x < 1.0 && p.y >= 0.0 && p.y < 1.0))
        return outh;
    uint pay = face_offset + fh.root;
    float eps = sc_trim_kd_word_f(pay);
    uint leaf = sc_trim_kd_find_leaf(face_offset, face_offset + SC_TRIM_WORD(pay + 1u), p);
    uint count = SC_TRIM_WORD(leaf) >> 3;
    int parity = int((SC_TRIM_WORD(leaf) >> 2) & 1u);
    sc_trim_kd_hit h = sc_trim_kd_hit(false, vec2(0.0), vec2(0.0), vec2(0.0), 0.0, 0);
    for (uint i = 0u; i < count; ++i)
        parity ^= sc_trim_kd_bin_search_curve_set(face_offset, face_offset + SC_TRIM_WORD(leaf + 1u + i), p, eps, h);
    outh.inside = parity != 0;
    outh.has_boundary = h.has_boundary;
    outh.curve_evals = h.curve_evals;
    if (h.has_boundary) {
        outh.closest = sc_trim_face_map_inverse(fh, h.closest);
        outh.seg_start = sc_trim_face_map_inverse(fh, h.start);
        outh.seg_end = sc_trim_face_map_inverse(fh, h.end);
    }
    return outh;
}

#endif
