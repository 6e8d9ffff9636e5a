/* sc_renderer_desc.volume_backend and .progress for volumes (issue #12 §3, #13 §3), through the
 * public headers only, on the beam sample (samples/beam_stress.xml, one von Mises isosurface):
 *  - a frame with the C backend reports "render" progress as rays done out of 1000, rising to
 *    1000, and the calls before and after the frame (0 of 1 and 1 of 1);
 *  - switching the backend by sc_renderer_configure rebuilds the volume; on llvmpipe, where AUTO
 *    picks the C backend, the image equals AUTO's (not a GPU-vs-C check: tests/test_iso_gpu.c
 *    compares those);
 *  - an unknown backend is SC_ERR_INVALID. */
#include "support/test_util.h"

#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <stdlib.h>
#include <string.h>

enum { W = 64, H = 48 };

typedef struct progress_log {
    int render_calls, ray_calls, decreasing;
    long long last_done, last_total, max_rays;
} progress_log;

static void on_progress(void *user, const char *stage, long long done, long long total)
{
    progress_log *p = user;
    if (strcmp(stage, "render"))
        return;
    p->render_calls++;
    if (total == 1000) {
        p->decreasing += p->ray_calls && done < p->last_done;
        p->ray_calls++;
        p->max_rays = done > p->max_rays ? done : p->max_rays;
    }
    p->last_done = done, p->last_total = total;
}

static void render(sc_renderer *r, sc_scene *scene, const sc_camera *cam, uint8_t *rgba)
{
    sc_error err = {0};
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(r, scene, cam, &frame, &err), &err);
    sc_test_ok(sc_frame_read_rgba8(frame, rgba, 4 * W * H, &err), &err);
}

static void test_backend_and_progress(void **state)
{
    (void)state;
    sc_error err = {0};
    sc_gpu_context *gpu = NULL;
    if (sc_gpu_context_create(&(sc_gpu_desc){.volumes = true}, &gpu, &err) != SC_OK)
        skip();
    sc_scene *scene = NULL;
    sc_test_ok(sc_scene_create(NULL, &scene, &err), &err);
    sc_object_desc beam = {.file = "samples/beam_stress.xml", .field = "von_mises", .n_isovalues = 1};
    sc_object_id id = 0;
    sc_test_ok(sc_scene_add(scene, &beam, &id, &err), &err);
    sc_object_info bi;
    sc_test_ok(sc_scene_object_info(scene, id, &bi, &err), &err);
    beam.isovalues[0] = bi.field_min + 0.5 * (bi.field_max - bi.field_min);
    sc_test_ok(sc_scene_update(scene, id, &beam, &err), &err);
    sc_camera cam;
    sc_test_ok(sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, W, H, &cam, &err), &err);
    sc_camera_fit_bounds(&cam, bi.bounds);

    sc_renderer *r = NULL;
    sc_test_ok(sc_renderer_create(gpu, &(sc_renderer_desc){.width = W, .height = H}, &r, &err), &err);
    uint8_t *auto_img = malloc(4 * W * H), *cpu_img = malloc(4 * W * H);
    render(r, scene, &cam, auto_img);

    progress_log log = {0};
    sc_test_ok(sc_renderer_configure(r,
                                     &(sc_renderer_desc){.width = W,
                                                         .height = H,
                                                         .volume_backend = SC_VOLUME_BACKEND_CPU,
                                                         .progress = on_progress,
                                                         .progress_user = &log},
                                     &err),
               &err);
    render(r, scene, &cam, cpu_img);
    print_message("render progress: %d calls, %d with rays (max %lld of 1000), last %lld of %lld\n",
                  log.render_calls, log.ray_calls, log.max_rays, log.last_done, log.last_total);
    assert_true(log.ray_calls >= 1);
    assert_int_equal(log.max_rays, 1000);
    assert_int_equal(log.decreasing, 0);
    assert_true(log.last_done == 1 && log.last_total == 1);       /* the frame's closing call */
    if (strstr(sc_gpu_context_caps(gpu)->renderer, "llvmpipe")) { /* AUTO chose the C backend too */
        int differ = 0;
        for (int i = 0; i < 4 * W * H; ++i)
            differ += auto_img[i] != cpu_img[i];
        assert_int_equal(differ, 0);
    }

    assert_int_equal(
        sc_renderer_configure(
            r, &(sc_renderer_desc){.width = W, .height = H, .volume_backend = (sc_volume_backend)7}, &err),
        SC_ERR_INVALID);
    free(auto_img), free(cpu_img);
    sc_renderer_destroy(r);
    sc_scene_destroy(scene);
    sc_gpu_context_destroy(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_backend_and_progress),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
