#include "warp_cases.h"

#include "test_util.h"

#include <math.h>

void sc_test_warp_case(int c, float *w, int width, int height, uint64_t seed)
{
    sc_rng rng = {seed};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            float v = 0;
            if (c == 0)
                v = 0.2f + 0.004f * x + 0.0015f * y;
            else if (c == 1)
                v = x < 41 * width / 100 ? 0.5f + 0.001f * y : 0.25f;
            else if (c == 2) {
                const float dx = (x - 0.5f * width) / 30.0f, dy = (y - 0.5f * height) / 30.0f,
                            r2 = dx * dx + dy * dy;
                v = r2 < 1 ? 1.0f / (4.0f - sqrtf(1 - r2)) : 0.0f;
            }
            w[y * width + x] = v;
        }
    if (c == 3)
        for (int k = 0; k < 12; ++k) { /* later rectangles in front */
            const int x0 = (int)sc_rng_range(&rng, -10, width), y0 = (int)sc_rng_range(&rng, -10, height);
            const int x1 = x0 + (int)sc_rng_range(&rng, 3, 40), y1 = y0 + (int)sc_rng_range(&rng, 3, 40);
            const float a = (float)sc_rng_range(&rng, 0.2, 0.6),
                        bx = (float)sc_rng_range(&rng, -0.003, 0.003),
                        by = (float)sc_rng_range(&rng, -0.003, 0.003);
            for (int y = y0 < 0 ? 0 : y0; y < y1 && y < height; ++y)
                for (int x = x0 < 0 ? 0 : x0; x < x1 && x < width; ++x)
                    w[y * width + x] = a + bx * x + by * y + 0.05f * k;
        }
}
