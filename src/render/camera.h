/* Camera and the 4x4 float matrices the renderers upload (column-major, as GL expects). Eye space
 * is right-handed with the camera looking down -z; the G-buffer's linear depth is -z_eye. */
#ifndef SC_RENDER_CAMERA_H
#define SC_RENDER_CAMERA_H

#include "math/vec.h"

typedef struct sc_mat4 {
    float m[16]; /* m[col * 4 + row] */
} sc_mat4;

typedef struct sc_camera {
    sc_mat4 view;       /* world -> eye */
    sc_mat4 projection; /* eye -> clip */
    double near_plane, far_plane;
} sc_camera;

sc_mat4 sc_mat4_identity(void);
sc_mat4 sc_mat4_mul(sc_mat4 a, sc_mat4 b); /* a * b */
sc_mat4 sc_mat4_look_at(sc_vec3 eye, sc_vec3 target, sc_vec3 up);
/* fovy in radians; aspect = width / height. */
sc_mat4 sc_mat4_perspective(double fovy, double aspect, double near_plane, double far_plane);
/* p' = M p for a point (w = 1), divided by w. */
sc_vec3 sc_mat4_transform_point(sc_mat4 m, sc_vec3 p);

/* A perspective camera at eye looking at target. */
sc_camera sc_camera_look_at(sc_vec3 eye, sc_vec3 target, sc_vec3 up, double fovy, double aspect,
                            double near_plane, double far_plane);

#endif
