/* The kd method end to end (thesis §3.5.1–3.5.3): random faces -> segments -> curve sets ->
 * optimisation -> kd-tree -> words -> Algorithm 3.1, compared point by point with the
 * brute-force even-odd reference (trim/reference.h), which shares no code with it beyond the
 * Bézier extraction. Property: for every sample point farther than 1e-6 of the domain size from
 * every trim curve the two agree -- zero disagreements (float storage puts the kd method's
 * boundary within ~1e-7 of the true one, so the band is 10x that). Also: when the search
 * reports a boundary point, that point is on a trim curve (within 1e-6 of the domain size).
 * All faces go into one buffer, so record offsets other than 0 are exercised. */
#include "support/test_util.h"
#include "support/trim_faces.h"

#include "math/bezier.h"

#include "trim/curve_words.h"
#include "trim/face_header.h"
#include "trim/kd_serialize.h"
#include "trim/methods.h"
#include "trim/reference.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define POINTS  10000
#define N_FACES 7

/* Face kinds: 0 star + 4 holes, 1 a wobbly loop of many short curves + circles, 2 like 0 far
 * from the origin (u ~ 12345: the float offset of the face map is rounded by ~2e-4 of the
 * domain, so the data is not exactly on [0,1]^2) and 4x larger,
 * 3 a smooth loop of many short curves + a star hole
 * (noise 0: rational cubics on the chords of a 400-gon, like a fitted intersection curve),
 * 4 random outer loop with random holes. */
static void make_face(int kind, sc_rng *rng, sc_face *f)
{
    memset(f, 0, sizeof *f);
    f->entity = -1;
    if (kind == 0 || kind == 2) {
        sc_vec2 c = kind == 0 ? sc_v2(0.5, 0.5) : sc_v2(12345.678, -49.5);
        double s = kind == 0 ? 1.0 : 4.0;
        sc_test_star_loop(rng, c, 0.45 * s, 8, 0, f);
        const double off[4][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
        for (int i = 0; i < 4; ++i)
            sc_test_star_loop(rng, sc_v2(c.x + 0.15 * s * off[i][0], c.y + 0.15 * s * off[i][1]), 0.08 * s,
                              3 + i, i & 1, f);
    } else if (kind == 1) {
        sc_test_many_curves_loop(rng, sc_v2(0.5, 0.5), 0.4, 300, 0.02, f);
        sc_test_circle_loop(sc_v2(0.45, 0.5), 0.12, 0, 0, f);
        sc_test_circle_loop(sc_v2(0.72, 0.5), 0.06, 1, 1, f);
        sc_test_circle_loop(sc_v2(0.5, 0.25), 0.05, 1, 0, f);
    } else if (kind == 3) {
        sc_test_many_curves_loop(rng, sc_v2(0.5, 0.5), 0.4, 400, 0.0, f);
        sc_test_star_loop(rng, sc_v2(0.55, 0.45), 0.15, 6, 1, f);
    } else {
        sc_test_star_loop(rng, sc_v2(0.5, 0.5), 0.45, 3 + (int)(sc_rng_next(rng) % 10),
                          (int)(sc_rng_next(rng) & 1), f);
        int holes = 1 + (int)(sc_rng_next(rng) % 6);
        for (int i = 0; i < holes; ++i) {
            double a = sc_rng_range(rng, 0, 6.283185307179586), r = sc_rng_range(rng, 0, 0.2);
            sc_test_star_loop(rng, sc_v2(0.5 + r * cos(a), 0.5 + r * sin(a)), sc_rng_range(rng, 0.02, 0.1),
                              3 + (int)(sc_rng_next(rng) % 5), (int)(sc_rng_next(rng) & 1), f);
        }
    }
}

/* The face's segments, its kd record alone in b (offset 0) and its brute-force reference. */
static void build_kd(const sc_face *f, sc_trim_segment **segs, int *n, sc_trim_buffer *b,
                     sc_trim_reference *ref)
{
    assert_int_equal(sc_trim_segments_build(f, segs, n, NULL), SC_OK);
    assert_int_equal(sc_trim_kd_serialize(*segs, *n, f, NULL, b, NULL), SC_OK);
    assert_int_equal(sc_trim_reference_build(f, ref, NULL), SC_OK);
}

static void test_kd_matches_reference(void **state)
{
    (void)state;
    const uint64_t seed = 0x5eed2026;
    sc_rng rng = {seed};
    sc_face faces[N_FACES];
    uint32_t offset[N_FACES];
    sc_trim_kd_stats stats[N_FACES];
    sc_box2 boxes[N_FACES];
    sc_trim_buffer b = {.method = SC_TRIM_KD};
    for (int i = 0; i < N_FACES; ++i) {
        make_face(i < 4 ? i : 4, &rng, &faces[i]);
        sc_trim_segment *segs = NULL;
        int n = 0;
        sc_error err = {0};
        assert_int_equal(sc_trim_segments_build(&faces[i], &segs, &n, &err), SC_OK);
        boxes[i] = sc_box2_empty();
        for (int k = 0; k < n; ++k)
            sc_box2_add(&boxes[i], segs[k].box.min), sc_box2_add(&boxes[i], segs[k].box.max);
        offset[i] = (uint32_t)b.n_words;
        if (sc_trim_kd_serialize_stats(segs, n, &faces[i], &(sc_trim_build_desc){0}, &b, &stats[i], &err) !=
            SC_OK)
            fail_msg("face %d: %s", i, err.message);
        assert_int_equal(stats[i].words, b.n_words - offset[i]);
        sc_trim_segments_free(segs, n);
    }
    long total_disagree = 0;
    for (int i = 0; i < N_FACES; ++i) {
        sc_trim_reference ref;
        assert_int_equal(sc_trim_reference_build(&faces[i], &ref, NULL), SC_OK);
        sc_box2 bx = boxes[i];
        double w = bx.max.x - bx.min.x, h = bx.max.y - bx.min.y, size = hypot(w, h);
        int checked = 0, band = 0, disagree = 0, inside = 0, no_boundary = 0, bad_closest = 0;
        long evals = 0;
        for (int k = 0; k < POINTS; ++k) {
            sc_vec2 p = sc_v2(bx.min.x + sc_rng_range(&rng, -0.05, 1.05) * w,
                              bx.min.y + sc_rng_range(&rng, -0.05, 1.05) * h);
            if (sc_trim_reference_distance(&ref, p) < 1e-6 * size) {
                ++band;
                continue;
            }
            int want = sc_trim_reference_classify(&ref, p);
            sc_trim_hit hit = sc_trim_kd_classify(b.words, offset[i], p, SC_TRIM_RADIUS_UNLIMITED);
            ++checked;
            inside += want;
            evals += hit.curve_evals;
            if (hit.inside != want) {
                if (disagree < 5)
                    print_message("seed %llx face %d: p=(%.17g, %.17g) kd %d reference %d (distance %.3g)\n",
                                  (unsigned long long)seed, i, p.x, p.y, hit.inside, want,
                                  sc_trim_reference_distance(&ref, p) / size);
                ++disagree;
            }
            if (!hit.has_boundary)
                ++no_boundary;
            else if (sc_trim_reference_distance(&ref, hit.closest) > 1e-6 * size)
                ++bad_closest;
        }
        const sc_trim_kd_stats *s = &stats[i];
        print_message(
            "face %d: %d loops, %d segments; curve sets %d -> %d (%d curve splits, cost %.2f -> %.2f); "
            "kd %d nodes (%d leaves, %d empty, depth %d); %zu bytes\n",
            i, faces[i].n_loops, s->segments, s->sets_before, s->sets_after, s->curve_splits, s->cost_before,
            s->cost_after, s->kd_nodes, s->kd_leaves, s->kd_empty_leaves, s->kd_depth, s->words * 4);
        print_message("  %d points checked (%d inside), %d in the 1e-6 band skipped, %d disagreements, "
                      "%d decided without a curve, %.3f curve evaluations per point, %d bad closest points\n",
                      checked, inside, band, disagree, no_boundary, (double)evals / checked, bad_closest);
        assert_true(checked > POINTS * 9 / 10);
        assert_true(inside > checked / 10 && inside < checked * 9 / 10); /* the faces are really trimmed */
        assert_int_equal(bad_closest, 0);
        total_disagree += disagree;
        sc_trim_reference_free(&ref);
    }
    assert_int_equal(total_disagree, 0);
    for (int i = 0; i < N_FACES; ++i)
        sc_face_free(&faces[i]);
    free(b.words);
}

static sc_nurbs_curve line(double x0, double y0, double x1, double y1)
{
    sc_nurbs_curve c;
    assert_int_equal(sc_nurbs_curve_init(&c, 1, 2, 2), SC_OK);
    c.knots[0] = c.knots[1] = 0, c.knots[2] = c.knots[3] = 1;
    c.ctrl[0] = x0, c.ctrl[1] = y0, c.ctrl[2] = x1, c.ctrl[3] = y1;
    return c;
}

/* Degenerate loops must neither crash nor invent inside regions: a point-sized curve, a
 * zero-area loop of two horizontal lines (its data box has no area: everything is outside), an
 * empty loop, and a square whose top and bottom are horizontal sets (never crossed, but they
 * report closest boundary points). */
static void test_degenerate_faces(void **state)
{
    (void)state;
    for (int kind = 0; kind < 4; ++kind) {
        sc_face f = {0};
        f.entity = -1;
        int nc = kind == 0 ? 1 : kind == 1 ? 2 : kind == 2 ? 0 : 4;
        sc_nurbs_curve *c = calloc((size_t)nc + 1, sizeof *c);
        if (kind == 0)
            c[0] = line(0.3, 0.3, 0.3, 0.3);
        if (kind == 1)
            c[0] = line(0.2, 0.5, 0.8, 0.5), c[1] = line(0.8, 0.5, 0.2, 0.5);
        if (kind == 3) {
            c[0] = line(0.2, 0.2, 0.8, 0.2), c[1] = line(0.8, 0.2, 0.8, 0.8);
            c[2] = line(0.8, 0.8, 0.2, 0.8), c[3] = line(0.2, 0.8, 0.2, 0.2);
        }
        sc_trim_loop loop = {.n_curves = nc, .curves = c};
        assert_int_equal(sc_face_add_loop(&f, &loop), SC_OK);
        sc_trim_segment *segs = NULL;
        int n = 0;
        sc_trim_buffer b = {.method = SC_TRIM_KD};
        sc_trim_reference ref;
        build_kd(&f, &segs, &n, &b, &ref);
        sc_rng rng = {(uint64_t)kind + 1};
        int inside = 0, boundary = 0;
        for (int k = 0; k < 2000; ++k) {
            sc_vec2 p = sc_v2(sc_rng_uniform(&rng), sc_rng_uniform(&rng));
            if (ref.n_pieces > 0 && sc_trim_reference_distance(&ref, p) < 1e-6)
                continue;
            sc_trim_hit h = sc_trim_kd_classify(b.words, 0, p, SC_TRIM_RADIUS_UNLIMITED);
            assert_int_equal(h.inside, sc_trim_reference_classify(&ref, p));
            inside += h.inside;
            boundary += h.has_boundary;
        }
        if (kind == 3)
            assert_true(inside > 0); /* the square: about 36 % inside */
        else
            assert_int_equal(inside, 0);
        if (kind == 3)
            assert_true(boundary > 0);
        sc_trim_reference_free(&ref);
        sc_trim_segments_free(segs, n);
        free(b.words);
        sc_face_free(&f);
    }
}

/* Boundary offered near every curve (thesis §3.5.4 needs the closest boundary point of every
 * pixel a curve passes through): a square with a square hole, whose horizontal edges lie on the
 * root cell's sides and on kd split lines, where the sets are IGNORE or FLIP for the cells on
 * both sides (kdtree.h). Property: every point within 1e-2 of the domain size of an edge (and
 * farther than 1e-6) gets a boundary point, at most 1.5x its brute-force distance away: edges
 * are lines, so the chord distance of a piece is exact and narrowing stops at a piece no longer
 * than half the distance (curve_words.c), whose nearer end is within sqrt(1 + 1/4) of it. */
static void test_boundary_near_every_curve(void **state)
{
    (void)state;
    const double sq[2][4] = {{0.2, 0.2, 0.8, 0.8}, {0.35, 0.4, 0.5, 0.6}};
    sc_face f = {0};
    f.entity = -1;
    for (int l = 0; l < 2; ++l) {
        const double *r = sq[l];
        sc_nurbs_curve *c = calloc(4, sizeof *c);
        c[0] = line(r[0], r[1], r[2], r[1]), c[1] = line(r[2], r[1], r[2], r[3]);
        c[2] = line(r[2], r[3], r[0], r[3]), c[3] = line(r[0], r[3], r[0], r[1]);
        sc_trim_loop loop = {.n_curves = 4, .curves = c};
        assert_int_equal(sc_face_add_loop(&f, &loop), SC_OK);
    }
    sc_trim_segment *segs = NULL;
    int n = 0;
    sc_trim_buffer b = {.method = SC_TRIM_KD};
    sc_trim_reference ref;
    build_kd(&f, &segs, &n, &b, &ref);
    const uint64_t seed = 0xb0dd2026;
    sc_rng rng = {seed};
    const double size = hypot(0.6, 0.6);
    int checked = 0, no_boundary = 0, far_closest = 0;
    for (int k = 0; k < 4000; ++k) {
        const double *r = sq[sc_rng_next(&rng) & 1];
        int edge = (int)(sc_rng_next(&rng) % 4);
        double t = sc_rng_uniform(&rng);
        sc_vec2 e = edge == 0   ? sc_v2(r[0] + t * (r[2] - r[0]), r[1])
                    : edge == 1 ? sc_v2(r[2], r[1] + t * (r[3] - r[1]))
                    : edge == 2 ? sc_v2(r[0] + t * (r[2] - r[0]), r[3])
                                : sc_v2(r[0], r[1] + t * (r[3] - r[1]));
        sc_vec2 p =
            sc_v2(e.x + sc_rng_range(&rng, -1e-2, 1e-2) * size, e.y + sc_rng_range(&rng, -1e-2, 1e-2) * size);
        double d = sc_trim_reference_distance(&ref, p);
        if (d < 1e-6 * size)
            continue;
        sc_trim_hit h = sc_trim_kd_classify(b.words, 0, p, SC_TRIM_RADIUS_UNLIMITED);
        assert_int_equal(h.inside, sc_trim_reference_classify(&ref, p));
        ++checked;
        if (!h.has_boundary) {
            if (++no_boundary <= 5)
                print_message("seed %llx: p=(%.17g, %.17g) distance %.3g: no boundary\n",
                              (unsigned long long)seed, p.x, p.y, d);
        } else if (sc_v2_len(sc_v2_sub(h.closest, p)) > 1.5 * d + 1e-6 * size) {
            if (++far_closest <= 5)
                print_message("seed %llx: p=(%.17g, %.17g) distance %.3g: closest (%.9g, %.9g)\n",
                              (unsigned long long)seed, p.x, p.y, d, h.closest.x, h.closest.y);
        }
    }
    print_message("boundary near every curve: %d points, %d without boundary, %d with a far closest point\n",
                  checked, no_boundary, far_closest);
    assert_true(checked > 3900);
    assert_int_equal(no_boundary, 0);
    assert_int_equal(far_closest, 0);
    sc_trim_reference_free(&ref);
    sc_trim_segments_free(segs, n);
    free(b.words);
    sc_face_free(&f);
}

/* The stored curves are the face's curves (docs/trim-layout.md, "Curve set"): a set keeps each
 * vertex once with weight 1 and rational curves are reweighted (w_i -> w_i rho^i / w_0) to get
 * there, which must not move them. Property: for points near the curves of rational faces
 * (random rational NURBS with weights in [0.3, 3], exact circles, rational cubics), the hit's
 * closest point, a vertex or an evaluation of a stored curve, lies on the true boundary within
 * 1e-6 of the domain size (the float storage costs ~1e-7); a wrong weight moves the inner
 * evaluations by up to the curve's bulge, 1e-2 and more. */
static void test_stored_curves_on_boundary(void **state)
{
    (void)state;
    sc_rng rng = {0x5e7c4a1ull};
    double worst = 0;
    int checked = 0;
    for (int kind = 0; kind < 5; ++kind) {
        sc_face f;
        make_face(kind, &rng, &f);
        sc_trim_segment *segs = NULL;
        int n = 0;
        sc_trim_buffer b = {.method = SC_TRIM_KD};
        sc_trim_reference ref;
        build_kd(&f, &segs, &n, &b, &ref);
        for (int k = 0; k < 2000; ++k) {
            const sc_bezier_curve *c = &ref.pieces[(int)(sc_rng_uniform(&rng) * ref.n_pieces)];
            double q[2], a = sc_rng_range(&rng, 0, 6.283185307179586), r = 1e-3 * ref.size;
            sc_bezier_horner(c->pw, c->degree, 2, sc_rng_uniform(&rng), q);
            sc_vec2 p = sc_v2(q[0] + r * cos(a), q[1] + r * sin(a));
            sc_trim_hit h = sc_trim_kd_classify(b.words, 0, p, SC_TRIM_RADIUS_UNLIMITED);
            assert_true(h.has_boundary);
            double d = sc_trim_reference_distance(&ref, h.closest) / ref.size;
            worst = fmax(worst, d);
            if (d > 1e-6)
                fail_msg("kind %d: closest point (%.17g, %.17g) of p = (%.17g, %.17g) is %.3g of the domain "
                         "off the boundary",
                         kind, h.closest.x, h.closest.y, p.x, p.y, d);
            ++checked;
        }
        sc_trim_reference_free(&ref);
        free(b.words);
        sc_trim_segments_free(segs, n);
        sc_face_free(&f);
    }
    print_message("stored curves: %d closest points, worst %.3g of the domain off the boundary\n", checked,
                  worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kd_matches_reference),
        cmocka_unit_test(test_degenerate_faces),
        cmocka_unit_test(test_boundary_near_every_curve),
        cmocka_unit_test(test_stored_curves_on_boundary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
