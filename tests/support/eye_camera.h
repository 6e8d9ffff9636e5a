/* The analytic camera of the render tests: at the origin looking down -z with a 60 degree
 * vertical field of view, so eye space = world space and a pixel's ray is closed-form. */
#ifndef SC_TEST_EYE_CAMERA_H
#define SC_TEST_EYE_CAMERA_H

#include "math/vec.h"
#include "splinecast/sc_camera.h"

/* tan(30 degrees): half the vertical field of view. */
#define SC_TEST_TAN_HALF_FOV 0.57735026918962576

sc_camera sc_test_eye_camera(int width, int height);
/* Eye-space direction (z = -1) of the ray through the centre of pixel (x, y), GL row order
 * (y = 0 at the bottom), in a width x height image. */
sc_vec3 sc_test_pixel_ray(int x, int y, int width, int height);

#endif
