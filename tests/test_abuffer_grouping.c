/* The compositor's surface grouping in the C reference (src/render/abuffer_reference.c, the rule
 * of shaders/render/composite.glsl; the GPU strategies are held against this reference by
 * test_abuffer_strategies.c): white partial fragments over a black background, so the pixel's
 * value is the coverage the fragments add up to.
 *  - two fragments of one face at one depth are one surface: max(a1, a2);
 *  - of two faces: independent, a1 + (1 - a1) a2 — unless both carry contour coverage
 *    (sc_contour_coverage), then max again: the contour is one curve across the faces;
 *  - one flagged and one not, or two flagged ones of different objects, or depths further apart
 *    than SC_ABUFFER_SAME_SURFACE: independent.
 * A rule that merged every face, or never merged across faces, fails one of the cases. */
#include "support/test_util.h"

#include "render/abuffer_reference.h"

#include <math.h>

static float blend(int object2, int face2, bool contour1, bool contour2, float depth2)
{
    sc_abuffer_fragment f[2] = {
        {.depth = 10.0f, .object_id = 1, .face_id = 3, .rgb = {1, 1, 1}, .alpha = 0.5f, .contour = contour1},
        {.depth = depth2,
         .object_id = object2,
         .face_id = face2,
         .rgb = {1, 1, 1},
         .alpha = 0.4f,
         .contour = contour2}};
    const float back[3] = {0, 0, 0};
    float out[3];
    sc_abuffer_reference_pixel(f, 2, INFINITY, back,
                               sc_abuffer_blend_rule_of(SC_ABUFFER_INSERT_CRITICAL_SECTION, 0), out);
    return out[0];
}

static void test_grouping(void **state)
{
    (void)state;
    const float merged = 0.5f, independent = 0.5f + 0.5f * 0.4f;
    assert_float_equal(blend(1, 3, false, false, 10.1f), merged, 1e-6);
    assert_float_equal(blend(1, 4, false, false, 10.1f), independent, 1e-6);
    assert_float_equal(blend(1, 4, true, true, 10.1f), merged, 1e-6);
    assert_float_equal(blend(1, 4, true, false, 10.1f), independent, 1e-6);
    assert_float_equal(blend(1, 4, false, true, 10.1f), independent, 1e-6);
    assert_float_equal(blend(2, 4, true, true, 10.1f), independent, 1e-6);
    assert_float_equal(blend(1, 4, true, true, 10.0f / (1.0f - SC_ABUFFER_SAME_SURFACE) + 1.0f), independent,
                       1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_grouping)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
