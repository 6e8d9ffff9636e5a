/* sc_frame_write (sc_output.h, public API only): the bracket rendered offscreen and written with the
 * face-id, uv and depth channels. The PNG holds exactly sc_frame_read_rgba8's pixels, each PFM
 * exactly sc_frame_read_channel's floats (uv padded with 0 to 3 components), both read back by
 * independent readers (libpng, tests/support/image_read.c); the sidecar's camera, loaded with
 * sc_camera_load, gives bit-identical view and projection matrices, its matrices are the
 * camera's, its passes and covered-pixel count are the frame's; a path without .png and a
 * directory that does not exist are errors naming the path. */
#include "support/output_read.h"
#include "support/test_util.h"

#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_output.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <cjson/cJSON.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 80, H = 64 };

static void test_files_hold_the_frame(void **state)
{
    (void)state;
    sc_error err = {0};
    sc_gpu_context *gpu = NULL;
    sc_renderer *r = NULL;
    sc_scene *scene = NULL;
    sc_object_id id = 0;
    sc_test_ok(sc_gpu_context_create(NULL, &gpu, &err), &err);
    sc_test_ok(sc_renderer_create(gpu, &(sc_renderer_desc){.width = W, .height = H}, &r, &err), &err);
    sc_test_ok(sc_scene_create(NULL, &scene, &err), &err);
    sc_test_ok(sc_scene_add(scene, &(sc_object_desc){.file = "samples/bracket.igs"}, &id, &err), &err);
    sc_box3 b;
    sc_test_ok(sc_scene_bounds(scene, &b, &err), &err);
    sc_camera cam;
    sc_test_ok(sc_camera_view("front", (sc_vec3){0, 0, 0}, 1, W, H, &cam, &err), &err);
    sc_camera_fit_bounds(&cam, b);
    sc_camera_orbit(&cam, 25, 20);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(r, scene, &cam, &frame, &err), &err);

    char dir[256], png[300], path[400];
    assert_int_equal(sc_test_temp_dir("frame_write", dir, sizeof dir), 0);
    snprintf(png, sizeof png, "%s/a.png", dir);
    const unsigned channels = SC_OUTPUT_CHANNEL(SC_CHANNEL_FACE) | SC_OUTPUT_CHANNEL(SC_CHANNEL_UV) |
                              SC_OUTPUT_CHANNEL(SC_CHANNEL_DEPTH);
    sc_output_files files;
    sc_test_ok(sc_frame_write(frame, &(sc_output_desc){.png = png, .channels = channels}, &files, &err),
               &err);
    /* the files listed, in order: image, channels in sc_channel order, sidecar */
    assert_int_equal(files.count, 5);
    assert_string_equal(files.paths[0], png);
    snprintf(path, sizeof path, "%s/a.depth.pfm", dir);
    assert_string_equal(files.paths[1], path);
    snprintf(path, sizeof path, "%s/a.uv.pfm", dir);
    assert_string_equal(files.paths[3], path);
    snprintf(path, sizeof path, "%s/a.json", dir);
    assert_string_equal(files.paths[4], path);

    int w, h;
    uint8_t *img = sc_test_read_png(png, &w, &h);
    assert_non_null(img);
    assert_true(w == W && h == H);
    static uint8_t rgba[W * H * 4];
    sc_test_ok(sc_frame_read_rgba8(frame, rgba, sizeof rgba, &err), &err);
    assert_memory_equal(img, rgba, sizeof rgba);
    free(img);

    const sc_channel chans[] = {SC_CHANNEL_FACE, SC_CHANNEL_UV, SC_CHANNEL_DEPTH};
    int face_pixels = 0;
    for (int c = 0; c < 3; ++c) {
        int k = sc_channel_components(chans[c]), pw, ph, pk;
        static float want[W * H * 3];
        sc_test_ok(sc_frame_read_channel(frame, chans[c], want, (size_t)W * H * k, &err), &err);
        snprintf(path, sizeof path, "%s/a.%s.pfm", dir, sc_channel_name(chans[c]));
        float *got = sc_test_read_pfm(path, &pw, &ph, &pk);
        assert_non_null(got);
        assert_true(pw == W && ph == H && pk == (k == 1 ? 1 : 3));
        for (int i = 0; i < W * H; ++i)
            for (int j = 0; j < pk; ++j) {
                float e = j < k ? want[i * k + j] : 0.0f;
                if (memcmp(&got[i * pk + j], &e, sizeof e))
                    fail_msg("%s pixel %d component %d: file %g, frame %g", path, i, j, got[i * pk + j], e);
            }
        if (chans[c] == SC_CHANNEL_FACE)
            for (int i = 0; i < W * H; ++i)
                face_pixels += got[i] >= 0;
        free(got);
    }
    assert_true(face_pixels > W * H / 20); /* the part is in view: the comparison covers faces */

    snprintf(path, sizeof path, "%s/a.json", dir);
    sc_camera back = {0};
    sc_test_ok(sc_camera_load(path, &back, &err), &err);
    double m0[16], m1[16], p0[16], p1[16];
    sc_camera_view_matrix(&cam, m0), sc_camera_view_matrix(&back, m1);
    sc_camera_projection_matrix(&cam, p0), sc_camera_projection_matrix(&back, p1);
    assert_memory_equal(m0, m1, sizeof m0);
    assert_memory_equal(p0, p1, sizeof p0);
    cJSON *side = sc_test_read_json(path);
    for (int i = 0; i < 16; ++i) {
        assert_true(cJSON_GetArrayItem(cJSON_GetObjectItem(side, "view_matrix"), i)->valuedouble == m0[i]);
        assert_true(cJSON_GetArrayItem(cJSON_GetObjectItem(side, "projection_matrix"), i)->valuedouble ==
                    p0[i]);
    }
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(side, "passes")), sc_frame_pass_count(frame));
    sc_frame_stats st;
    sc_frame_get_stats(frame, &st);
    assert_true(cJSON_GetObjectItem(cJSON_GetObjectItem(side, "fragments"), "covered_pixels")->valuedouble ==
                (double)st.covered_pixels);
    cJSON_Delete(side);

    /* Bad paths. */
    sc_error e2 = {0};
    assert_int_equal(sc_frame_write(frame, &(sc_output_desc){.png = "out.jpg"}, NULL, &e2), SC_ERR_INVALID);
    assert_non_null(strstr(e2.message, ".png"));
    assert_int_equal(sc_frame_write(frame, &(sc_output_desc){.png = "/nonexistent/dir/a.png"}, NULL, &e2),
                     SC_ERR_IO);
    assert_non_null(strstr(e2.file, "/nonexistent/dir/a"));

    assert_int_equal(sc_test_remove_dir(dir), 0);
    sc_scene_destroy(scene);
    sc_renderer_destroy(r);
    sc_gpu_context_destroy(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_files_hold_the_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
