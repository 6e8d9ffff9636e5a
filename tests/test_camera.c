/* Camera: projection matches the matrices, rays invert projection, fit encloses the sphere,
 * JSON round-trips, bad JSON is rejected with a message. */
#include "support/test_util.h"

#include "render/camera.h"

#include <stdlib.h>
#include <string.h>

/* The matrices, applied by hand, give the same pixel as sc_camera_project; a ray through that
 * pixel passes through the point. Breaks if matrix layout (row-major), y flip or aspect is off. */
static void test_project_matches_matrices_and_rays(void **state)
{
    (void)state;
    sc_camera c;
    assert_int_equal(sc_camera_view("iso", sc_v3(1, 2, 3), 5, 200, 100, &c, NULL), SC_OK);
    double v[16], p[16];
    sc_camera_view_matrix(&c, v);
    sc_camera_projection_matrix(&c, p);
    sc_rng rng = {7};
    for (int k = 0; k < 200; ++k) {
        sc_vec3 q = sc_v3(1 + sc_rng_range(&rng, -3, 3), 2 + sc_rng_range(&rng, -3, 3),
                          3 + sc_rng_range(&rng, -3, 3));
        double px, py, z;
        assert_true(sc_camera_project(&c, q, &px, &py, &z));
        double e[4], x[4] = {q.x, q.y, q.z, 1}, clip[4];
        for (int i = 0; i < 4; ++i)
            e[i] = v[4 * i] * x[0] + v[4 * i + 1] * x[1] + v[4 * i + 2] * x[2] + v[4 * i + 3];
        for (int i = 0; i < 4; ++i)
            clip[i] = p[4 * i] * e[0] + p[4 * i + 1] * e[1] + p[4 * i + 2] * e[2] + p[4 * i + 3] * e[3];
        sc_assert_near((clip[0] / clip[3] * 0.5 + 0.5) * 200, px, 1e-9);
        sc_assert_near((0.5 - clip[1] / clip[3] * 0.5) * 100, py, 1e-9);
        sc_assert_near(-e[2], z, 1e-9);
        sc_vec3 o, d;
        sc_camera_ray(&c, px, py, &o, &d);
        sc_vec3 w = sc_v3_sub(q, o);
        double along = sc_v3_dot(w, d);
        sc_assert_near(sc_v3_len(sc_v3_sub(w, sc_v3_scale(d, along))), 0.0, 1e-9);
    }
}

/* After fitting, the whole sphere projects inside the image and lies between near and far. */
static void test_fit_encloses_sphere(void **state)
{
    (void)state;
    const char *views[] = {"iso", "front", "top", "left"};
    for (int vi = 0; vi < 4; ++vi) {
        sc_camera c;
        assert_int_equal(sc_camera_view(views[vi], sc_v3(0, 0, 0), 2, 64, 128, &c, NULL), SC_OK);
        sc_rng rng = {99};
        for (int k = 0; k < 500; ++k) {
            sc_vec3 d = sc_v3_norm(
                sc_v3(sc_rng_range(&rng, -1, 1), sc_rng_range(&rng, -1, 1), sc_rng_range(&rng, -1, 1)));
            double px, py, z;
            assert_true(sc_camera_project(&c, sc_v3_scale(d, 2), &px, &py, &z));
            assert_true(px >= 0 && px <= 64 && py >= 0 && py <= 128);
            assert_true(z > c.near_plane && z < c.far_plane);
        }
    }
}

static void test_json_round_trip_and_errors(void **state)
{
    (void)state;
    sc_camera c, d;
    assert_int_equal(sc_camera_view("front", sc_v3(0.5, 0, 0), 1, 256, 192, &c, NULL), SC_OK);
    sc_camera_zoom(&c, 3);
    char *s = sc_camera_to_json(&c);
    memset(&d, 0, sizeof d);
    assert_int_equal(sc_camera_from_json(s, "cam.json", &d, NULL), SC_OK);
    free(s);
    assert_true(memcmp(&c.eye, &d.eye, sizeof c.eye) == 0);
    assert_true(c.near_plane == d.near_plane && c.far_plane == d.far_plane && d.width == 256);
    sc_error err = {0};
    assert_int_equal(sc_camera_from_json("{\"eye\": [1, 2]}", "cam.json", &d, &err), SC_ERR_PARSE);
    assert_non_null(strstr(err.message, "eye"));
    assert_string_equal(err.file, "cam.json");
    assert_int_equal(sc_camera_from_json("[1", "cam.json", &d, &err), SC_ERR_PARSE);
    assert_int_equal(sc_camera_from_json("{\"near\": -1}", "cam.json", &d, &err), SC_ERR_INVALID);
    assert_int_equal(sc_camera_view("sideways", sc_v3(0, 0, 0), 1, 10, 10, &d, &err), SC_ERR_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_project_matches_matrices_and_rays),
        cmocka_unit_test(test_fit_encloses_sphere),
        cmocka_unit_test(test_json_round_trip_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
