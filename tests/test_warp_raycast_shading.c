/* Deferred shading of the warp in the target view (src/render/warp/warp_fragments_view.h):
 *  - oracle: a fragment and an opaque surface shaded again for an eye moved along the right axis
 *    equal their colour plus sc_shade at the point seen from that eye (the source point minus the
 *    offset, computed here from the camera's field of view) minus their source shading;
 *  - a glossy semi-transparent rectangle under the camera's headlight, the centre view ray cast
 *    into each eye, against the rendered eyes in every pixel the rectangle covers fully: shaded in
 *    each eye its highlight sits where the eye sees it (off by the half-pixel resampling of the
 *    warp only: a few 1/255 steps at most, on a few percent of the pixels); keeping the source
 *    view's colours (source_shading) moves the highlight with the rectangle and is off by a
 *    multiple of that, in over four times as many pixels. */
#include "support/stress_plane.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/warp/stereo_stress.h"
#include "render/warp/warp_fragments_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void test_view_oracle(void **state)
{
    (void)state;
    enum { W = 8, H = 6 };
    sc_camera centre;
    sc_error err = {0};
    sc_test_ok(sc_camera_look_at(sc_v3(0, 0, 0), sc_v3(0, 0, -5), sc_v3(0, 1, 0), W, H, &centre, &err), &err);
    const double offset = 0.25;
    sc_stereo_view from = {centre, 0}, to;
    sc_stereo_eye_view(&centre, offset, 5.0, &to);
    const sc_light_rig rig = sc_light_rig_default();
    const double f = 0.5 * H / tan(0.5 * centre.fov_y_deg * 3.14159265358979323846 / 180.0);
    /* a surface's point at pixel (x, y), depth d, in the source and in the eye */
    const int fx = 5, fy = 2, sx = 1, sy = 4;
    const double fd = 3.0, sd = 4.5;
    const sc_vec3 n = sc_v3_norm(sc_v3(0.3, -0.2, 1.0));
    sc_warp_surface in = {(float)fd, {(float)n.x, (float)n.y, (float)n.z}, 0.15f, 0.0f, {0.6f, 0.7f, 0.8f},
                          {0}};
    const sc_vec3 ps = sc_v3((fx + 0.5 - 0.5 * W) / f * fd, (0.5 * H - (fy + 0.5)) / f * fd, -fd);
    const sc_vec3 c0 = sc_shade(&rig, ps, n, sc_v3(0.6, 0.7, 0.8), 0.15, 0.0);
    in.src_shade[0] = (float)c0.x, in.src_shade[1] = (float)c0.y, in.src_shade[2] = (float)c0.z;
    sc_warp_fragment frag = {.w = (float)(1 / fd), .alpha = 0.5f, .in = in};
    for (int c = 0; c < 3; ++c)
        frag.src_rgb[c] = frag.rgb[c] = in.src_shade[c] + 0.05f; /* as if merged with a partial one */
    uint32_t first[W * H + 1] = {0};
    for (int p = fy * W + fx + 1; p <= W * H; ++p)
        first[p] = 1;
    sc_warp_surface surface[W * H];
    memset(surface, 0, sizeof surface);
    surface[sy * W + sx] = in;
    surface[sy * W + sx].depth = (float)sd;
    const sc_vec3 qs = sc_v3((sx + 0.5 - 0.5 * W) / f * sd, (0.5 * H - (sy + 0.5)) / f * sd, -sd);
    const sc_vec3 q0 = sc_shade(&rig, qs, n, sc_v3(0.6, 0.7, 0.8), 0.15, 0.0);
    surface[sy * W + sx].src_shade[0] = (float)q0.x, surface[sy * W + sx].src_shade[1] = (float)q0.y;
    surface[sy * W + sx].src_shade[2] = (float)q0.z;
    sc_warp_fragments fr = {
        .width = W, .height = H, .first = first, .frags = &frag, .count = 1, .surface = surface, .rig = rig};
    uint8_t layer[4 * W * H], out[4 * W * H];
    for (int i = 0; i < 4 * W * H; ++i)
        layer[i] = (uint8_t)(60 + i % 97);
    sc_warp_fragments_view(&fr, &from, &to, NULL, layer, out);
    /* the eye sits at +offset on the right axis (x), parallel axes: the point moves by -offset */
    const sc_vec3 ce = sc_shade(&rig, sc_v3(ps.x - offset, ps.y, ps.z), n, sc_v3(0.6, 0.7, 0.8), 0.15, 0.0);
    const sc_vec3 qe = sc_shade(&rig, sc_v3(qs.x - offset, qs.y, qs.z), n, sc_v3(0.6, 0.7, 0.8), 0.15, 0.0);
    const double want[3] = {ce.x - c0.x, ce.y - c0.y, ce.z - c0.z},
                 wq[3] = {qe.x - q0.x, qe.y - q0.y, qe.z - q0.z};
    double moved = 0;
    for (int c = 0; c < 3; ++c) {
        assert_true(fabs(frag.rgb[c] - (frag.src_rgb[c] + want[c])) < 1e-5);
        moved = fmax(moved, fabs(want[c]));
        const size_t i = 4 * (size_t)(sy * W + sx) + (size_t)c;
        const int expect = (int)lrint(255.0 * sc_srgb_encode(sc_warp_srgb_decode(layer[i]) + wq[c]));
        assert_int_equal(out[i], expect);
    }
    assert_true(moved > 1e-3);      /* the eye's view changes the glossy shading: not vacuous */
    for (int p = 0; p < W * H; ++p) /* pixels without a surface keep the layer */
        if (p != sy * W + sx)
            assert_memory_equal(out + 4 * p, layer + 4 * p, 4);
    /* the source view itself changes nothing */
    sc_warp_fragments_view(&fr, &from, &from, NULL, layer, out);
    for (int c = 0; c < 3; ++c)
        assert_true(fabsf(frag.rgb[c] - frag.src_rgb[c]) < 1e-6f);
}

static void test_highlight_exact(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    enum { W = 160, H = 96 };
    sc_error err = {0};
    sc_stress_scene scene;
    sc_test_stress_plane(&scene, W, H, 0.6f, 0.6f);
    scene.objects[0].material.roughness = 0.15f; /* a sharp GGX highlight of the headlight */
    sc_stereo_stress_renderer r = {gpu, &scene, {.no_fxaa = true, .background = {0.1f, 0.3f, 0.2f}}};
    sc_camera cam = scene.camera;
    cam.target = (sc_vec3){0, 0, -5};
    sc_stereo_pair truth = {0}, pair = {0};
    const sc_stereo_desc base = {.eye_separation = 0.4, .warp = SC_STEREO_WARP_NONE};
    sc_test_ok(sc_stereo_run(&cam, &base, sc_stereo_render_stress, &r, &truth, &err), &err);
    const uint8_t bg[3] = {truth.left[0], truth.left[1], truth.left[2]};
    long bads[2];
    int worsts[2];
    for (int mode = 0; mode < 2; ++mode) {
        sc_stereo_desc d = base;
        d.warp = SC_STEREO_WARP_CYCLOPS, d.source_shading = mode;
        sc_test_ok(sc_stereo_run(&cam, &d, sc_stereo_render_stress, &r, &pair, &err), &err);
        long inside = 0, bad = 0;
        int worst = 0;
        for (int e = 0; e < 2; ++e) {
            const uint8_t *t = e ? truth.right : truth.left, *o = e ? pair.right : pair.left;
            for (int y = 1; y + 1 < H; ++y)
                for (int x = 1; x + 1 < W; ++x) {
                    /* fully covered: neither it nor a 4-neighbour shows the background */
                    int edge = 0;
                    for (int k = 0; k < 5; ++k) {
                        const int q = (y + (k == 3) - (k == 4)) * W + x + (k == 1) - (k == 2);
                        edge |= !memcmp(t + 4 * q, bg, 3);
                    }
                    if (edge)
                        continue;
                    ++inside;
                    int diff = 0;
                    for (int c = 0; c < 3; ++c)
                        diff = abs(t[4 * (y * W + x) + c] - o[4 * (y * W + x) + c]) > diff
                                   ? abs(t[4 * (y * W + x) + c] - o[4 * (y * W + x) + c])
                                   : diff;
                    worst = diff > worst ? diff : worst;
                    bad += diff > 1;
                }
        }
        print_message("%s: %ld pixels inside the rectangle, %ld differ from the rendered eyes by > 1/255 "
                      "(worst %d)\n",
                      mode ? "source shading" : "shaded in each eye", inside, bad, worst);
        assert_true(inside > W * H / 4);
        bads[mode] = bad, worsts[mode] = worst;
        sc_stereo_pair_free(&pair);
    }
    /* each fragment is shaded at its source pixel's centre, not where the eye's ray meets it (up to
     * half a source pixel away): on the highlight's steep flank that resampling alone is worth a
     * few steps of 1/255, so the check is against keeping the source's colours */
    assert_true(worsts[0] <= 16 && 4 * worsts[0] < worsts[1] && 4 * bads[0] < bads[1]);
    sc_stereo_pair_free(&truth);
    sc_stress_scene_free(&scene);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_view_oracle),
                                       cmocka_unit_test(test_highlight_exact)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
