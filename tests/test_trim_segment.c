/* Bi-monotonic trim segments (thesis §3.5.1) and the curve bisection of [123]:
 *  - every segment of random rational NURBS curves is monotone in u and v (dense sampling) and
 *    its box holds it; without the split at interior extrema this fails for most curves;
 *  - the segments reproduce the curve: their parameter intervals tile the curve's domain and
 *    their points equal the NURBS evaluation there; consecutive pieces meet exactly;
 *  - sc_trim_segment_crosses agrees with a dense polyline of the segment for points off it;
 *  - NaN and wrong-dimension input is rejected with the loop and curve named. */
#include "support/test_util.h"
#include "support/trim_faces.h"

#include "trim/segment.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SAMPLES 400

static sc_vec2 seg_point(const sc_trim_segment *s, double t)
{
    double q[2];
    sc_bezier_horner(s->curve.pw, s->curve.degree, 2, t, q);
    return sc_v2(q[0], q[1]);
}

static void test_monotone_split(void **state)
{
    (void)state;
    const uint64_t seed = 20261213;
    sc_rng rng = {seed};
    int total_segments = 0, curves_with_extrema = 0;
    for (int trial = 0; trial < 300; ++trial) {
        sc_face face = {0};
        face.entity = -1;
        sc_nurbs_curve *c = calloc(1, sizeof *c);
        /* Large jitter: plenty of interior extrema. */
        sc_test_random_curve(&rng, sc_v2(sc_rng_uniform(&rng), sc_rng_uniform(&rng)),
                             sc_v2(sc_rng_uniform(&rng), sc_rng_uniform(&rng)), 1.5, c);
        sc_trim_loop loop = {.n_curves = 1, .curves = c, .outer = 1};
        assert_int_equal(sc_face_add_loop(&face, &loop), SC_OK);
        sc_trim_segment *segs = NULL;
        int n = 0;
        sc_error err = {0};
        assert_int_equal(sc_trim_segments_build(&face, &segs, &n, &err), SC_OK);
        assert_true(n >= 1);
        const sc_nurbs_curve *cv = &face.loops[0].curves[0];
        double t0, t1;
        sc_nurbs_curve_domain(cv, &t0, &t1);
        /* Size of the curve for tolerances: the control polygon's extent. */
        double size = 0;
        for (int i = 0; i < cv->n_ctrl; ++i)
            size = fmax(size, fmax(fabs(cv->ctrl[2 * i]), fabs(cv->ctrl[2 * i + 1])));
        /* Monotone to round-off: a missed extremum of a random curve shows deviations of order
         * 1e-3..1e-1 of the size, a merged near-end root at most ~1e-12. */
        const double mono_tol = 1e-9 * fmax(size, 1);
        int nsegs_here = 0;
        double expect_t = t0;
        for (int i = 0; i < n; ++i) {
            const sc_trim_segment *s = &segs[i];
            if (fabs(s->curve.t0 - expect_t) > 1e-12 * fmax(1, fabs(t1)))
                fail_msg("seed %llu trial %d: segment %d starts at t=%.17g, expected %.17g",
                         (unsigned long long)seed, trial, i, s->curve.t0, expect_t);
            expect_t = s->curve.t1;
            if (i > 0 && segs[i - 1].curve.t1 == s->curve.t0 && s->curve.t0 != t0) {
                /* Pieces of one curve meet in a shared control point or across a knot. */
                sc_assert_near(segs[i - 1].p1.x, s->p0.x, 1e-12 * fmax(size, 1));
                sc_assert_near(segs[i - 1].p1.y, s->p0.y, 1e-12 * fmax(size, 1));
            }
            sc_vec2 prev = s->p0;
            for (int k = 1; k <= SAMPLES; ++k) {
                double t = (double)k / SAMPLES;
                sc_vec2 q = seg_point(s, t);
                if ((q.x - prev.x) * s->dir_u < -mono_tol ||
                    (s->dir_u == 0 && fabs(q.x - prev.x) > mono_tol) ||
                    (q.y - prev.y) * s->dir_v < -mono_tol || (s->dir_v == 0 && fabs(q.y - prev.y) > mono_tol))
                    fail_msg("seed %llu trial %d: segment %d not monotone at t=%g (dir %d,%d)",
                             (unsigned long long)seed, trial, i, t, s->dir_u, s->dir_v);
                if (q.x < s->box.min.x - mono_tol || q.x > s->box.max.x + mono_tol ||
                    q.y < s->box.min.y - mono_tol || q.y > s->box.max.y + mono_tol)
                    fail_msg("seed %llu trial %d: segment %d leaves its box at t=%g",
                             (unsigned long long)seed, trial, i, t);
                /* The union equals the curve: same point as the NURBS at the mapped parameter. */
                if (k % 40 == 0) {
                    double r[2];
                    sc_nurbs_curve_eval(cv, s->curve.t0 + t * (s->curve.t1 - s->curve.t0), r);
                    sc_assert_near(q.x, r[0], 1e-10 * fmax(size, 1));
                    sc_assert_near(q.y, r[1], 1e-10 * fmax(size, 1));
                }
                prev = q;
            }
            ++nsegs_here;
        }
        sc_assert_near(expect_t, t1, 1e-12 * fmax(1, fabs(t1)));
        total_segments += nsegs_here;
        curves_with_extrema += nsegs_here > 1;
        sc_trim_segments_free(segs, n);
        sc_face_free(&face);
    }
    print_message(
        "monotone split: 300 random rational curves -> %d segments, %d curves had interior extrema\n",
        total_segments, curves_with_extrema);
    /* The jittered curves must exercise the splitting, or this test proves nothing. */
    assert_true(curves_with_extrema > 150);
}

/* Crossing of the +u ray with a dense polyline of the segment (independent of the bisection):
 * half-open v rule on each polyline edge; *dist = distance to the nearest polyline vertex. */
enum { POLY = 4000 };
static void polyline(const sc_trim_segment *s, sc_vec2 *pts)
{
    pts[0] = s->p0;
    for (int k = 1; k < POLY; ++k)
        pts[k] = seg_point(s, (double)k / POLY);
    pts[POLY] = s->p1;
}

static int polyline_crosses(const sc_vec2 *pts, sc_vec2 p, double *dist)
{
    int c = 0;
    *dist = sc_v2_len(sc_v2_sub(pts[0], p));
    for (int k = 1; k <= POLY; ++k) {
        sc_vec2 a = pts[k - 1], b = pts[k];
        if ((a.y <= p.y) != (b.y <= p.y)) {
            double u = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            c += u > p.x;
        }
        *dist = fmin(*dist, sc_v2_len(sc_v2_sub(b, p)));
    }
    return c & 1;
}

static void test_crosses(void **state)
{
    (void)state;
    const uint64_t seed = 777;
    sc_rng rng = {seed};
    int checked = 0, evals = 0;
    sc_vec2 *pts = calloc(POLY + 1, sizeof(sc_vec2));
    for (int trial = 0; trial < 40; ++trial) {
        sc_face face = {0};
        face.entity = -1;
        sc_nurbs_curve *c = calloc(1, sizeof *c);
        sc_test_random_curve(&rng, sc_v2(0, 0), sc_v2(1, 1), 0.8, c);
        sc_trim_loop loop = {.n_curves = 1, .curves = c};
        assert_int_equal(sc_face_add_loop(&face, &loop), SC_OK);
        sc_trim_segment *segs = NULL;
        int n = 0;
        assert_int_equal(sc_trim_segments_build(&face, &segs, &n, NULL), SC_OK);
        for (int i = 0; i < n; ++i) {
            const sc_trim_segment *s = &segs[i];
            polyline(s, pts);
            for (int k = 0; k < 100; ++k) {
                sc_vec2 p = sc_v2(sc_rng_range(&rng, s->box.min.x - 0.05, s->box.max.x + 0.05),
                                  sc_rng_range(&rng, s->box.min.y - 0.05, s->box.max.y + 0.05));
                double d;
                int ref = polyline_crosses(pts, p, &d);
                /* The polyline is within ~1e-7 of the curve (4000 chords of a unit-size curve);
                 * farther than 1e-5 both must agree. */
                if (d < 1e-5)
                    continue;
                sc_trim_hit hit = {0};
                int got = sc_trim_segment_crosses(s, p, 1e-9, &hit);
                if (got != ref)
                    fail_msg("seed %llu trial %d seg %d: p=(%.17g, %.17g) crosses %d, polyline says %d",
                             (unsigned long long)seed, trial, i, p.x, p.y, got, ref);
                if (hit.has_boundary) {
                    /* closest is one of the curve points the bisection evaluated. */
                    double dd;
                    polyline_crosses(pts, hit.closest, &dd);
                    if (!(dd < 1e-3))
                        fail_msg("closest (%g,%g) is %g from the curve; p=(%g,%g) seg box [%g,%g]x[%g,%g] "
                                 "evals %d",
                                 hit.closest.x, hit.closest.y, dd, p.x, p.y, s->box.min.x, s->box.max.x,
                                 s->box.min.y, s->box.max.y, hit.curve_evals);
                }
                evals += hit.curve_evals;
                ++checked;
            }
        }
        sc_trim_segments_free(segs, n);
        sc_face_free(&face);
    }
    free(pts);
    print_message("crosses: %d points agree with the polyline, %.2f curve evaluations per point\n", checked,
                  (double)evals / checked);
    assert_true(checked > 1000);
}

static void test_rejects(void **state)
{
    (void)state;
    sc_rng rng = {5};
    sc_face face = {0};
    face.entity = 42;
    sc_nurbs_curve *c = calloc(2, sizeof *c);
    sc_test_random_curve(&rng, sc_v2(0, 0), sc_v2(1, 0), 0.3, &c[0]);
    sc_test_random_curve(&rng, sc_v2(1, 0), sc_v2(0, 0), 0.3, &c[1]);
    c[1].ctrl[1] = NAN;
    sc_trim_loop loop = {.n_curves = 2, .curves = c};
    assert_int_equal(sc_face_add_loop(&face, &loop), SC_OK);
    sc_trim_segment *segs = NULL;
    int n = -1;
    sc_error err = {0};
    assert_int_equal(sc_trim_segments_build(&face, &segs, &n, &err), SC_ERR_INVALID);
    assert_null(segs);
    assert_int_equal(n, 0);
    assert_non_null(strstr(err.message, "loop 0 curve 1"));
    face.loops[0].curves[1].ctrl[1] = 0;
    face.loops[0].curves[0].dim = 3;
    memset(&err, 0, sizeof err);
    assert_int_equal(sc_trim_segments_build(&face, &segs, &n, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "loop 0 curve 0"));
    face.loops[0].curves[0].dim = 2;
    sc_face_free(&face);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_monotone_split),
        cmocka_unit_test(test_crosses),
        cmocka_unit_test(test_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
