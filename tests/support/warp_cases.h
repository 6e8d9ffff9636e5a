/* Inverse-depth buffers (w = 1/z, 0 = background) for the GPU-against-C warp tests
 * (test_warp_quadtree_gpu.c, test_warp_grid_gpu.c): case 0 an inclined plane, 1 a step edge,
 * 2 a sphere cap over background, 3 random slanted rectangles over each other (from seed). */
#ifndef SC_TEST_WARP_CASES_H
#define SC_TEST_WARP_CASES_H

#include <stdint.h>

enum { SC_TEST_WARP_CASES = 4 };

/* Fills w (width x height, top row first) with case c. */
void sc_test_warp_case(int c, float *w, int width, int height, uint64_t seed);

#endif
