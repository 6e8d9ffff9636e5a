/* Stereo pairs through the public API (include/splinecast/sc_stereo.h) on the bracket sample:
 *  - ground truth (warp none): the eyes differ, and each eye's image is the wide symmetric render
 *    cropped (checked independently: the left eye equals a render of the wide camera built here
 *    from the public camera alone, cropped at the documented column);
 *  - cyclops and alternate warps against the ground truth: PSNR and SSIM (image_metrics.c) above
 *    floors, and clearly better than not warping at all (the source view shown to the eye) — a
 *    warp in the wrong direction or with the wrong disparity falls below that baseline;
 *  - our hole filling at least as good as stretch inpainting on the same warp;
 *  - layouts: side by side, top-bottom and anaglyph built from the eyes' pixels;
 *  - errors: an orthographic camera, a separation beyond the convergence distance, unknown names;
 *  - the CLI: --stereo pair writes OUT.left.png and OUT.right.png, a bad --warp exits 2, and so
 *    does --warp without --stereo. */
#include "support/test_util.h"

#include "render/image_metrics.h"

#include "splinecast/sc_gpu.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_stereo.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 160, H = 120 };

typedef struct fixture {
    sc_gpu_context *gpu;
    sc_renderer *renderer;
    sc_renderer_desc desc;
    sc_scene *scene;
    sc_camera camera;
    sc_stereo_pair truth;
    double separation;
} fixture;

static int setup(void **state)
{
    static fixture fx;
    sc_error err = {0};
    fx.desc = (sc_renderer_desc){.width = W, .height = H};
    sc_box3 box;
    if (sc_gpu_context_create(&(sc_gpu_desc){0}, &fx.gpu, &err) != SC_OK ||
        sc_renderer_create(fx.gpu, &fx.desc, &fx.renderer, &err) != SC_OK ||
        sc_scene_create(NULL, &fx.scene, &err) != SC_OK ||
        sc_scene_add(fx.scene, &(sc_object_desc){.file = "samples/bracket.igs"}, NULL, &err) != SC_OK ||
        sc_scene_bounds(fx.scene, &box, &err) != SC_OK ||
        sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, W, H, &fx.camera, &err) != SC_OK) {
        print_message("set-up failed: %s\n", err.message);
        return -1;
    }
    sc_camera_fit_bounds(&fx.camera, box);
    sc_camera_zoom(&fx.camera, 2); /* the part fills the view: disparity errors weigh */
    const double dx = fx.camera.target.x - fx.camera.eye.x, dy = fx.camera.target.y - fx.camera.eye.y,
                 dz = fx.camera.target.z - fx.camera.eye.z;
    fx.separation = sqrt(dx * dx + dy * dy + dz * dz) / 20;
    if (sc_stereo_render(fx.renderer, &fx.desc, fx.scene, &fx.camera,
                         &(sc_stereo_desc){.eye_separation = fx.separation}, &fx.truth, &err) != SC_OK) {
        print_message("ground truth failed: %s\n", err.message);
        return -1;
    }
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    sc_stereo_pair_free(&fx->truth);
    sc_scene_destroy(fx->scene);
    sc_renderer_destroy(fx->renderer);
    sc_gpu_context_destroy(fx->gpu);
    return 0;
}

static double psnr(const uint8_t *a, const uint8_t *b)
{
    return sc_image_psnr(sc_image_rmse_rgba8(a, b, (size_t)W * H));
}

static double ssim(const uint8_t *a, const uint8_t *b)
{
    static float la[W * H], lb[W * H];
    sc_image_luma_rgba8(a, (size_t)W * H, la);
    sc_image_luma_rgba8(b, (size_t)W * H, lb);
    return sc_image_ssim(la, lb, W, H);
}

static void test_ground_truth_crops_wide_render(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    assert_true(fx->truth.stats.shift_px[0] < 0 &&
                fx->truth.stats.shift_px[1] == -fx->truth.stats.shift_px[0]);
    print_message("left vs right eye: %.2f dB\n", psnr(fx->truth.left, fx->truth.right));
    assert_true(psnr(fx->truth.left, fx->truth.right) < 28); /* the eyes see different images */
    /* the left eye by hand: camera moved by -sep/2 along its right axis, rendered 2|s| wider */
    double v[16];
    sc_camera_view_matrix(&fx->camera, v);
    const int s = -fx->truth.stats.shift_px[0];
    sc_camera wide = fx->camera;
    const double h = -0.5 * fx->separation;
    wide.eye = (sc_vec3){wide.eye.x + h * v[0], wide.eye.y + h * v[1], wide.eye.z + h * v[2]};
    wide.target = (sc_vec3){wide.target.x + h * v[0], wide.target.y + h * v[1], wide.target.z + h * v[2]};
    wide.width = W + 2 * s;
    sc_renderer_desc d = fx->desc;
    d.width = wide.width;
    sc_test_ok(sc_renderer_configure(fx->renderer, &d, &err), &err);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &wide, &frame, &err), &err);
    uint8_t *img = malloc(4 * (size_t)wide.width * H);
    sc_test_ok(sc_frame_read_rgba8(frame, img, 4 * (size_t)wide.width * H, &err), &err);
    /* off-axis shift -s: the eye's column x is the wide image's column x + 2 s */
    for (int y = 0; y < H; ++y)
        assert_memory_equal(fx->truth.left + 4 * (size_t)y * W, img + 4 * ((size_t)y * wide.width + 2 * s),
                            4 * W);
    free(img);
    sc_test_ok(sc_renderer_configure(fx->renderer, &fx->desc, &err), &err);
}

static void test_warps_match_ground_truth(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &fx->camera, &frame, &err), &err);
    static uint8_t centre[4 * W * H];
    sc_test_ok(sc_frame_read_rgba8(frame, centre, sizeof centre, &err), &err);
    /* the baselines: the source view shown to the eye (centre for cyclops, left for alternate) */
    const double bases[2] = {0.5 * (psnr(centre, fx->truth.left) + psnr(centre, fx->truth.right)),
                             psnr(fx->truth.left, fx->truth.right)};
    const sc_stereo_warp warps[2] = {SC_STEREO_WARP_CYCLOPS, SC_STEREO_WARP_ALTERNATE};
    double fills[2] = {0};
    for (int k = 0; k < 2; ++k)
        for (int f = 0; f < 2; ++f) {
            sc_stereo_pair pair = {0};
            sc_test_ok(sc_stereo_render(
                           fx->renderer, &fx->desc, fx->scene, &fx->camera,
                           &(sc_stereo_desc){.eye_separation = fx->separation,
                                             .warp = warps[k],
                                             .fill = f ? SC_STEREO_FILL_STRETCH : SC_STEREO_FILL_PYRAMID},
                           &pair, &err),
                       &err);
            const double pl = psnr(pair.left, fx->truth.left), pr = psnr(pair.right, fx->truth.right);
            const double sl = ssim(pair.left, fx->truth.left), sr = ssim(pair.right, fx->truth.right);
            print_message("%s fill %s: PSNR %.2f / %.2f dB, SSIM %.4f / %.4f (no warp: %.2f dB); %zu cells, "
                          "%ld holes\n",
                          k ? "alternate" : "cyclops", f ? "stretch" : "pyramid", pl, pr, sl, sr, bases[k],
                          pair.stats.cells, pair.stats.holes);
            assert_true(pair.stats.holes > 0 && pair.stats.cells > 0);
            if (k == 1)
                assert_memory_equal(pair.left, fx->truth.left, 4 * (size_t)W * H); /* rendered, not warped */
            const double p = k ? pr : 0.5 * (pl + pr);
            assert_true(p > bases[k] + (f ? 0 : 2));
            if (!f) { /* twice the disparity for alternate: one eye warped over the full separation */
                assert_true(p > (k ? 31 : 33));
                assert_true((k ? sr : 0.5 * (sl + sr)) > (k ? 0.97 : 0.98));
            }
            fills[f] += p;
            sc_stereo_pair_free(&pair);
        }
    assert_true(fills[0] >= fills[1] - 0.05);
}

static void test_layouts(void **state)
{
    fixture *fx = *state;
    int w = 0, h = 0;
    uint8_t *sbs = sc_stereo_compose(&fx->truth, SC_STEREO_SIDE_BY_SIDE, &w, &h);
    assert_true(sbs && w == 2 * W && h == H);
    assert_memory_equal(sbs + 4 * (size_t)(5 * w + W), fx->truth.right + 4 * (size_t)(5 * W), 4 * W);
    free(sbs);
    uint8_t *tb = sc_stereo_compose(&fx->truth, SC_STEREO_TOP_BOTTOM, &w, &h);
    assert_true(tb && w == W && h == 2 * H);
    assert_memory_equal(tb + 4 * (size_t)W * H, fx->truth.right, 4 * (size_t)W * H);
    free(tb);
    uint8_t *ana = sc_stereo_compose(&fx->truth, SC_STEREO_ANAGLYPH, &w, &h);
    assert_true(ana && w == W && h == H);
    for (int i = 0; i < W * H; ++i) {
        assert_int_equal(ana[4 * i], fx->truth.left[4 * i]);
        assert_int_equal(ana[4 * i + 1], fx->truth.right[4 * i + 1]);
        assert_int_equal(ana[4 * i + 2], fx->truth.right[4 * i + 2]);
    }
    free(ana);
}

static void test_errors(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_stereo_pair pair = {0};
    sc_camera ortho = fx->camera;
    sc_test_ok(sc_camera_set_orthographic(&ortho, 0, &err), &err);
    assert_int_equal(sc_stereo_render(fx->renderer, &fx->desc, fx->scene, &ortho, NULL, &pair, &err),
                     SC_ERR_UNSUPPORTED);
    assert_int_equal(sc_stereo_render(fx->renderer, &fx->desc, fx->scene, &fx->camera,
                                      &(sc_stereo_desc){.eye_separation = 1e9}, &pair, &err),
                     SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "separation"));
    sc_stereo_warp warp;
    assert_int_equal(sc_stereo_warp_parse("sideways", &warp, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "cyclops"));
}

static void test_cli_pair(void **state)
{
    (void)state;
    char dir[256], args[1024], out[4096];
    assert_int_equal(sc_test_temp_dir("stereo", dir, sizeof dir), 0);
    snprintf(args, sizeof args,
             "render samples/bracket.igs -o %s/s.png --size 64x48 --stereo pair --warp cyclops "
             "--eye-separation 10",
             dir);
    if (sc_test_run_cli(args, out, sizeof out) != 0)
        fail_msg("%s", out);
    assert_non_null(strstr(out, "s.left.png"));
    for (int k = 0; k < 2; ++k) {
        char path[512];
        snprintf(path, sizeof path, "%s/s.%s.png", dir, k ? "right" : "left");
        FILE *f = fopen(path, "rb");
        assert_non_null(f);
        fclose(f);
    }
    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/s.png --stereo sbs --warp sideways", dir);
    assert_int_equal(sc_test_run_cli(args, out, sizeof out), 2);
    assert_non_null(strstr(out, "--warp"));
    /* a warp option alone would be ignored: an error naming it, not a single view */
    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/m.png --size 64x48 --warp cyclops", dir);
    assert_int_equal(sc_test_run_cli(args, out, sizeof out), 2);
    assert_non_null(strstr(out, "--stereo"));
    assert_non_null(strstr(out, "--warp"));
    sc_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ground_truth_crops_wide_render),
        cmocka_unit_test(test_warps_match_ground_truth),
        cmocka_unit_test(test_layouts),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_cli_pair),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
