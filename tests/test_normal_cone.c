/* Normal cones of Bézier patches and the per-patch contour test (src/render/surface/normal_cone.c):
 *  1. conservative, against an independent oracle: for every patch of the samples (and of corpus
 *     parts when ../shared/data is there) the normals S_u x S_v evaluated by de Casteljau
 *     (sc_bezier_surface_eval) on a 33 x 33 grid lie inside the patch's cone; a cone is found for
 *     most patches of the CAD parts (otherwise the test would pass with "no cone" everywhere);
 *  2. closed forms: a planar patch has a zero-angle cone with its normal as axis; a quarter
 *     cylinder's cone has half-angle 45 degrees; a half cylinder (normals over 180 degrees) has
 *     none;
 *  3. the contour test on a plane: seen face-on it cannot show a contour, seen edge-on it can;
 *     the same for an orthographic view, and an eye inside the bounding sphere always can. */
#include "support/test_util.h"

#include "math/bezier.h"
#include "model/model.h"
#include "render/surface/normal_cone.h"
#include "splinecast/sc_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define SC_TEST_PI 3.14159265358979323846

/* Largest angle (radians) between the cone axis and a normal sampled on the patch; normals
 * shorter than 1e-6 of the longest (at a pole, where S_u or S_v vanishes and the cross product
 * is rounding noise) have no direction and are left out. */
static double widest_sampled(const sc_bezier_surface *p, const double axis[3])
{
    enum { N = 33 };
    static double n[N * N][4];
    double longest = 0, worst = -1;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
            double x[3], su[3], sv[3], *o = n[j * N + i];
            sc_bezier_surface_eval(p, i / (N - 1.0), j / (N - 1.0), x, su, sv);
            o[0] = su[1] * sv[2] - su[2] * sv[1], o[1] = su[2] * sv[0] - su[0] * sv[2];
            o[2] = su[0] * sv[1] - su[1] * sv[0];
            o[3] = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
            longest = fmax(longest, o[3]);
        }
    for (int k = 0; k < N * N; ++k)
        if (n[k][3] > 1e-6 * longest) {
            const double c = (n[k][0] * axis[0] + n[k][1] * axis[1] + n[k][2] * axis[2]) / n[k][3];
            worst = fmax(worst, acos(fmax(-1.0, fmin(1.0, c))));
        }
    return worst;
}

static void check_model(const char *path, int *patches, int *with_cone)
{
    sc_error err = {0};
    sc_model *m = NULL;
    if (sc_model_load(path, NULL, &m, &err) != SC_OK) {
        print_message("%s: not loaded (%s), skipped\n", path, err.message);
        sc_model_destroy(m);
        return;
    }
    int n = 0, cones = 0;
    double worst_excess = -1;
    for (int f = 0; f < m->n_faces; ++f)
        for (int k = 0; k < m->faces[f].n_patches; ++k, ++n) {
            double axis[3], c;
            const sc_bezier_surface *p = &m->faces[f].patches[k];
            if (!sc_patch_normal_cone(p, axis, &c))
                continue;
            ++cones;
            const double excess = widest_sampled(p, axis) - acos(c);
            worst_excess = fmax(worst_excess, excess);
            if (excess > 1e-6) /* acos near 1 resolves only ~1e-8 rad */
                fail_msg("%s face %d patch %d: a normal %.3g rad outside the cone", path, f, k, excess);
        }
    print_message(
        "%-40s %5d patches, %5d with a cone; sampled normals at most %.3g rad inside its boundary\n", path, n,
        cones, -worst_excess);
    *patches += n, *with_cone += cones;
    sc_model_destroy(m);
}

static void test_cones_hold_the_sampled_normals(void **state)
{
    (void)state;
    int patches = 0, cones = 0;
    static const char *const samples[] = {"samples/sphere.igs", "samples/torus.igs", "samples/vase.igs",
                                          "samples/bracket.igs", "samples/trimtest.igs"};
    for (size_t i = 0; i < sizeof samples / sizeof samples[0]; ++i)
        check_model(samples[i], &patches, &cones);
    const char *dir = sc_test_data_dir();
    if (dir) {
        static const char *const corpus[] = {"hammer.iges", "BIGES.igs", "OCC26138_Torus.igs"};
        for (size_t i = 0; i < sizeof corpus / sizeof corpus[0]; ++i) {
            char path[1024];
            snprintf(path, sizeof path, "%s/iges/%s", dir, corpus[i]);
            check_model(path, &patches, &cones);
        }
    }
    assert_true(patches > 20);
    assert_true(2 * cones > patches);
}

/* A bilinear-in-u, quadratic-in-v rational patch: the arc of a cylinder of radius 1 about the
 * z axis from angle 0 to `angle` (<= 90 degrees: one rational quadratic arc), height 1. */
static void cylinder_patch(double angle, double pw[2 * 3 * 4], sc_bezier_surface *p)
{
    const double h = 0.5 * angle, wm = cos(h), r = 1 / cos(h);
    const double arc[3][3] = {{1, 0, 0}, {r * cos(h), r * sin(h), 0}, {cos(angle), sin(angle), 0}};
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 2; ++i) {
            const double w = j == 1 ? wm : 1;
            double *q = pw + 4 * (j * 2 + i);
            q[0] = w * arc[j][0], q[1] = w * arc[j][1], q[2] = w * i, q[3] = w;
        }
    *p = (sc_bezier_surface){.degree_u = 1, .degree_v = 2, .pw = pw, .u0 = 0, .u1 = 1, .v0 = 0, .v1 = 1};
}

static void test_closed_forms(void **state)
{
    (void)state;
    double pw[12 * 4], axis[3], c;
    /* a plane z = 0, bilinear, with a non-affine parametrisation */
    const double plane[4][4] = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {2, 3, 0, 1}};
    for (int k = 0; k < 4; ++k)
        for (int c4 = 0; c4 < 4; ++c4)
            pw[4 * k + c4] = plane[k][c4];
    sc_bezier_surface p = {.degree_u = 1, .degree_v = 1, .pw = pw, .u0 = 0, .u1 = 1, .v0 = 0, .v1 = 1};
    assert_true(sc_patch_normal_cone(&p, axis, &c));
    sc_assert_near(fabs(axis[2]), 1, 1e-12);
    sc_assert_near(c, 1, 1e-12);
    cylinder_patch(SC_TEST_PI / 2, pw, &p);
    assert_true(sc_patch_normal_cone(&p, axis, &c));
    print_message("quarter cylinder: half-angle %.6f (pi/4 = %.6f)\n", acos(c), SC_TEST_PI / 4);
    assert_true(acos(c) >= SC_TEST_PI / 4 - 1e-9); /* holds the end normals (1,0,0) and (0,1,0) */
    assert_true(acos(c) < SC_TEST_PI / 4 + 0.2);   /* and is not far wider */
    /* an arc of 171 degrees (one rational quadratic): no cone, or one of at least 85.5 degrees
     * (the coefficient bound is conservative, not tight) */
    cylinder_patch(0.95 * SC_TEST_PI, pw, &p);
    assert_true(!sc_patch_normal_cone(&p, axis, &c) || acos(c) >= 0.475 * SC_TEST_PI - 1e-9);
    /* a fold: x runs 0, 1, 0 along u, so S_u reverses and the normal flips: no cone */
    const double fold[6][4] = {{0, 0, 0, 1}, {1, 0, 0.2, 1}, {0, 0, 0, 1},
                               {0, 1, 0, 1}, {1, 1, 0.2, 1}, {0, 1, 0, 1}};
    for (int k = 0; k < 6; ++k)
        for (int c4 = 0; c4 < 4; ++c4)
            pw[4 * k + c4] = fold[k][c4];
    p = (sc_bezier_surface){.degree_u = 2, .degree_v = 1, .pw = pw, .u0 = 0, .u1 = 1, .v0 = 0, .v1 = 1};
    assert_false(sc_patch_normal_cone(&p, axis, &c));
    for (int k = 0; k < 6; ++k) /* every point the same: degenerate, no cone */
        for (int c4 = 0; c4 < 4; ++c4)
            pw[4 * k + c4] = fold[0][c4];
    assert_false(sc_patch_normal_cone(&p, axis, &c));
}

static void test_contour_test(void **state)
{
    (void)state;
    const float plane_cone[4] = {0, 0, 1, 1}; /* normal +z, zero half-angle */
    const float centre[3] = {0, 0, 0};
    const float above[4] = {0.1f, 0.2f, 10, 1}, beside[4] = {10, 0, 0.01f, 1}, inside[4] = {0.1f, 0, 0, 1};
    assert_false(sc_patch_may_show_contour(plane_cone, centre, 1, above));
    assert_true(sc_patch_may_show_contour(plane_cone, centre, 1, beside));
    assert_true(sc_patch_may_show_contour(plane_cone, centre, 1, inside));
    /* the sphere's view cone: at distance 10 it spans asin(0.1) = 5.7 degrees, at distance 3
     * asin(1/3) = 19.5 degrees; an eye 11.5 degrees above the plane sees no contour from 10 but
     * may from 3 (the sphere's far side is seen edge-on or from below) */
    const float oblique[4] = {10 * (float)cos(0.2), 0, 10 * (float)sin(0.2), 1};
    assert_false(sc_patch_may_show_contour(plane_cone, centre, 1, oblique));
    const float oblique_near[4] = {3 * (float)cos(0.2), 0, 3 * (float)sin(0.2), 1};
    assert_true(sc_patch_may_show_contour(plane_cone, centre, 1, oblique_near));
    const float ortho_top[4] = {0, 0, 1, 0}, ortho_side[4] = {1, 0, 0, 0};
    assert_false(sc_patch_may_show_contour(plane_cone, centre, 1, ortho_top));
    assert_true(sc_patch_may_show_contour(plane_cone, centre, 1, ortho_side));
    const float no_cone[4] = {0, 0, 1, -2};
    assert_true(sc_patch_may_show_contour(no_cone, centre, 1, above));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cones_hold_the_sampled_normals),
        cmocka_unit_test(test_closed_forms),
        cmocka_unit_test(test_contour_test),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
