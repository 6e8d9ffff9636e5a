/* Serialised bi-monotonic segment curves and the word-level curve bisection of [123], shared by
 * all three methods of thesis Table 3.3 (classify_kd.c, double_binary.c, curve_list.c) and
 * mirrored by shaders/trim/curve_words.glsl. Layouts: docs/trim-layout-baselines.md ("Curve
 * record", the baselines') and docs/trim-layout.md ("Curve set", the kd method's chains).
 *
 * A stored curve is the segment's rational Bézier curve in the face's normalised domain, as
 * float control points, oriented so that v does not decrease from the first to the last
 * control point (horizontal kd sets: u): then "the half of [ta,tb] whose v-range holds p.v" is the lower half
 * exactly when p.v < v(tm), in C and GLSL alike. All arithmetic here is float, like the GPU's.
 *
 * Hits: besides the even-odd answer a classification reports the nearest boundary piece it
 * knows (sc_trim_hit). A curve whose box is nearer to p than the current hit's piece is
 * narrowed towards p — keep the half whose chord is nearer — until its chord is at most half its
 * distance to p; its chord is then a tangent approximation whose error is second order in a
 * length bounded by the distance, which is what the linear edge model of the coverage
 * estimation (§3.5.4, trim/coverage.h) needs. Distances are measured in the face's own units
 * (the normalisation is anisotropic), through the map's scale. */
#ifndef SC_TRIM_CURVE_WORDS_H
#define SC_TRIM_CURVE_WORDS_H

#include "trim/face_header.h"

#include <float.h>
#include <stdint.h>

/* Words of a curve record of the given degree: [0] degree (bits 0-7; readers mask them), then
 * (degree+1) x (w*u, w*v, w). */
#define SC_TRIM_CURVE_WORDS(degree) (1u + 3u * ((uint32_t)(degree) + 1u))
/* Bisection steps after which float t no longer changes; the loops stop there at the latest. */
#define SC_TRIM_CURVE_MAX_STEPS 40

/* Bisection stop size in normalised units stored with a face: the build desc's eps or 1e-7. */
static inline float sc_trim_curve_words_eps(const sc_trim_build_desc *d)
{
    return (float)(d && d->eps > 0 ? d->eps : 1e-7);
}

/* Search radius (face units) that leaves no piece out: every distance of a finite domain is
 * below it. C and GLSL (curve_words.glsl) use the same float value. */
#define SC_TRIM_RADIUS_UNLIMITED FLT_MAX

/* The nearest piece found so far, in normalised float coordinates (what the classifiers carry
 * while they search; sc_trim_word_hit_finish turns it into an sc_trim_hit). `dist` starts at
 * the search radius (partition.h, sc_trim_classify_within): a piece or a cell is looked at only
 * while it may be nearer than `dist`, so nothing at or beyond the radius is ever narrowed or
 * visited, and radius 0 offers nothing at all. */
typedef struct sc_trim_word_hit {
    int has;
    float dist;       /* chord distance of the piece to p (the radius while !has), in face units */
    float a[2], b[2]; /* piece end points, v non-decreasing */
    int evals;
} sc_trim_word_hit;

/* The empty hit of a search within `radius` (face units, float; see sc_trim_search_radius). */
static inline sc_trim_word_hit sc_trim_word_hit_start(float radius)
{
    sc_trim_word_hit h = {0};
    h.dist = radius;
    return h;
}

/* The float search radius of a double one: NaN and values <= 0 give 0 (parity only), values
 * beyond the float range SC_TRIM_RADIUS_UNLIMITED. */
static inline float sc_trim_search_radius(double radius)
{
    if (!(radius > 0))
        return 0.0f;
    return radius >= (double)FLT_MAX ? SC_TRIM_RADIUS_UNLIMITED : (float)radius;
}

/* The classified point in normalised float coordinates: mapped in double and rounded once, so a
 * domain far from the origin (u in [100, 100.01]) keeps the float precision of the normalised
 * box instead of that of the raw coordinate. Equals the float map of face_header.h up to one
 * rounding for float inputs (what the GLSL classifiers receive). */
void sc_trim_word_point(const sc_trim_face_map *m, sc_vec2 p, float out[2]);

/* What the two baseline classifiers (curve list, double-binary) read first: the face header,
 * the classified point and the face unit lengths in normalised coordinates, and their common
 * payload head (word 0 a count, word 1 eps; docs/trim-layout-baselines.md). */
typedef struct sc_trim_baseline_face {
    sc_trim_face_header h;
    float p[2], unit[2];
    const uint32_t *payload; /* the method's payload at the header's root */
    uint32_t count;          /* payload word 0: segments (curve list) or v values (double-binary) */
    float eps;               /* payload word 1 */
} sc_trim_baseline_face;
/* Fills *f for point pd (the face's own coordinates) of the face record at face_offset; returns
 * 0 for a face flagged untrimmed (everything inside, no payload). Mirrored in GLSL. */
int sc_trim_baseline_face_open(const uint32_t *words, uint32_t face_offset, sc_vec2 pd,
                               sc_trim_baseline_face *f);

/* Appends the record of s, mapped by m, to b; *offset receives its word offset relative to
 * `base` (the face record's first word). Fails with SC_ERR_INVALID for a non-finite or
 * non-positive mapped weight, SC_ERR_NOMEM when the buffer cannot grow. */
sc_status sc_trim_curve_words_write(const sc_trim_segment *s, const sc_trim_face_map *m, sc_trim_buffer *b,
                                    size_t base, uint32_t *offset, sc_error *err);

/* A failed serialisation leaves the buffer as it was: truncates it back to `base`, names the
 * method and the face entity in e and returns e->status. */
sc_status sc_trim_words_rollback(sc_trim_buffer *b, size_t base, const sc_face *face, sc_error *e,
                                 const char *method);

/* Where one stored curve's control points are. The first and last one take `end_words` words
 * each, the inner ones (1 .. degree-1) `inner_words` words each from `inner` on: 3 words are a
 * homogeneous float point (w*u, w*v, w), 2 words a point (u, v) of weight 1. A curve record
 * above is all 3-word points (sc_trim_curve_record); the kd method's curve sets store their
 * curves' end points once, shared by consecutive curves and of weight 1, and the inner points
 * of polynomial sets without weights (docs/trim-layout.md). The readers below take any of
 * them and do the same float arithmetic on each (a stored weight 1 and an implied one alike). */
typedef struct sc_trim_curve {
    const uint32_t *first, *last, *inner;
    int degree;
    int end_words, inner_words; /* 2 or 3 */
} sc_trim_curve;

/* The curve of a curve record (layout above). */
sc_trim_curve sc_trim_curve_record(const uint32_t *rec);

/* Point at t (Horner in Bernstein basis, Fig. 2.2) and the curve's end points. */
void sc_trim_curve_words_eval(const sc_trim_curve *c, float t, float out[2]);
void sc_trim_curve_words_ends(const sc_trim_curve *c, float first[2], float last[2]);

/* Does the +u ray from p cross the curve, given v(first) <= p.v < v(last)? Box first, then
 * bisection in t keeping the half whose v-range holds p.v until p leaves the box in u or the
 * box is below eps (then the side of the chord decides). */
int sc_trim_curve_words_crosses(const sc_trim_curve *c, const float p[2], float eps, sc_trim_word_hit *hit);

/* Distance in face units from p to the box spanned by corners a and b (normalised). */
float sc_trim_curve_words_box_dist(const float p[2], const float a[2], const float b[2], const float unit[2]);

/* Offers the curve to the hit: narrows it towards p as described above when its box is nearer
 * than the hit's piece (or, with no piece yet, than the search radius) and keeps it when its
 * narrowed chord is nearer still. unit[2] = 1/scale of the face map (face units per normalised unit). */
void sc_trim_curve_words_offer(const sc_trim_curve *c, const float p[2], const float unit[2], float eps,
                               sc_trim_word_hit *hit);

/* The sc_trim_hit in the face's own coordinates (closest = the piece's end point nearer to p). */
sc_trim_hit sc_trim_word_hit_finish(const sc_trim_word_hit *h, const sc_trim_face_map *m, const float p[2],
                                    const float unit[2], int inside);

#endif
