/* Bounding boxes (thesis §3.6.1 projects a patch's OBB to the screen, so the OBB must enclose the
 * patch). Properties: the AABB equals the brute-force min/max of the projected points; the OBB
 * has an orthonormal right-handed frame, contains every control point and, by the convex-hull
 * property, every surface point of random rational patches; its volume never exceeds the
 * AABB's; it recovers a rotated box exactly (PCA of a box's corners gives the box's axes);
 * degenerate input (coincident, collinear, planar, empty) gives finite boxes.
 *
 * Tolerances: containment slack 1e-12 S (S = extent of the points): the box's extents are
 * min/max of dot products whose rounding is a few ulps of S, while a missed point would lie
 * outside by a finite fraction of S. */
#include "support/test_util.h"

#include "math/bbox.h"
#include "math/bezier.h"

#include <math.h>
#include <string.h>

static sc_vec3 random_unit(sc_rng *rng)
{
    for (;;) {
        sc_vec3 v = {sc_rng_range(rng, -1, 1), sc_rng_range(rng, -1, 1), sc_rng_range(rng, -1, 1)};
        const double l = sc_v3_len(v);
        if (l > 0.1 && l <= 1.0)
            return sc_v3_scale(v, 1.0 / l);
    }
}

/* Random right-handed orthonormal frame. */
static void random_frame(sc_rng *rng, sc_vec3 f[3])
{
    f[0] = random_unit(rng);
    f[1] = sc_v3_norm(sc_v3_cross(f[0], random_unit(rng)));
    f[2] = sc_v3_cross(f[0], f[1]);
}

static double aabb_volume(const sc_vec3 *p, int n)
{
    sc_box3 b = sc_box3_empty();
    for (int i = 0; i < n; ++i)
        sc_box3_add(&b, p[i]);
    return (b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z);
}

static double obb_volume(const sc_obb *b)
{
    return 8.0 * b->half[0] * b->half[1] * b->half[2];
}

/* Frame orthonormal and right-handed, extents finite and >= 0. */
static void check_frame(const sc_obb *b)
{
    for (int i = 0; i < 3; ++i) {
        assert_true(isfinite(b->half[i]) && b->half[i] >= 0);
        for (int j = 0; j < 3; ++j)
            sc_assert_near(sc_v3_dot(b->axis[i], b->axis[j]), i == j ? 1.0 : 0.0, 1e-12);
    }
    assert_true(isfinite(b->center.x) && isfinite(b->center.y) && isfinite(b->center.z));
    sc_assert_near(sc_v3_dot(sc_v3_cross(b->axis[0], b->axis[1]), b->axis[2]), 1.0, 1e-12);
}

static void check_contains_all(const sc_obb *b, const sc_vec3 *p, int n, double scale)
{
    for (int i = 0; i < n; ++i)
        if (!sc_obb_contains(b, p[i], 1e-12 * scale))
            fail_msg("point %d (%g,%g,%g) outside the OBB", i, p[i].x, p[i].y, p[i].z);
}

static void test_aabb_homogeneous(void **state)
{
    (void)state;
    sc_rng rng = {0xb0b0001};
    for (int dim = 2; dim <= 3; ++dim) {
        double pw[50 * 4];
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int i = 0; i < 50; ++i) {
            const double w = sc_rng_range(&rng, 0.2, 5.0);
            for (int c = 0; c < dim; ++c) {
                const double x = sc_rng_range(&rng, -10, 10);
                pw[i * (dim + 1) + c] = w * x;
                lo[c] = fmin(lo[c], x), hi[c] = fmax(hi[c], x);
            }
            pw[i * (dim + 1) + dim] = w;
        }
        sc_box3 b = sc_aabb_homogeneous(pw, 50, dim);
        const double bl[3] = {b.min.x, b.min.y, b.min.z}, bh[3] = {b.max.x, b.max.y, b.max.z};
        for (int c = 0; c < dim; ++c) {
            sc_assert_near(bl[c], lo[c], 1e-13);
            sc_assert_near(bh[c], hi[c], 1e-13);
        }
        if (dim == 2)
            assert_true(b.min.z == 0 && b.max.z == 0);
    }
    assert_true(sc_box3_diag(sc_aabb_homogeneous(NULL, 0, 3)) != 0); /* empty: min > max */
    sc_box3 e = sc_aabb_homogeneous((double[4]){1, 2, 3, 1}, 1, 4);
    assert_true(e.min.x > e.max.x);
}

/* Points spread in a randomly rotated box with distinct extents: the OBB encloses them and is no
 * larger than the AABB. For a point set symmetric in the box frame (with the corners) the PCA
 * frame is the box's own, so the OBB volume equals the box volume. */
static void test_obb_rotated_box(void **state)
{
    (void)state;
    const uint64_t seed = 0xb0b0002;
    sc_rng rng = {seed};
    for (int trial = 0; trial < 200; ++trial) {
        sc_vec3 f[3], c = {sc_rng_range(&rng, -5, 5), sc_rng_range(&rng, -5, 5), sc_rng_range(&rng, -5, 5)};
        random_frame(&rng, f);
        const double e[3] = {sc_rng_range(&rng, 0.1, 1), sc_rng_range(&rng, 1.5, 3),
                             sc_rng_range(&rng, 4, 8)};
        sc_vec3 p[112];
        int n = 0;
        for (int i = 0; i < 8; ++i) {
            sc_vec3 q = c;
            for (int k = 0; k < 3; ++k)
                q = sc_v3_add(q, sc_v3_scale(f[k], (i >> k & 1) ? e[k] : -e[k]));
            p[n++] = q;
        }
        /* Even trials: the corners plus interior points with all their mirror images, a set
         * symmetric in the box frame, so the covariance is diagonal there. Odd: random points. */
        const int symmetric = trial % 2 == 0;
        if (!symmetric)
            n = 0;
        while (n < 104) {
            double x[3];
            for (int k = 0; k < 3; ++k)
                x[k] = e[k] * sc_rng_range(&rng, -1, 1);
            for (int m = 0; m < (symmetric ? 8 : 1); ++m) {
                sc_vec3 q = c;
                for (int k = 0; k < 3; ++k)
                    q = sc_v3_add(q, sc_v3_scale(f[k], (m >> k & 1) ? -x[k] : x[k]));
                p[n++] = q;
            }
        }
        sc_obb b = sc_obb_fit(p, n);
        check_frame(&b);
        check_contains_all(&b, p, n, 10.0);
        const double va = aabb_volume(p, n), vo = obb_volume(&b), vt = 8 * e[0] * e[1] * e[2];
        if (!(vo <= va * (1 + 1e-12)))
            fail_msg("seed %#llx trial %d: OBB volume %g > AABB volume %g", (unsigned long long)seed, trial,
                     vo, va);
        if (symmetric && !(fabs(vo - vt) <= 1e-9 * vt))
            fail_msg("seed %#llx trial %d: OBB volume %g, box volume %g", (unsigned long long)seed, trial, vo,
                     vt);
    }
}

/* Random rational patches (extracted from random NURBS surfaces): the OBB of the Euclidean
 * control points contains 1000 random points of every patch. */
static void test_obb_contains_patches(void **state)
{
    (void)state;
    const uint64_t seed = 0xb0b0003;
    sc_rng rng = {seed};
    int patches = 0, tighter = 0;
    for (int trial = 0; trial < 20; ++trial) {
        const int pu = 1 + (int)(sc_rng_next(&rng) % 5), pv = 1 + (int)(sc_rng_next(&rng) % 5);
        sc_nurbs_surface s;
        assert_int_equal(sc_nurbs_surface_init(&s, pu, pv, pu + 2, pv + 2), SC_OK);
        for (int i = 0; i <= pu; ++i)
            s.knots_u[i] = 0, s.knots_u[pu + 2 + i] = 1;
        for (int i = 0; i <= pv; ++i)
            s.knots_v[i] = 0, s.knots_v[pv + 2 + i] = 1;
        s.knots_u[pu + 1] = sc_rng_range(&rng, 0.2, 0.8), s.knots_v[pv + 1] = sc_rng_range(&rng, 0.2, 0.8);
        sc_vec3 f[3];
        random_frame(&rng, f);
        for (int i = 0; i < s.n_u * s.n_v; ++i) {
            /* A thin, rotated sheet so that the OBB differs from the AABB. */
            sc_vec3 q = sc_v3_add(sc_v3_scale(f[0], sc_rng_range(&rng, -4, 4)),
                                  sc_v3_add(sc_v3_scale(f[1], sc_rng_range(&rng, -2, 2)),
                                            sc_v3_scale(f[2], sc_rng_range(&rng, -0.2, 0.2))));
            s.ctrl[3 * i] = q.x, s.ctrl[3 * i + 1] = q.y, s.ctrl[3 * i + 2] = q.z;
            s.weights[i] = sc_rng_range(&rng, 0.3, 3);
        }
        sc_bezier_surface *pat;
        int count;
        assert_int_equal(sc_nurbs_surface_to_bezier(&s, &pat, &count), SC_OK);
        for (int k = 0; k < count; ++k, ++patches) {
            const int np = (pu + 1) * (pv + 1);
            sc_vec3 cp[36];
            for (int i = 0; i < np; ++i) {
                const double *h = pat[k].pw + 4 * i;
                cp[i] = sc_v3(h[0] / h[3], h[1] / h[3], h[2] / h[3]);
            }
            sc_obb b = sc_obb_fit(cp, np);
            check_frame(&b);
            check_contains_all(&b, cp, np, 10.0);
            const double va = aabb_volume(cp, np);
            assert_true(obb_volume(&b) <= va * (1 + 1e-12));
            tighter += obb_volume(&b) < 0.5 * va;
            for (int j = 0; j < 1000; ++j) {
                double x[3];
                sc_bezier_surface_eval(&pat[k], sc_rng_uniform(&rng), sc_rng_uniform(&rng), x, NULL, NULL);
                if (!sc_obb_contains(&b, sc_v3(x[0], x[1], x[2]), 1e-11))
                    fail_msg("seed %#llx trial %d patch %d: surface point outside OBB",
                             (unsigned long long)seed, trial, k);
            }
        }
        sc_bezier_surfaces_free(pat, count);
        sc_nurbs_surface_free(&s);
    }
    print_message("OBB contains 1000 surface points of each of %d patches (%d at < half the AABB volume)\n",
                  patches, tighter);
}

static void test_obb_degenerate(void **state)
{
    (void)state;
    sc_rng rng = {0xb0b0004};
    sc_vec3 p[50];
    /* Coincident. */
    for (int i = 0; i < 50; ++i)
        p[i] = sc_v3(1.5, -2, 3);
    sc_obb b = sc_obb_fit(p, 50);
    check_frame(&b);
    check_contains_all(&b, p, 50, 1.0);
    assert_true(b.half[0] == 0 && b.half[1] == 0 && b.half[2] == 0);
    sc_assert_near(b.center.x, 1.5, 1e-15);
    /* Collinear along a random direction: two extents vanish, the third is the segment's half. */
    sc_vec3 d = random_unit(&rng), o = sc_v3(1, 2, 3);
    for (int i = 0; i < 50; ++i)
        p[i] = sc_v3_add(o, sc_v3_scale(d, i == 0 ? -2.0 : i == 1 ? 3.0 : sc_rng_range(&rng, -2, 3)));
    b = sc_obb_fit(p, 50);
    check_frame(&b);
    check_contains_all(&b, p, 50, 5.0);
    sc_assert_near(b.half[0] + b.half[1] + b.half[2], 2.5, 1e-12);
    assert_true(obb_volume(&b) <= 1e-20);
    /* Planar in a tilted plane: the normal extent vanishes. */
    sc_vec3 f[3];
    random_frame(&rng, f);
    for (int i = 0; i < 50; ++i)
        p[i] = sc_v3_add(o, sc_v3_add(sc_v3_scale(f[0], sc_rng_range(&rng, -3, 3)),
                                      sc_v3_scale(f[1], sc_rng_range(&rng, -1, 1))));
    b = sc_obb_fit(p, 50);
    check_frame(&b);
    check_contains_all(&b, p, 50, 5.0);
    assert_true(fmin(b.half[0], fmin(b.half[1], b.half[2])) <= 1e-12);
    /* Planar and axis aligned: both boxes are flat; still finite and enclosing. */
    for (int i = 0; i < 50; ++i)
        p[i] = sc_v3(sc_rng_range(&rng, -3, 3), sc_rng_range(&rng, -1, 1), 7.0);
    b = sc_obb_fit(p, 50);
    check_frame(&b);
    check_contains_all(&b, p, 50, 5.0);
    /* Two points, one point, none, and a non-finite point that is ignored. */
    b = sc_obb_fit(p, 2);
    check_frame(&b);
    check_contains_all(&b, p, 2, 5.0);
    b = sc_obb_fit(p, 1);
    check_frame(&b);
    check_contains_all(&b, p, 1, 1.0);
    b = sc_obb_fit(NULL, 0);
    check_frame(&b);
    p[3] = sc_v3(NAN, 0, INFINITY);
    b = sc_obb_fit(p, 10);
    check_frame(&b);
    check_contains_all(&b, p, 3, 5.0);
}

/* Corners follow the bit order of the header and lie on the box surface; contains() honours eps. */
static void test_obb_corners_contains(void **state)
{
    (void)state;
    sc_rng rng = {0xb0b0005};
    sc_obb b = {.center = {1, 2, 3}, .half = {0.5, 1, 2}};
    random_frame(&rng, b.axis);
    sc_vec3 c[8];
    sc_obb_corners(&b, c);
    for (int i = 0; i < 8; ++i) {
        const sc_vec3 d = sc_v3_sub(c[i], b.center);
        for (int k = 0; k < 3; ++k)
            sc_assert_near(sc_v3_dot(d, b.axis[k]), (i >> k & 1) ? b.half[k] : -b.half[k], 1e-14);
        assert_true(sc_obb_contains(&b, c[i], 1e-12));
        const sc_vec3 out = sc_v3_add(c[i], sc_v3_scale(d, 1e-3));
        assert_false(sc_obb_contains(&b, out, 1e-6));
        assert_true(sc_obb_contains(&b, out, 1e-2));
    }
    assert_true(sc_obb_contains(&b, b.center, 0));
    assert_false(sc_obb_contains(&b, sc_v3(NAN, 0, 0), 1));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aabb_homogeneous),     cmocka_unit_test(test_obb_rotated_box),
        cmocka_unit_test(test_obb_contains_patches), cmocka_unit_test(test_obb_degenerate),
        cmocka_unit_test(test_obb_corners_contains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
