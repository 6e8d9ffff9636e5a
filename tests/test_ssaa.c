/* Whole-image supersampling, `--aa ssaa:K` (SC_ANTIALIAS_SSAA; render/frame.h's supersample,
 * render/downsample.h), through the public renderer on samples/sphere.igs in the iso view:
 *  1. GLSL against C: the ssaa:k image at N² is the C box filter (sc_image_downsample_rgba8) of
 *     the --aa none image at (kN)², within one 8-bit step (float vs double rounding), k = 2, 3, 4;
 *  2. the G-buffer reads stay at the image's size: every channel of the ssaa:k frame is the
 *     (kN)² frame's at the middle sample (x k + k/2, y k + k/2), and so is a pick;
 *  3. independent oracle: against a 16x16 supersampled reference (the whole image at 16 N,
 *     box-filtered in C), ssaa:2 and ssaa:4 each beat none and ssaa:4 beats ssaa:2 by >= 3 dB
 *     (a box filter of k² samples should roughly halve the edge error per doubling of k); ss:4,
 *     which only supersamples trim tests, gives the sphere's silhouettes nothing (the reason
 *     ssaa:k exists). */
#include "support/test_util.h"

#include "math/vec.h"
#include "render/image_metrics.h"
#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N = 48 };

typedef struct fixture {
    sc_gpu_context *gpu;
    sc_scene *scene;
} fixture;

static int setup(void **state)
{
    static fixture fx;
    sc_error err = {0};
    if (sc_gpu_context_create(&(sc_gpu_desc){0}, &fx.gpu, &err) != SC_OK ||
        sc_scene_create(NULL, &fx.scene, &err) != SC_OK ||
        sc_scene_add(fx.scene, &(sc_object_desc){.file = "samples/sphere.igs"}, NULL, &err) != SC_OK) {
        print_message("no scene: %s\n", err.message);
        return -1;
    }
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    sc_scene_destroy(fx->scene);
    sc_gpu_context_destroy(fx->gpu);
    return 0;
}

/* A renderer of n² pixels with the AA mode, its frame of the sphere's iso view. */
static sc_renderer *render(fixture *fx, int n, sc_antialias aa, int samples, const sc_frame **frame)
{
    sc_error err = {0};
    sc_renderer *r = NULL;
    sc_test_ok(
        sc_renderer_create(
            fx->gpu, &(sc_renderer_desc){.width = n, .height = n, .aa = aa, .aa_samples = samples}, &r, &err),
        &err);
    sc_box3 box;
    sc_test_ok(sc_scene_bounds(fx->scene, &box, &err), &err);
    sc_camera cam;
    sc_test_ok(sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, n, n, &cam, &err), &err);
    sc_camera_fit_bounds(&cam, box);
    sc_test_ok(sc_renderer_render(r, fx->scene, &cam, frame, &err), &err);
    return r;
}

/* The image (top row first) of an n² render. */
static uint8_t *image(fixture *fx, int n, sc_antialias aa, int samples)
{
    const sc_frame *frame = NULL;
    sc_renderer *r = render(fx, n, aa, samples, &frame);
    int w = 0, h = 0;
    sc_frame_size(frame, &w, &h);
    assert_int_equal(w, n);
    assert_int_equal(h, n);
    uint8_t *rgba = malloc(4 * (size_t)n * (size_t)n);
    sc_error err = {0};
    sc_test_ok(sc_frame_read_rgba8(frame, rgba, 4 * (size_t)n * (size_t)n, &err), &err);
    sc_renderer_destroy(r);
    return rgba;
}

static void test_glsl_matches_c(void **state)
{
    fixture *fx = *state;
    for (int k = 2; k <= 4; ++k) {
        uint8_t *big = image(fx, k * N, SC_ANTIALIAS_NONE, 0), *gpu = image(fx, N, SC_ANTIALIAS_SSAA, k);
        uint8_t *c = malloc(4 * N * N);
        sc_image_downsample_rgba8(big, N, N, k, c);
        int worst = 0, differ = 0;
        for (int i = 0; i < 4 * N * N; ++i) {
            const int d = abs((int)gpu[i] - (int)c[i]);
            worst = d > worst ? d : worst;
            differ += d > 0;
        }
        print_message("ssaa:%d: %d of %d values differ from the C filter, by at most %d\n", k, differ,
                      4 * N * N, worst);
        assert_true(worst <= 1);
        free(big), free(gpu), free(c);
    }
}

static void test_channels_at_image_size(void **state)
{
    fixture *fx = *state;
    enum { K = 3 };
    const sc_frame *small = NULL, *big = NULL;
    sc_renderer *rs = render(fx, N, SC_ANTIALIAS_SSAA, K, &small),
                *rb = render(fx, K * N, SC_ANTIALIAS_NONE, 0, &big);
    sc_error err = {0};
    const sc_channel channels[] = {SC_CHANNEL_DEPTH, SC_CHANNEL_NORMAL, SC_CHANNEL_FACE, SC_CHANNEL_UV};
    float *a = calloc(3 * N * N, sizeof *a), *b = calloc(3 * K * K * N * N, sizeof *b);
    int covered = 0;
    for (size_t c = 0; c < sizeof channels / sizeof channels[0]; ++c) {
        const int comps = sc_channel_components(channels[c]);
        sc_test_ok(sc_frame_read_channel(small, channels[c], a, 3 * N * N, &err), &err);
        sc_test_ok(sc_frame_read_channel(big, channels[c], b, 3 * K * K * N * N, &err), &err);
        for (int y = 0; y < N; ++y)
            for (int x = 0; x < N; ++x) {
                /* top row first in both: the middle sample's row from the top is y K + K/2 for odd K */
                const float *va = a + comps * (y * N + x),
                            *vb = b + comps * ((y * K + K / 2) * K * N + x * K + K / 2);
                for (int i = 0; i < comps; ++i)
                    if (va[i] != vb[i])
                        fail_msg("%s (%d, %d)[%d]: %g, the (%dN)^2 frame's middle sample %g",
                                 sc_channel_name(channels[c]), x, y, i, va[i], K, vb[i]);
                covered += channels[c] == SC_CHANNEL_DEPTH && va[0] > 0;
            }
    }
    print_message("%d of %d pixels covered\n", covered, N * N);
    assert_true(covered > N * N / 8);
    sc_pick ps, pb;
    sc_test_ok(sc_frame_pick(small, N / 2, N / 2, &ps, &err), &err);
    sc_test_ok(sc_frame_pick(big, K * (N / 2) + K / 2, K * (N / 2) + K / 2, &pb, &err), &err);
    assert_true(ps.hit && pb.hit);
    assert_int_equal(ps.face, pb.face);
    assert_true(ps.depth == pb.depth && sc_v3_len(sc_v3_sub(ps.position, pb.position)) < 1e-9);
    assert_int_equal(sc_frame_pick(small, N, 0, &ps, &err), SC_ERR_INVALID);
    free(a), free(b);
    sc_renderer_destroy(rs);
    sc_renderer_destroy(rb);
}

static double psnr(const uint8_t *img, const uint8_t *ref)
{
    return sc_image_psnr(sc_image_rmse_rgba8(img, ref, (size_t)N * N));
}

static void test_against_reference(void **state)
{
    fixture *fx = *state;
    enum { R = 16 };
    uint8_t *big = image(fx, R * N, SC_ANTIALIAS_NONE, 0), *ref = malloc(4 * N * N);
    sc_image_downsample_rgba8(big, N, N, R, ref);
    uint8_t *none = image(fx, N, SC_ANTIALIAS_NONE, 0), *ss4 = image(fx, N, SC_ANTIALIAS_SUPERSAMPLE, 4);
    uint8_t *s2 = image(fx, N, SC_ANTIALIAS_SSAA, 2), *s4 = image(fx, N, SC_ANTIALIAS_SSAA, 4);
    const double p_none = psnr(none, ref), p_ss4 = psnr(ss4, ref), p2 = psnr(s2, ref), p4 = psnr(s4, ref);
    print_message("PSNR against 16x16: none %.2f, ss:4 %.2f, ssaa:2 %.2f, ssaa:4 %.2f dB\n", p_none, p_ss4,
                  p2, p4);
    assert_true(fabs(p_ss4 - p_none) < 0.01); /* untrimmed: trim supersampling changes nothing */
    assert_true(p2 > p_none + 3);
    assert_true(p4 > p2 + 3);
    free(big), free(ref), free(none), free(ss4), free(s2), free(s4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glsl_matches_c),
        cmocka_unit_test(test_channels_at_image_size),
        cmocka_unit_test(test_against_reference),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
