#include "stress_plane.h"

#include "test_util.h"

void sc_test_stress_plane(sc_stress_scene *scene, int w, int h, float sx, float sy)
{
    sc_error err = {0};
    sc_test_ok(sc_stress_planes(scene, 1, 0.5f, true, w, h, &err), &err);
    float *pos = scene->objects[0].mesh.positions;
    for (int v = 0; v < 4; ++v)
        pos[3 * v] *= sx, pos[3 * v + 1] *= sy;
}
