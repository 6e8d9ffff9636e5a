// Serialised bi-monotonic segment curves and the word-level curve bisection of [123] — GLSL
// mirror of src/trim/curve_words.c (same function names, same comments); layout in
// docs/trim-layout-baselines.md ("Curve record"). Words are read through SC_TRIM_WORD(i) of
// trim/face_header.glsl.
#ifndef SC_TRIM_CURVE_WORDS_GLSL
#define SC_TRIM_CURVE_WORDS_GLSL

#include "trim/face_header.glsl"
#include "trim/hit.glsl"

// Bisection steps after which float t no longer changes; the loops stop there at the latest.
#define SC_TRIM_CURVE_MAX_STEPS 40

// Search radius (face units) that leaves no piece out: FLT_MAX, the value C uses.
#define SC_TRIM_RADIUS_UNLIMITED uintBitsToFloat(0x7f7fffffu)

// The nearest piece found so far, in normalised coordinates. `dist` starts at the search
// radius: a piece or a cell is looked at only while it may be nearer than `dist`, so nothing at
// or beyond the radius is ever narrowed or visited, and radius 0 offers nothing at all.
struct sc_trim_word_hit {
    bool has;
    float dist; // chord distance of the piece to p (the radius while !has), in face units
    vec2 a, b;  // piece end points, v non-decreasing
    int evals;
};

// The empty hit of a search within `radius` (face units; <= 0: parity only).
sc_trim_word_hit sc_trim_word_hit_start(float radius)
{
    return sc_trim_word_hit(false, max(radius, 0.0), vec2(0.0), vec2(0.0), 0);
}

// Where one stored curve's control points are (word offsets): the first and last one take
// end_words words each, the inner ones (1 .. degree-1) inner_words words each from `inner` on:
// 3 words are (w*u, w*v, w), 2 words (u, v) of weight 1. Curve records are all 3-word points
// (sc_trim_curve_record); the kd sets store shared end points once, of weight 1, and the inner
// points of polynomial sets without weights (docs/trim-layout.md).
struct sc_trim_curve {
    uint first, last, inner;
    int degree;
    uint end_words, inner_words; // 2 or 3
};

// The curve of a curve record: [0] degree, then (n+1) x (w*u, w*v, w).
sc_trim_curve sc_trim_curve_record(uint rec)
{
    int n = int(SC_TRIM_WORD(rec) & 0xffu);
    return sc_trim_curve(rec + 1u, rec + 1u + 3u * uint(n), rec + 4u, n, 3u, 3u);
}

// Words of a curve record of degree n: [0] degree, then (n+1) x (w*u, w*v, w).
uint sc_trim_curve_words_size(uint rec) { return 1u + 3u * ((SC_TRIM_WORD(rec) & 0xffu) + 1u); }

// Control point i as (w*u, w*v, w); a 2-word point has weight 1.
vec3 sc_trim_curve_words_ctrl(sc_trim_curve c, int i)
{
    bool end = i == 0 || i == c.degree;
    uint k = i == 0 ? c.first : i == c.degree ? c.last : c.inner + uint(i - 1) * c.inner_words;
    uint words = end ? c.end_words : c.inner_words;
    return vec3(sc_trim_bits_float(k), sc_trim_bits_float(k + 1u), words == 3u ? sc_trim_bits_float(k + 2u) : 1.0);
}

vec2 sc_trim_curve_words_eval(sc_trim_curve c, float t)
{
    // Horner in Bernstein basis: sum C(n,i) t^i s^(n-i) P_i with the binomial updated on the
    // fly and s factored out term by term, reading the control points once, in order.
    int n = c.degree;
    float s = 1.0 - t, tn = 1.0, binom = 1.0;
    vec3 acc = sc_trim_curve_words_ctrl(c, 0) * s;
    for (int i = 1; i < n; ++i) {
        tn *= t;
        binom *= float(n - i + 1) / float(i);
        acc = (acc + tn * binom * sc_trim_curve_words_ctrl(c, i)) * s;
    }
    acc += tn * t * sc_trim_curve_words_ctrl(c, n);
    return acc.xy / acc.z;
}

void sc_trim_curve_words_ends(sc_trim_curve c, out vec2 first, out vec2 last)
{
    vec3 p0 = sc_trim_curve_words_ctrl(c, 0), pn = sc_trim_curve_words_ctrl(c, c.degree);
    first = p0.xy / p0.z;
    last = pn.xy / pn.z;
}

// Does the +u ray from p cross the curve, given v(first) <= p.v < v(last)? Box first, then
// bisection in t keeping the half whose v-range holds p.v until p leaves the box in u or the
// box is below eps (then the side of the chord decides).
bool sc_trim_curve_words_crosses(sc_trim_curve c, vec2 p, float eps, inout sc_trim_word_hit hit)
{
    vec2 a, b;
    float ta = 0.0, tb = 1.0;
    sc_trim_curve_words_ends(c, a, b);
    for (int it = 0;; ++it) {
        float umin = min(a.x, b.x), umax = max(a.x, b.x);
        if (p.x < umin)
            return true;
        if (p.x >= umax)
            return false;
        if ((umax - umin < eps && b.y - a.y < eps) || it == SC_TRIM_CURVE_MAX_STEPS)
            // p is left of the upward chord a -> b exactly when the ray crosses it
            return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) > 0.0;
        float tm = 0.5 * (ta + tb);
        vec2 m = sc_trim_curve_words_eval(c, tm);
        ++hit.evals;
        if (p.y < m.y) {
            tb = tm;
            b = m;
        } else {
            ta = tm;
            a = m;
        }
    }
}

// Distances in face units: normalised differences times unit.
float sc_trim_chord_dist(vec2 p, vec2 a, vec2 b, vec2 unit)
{
    vec2 ab = (b - a) * unit, ap = (p - a) * unit;
    float l2 = dot(ab, ab);
    float t = l2 > 0.0 ? clamp(dot(ap, ab) / l2, 0.0, 1.0) : 0.0;
    return length(ap - t * ab);
}

float sc_trim_box_dist(vec2 p, vec2 a, vec2 b, vec2 unit)
{
    vec2 d = max(max(min(a, b) - p, p - max(a, b)), vec2(0.0)) * unit;
    return length(d);
}

// Offers the curve to the hit: when its box is nearer than the hit's piece (or, with no piece
// yet, than the search radius), it is narrowed towards p (keep the half whose chord is nearer)
// until its chord is at most half its distance to p, and kept when that chord is nearer still. unit = 1/scale of the face map (face units per normalised unit).
void sc_trim_curve_words_offer(sc_trim_curve c, vec2 p, vec2 unit, float eps, inout sc_trim_word_hit hit)
{
    vec2 a, b;
    float ta = 0.0, tb = 1.0;
    sc_trim_curve_words_ends(c, a, b);
    if (sc_trim_box_dist(p, a, b, unit) >= hit.dist)
        return;
    float d = sc_trim_chord_dist(p, a, b, unit);
    for (int it = 0; it < SC_TRIM_CURVE_MAX_STEPS; ++it) {
        float len = length((b - a) * unit);
        if (len <= 0.5 * d || (abs(b.x - a.x) < eps && abs(b.y - a.y) < eps))
            break;
        float tm = 0.5 * (ta + tb);
        vec2 m = sc_trim_curve_words_eval(c, tm);
        ++hit.evals;
        float dl = sc_trim_chord_dist(p, a, m, unit), dr = sc_trim_chord_dist(p, m, b, unit);
        if (dl <= dr) {
            tb = tm;
            b = m;
            d = dl;
        } else {
            ta = tm;
            a = m;
            d = dr;
        }
    }
    if (d >= hit.dist)
        return;
    hit.has = true;
    hit.dist = d;
    hit.a = a;
    hit.b = b;
}

// The sc_trim_hit, as offsets from p in face units (hit.glsl; closest = the piece's end point
// nearer to p).
sc_trim_hit sc_trim_word_hit_finish(sc_trim_word_hit h, sc_trim_face_header fh, vec2 p, vec2 unit, bool inside)
{
    sc_trim_hit r;
    r.inside = inside;
    r.has_boundary = h.has;
    r.curve_evals = h.evals;
    r.seg_start = (h.a - p) / fh.scale;
    r.seg_end = (h.b - p) / fh.scale;
    r.closest = length((h.a - p) * unit) <= length((h.b - p) * unit) ? r.seg_start : r.seg_end;
    if (!h.has)
        r.closest = r.seg_start = r.seg_end = vec2(0.0);
    return r;
}

#endif

// What the two baseline classifiers (curve list, double-binary) read first: the face header,
// p and the face unit lengths in normalised coordinates, and their common payload head (word 0
// a count, word 1 eps). sc_trim_baseline_face_open of curve_words.c; false for an untrimmed face.
struct sc_trim_baseline_face {
    sc_trim_face_header h;
    vec2 p, unit;
    uint payload; // word of the method's payload (the header's root)
    uint count;   // payload word 0: segments (curve list) or v values (double-binary)
    float eps;    // payload word 1
};

bool sc_trim_baseline_face_open(uint face, vec2 pd, out sc_trim_baseline_face f)
{
    f.h = sc_trim_face_header_read(face);
    f.p = vec2(0.0), f.unit = vec2(1.0), f.payload = 0u, f.count = 0u, f.eps = 0.0;
    if ((f.h.flags & SC_TRIM_FACE_UNTRIMMED) != 0u)
        return false;
    f.p = sc_trim_face_map_apply(f.h, pd), f.unit = 1.0 / f.h.scale;
    f.payload = face + f.h.root;
    f.count = SC_TRIM_WORD(f.payload);
    f.eps = sc_trim_bits_float(f.payload + 1u);
    return true;
}
