/* The two baselines of thesis Table 3.3 — SF2009 double-binary partition and plain curve list —
 * classify exactly like the brute-force even-odd reference (trim/reference.h, which works on the
 * NURBS curves directly and shares no code with them) for every point farther than 1e-6 of the
 * domain size from a curve, on random faces: a star-shaped outer loop of random rational
 * curves of degree 1-3 with interior knots, a circular hole and a hole of 160 short curves, the
 * whole domain under a random anisotropic affine map. Several faces share one buffer, so face
 * offsets are exercised too. The hits they report must lie on the boundary (checked against the
 * reference distance), since the coverage estimation builds its edge line from them. */
#include "support/test_util.h"
#include "support/trim_faces.h"

#include "trim/curve_words.h"
#include "trim/methods.h"
#include "trim/reference.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI       3.14159265358979323846
#define N_FACES  7    /* the last two are lenses */
#define N_POINTS 3000 /* per face: half uniform over the box, half close to a curve */

typedef struct face_map {
    double su, sv, ou, ov;
} face_map;

static sc_vec2 fm(const face_map *m, double u, double v)
{
    return sc_v2(m->ou + m->su * u, m->ov + m->sv * v);
}

/* One NURBS curve through the given control points (Euclidean), clamped uniform knots. */
static void make_curve(sc_nurbs_curve *c, int degree, int n, const sc_vec2 *pts, const double *w)
{
    assert_int_equal(sc_nurbs_curve_init(c, degree, n, 2), SC_OK);
    for (int i = 0; i < n + degree + 1; ++i) {
        int k = i - degree;
        c->knots[i] = k < 0 ? 0 : (k > n - degree ? (double)(n - degree) : (double)k);
    }
    for (int i = 0; i < n; ++i)
        c->ctrl[2 * i] = pts[i].x, c->ctrl[2 * i + 1] = pts[i].y, c->weights[i] = w[i];
}

static void add_loop(sc_face *f, sc_nurbs_curve *curves, int n, int outer)
{
    sc_trim_loop loop = {.n_curves = n, .curves = curves, .outer = outer};
    assert_int_equal(sc_face_add_loop(f, &loop), SC_OK);
}

/* Star-shaped outer loop: wedge i spans 30 degrees; all control points of its curve lie in the
 * wedge at radius 0.6..1, so by the convex hull property the curves meet only at the shared
 * vertices and stay outside radius 0.58, where the holes cannot reach. The control points are
 * in increasing angle, so every ray from the origin meets the control polygon once and, by
 * variation diminishing, the curve at most once: no curve intersects itself (the even-odd rule
 * and the double-binary order both need a simple loop). */
static void build_face(sc_face *f, sc_rng *rng)
{
    memset(f, 0, sizeof *f);
    f->entity = -1;
    face_map m = {exp(sc_rng_range(rng, log(0.1), log(10.0))), exp(sc_rng_range(rng, log(0.1), log(10.0))),
                  sc_rng_range(rng, -100, 100), sc_rng_range(rng, -100, 100)};
    const int K = 12;
    double rad[12];
    for (int i = 0; i < K; ++i)
        rad[i] = sc_rng_range(rng, 0.6, 1.0);
    sc_nurbs_curve *outer = calloc(K, sizeof *outer);
    for (int i = 0; i < K; ++i) {
        int degree = 1 + (int)(sc_rng_uniform(rng) * 3), n = degree + 1 + (int)(sc_rng_uniform(rng) * 3);
        double a0 = 2 * PI * i / K, a1 = 2 * PI * (i + 1) / K;
        sc_vec2 pts[8];
        double w[8], frac[8];
        for (int j = 0; j < n; ++j) /* increasing angles, see below */
            frac[j] = j == 0 ? 0 : j == n - 1 ? 1 : sc_rng_range(rng, 0.05, 0.95);
        for (int j = 2; j < n - 1; ++j)
            for (int l = j; l > 1 && frac[l] < frac[l - 1]; --l) {
                double t = frac[l];
                frac[l] = frac[l - 1], frac[l - 1] = t;
            }
        for (int j = 0; j < n; ++j) {
            double a = a0 + (a1 - a0) * frac[j];
            double r = j == 0 ? rad[i] : j == n - 1 ? rad[(i + 1) % K] : sc_rng_range(rng, 0.6, 1.0);
            pts[j] = fm(&m, r * cos(a), r * sin(a));
            w[j] = exp(sc_rng_range(rng, log(0.3), log(3.0)));
        }
        make_curve(&outer[i], degree, n, pts, w);
    }
    add_loop(f, outer, K, 1);

    /* Circular hole: the exact 9-point rational quadratic circle. */
    sc_nurbs_curve *circle = calloc(1, sizeof *circle);
    sc_vec2 pts[9];
    double w[9];
    for (int i = 0; i < 9; ++i) {
        double a = PI / 4 * i, r = (i % 2) ? 0.12 * sqrt(2.0) : 0.12;
        pts[i] = fm(&m, -0.2 + r * cos(a), -0.1 + r * sin(a));
        w[i] = (i % 2) ? sqrt(0.5) : 1.0;
    }
    assert_int_equal(sc_nurbs_curve_init(circle, 2, 9, 2), SC_OK);
    const double kn[] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};
    memcpy(circle->knots, kn, sizeof kn);
    for (int i = 0; i < 9; ++i)
        circle->ctrl[2 * i] = pts[i].x, circle->ctrl[2 * i + 1] = pts[i].y, circle->weights[i] = w[i];
    add_loop(f, circle, 1, 0);

    /* A hole of many short lines, as surface-surface intersections produce them (Fig. 3.3a). */
    const int M = 160;
    sc_nurbs_curve *wavy = calloc(M, sizeof *wavy);
    for (int i = 0; i < M; ++i) {
        sc_vec2 q[2];
        for (int j = 0; j < 2; ++j) {
            double a = 2 * PI * ((i + j) % M) / M, r = 0.1 + 0.02 * sin(7 * a);
            q[j] = fm(&m, 0.18 + r * cos(a), 0.1 + r * sin(a));
        }
        make_curve(&wavy[i], 1, 2, q, (double[]){1, 1});
    }
    add_loop(f, wavy, M, 0);
}

/* A lens alone: a monotone rational arc closed by its chord. Both share both end points, so
 * they span the one slab of the double-binary partition with equal u-bounds; only their
 * interior tells which is left (sorting by the bounds alone got this wrong). */
static void build_lens(sc_face *f, sc_rng *rng)
{
    memset(f, 0, sizeof *f);
    f->entity = -1;
    double a = sc_rng_range(rng, 0.1, 1.4), bulge = exp(sc_rng_range(rng, log(1e-3), log(0.3)));
    sc_vec2 l0 = {0, 0}, l1 = {cos(a), sin(a)};
    sc_vec2 lm = sc_v2_add(sc_v2_scale(l1, 0.5), sc_v2_scale(sc_v2(sin(a), -cos(a)), bulge * 0.4));
    sc_nurbs_curve *lens = calloc(2, sizeof *lens);
    make_curve(&lens[0], 2, 3, (sc_vec2[]){l0, lm, l1}, (double[]){1, exp(sc_rng_range(rng, -1, 1)), 1});
    make_curve(&lens[1], 1, 2, (sc_vec2[]){l1, l0}, (double[]){1, 1});
    add_loop(f, lens, 2, 1);
}

typedef struct method_run {
    const char *name;
    sc_status (*serialize)(const sc_trim_segment *, int, const sc_face *, const sc_trim_build_desc *,
                           sc_trim_buffer *, sc_error *);
    sc_trim_hit (*classify)(const uint32_t *, uint32_t, sc_vec2, float);
    sc_trim_buffer buf;
    uint32_t offset[N_FACES];
    int disagree, excused, hits_off, evals;
} method_run;

static void test_agree_with_reference(void **state)
{
    (void)state;
    method_run runs[2] = {
        {"double-binary", sc_trim_double_binary_serialize, sc_trim_double_binary_classify},
        {"curve-list", sc_trim_curve_list_serialize, sc_trim_curve_list_classify},
    };
    sc_face faces[N_FACES];
    sc_trim_reference refs[N_FACES];
    const uint64_t seed = 20090601;
    sc_rng rng = {seed};
    int total_segments = 0;
    for (int fi = 0; fi < N_FACES; ++fi) {
        if (fi < N_FACES - 2)
            build_face(&faces[fi], &rng);
        else
            build_lens(&faces[fi], &rng);
        sc_error err = {0};
        assert_int_equal(sc_trim_reference_build(&faces[fi], &refs[fi], &err), SC_OK);
        sc_trim_segment *segs = NULL;
        int n = 0;
        if (sc_trim_segments_build(&faces[fi], &segs, &n, &err) != SC_OK)
            fail_msg("seed %llu face %d: %s", (unsigned long long)seed, fi, err.message);
        total_segments += n;
        for (int r = 0; r < 2; ++r) {
            runs[r].offset[fi] = (uint32_t)runs[r].buf.n_words;
            if (runs[r].serialize(segs, n, &faces[fi], NULL, &runs[r].buf, &err) != SC_OK)
                fail_msg("%s face %d: %s", runs[r].name, fi, err.message);
        }
        sc_trim_segments_free(segs, n);
    }
    int tested = 0;
    for (int fi = 0; fi < N_FACES; ++fi) {
        const sc_trim_reference *ref = &refs[fi];
        sc_box2 box = sc_box2_empty();
        for (int i = 0; i < ref->n_pieces; ++i)
            for (int k = 0; k <= ref->pieces[i].degree; ++k) {
                const double *q = ref->pieces[i].pw + 3 * k;
                sc_box2_add(&box, sc_v2(q[0] / q[2], q[1] / q[2]));
            }
        sc_vec2 ext = sc_v2_sub(box.max, box.min);
        for (int k = 0; k < N_POINTS; ++k) {
            sc_vec2 p;
            if (k % 2 == 0) {
                p = sc_v2(box.min.x + ext.x * sc_rng_range(&rng, -0.1, 1.1),
                          box.min.y + ext.y * sc_rng_range(&rng, -0.1, 1.1));
            } else { /* near a random curve piece, at 10^-5.5 .. 10^-1.5 of the domain size */
                const sc_bezier_curve *bz = &ref->pieces[(int)(sc_rng_uniform(&rng) * ref->n_pieces)];
                double q[2], a = sc_rng_range(&rng, 0, 2 * PI);
                sc_bezier_horner(bz->pw, bz->degree, 2, sc_rng_uniform(&rng), q);
                double r = ref->size * pow(10.0, sc_rng_range(&rng, -5.5, -1.5));
                p = sc_v2(q[0] + r * cos(a), q[1] + r * sin(a));
            }
            ++tested;
            int truth = sc_trim_reference_classify(ref, p);
            for (int r = 0; r < 2; ++r) {
                method_run *mr = &runs[r];
                sc_trim_hit h = mr->classify(mr->buf.words, mr->offset[fi], p, SC_TRIM_RADIUS_UNLIMITED);
                mr->evals += h.curve_evals;
                if (h.inside != truth) {
                    /* the exact distance is costly: only a disagreement needs it */
                    double dist = sc_trim_reference_distance(ref, p);
                    if (dist <= 1e-6 * ref->size) {
                        mr->excused++;
                    } else if (mr->disagree++ < 5) {
                        print_message(
                            "%s: seed %llu face %d point %d (%.9g, %.9g) dist %.3g: got %d want %d\n",
                            mr->name, (unsigned long long)seed, fi, k, p.x, p.y, dist / ref->size, h.inside,
                            truth);
                    }
                }
                if (!h.has_boundary && r == 1)
                    mr->hits_off++; /* the curve list sees every segment */
                /* A hit is a curve point in float precision: within ~1e-6 of the boundary
                 * (checked on every 25th point, the reference distance being costly). */
                if (k % 25 == 1 && h.has_boundary &&
                    sc_trim_reference_distance(ref, h.closest) > 4e-6 * ref->size)
                    mr->hits_off++;
            }
        }
    }
    print_message("%d faces, %d segments, %d points\n", N_FACES, total_segments, tested);
    for (int r = 0; r < 2; ++r) {
        print_message(
            "%-14s: %zu bytes for %d faces (%.1f per segment), %d disagreements (+%d within 1e-6 of a "
            "curve), %d bad hits, %.2f curve evaluations per point\n",
            runs[r].name, runs[r].buf.n_words * 4 + N_FACES * 4u, N_FACES,
            (runs[r].buf.n_words * 4.0 + N_FACES * 4.0) / total_segments, runs[r].disagree, runs[r].excused,
            runs[r].hits_off, (double)runs[r].evals / tested);
    }
    for (int r = 0; r < 2; ++r) {
        assert_int_equal(runs[r].disagree, 0);
        assert_int_equal(runs[r].hits_off, 0);
        free(runs[r].buf.words);
    }
    for (int fi = 0; fi < N_FACES; ++fi) {
        sc_trim_reference_free(&refs[fi]);
        sc_face_free(&faces[fi]);
    }
}

/* A face without segments is stored as "all inside"; a segment with a NaN control point is
 * rejected with SC_ERR_INVALID and leaves the buffer as it was. */
static void test_empty_and_invalid(void **state)
{
    (void)state;
    sc_status (*ser[2])(const sc_trim_segment *, int, const sc_face *, const sc_trim_build_desc *,
                        sc_trim_buffer *,
                        sc_error *) = {sc_trim_double_binary_serialize, sc_trim_curve_list_serialize};
    sc_trim_hit (*cls[2])(const uint32_t *, uint32_t, sc_vec2, float) = {sc_trim_double_binary_classify,
                                                                         sc_trim_curve_list_classify};
    for (int r = 0; r < 2; ++r) {
        sc_trim_buffer b = {0};
        sc_error err = {0};
        assert_int_equal(ser[r](NULL, 0, NULL, NULL, &b, &err), SC_OK);
        sc_trim_hit h = cls[r](b.words, 0, sc_v2(3, -7), SC_TRIM_RADIUS_UNLIMITED);
        assert_int_equal(h.inside, 1);
        assert_int_equal(h.has_boundary, 0);
        size_t before = b.n_words;
        double pw[6] = {0, 0, 1, NAN, 1, 1};
        sc_trim_segment s = {.curve = {.degree = 1, .dim = 2, .pw = pw, .t0 = 0, .t1 = 1},
                             .p0 = {0, 0},
                             .p1 = {1, 1},
                             .box = {{0, 0}, {1, 1}},
                             .dir_u = 1,
                             .dir_v = 1};
        assert_int_equal(ser[r](&s, 1, NULL, NULL, &b, &err), SC_ERR_INVALID);
        assert_int_equal(b.n_words, before);
        assert_non_null(strstr(err.message, "not finite"));
        assert_int_equal(ser[r](&s, 1, NULL, NULL, &b, NULL), SC_ERR_INVALID); /* no error record */
        assert_int_equal(b.n_words, before);
        free(b.words);
    }
}

/* The same agreement through the sc_trim_buffer API (partition.c dispatch, face offsets of a
 * multi-face buffer) on the shared test faces of support/trim_faces.h: curves of degree up to 5
 * with repeated knots, clockwise and counter-clockwise loops, 300-curve wobbly loops, exact
 * circles, a domain far from the origin. Prints the partition bytes of all three methods
 * (the memory column of Table 3.3). */
static void test_buffer_api(void **state)
{
    (void)state;
    const uint64_t seed = 0xdb2009;
    sc_rng rng = {seed};
    enum { N = 4, PTS = 2500 };
    sc_face faces[N];
    for (int i = 0; i < N; ++i) {
        sc_face *f = &faces[i];
        memset(f, 0, sizeof *f);
        f->entity = 100 + i;
        if (i == 0) {
            sc_test_star_loop(&rng, sc_v2(0.5, 0.5), 0.45, 9, 0, f);
            sc_test_star_loop(&rng, sc_v2(0.38, 0.5), 0.08, 5, 1, f);
            sc_test_star_loop(&rng, sc_v2(0.62, 0.5), 0.08, 4, 0, f);
        } else if (i == 1) {
            sc_test_many_curves_loop(&rng, sc_v2(0.5, 0.5), 0.4, 300, 0.02, f);
            sc_test_circle_loop(sc_v2(0.45, 0.5), 0.1, 0, 0, f);
            sc_test_circle_loop(sc_v2(0.7, 0.5), 0.05, 1, 1, f);
        } else if (i == 2) {
            sc_test_many_curves_loop(&rng, sc_v2(250.0, -80.0), 3.0, 400, 0.0, f);
            sc_test_star_loop(&rng, sc_v2(250.5, -80.2), 1.0, 6, 1, f);
        } else {
            sc_test_circle_loop(sc_v2(0.5, 0.5), 0.3, 1, 0, f);
        }
    }
    sc_trim_buffer b[SC_TRIM_METHOD_COUNT];
    sc_trim_reference refs[N];
    for (int m = 0; m < SC_TRIM_METHOD_COUNT; ++m) {
        assert_int_equal(sc_trim_buffer_init(&b[m], (sc_trim_method)m), SC_OK);
        for (int i = 0; i < N; ++i) {
            sc_error err = {0};
            int idx = -1;
            if (sc_trim_buffer_add_face(&b[m], &faces[i], NULL, &idx, &err) != SC_OK)
                fail_msg("%s face %d: %s", sc_trim_method_name((sc_trim_method)m), i, err.message);
            assert_int_equal(idx, i);
        }
    }
    int disagree[SC_TRIM_METHOD_COUNT] = {0}, tested = 0;
    for (int i = 0; i < N; ++i) {
        assert_int_equal(sc_trim_reference_build(&faces[i], &refs[i], NULL), SC_OK);
        const sc_trim_reference *ref = &refs[i];
        for (int k = 0; k < PTS; ++k) {
            const sc_bezier_curve *bz = &ref->pieces[(int)(sc_rng_uniform(&rng) * ref->n_pieces)];
            double q[2], a = sc_rng_range(&rng, 0, 2 * PI),
                         r = ref->size * pow(10.0, sc_rng_range(&rng, -5.5, -0.5));
            sc_bezier_horner(bz->pw, bz->degree, 2, sc_rng_uniform(&rng), q);
            sc_vec2 p = sc_v2(q[0] + r * cos(a), q[1] + r * sin(a));
            int truth = sc_trim_reference_classify(ref, p);
            ++tested;
            for (int m = SC_TRIM_DOUBLE_BINARY; m <= SC_TRIM_CURVE_LIST; ++m)
                if (sc_trim_classify(&b[m], i, p).inside != truth &&
                    sc_trim_reference_distance(ref, p) > 1e-6 * ref->size && disagree[m]++ < 5)
                    print_message("%s: seed %llu face %d point (%.9g, %.9g): want %d\n",
                                  sc_trim_method_name((sc_trim_method)m), (unsigned long long)seed, i, p.x,
                                  p.y, truth);
        }
    }
    print_message("buffer API: %d faces, %d points near curves\n", N, tested);
    for (int m = 0; m < SC_TRIM_METHOD_COUNT; ++m)
        print_message("  %-14s %8zu bytes%s\n", sc_trim_method_name((sc_trim_method)m),
                      sc_trim_buffer_bytes(&b[m]),
                      m == SC_TRIM_KD ? " (kd: for comparison, tested in test_trim_kd)" : "");
    for (int m = SC_TRIM_DOUBLE_BINARY; m <= SC_TRIM_CURVE_LIST; ++m)
        assert_int_equal(disagree[m], 0);
    for (int m = 0; m < SC_TRIM_METHOD_COUNT; ++m)
        sc_trim_buffer_free(&b[m]);
    for (int i = 0; i < N; ++i) {
        sc_trim_reference_free(&refs[i]);
        sc_face_free(&faces[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_agree_with_reference),
        cmocka_unit_test(test_empty_and_invalid),
        cmocka_unit_test(test_buffer_api),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
