/* Trim-loop closing (model/loop_build.h): which gaps are bridged and which reject the loop, and
 * loops on closed surfaces (seams, poles) against the closed-form areas of the regions they
 * bound. */
#include "support/face_area.h"
#include "support/test_util.h"

#include "math/nurbs.h"
#include "math/nurbs_conic.h"
#include "model/loop_build.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The unit square z = 0 as a bilinear NURBS patch: u, v are the model coordinates, so model
 * and parameter distances agree. */
static void unit_square(sc_nurbs_surface *s)
{
    assert_int_equal(sc_nurbs_surface_init(s, 1, 1, 2, 2), SC_OK);
    static const double knots[] = {0, 0, 1, 1};
    memcpy(s->knots_u, knots, sizeof knots);
    memcpy(s->knots_v, knots, sizeof knots);
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            double *p = s->ctrl + 3 * (2 * j + i);
            p[0] = i, p[1] = j, p[2] = 0;
        }
}

/* The square's boundary with its first corner cut open: the first side ends at (1 - gap, 0),
 * the second starts at (1, gap). The gap is diagonal (along no iso-parameter line). */
static void open_square(double gap, sc_nurbs_curve c[4])
{
    const double pts[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
    for (int i = 0; i < 4; ++i) {
        double a[2] = {pts[i][0], pts[i][1]}, b[2] = {pts[i + 1][0], pts[i + 1][1]};
        if (i == 0)
            b[0] -= gap;
        if (i == 1)
            a[1] += gap;
        assert_int_equal(sc_nurbs_line(a, b, 2, &c[i]), SC_OK);
    }
}

/* Closes the square with a corner gap of `gap` (model space: gap * sqrt 2) and the given vertex
 * slack; returns the status and the number of bridges. */
static sc_status close_square(double gap, double slack, int *bridged)
{
    sc_nurbs_surface s;
    unit_square(&s);
    sc_loop_builder lb;
    sc_loop_builder_init(&lb, &s, 1e-6);
    lb.vertex_slack = slack;
    sc_nurbs_curve c[4];
    open_square(gap, c);
    sc_face face;
    memset(&face, 0, sizeof face);
    sc_error err = {0};
    sc_status st = sc_loop_finish(&lb, c, 4, 1, &face, &err);
    *bridged = lb.n_bridged;
    sc_face_free(&face);
    sc_loop_builder_free(&lb);
    return st;
}

/* A gap of 3 % of the diagonal is more than the 1 % a loop may miss by, unless the file's
 * vertices lie that far off their curves (vertex_slack): then half the gap is enough slack, a
 * little less is not. */
static void test_gap_within_vertex_slack(void **state)
{
    (void)state;
    const double gap = 0.03, model_gap = gap * sqrt(2.0);
    int bridged = -1;
    assert_int_equal(close_square(gap, 0, &bridged), SC_ERR_INVALID);
    assert_int_equal(close_square(gap, 0.45 * model_gap, &bridged), SC_ERR_INVALID);
    assert_int_equal(close_square(gap, 0.55 * model_gap, &bridged), SC_OK);
    assert_int_equal(bridged, 1);
    /* Below 1 % of the diagonal the gap is bridged without slack. */
    assert_int_equal(close_square(0.005, 0, &bridged), SC_OK);
    assert_int_equal(bridged, 1);
}

/* Surfaces of revolution about z with u the angle (STEP's convention): the unit sphere (v the
 * latitude, -pi/2..pi/2) and the torus of radii 2 and 1 (v the tube's angle, 0..2 pi). Their
 * NURBS are not parametrised by angle inside a quarter arc, so the loops below keep to the
 * quarter-arc ends, where parameter and angle agree. */
static void sphere(sc_nurbs_surface *s)
{
    const double c[3] = {0, 0, 0}, x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
    sc_nurbs_curve meridian;
    assert_int_equal(sc_nurbs_arc(c, x, z, 1, 1, -0.5 * PI, 0.5 * PI, &meridian, NULL), SC_OK);
    assert_int_equal(sc_nurbs_revolve(&meridian, c, z, 0, 2 * PI, 1, s), SC_OK);
    sc_nurbs_curve_free(&meridian);
}

static void torus(sc_nurbs_surface *s)
{
    const double c[3] = {2, 0, 0}, o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
    sc_nurbs_curve tube;
    assert_int_equal(sc_nurbs_arc(c, x, z, 1, 1, 0, 2 * PI, &tube, NULL), SC_OK);
    assert_int_equal(sc_nurbs_revolve(&tube, o, z, 0, 2 * PI, 1, s), SC_OK);
    sc_nurbs_curve_free(&tube);
}

/* The polyline through pts[0..n-1] in the (u,v) domain: segment i from pts[2i] to pts[2i+1]
 * (segments need not meet: the loop builder closes them). */
static void segments(const double (*pts)[2], int n, sc_nurbs_curve *c)
{
    for (int i = 0; i < n; ++i)
        assert_int_equal(sc_nurbs_line(pts[2 * i], pts[2 * i + 1], 2, &c[i]), SC_OK);
}

/* The area of the face that one loop of the n segments bounds on surface s (consumed), the
 * builder's orientation set as given; SC_OK expected. */
static double loop_area(sc_nurbs_surface *s, const double (*pts)[2], int n, int orientation)
{
    sc_loop_builder lb;
    sc_loop_builder_init(&lb, s, 1e-6);
    lb.orientation = orientation;
    sc_nurbs_curve c[8];
    segments(pts, n, c);
    sc_face face;
    memset(&face, 0, sizeof face);
    sc_error err = {0};
    assert_int_equal(sc_loop_finish(&lb, c, n, 1, &face, &err), SC_OK);
    assert_int_equal(sc_loop_builder_take_surface(&lb, &face, &face.surface, &err), SC_OK);
    int in = 0;
    double a = sc_test_face_area(&face, 160, &in);
    sc_face_free(&face);
    sc_loop_builder_free(&lb);
    return a;
}

/* Two meridians of the unit sphere meet only at the poles: the loop up u = 0 and down
 * u = 3 pi/2 bounds a 90 or a 270 degree lune (area 2 x angle) depending on the side of the
 * seam it takes, and only its orientation says which: counterclockwise, the face lies left of
 * "up at u = 0", i.e. between 3 pi/2 and 2 pi (trj3_s1-ct-203.stp #1677). */
static void test_lune_by_orientation(void **state)
{
    (void)state;
    const double pts[][2] = {{0, -0.5 * PI}, {0, 0.5 * PI}, {1.5 * PI, 0.5 * PI}, {1.5 * PI, -0.5 * PI}};
    sc_nurbs_surface s;
    sphere(&s);
    assert_float_equal(loop_area(&s, pts, 2, 1), PI, 1e-2 * PI);
    sphere(&s);
    assert_float_equal(loop_area(&s, pts, 2, -1), 3 * PI, 3e-2 * PI);
}

/* A loop that starts at a pole: up the seam from the south pole to the latitude -pi/8, round
 * that circle, down the seam (given at u = 0, moved a period over by the builder) — the cap
 * below -pi/8, area 2 pi (1 - sin(pi/8)), closed along the pole at the junction from the last
 * curve to the first (trj6_k1-ec-214.stp #5808; the rest of the sphere, above -pi/8, would be
 * 2 pi (sin(pi/4) + sin(pi/8))). */
static void test_loop_closed_at_pole(void **state)
{
    (void)state;
    const double c[3] = {0, 0, 0}, x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
    sc_nurbs_curve meridian;
    sc_nurbs_surface s;
    /* Two arcs of 3 pi/8: the knot between them is the latitude -pi/8 exactly. */
    assert_int_equal(sc_nurbs_arc(c, x, z, 1, 1, -0.5 * PI, 0.25 * PI, &meridian, NULL), SC_OK);
    assert_int_equal(sc_nurbs_revolve(&meridian, c, z, 0, 2 * PI, 1, &s), SC_OK);
    sc_nurbs_curve_free(&meridian);
    const double v = -0.125 * PI;
    const double pts[][2] = {{0, -0.5 * PI}, {0, v}, {0, v}, {2 * PI, v}, {0, v}, {0, -0.5 * PI}};
    const double want = 2 * PI * (1 - sin(0.125 * PI));
    assert_float_equal(loop_area(&s, pts, 3, 0), want, 1e-2 * want);
}

/* The outer half of the torus, tube angles -pi/2 .. pi/2 across the v seam (area
 * 2 pi r (R pi + 2 r) = 2 pi (2 pi + 2)), bounded by two full circles and the u seam, once
 * each way. The second circle starts 1e-9 off the seam edge's end and ends exactly one period
 * away from it: it already chains, and distances must not reverse it (rounding did, for
 * trj6_pm4-ec-203.stp #1019: the loop then wound twice round the torus). */
static void test_closed_curve_keeps_direction(void **state)
{
    (void)state;
    const double h = 0.5 * PI, t = 2 * PI;
    const double pts[][2] = {{0, -h}, {t, -h}, {t, -h}, {t, h}, {t - 1e-9, h}, {0, h}, {0, h}, {0, -h}};
    sc_nurbs_surface s;
    torus(&s);
    assert_float_equal(loop_area(&s, pts, 4, 0), 2 * PI * (2 * PI + 2), 1e-2 * 2 * PI * (2 * PI + 2));
}

/* A square of the torus around the corner of its domain, [-pi/2, pi/2]^2: it crosses both
 * seams, and its parts beyond the u seam, beyond the v seam and beyond both are copies shifted
 * in u, in v and in both (bug28414_bug_toroidal_surface.stp). Area: pi r (R pi + 2 r) =
 * pi (2 pi + 2). */
static void test_loop_across_both_seams(void **state)
{
    (void)state;
    const double h = 0.5 * PI;
    const double pts[][2] = {{-h, -h}, {h, -h}, {h, -h}, {h, h}, {h, h}, {-h, h}, {-h, h}, {-h, -h}};
    sc_nurbs_surface s;
    torus(&s);
    assert_float_equal(loop_area(&s, pts, 4, 0), PI * (2 * PI + 2), 1e-2 * PI * (2 * PI + 2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gap_within_vertex_slack), cmocka_unit_test(test_lune_by_orientation),
        cmocka_unit_test(test_loop_closed_at_pole),     cmocka_unit_test(test_closed_curve_keeps_direction),
        cmocka_unit_test(test_loop_across_both_seams),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
