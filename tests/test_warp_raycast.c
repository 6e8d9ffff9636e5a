/* A-buffer ray casting into a warped view (thesis §6.5.2, §6.6.3; src/render/warp/):
 *  - the min-max quadtree: every node's [lo, hi] is the min and max over the boxes of the
 *    fragments of the pixels it covers (brute force), random fragments, seed printed;
 *  - exact case: one semi-transparent rectangle at a known depth over the background, unlit, the
 *    centre view ray cast into an eye equals that eye rendered, in every pixel the rectangle
 *    covers fully or not at all (the opaque-depth baseline paints it at the background's
 *    disparity and fails the same comparison; a double hit in the rectangle's interior — the ray
 *    passes several of its pixels — or a hole between its pixels changes the colour);
 *  - the window gallery: ray casting is nearer to the rendered eyes (SSIM) than both depth-only
 *    warps (Fig. 6.7). */
#include "support/stress_plane.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/image_metrics.h"
#include "render/warp/abuffer_raycast.h"
#include "render/warp/stereo_stress.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void test_minmax_tree(void **state)
{
    (void)state;
    enum { W = 75, H = 41 };
    const uint64_t seed = 0x5eed1234u;
    print_message("seed %#llx\n", (unsigned long long)seed);
    sc_rng rng = {seed};
    sc_warp_fragments f = {.width = W, .height = H};
    f.first = calloc(W * H + 1, sizeof(uint32_t));
    f.frags = calloc(3 * W * H, sizeof *f.frags);
    for (int p = 0; p < W * H; ++p) {
        const int n = (int)(sc_rng_uniform(&rng) * 4); /* 0..3 */
        for (int i = 0; i < n; ++i)
            f.frags[f.count++] = (sc_warp_fragment){.w = (float)sc_rng_range(&rng, 0.1, 2.0),
                                                    .extent = (float)sc_rng_range(&rng, 0, 0.05)};
        f.first[p + 1] = (uint32_t)f.count;
    }
    sc_minmax_tree t;
    assert_int_equal(sc_minmax_tree_build(&f, &t), 0);
    for (int l = 0; l < SC_WARP_LEVELS; ++l)
        for (int y = 0; y < t.level_h[l]; ++y)
            for (int x = 0; x < t.level_w[l]; ++x) {
                float lo = SC_MINMAX_EMPTY_LO, hi = -SC_MINMAX_EMPTY_LO;
                for (int py = y << l; py < ((y + 1) << l) && py < H; ++py)
                    for (int px = x << l; px < ((x + 1) << l) && px < W; ++px)
                        for (uint32_t i = f.first[py * W + px]; i < f.first[py * W + px + 1]; ++i) {
                            lo = fminf(lo, f.frags[i].w - f.frags[i].extent);
                            hi = fmaxf(hi, f.frags[i].w + f.frags[i].extent);
                        }
                const float *r = sc_minmax_node(&t, l, x, y);
                assert_true(r[0] == lo && r[1] == hi);
            }
    sc_minmax_tree_free(&t);
    sc_warp_fragments_free(&f);
}

static void test_plane_exact(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    enum { W = 160, H = 96 };
    sc_error err = {0};
    sc_stress_scene scene;
    sc_test_stress_plane(&scene, W, H, 0.35f, 0.45f); /* a rectangle in the middle */
    sc_stereo_stress_renderer r = {
        gpu, &scene, {.shading = SC_SHADING_UNLIT, .no_fxaa = true, .background = {0.1f, 0.3f, 0.2f}}};
    sc_camera cam = scene.camera;
    cam.target = (sc_vec3){0, 0, -5}; /* convergence 5: the plane at depth 2 has disparity */
    sc_stereo_pair truth = {0}, pair = {0};
    const sc_stereo_desc base = {.eye_separation = 0.2, .warp = SC_STEREO_WARP_NONE};
    sc_test_ok(sc_stereo_run(&cam, &base, sc_stereo_render_stress, &r, &truth, &err), &err);
    const uint8_t bg[3] = {truth.left[0], truth.left[1], truth.left[2]};
    for (int mode = 0; mode < 2; ++mode) {
        sc_stereo_desc d = base;
        d.warp = SC_STEREO_WARP_CYCLOPS;
        d.transparency = mode ? SC_STEREO_TRANSPARENCY_OPAQUE_DEPTH : SC_STEREO_TRANSPARENCY_RAYCAST;
        sc_test_ok(sc_stereo_run(&cam, &d, sc_stereo_render_stress, &r, &pair, &err), &err);
        long inside = 0, bad = 0;
        for (int e = 0; e < 2; ++e) {
            const uint8_t *t = e ? truth.right : truth.left, *o = e ? pair.right : pair.left;
            /* the rectangle's full-coverage colour: the eye's centre pixel */
            const uint8_t *in = t + 4 * ((H / 2) * W + W / 2);
            for (int i = 0; i < W * H; ++i) {
                const int is_in = !memcmp(t + 4 * i, in, 3), is_bg = !memcmp(t + 4 * i, bg, 3);
                if (!is_in && !is_bg)
                    continue; /* partially covered edge pixel */
                inside += is_in;
                for (int c = 0; c < 3; ++c)
                    if (abs(t[4 * i + c] - o[4 * i + c]) > 1) {
                        ++bad;
                        break;
                    }
            }
        }
        print_message("%s: %ld pixels inside the rectangle, %ld differ from the rendered eyes\n",
                      mode ? "opaque-depth warp" : "ray cast", inside, bad);
        assert_true(inside > W * H / 6);
        if (mode)
            assert_true(bad > 100);
        else
            assert_int_equal(bad, 0);
        sc_stereo_pair_free(&pair);
    }
    sc_stereo_pair_free(&truth);
    sc_stress_scene_free(&scene);
    sc_test_gpu_assert_clean(gpu);
}

/* A semi-transparent plane wider than the view: each eye sees it at its image border where the
 * centre view has no pixels. The ray caster extends the source by its border pixels (clamp to
 * edge), so every pixel equals the rendered eye; rays clipped at the image border instead would
 * show the background in the strip of |disparity| columns. */
static void test_border_clamp(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    enum { W = 160, H = 96 };
    sc_error err = {0};
    sc_stress_scene scene;
    sc_test_stress_plane(&scene, W, H, 1, 1);
    sc_stereo_stress_renderer r = {
        gpu, &scene, {.shading = SC_SHADING_UNLIT, .no_fxaa = true, .background = {0.1f, 0.3f, 0.2f}}};
    sc_camera cam = scene.camera;
    cam.target = (sc_vec3){0, 0, -5};
    sc_stereo_pair truth = {0}, pair = {0};
    sc_stereo_desc d = {.eye_separation = 0.2, .warp = SC_STEREO_WARP_NONE};
    sc_test_ok(sc_stereo_run(&cam, &d, sc_stereo_render_stress, &r, &truth, &err), &err);
    d.warp = SC_STEREO_WARP_CYCLOPS;
    sc_test_ok(sc_stereo_run(&cam, &d, sc_stereo_render_stress, &r, &pair, &err), &err);
    long bad = 0;
    for (int e = 0; e < 2; ++e) {
        const uint8_t *t = e ? truth.right : truth.left, *o = e ? pair.right : pair.left;
        for (int i = 0; i < W * H; ++i)
            for (int c = 0; c < 3; ++c)
                if (abs(t[4 * i + c] - o[4 * i + c]) > 1) {
                    ++bad;
                    break;
                }
    }
    print_message("view-filling plane: %ld pixels differ from the rendered eyes (eye shifts %d, %d px)\n",
                  bad, pair.stats.shift_px[0], pair.stats.shift_px[1]);
    assert_true(abs(pair.stats.shift_px[0]) >= 2);
    assert_int_equal(bad, 0);
    sc_stereo_pair_free(&pair);
    sc_stereo_pair_free(&truth);
    sc_stress_scene_free(&scene);
    sc_test_gpu_assert_clean(gpu);
}

static double ssim_pair(const sc_stereo_pair *a, const sc_stereo_pair *b)
{
    const size_t n = (size_t)a->width * (size_t)a->height;
    float *la = malloc(sizeof(float) * n), *lb = malloc(sizeof(float) * n);
    double s = 0;
    for (int e = 0; e < 2; ++e) {
        sc_image_luma_rgba8(e ? a->right : a->left, n, la);
        sc_image_luma_rgba8(e ? b->right : b->left, n, lb);
        s += 0.5 * sc_image_ssim(la, lb, a->width, a->height);
    }
    free(la), free(lb);
    return s;
}

static void test_gallery(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    enum { W = 192, H = 108 };
    sc_error err = {0};
    sc_stress_scene scene;
    sc_test_ok(sc_stress_gallery(&scene, 8, 0.5f, W, H, &err), &err);
    sc_stereo_stress_renderer r = {gpu, &scene, {.background = SC_FRAME_BACKGROUND}};
    sc_stereo_pair truth = {0}, pair = {0};
    const sc_stereo_desc base = {.eye_separation = 0.3, .warp = SC_STEREO_WARP_NONE};
    sc_test_ok(sc_stereo_run(&scene.camera, &base, sc_stereo_render_stress, &r, &truth, &err), &err);
    double ssim[3];
    static const char *const names[3] = {"ray cast", "opaque depth", "nearest depth"};
    for (int m = 0; m < 3; ++m) {
        sc_stereo_desc d = base;
        d.warp = SC_STEREO_WARP_CYCLOPS, d.transparency = (sc_stereo_transparency)m;
        sc_test_ok(sc_stereo_run(&scene.camera, &d, sc_stereo_render_stress, &r, &pair, &err), &err);
        ssim[m] = ssim_pair(&pair, &truth);
        print_message("gallery, %s: SSIM %.4f\n", names[m], ssim[m]);
        sc_stereo_pair_free(&pair);
    }
    assert_true(ssim[0] > ssim[1] && ssim[0] > ssim[2]);
    sc_stereo_pair_free(&truth);
    sc_stress_scene_free(&scene);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_minmax_tree), cmocka_unit_test(test_plane_exact),
                                       cmocka_unit_test(test_border_clamp), cmocka_unit_test(test_gallery)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
