#include "trim/curve_words.h"

#include "core/error.h"

#include <math.h>

/* Stores the record of s, mapped by m, into w (SC_TRIM_CURVE_WORDS(degree) words), control
 * points reversed when `reverse` is set. Fails with SC_ERR_INVALID for a bad degree or a
 * non-finite or non-positive weight. */
static sc_status store_record(const sc_trim_segment *s, const sc_trim_face_map *m, int reverse, uint32_t *w,
                              sc_error *err)
{
    int n = s->curve.degree;
    if (n < 1 || n > SC_MAX_DEGREE || s->curve.dim != 2)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "trim segment of degree %d, dim %d", n,
                            s->curve.dim);
    w[0] = (uint32_t)n;
    for (int i = 0; i <= n; ++i) {
        const double *q = s->curve.pw + 3 * (reverse ? n - i : i);
        double wt = q[2];
        sc_vec2 e = sc_trim_face_map_apply_d(m, sc_v2(q[0] / wt, q[1] / wt));
        float f[3] = {(float)(e.x * wt), (float)(e.y * wt), (float)wt};
        if (!(f[2] > 0) || !isfinite(f[0]) || !isfinite(f[1]) || !isfinite(f[2]))
            return sc_error_set(
                err, SC_ERR_INVALID, NULL, 0, -1,
                "trim segment (loop %d, curve %d): control point %d is not finite or has weight <= 0",
                s->loop, s->curve_index, i);
        for (int k = 0; k < 3; ++k)
            w[1 + 3 * i + k] = sc_trim_float_bits(f[k]);
    }
    return SC_OK;
}

sc_status sc_trim_curve_words_write(const sc_trim_segment *s, const sc_trim_face_map *m, sc_trim_buffer *b,
                                    size_t base, uint32_t *offset, sc_error *err)
{
    int n = s->curve.degree;
    if (n < 1 || n > SC_MAX_DEGREE || s->curve.dim != 2)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "trim segment of degree %d, dim %d", n,
                            s->curve.dim);
    size_t at = b->n_words;
    uint32_t *w = sc_trim_buffer_grow(b, SC_TRIM_CURVE_WORDS(n), err);
    if (!w)
        return SC_ERR_NOMEM;
    /* Reversing a decreasing curve keeps it the same point set; the record then always runs
     * upwards in v (dir_v == 0 curves are stored as they come). */
    sc_status st = store_record(s, m, s->dir_v < 0, w, err);
    if (st != SC_OK) {
        b->n_words = at;
        return st;
    }
    *offset = (uint32_t)(at - base);
    return SC_OK;
}

void sc_trim_word_point(const sc_trim_face_map *m, sc_vec2 p, float out[2])
{
    sc_vec2 n = sc_trim_face_map_apply_d(m, p);
    out[0] = (float)n.x, out[1] = (float)n.y;
}

sc_status sc_trim_words_rollback(sc_trim_buffer *b, size_t base, const sc_face *face, sc_error *e,
                                 const char *method)
{
    b->n_words = base;
    e->entity = face ? face->entity : -1;
    sc_error_prefix(e, "%s face", method);
    return e->status;
}

/* min and max of two numbers, as GLSL's min() and max() give them: libm's fminf and fmaxf are
 * function calls here (their NaN rules keep the compiler from inlining them) and took 17 % of
 * `bench trim`'s time in the hit search. */
static float minf(float a, float b)
{
    return b < a ? b : a;
}

static float maxf(float a, float b)
{
    return a < b ? b : a;
}

sc_trim_curve sc_trim_curve_record(const uint32_t *rec)
{
    int n = (int)(rec[0] & 0xffu);
    return (sc_trim_curve){rec + 1, rec + 1 + 3 * n, rec + 4, n, 3, 3};
}

/* Control point i as (w*u, w*v, w); a 2-word point has weight 1. */
static void ctrl(const sc_trim_curve *c, int i, float out[3])
{
    const uint32_t *w = i == 0 ? c->first : i == c->degree ? c->last : c->inner + (i - 1) * c->inner_words;
    int words = i == 0 || i == c->degree ? c->end_words : c->inner_words;
    out[0] = sc_trim_bits_float(w[0]);
    out[1] = sc_trim_bits_float(w[1]);
    out[2] = words == 3 ? sc_trim_bits_float(w[2]) : 1.0f;
}

void sc_trim_curve_words_eval(const sc_trim_curve *c, float t, float out[2])
{
    /* Horner in Bernstein basis: sum C(n,i) t^i s^(n-i) P_i with the binomial updated on the fly
     * and s factored out term by term, reading the control points once, in order. */
    int n = c->degree;
    float s = 1.0f - t, tn = 1.0f, binom = 1.0f, acc[3], q[3];
    ctrl(c, 0, q);
    for (int k = 0; k < 3; ++k)
        acc[k] = q[k] * s;
    for (int i = 1; i < n; ++i) {
        tn *= t;
        binom *= (float)(n - i + 1) / (float)i;
        ctrl(c, i, q);
        for (int k = 0; k < 3; ++k)
            acc[k] = (acc[k] + tn * binom * q[k]) * s;
    }
    ctrl(c, n, q);
    for (int k = 0; k < 3; ++k)
        acc[k] += tn * t * q[k];
    out[0] = acc[0] / acc[2];
    out[1] = acc[1] / acc[2];
}

void sc_trim_curve_words_ends(const sc_trim_curve *c, float first[2], float last[2])
{
    float q[3];
    ctrl(c, 0, q);
    first[0] = q[0] / q[2], first[1] = q[1] / q[2];
    ctrl(c, c->degree, q);
    last[0] = q[0] / q[2], last[1] = q[1] / q[2];
}

int sc_trim_curve_words_crosses(const sc_trim_curve *c, const float p[2], float eps, sc_trim_word_hit *hit)
{
    float a[2], b[2], ta = 0.0f, tb = 1.0f;
    sc_trim_curve_words_ends(c, a, b);
    for (int it = 0;; ++it) {
        float umin = minf(a[0], b[0]), umax = maxf(a[0], b[0]);
        if (p[0] < umin)
            return 1;
        if (p[0] >= umax)
            return 0;
        if ((umax - umin < eps && b[1] - a[1] < eps) || it == SC_TRIM_CURVE_MAX_STEPS)
            /* p is left of the upward chord a -> b exactly when the ray crosses it */
            return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0.0f;
        float tm = 0.5f * (ta + tb), m[2];
        sc_trim_curve_words_eval(c, tm, m);
        ++hit->evals;
        if (p[1] < m[1])
            tb = tm, b[0] = m[0], b[1] = m[1];
        else
            ta = tm, a[0] = m[0], a[1] = m[1];
    }
}

/* Length as GLSL's length() computes it, sqrt(x^2 + y^2) in float (not hypotf, which rounds
 * differently): the hit's narrowing compares such lengths, and C and GLSL should take the same
 * branch at a near tie (test_trim_gpu.c compares their coverages). */
static float len2f(float x, float y)
{
    return sqrtf(x * x + y * y);
}

/* Distances in face units: normalised differences times unit[]. */
static float chord_dist(const float p[2], const float a[2], const float b[2], const float unit[2])
{
    float abx = (b[0] - a[0]) * unit[0], aby = (b[1] - a[1]) * unit[1];
    float apx = (p[0] - a[0]) * unit[0], apy = (p[1] - a[1]) * unit[1];
    float l2 = abx * abx + aby * aby;
    float t = l2 > 0.0f ? minf(maxf((apx * abx + apy * aby) / l2, 0.0f), 1.0f) : 0.0f;
    return len2f(apx - t * abx, apy - t * aby);
}

float sc_trim_curve_words_box_dist(const float p[2], const float a[2], const float b[2], const float unit[2])
{
    float dx = maxf(maxf(minf(a[0], b[0]) - p[0], p[0] - maxf(a[0], b[0])), 0.0f) * unit[0];
    float dy = maxf(maxf(minf(a[1], b[1]) - p[1], p[1] - maxf(a[1], b[1])), 0.0f) * unit[1];
    return len2f(dx, dy);
}

void sc_trim_curve_words_offer(const sc_trim_curve *c, const float p[2], const float unit[2], float eps,
                               sc_trim_word_hit *hit)
{
    float a[2], b[2], ta = 0.0f, tb = 1.0f;
    sc_trim_curve_words_ends(c, a, b);
    if (sc_trim_curve_words_box_dist(p, a, b, unit) >= hit->dist)
        return;
    float d = chord_dist(p, a, b, unit);
    for (int it = 0; it < SC_TRIM_CURVE_MAX_STEPS; ++it) {
        float len = len2f((b[0] - a[0]) * unit[0], (b[1] - a[1]) * unit[1]);
        if (len <= 0.5f * d || (fabsf(b[0] - a[0]) < eps && fabsf(b[1] - a[1]) < eps))
            break;
        float tm = 0.5f * (ta + tb), m[2];
        sc_trim_curve_words_eval(c, tm, m);
        ++hit->evals;
        float dl = chord_dist(p, a, m, unit), dr = chord_dist(p, m, b, unit);
        if (dl <= dr)
            tb = tm, b[0] = m[0], b[1] = m[1], d = dl;
        else
            ta = tm, a[0] = m[0], a[1] = m[1], d = dr;
    }
    if (d >= hit->dist)
        return;
    hit->has = 1, hit->dist = d;
    hit->a[0] = a[0], hit->a[1] = a[1], hit->b[0] = b[0], hit->b[1] = b[1];
}

sc_trim_hit sc_trim_word_hit_finish(const sc_trim_word_hit *h, const sc_trim_face_map *m, const float p[2],
                                    const float unit[2], int inside)
{
    sc_trim_hit r = {0};
    r.inside = inside;
    r.curve_evals = h->evals;
    if (!h->has)
        return r;
    float da = len2f((h->a[0] - p[0]) * unit[0], (h->a[1] - p[1]) * unit[1]);
    float db = len2f((h->b[0] - p[0]) * unit[0], (h->b[1] - p[1]) * unit[1]);
    r.has_boundary = 1;
    r.seg_start = sc_trim_face_map_inverse(m, h->a[0], h->a[1]);
    r.seg_end = sc_trim_face_map_inverse(m, h->b[0], h->b[1]);
    r.closest = da <= db ? r.seg_start : r.seg_end;
    return r;
}

int sc_trim_baseline_face_open(const uint32_t *words, uint32_t face_offset, sc_vec2 pd,
                               sc_trim_baseline_face *f)
{
    f->h = sc_trim_face_header_read(words, face_offset);
    if (f->h.flags & SC_TRIM_FACE_UNTRIMMED)
        return 0;
    f->unit[0] = 1.0f / f->h.map.scale[0], f->unit[1] = 1.0f / f->h.map.scale[1];
    sc_trim_word_point(&f->h.map, pd, f->p);
    f->payload = words + face_offset + f->h.root;
    f->count = f->payload[0];
    f->eps = sc_trim_bits_float(f->payload[1]);
    return 1;
}
