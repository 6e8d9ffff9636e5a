/* The GLSL A-buffer ray caster (shaders/warp/raycast.comp.glsl) against its C reference
 * (src/render/warp/minmax_tree.c, abuffer_raycast.c) on the window gallery's A-buffer read back
 * from a rendered centre view, ray cast into both eyes over their warped opaque layer: the
 * min-max quadtree agrees bit for bit (min and max are exact), the images within 1/255 per
 * channel (pow and rounding of the sRGB transfer may differ by one step) in all but 0.1 % of
 * the pixels, and the ray cast changes thousands of pixels (the comparison is not vacuous). */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/warp/raycast_gpu.h"
#include "render/warp/stereo_camera.h"
#include "render/warp/stereo_stress.h"

#include <stdlib.h>
#include <string.h>

static void test_gpu_matches_c(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    enum { W = 160, H = 90 };
    sc_error err = {0};
    sc_stress_scene scene;
    sc_test_ok(sc_stress_gallery(&scene, 8, 0.5f, W, H, &err), &err);
    sc_stereo_stress_renderer r = {gpu, &scene, {.background = SC_FRAME_BACKGROUND}};
    static uint8_t rgba[4 * W * H], c_out[4 * W * H], g_out[4 * W * H];
    static float depth[W * H], w[W * H];
    sc_warp_fragments f;
    sc_test_ok(sc_stereo_render_stress(&r, &scene.camera, rgba, depth, &f, &err), &err);
    assert_true(f.count > W * H);
    sc_minmax_tree tree;
    assert_int_equal(sc_minmax_tree_build(&f, &tree), 0);
    sc_raycast_gpu g;
    sc_test_ok(sc_raycast_gpu_create(&g, &f, &err), &err);
    sc_test_ok(sc_raycast_gpu_read_tree(&g, &err), &err);
    assert_int_equal(g.layout.count, tree.count);
    assert_memory_equal(g.layout.range, tree.range, 2 * sizeof(float) * tree.count);
    /* the warped opaque layer of an eye, stand-in: the source image and depth unwarped (the ray
     * caster only reads its colour and w) */
    for (int i = 0; i < W * H; ++i)
        w[i] = depth[i] > 0 ? 1.0f / depth[i] : -1.0f;
    const sc_stereo_view centre = {scene.camera, 0};
    for (int e = 0; e < 2; ++e) {
        sc_stereo_view eye;
        sc_stereo_eye_view(&scene.camera, e ? 0.15 : -0.15, 4.0, &eye);
        double M[16];
        float inv[16];
        sc_stereo_warp_matrix(&centre, &eye, M);
        assert_int_equal(sc_raycast_inverse(M, inv), 0);
        memcpy(c_out, rgba, sizeof rgba), memcpy(g_out, rgba, sizeof rgba);
        sc_warp_target tc = {W, H, c_out, w}, tg = {W, H, g_out, w};
        sc_raycast_stats stats = {0};
        sc_abuffer_raycast(&f, &tree, inv, &tc, &stats);
        sc_test_ok(sc_raycast_gpu_run(&g, inv, &tg, &err), &err);
        long off = 0, changed = 0;
        int worst = 0;
        for (int i = 0; i < 4 * W * H; ++i) {
            const int d = abs(c_out[i] - g_out[i]);
            worst = d > worst ? d : worst;
            off += d > 1;
            changed += (i & 3) != 3 && c_out[i] != rgba[i];
        }
        print_message("eye %d: %ld of %d channels differ by more than 1 (worst %d); %ld channels changed by "
                      "the ray cast; %ld traversal steps\n",
                      e, off, 4 * W * H, worst, changed, stats.steps);
        assert_true(off <= W * H / 250);
        assert_true(changed > W * H / 2);
    }
    sc_raycast_gpu_destroy(&g);
    sc_minmax_tree_free(&tree);
    sc_warp_fragments_free(&f);
    sc_stress_scene_free(&scene);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_gpu_matches_c)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
