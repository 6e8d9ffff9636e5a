#include "eye_camera.h"

#include "test_util.h"

#include <stdlib.h>
#include <string.h>

sc_camera sc_test_eye_camera(int w, int h)
{
    return (sc_camera){.eye = sc_v3(0, 0, 0),
                       .target = sc_v3(0, 0, -1),
                       .up = sc_v3(0, 1, 0),
                       .fov_y_deg = 60,
                       .near_plane = 0.1,
                       .far_plane = 100,
                       .width = w,
                       .height = h};
}

sc_vec3 sc_test_pixel_ray(int x, int y, int w, int h)
{
    double nx = 2.0 * (x + 0.5) / w - 1.0, ny = 2.0 * (y + 0.5) / h - 1.0;
    return sc_v3(nx * SC_TEST_TAN_HALF_FOV * w / h, ny * SC_TEST_TAN_HALF_FOV, -1.0);
}

void sc_test_eye_quad(sc_mesh *m, double z, double h, bool with_uv)
{
    assert_int_equal(sc_mesh_init(m, 4, 2, NULL), SC_OK);
    const float p[12] = {(float)-h, (float)-h, (float)z, (float)h,  (float)-h, (float)z,
                         (float)h,  (float)h,  (float)z, (float)-h, (float)h,  (float)z};
    memcpy(m->positions, p, sizeof p);
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    memcpy(m->indices, idx, sizeof idx);
    if (with_uv) {
        const float uv[8] = {0, 0, 1, 0, 1, 1, 0, 1};
        m->uvs = calloc(8, sizeof(float));
        assert_non_null(m->uvs);
        memcpy(m->uvs, uv, sizeof uv);
    }
}
