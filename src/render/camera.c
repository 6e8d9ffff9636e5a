#include "render/camera.h"

#include <math.h>

sc_mat4 sc_mat4_identity(void)
{
    return (sc_mat4){{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
}

sc_mat4 sc_mat4_mul(sc_mat4 a, sc_mat4 b)
{
    sc_mat4 r;
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += (double)a.m[k * 4 + row] * b.m[c * 4 + k];
            r.m[c * 4 + row] = (float)s;
        }
    return r;
}

sc_mat4 sc_mat4_look_at(sc_vec3 eye, sc_vec3 target, sc_vec3 up)
{
    sc_vec3 f = sc_v3_norm(sc_v3_sub(target, eye));
    sc_vec3 s = sc_v3_norm(sc_v3_cross(f, up));
    sc_vec3 u = sc_v3_cross(s, f);
    return (sc_mat4){{(float)s.x, (float)u.x, (float)-f.x, 0, (float)s.y, (float)u.y, (float)-f.y, 0,
                      (float)s.z, (float)u.z, (float)-f.z, 0, (float)-sc_v3_dot(s, eye),
                      (float)-sc_v3_dot(u, eye), (float)sc_v3_dot(f, eye), 1}};
}

sc_mat4 sc_mat4_perspective(double fovy, double aspect, double n, double f)
{
    double t = 1.0 / tan(fovy / 2);
    sc_mat4 r = {{0}};
    r.m[0] = (float)(t / aspect);
    r.m[5] = (float)t;
    r.m[10] = (float)((f + n) / (n - f));
    r.m[11] = -1;
    r.m[14] = (float)(2 * f * n / (n - f));
    return r;
}

sc_vec3 sc_mat4_transform_point(sc_mat4 m, sc_vec3 p)
{
    double v[4];
    for (int row = 0; row < 4; ++row)
        v[row] = m.m[row] * p.x + m.m[4 + row] * p.y + m.m[8 + row] * p.z + m.m[12 + row];
    return sc_v3(v[0] / v[3], v[1] / v[3], v[2] / v[3]);
}

sc_camera sc_camera_look_at(sc_vec3 eye, sc_vec3 target, sc_vec3 up, double fovy, double aspect, double n,
                            double f)
{
    return (sc_camera){sc_mat4_look_at(eye, target, up), sc_mat4_perspective(fovy, aspect, n, f), n, f};
}
