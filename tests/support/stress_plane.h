/* The one-plane stress scene of the A-buffer ray-casting tests (test_warp_raycast*.c): a
 * semi-transparent plane at z = -2 that fills a w x h view, its corners scaled by (sx, sy)
 * towards the view axis (1, 1 keeps it view-filling). Fails the test on error. */
#ifndef SC_TEST_STRESS_PLANE_H
#define SC_TEST_STRESS_PLANE_H

#include "render/warp/stereo_stress.h"

void sc_test_stress_plane(sc_stress_scene *scene, int w, int h, float sx, float sy);

#endif
