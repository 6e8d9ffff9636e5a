/* Trim-loop closing (model/loop_build.h): which gaps are bridged and which reject the loop. */
#include "support/test_util.h"

#include "math/nurbs.h"
#include "model/loop_build.h"

#include <string.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gap_within_vertex_slack),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
