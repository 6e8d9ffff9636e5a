/* The analytic camera of the render tests: at the origin looking down -z with a 60 degree
 * vertical field of view, so eye space = world space and a pixel's ray is closed-form. */
#ifndef SC_TEST_EYE_CAMERA_H
#define SC_TEST_EYE_CAMERA_H

#include "math/vec.h"
#include "model/mesh.h"
#include "splinecast/sc_camera.h"

#include <stdbool.h>

/* tan(30 degrees): half the vertical field of view. */
#define SC_TEST_TAN_HALF_FOV 0.57735026918962576

sc_camera sc_test_eye_camera(int width, int height);
/* Eye-space direction (z = -1) of the ray through the centre of pixel (x, y), GL row order
 * (y = 0 at the bottom), in a width x height image. */
sc_vec3 sc_test_pixel_ray(int x, int y, int width, int height);
/* A square of half-size h in the plane z (< 0), counter-clockwise towards the eye, as two
 * triangles; with_uv adds uv (0,0)..(1,1) over it. Fails the running test when out of memory. */
void sc_test_eye_quad(sc_mesh *m, double z, double h, bool with_uv);

#endif
