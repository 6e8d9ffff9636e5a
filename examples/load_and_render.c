/* load_and_render MODEL.igs OUT.png — an IGES model rendered to a PNG (and OUT.json, the
 * sidecar with camera and timings) through the public API. */
#include <splinecast/sc_camera.h>
#include <splinecast/sc_gpu.h>
#include <splinecast/sc_output.h>
#include <splinecast/sc_renderer.h>
#include <splinecast/sc_scene.h>
#include <splinecast/sc_version.h>

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: load_and_render MODEL.igs OUT.png\n");
        return 2;
    }
    sc_error err = {0};
    sc_scene *scene = NULL;
    sc_camera cam;
    sc_box3 bounds;
    if (sc_scene_create(NULL, &scene, &err) != SC_OK ||
        sc_scene_add(scene, &(sc_object_desc){.file = argv[1]}, NULL, &err) != SC_OK ||
        sc_scene_bounds(scene, &bounds, &err) != SC_OK ||
        sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, 256, 256, &cam, &err) != SC_OK)
        return sc_error_report("load_and_render", &err);
    sc_camera_fit_bounds(&cam, bounds);
    sc_gpu_context *gpu = NULL;
    sc_renderer *renderer = NULL;
    const sc_frame *frame = NULL;
    sc_output_files files = {0}; /* the paths written: OUT.png, OUT.json */
    if (sc_gpu_context_create(&(sc_gpu_desc){0}, &gpu, &err) != SC_OK ||
        sc_renderer_create(gpu, &(sc_renderer_desc){.width = 256, .height = 256}, &renderer, &err) != SC_OK ||
        sc_renderer_render(renderer, scene, &cam, &frame, &err) != SC_OK ||
        sc_frame_write(frame, &(sc_output_desc){.png = argv[2]}, &files, &err) != SC_OK)
        return sc_error_report("load_and_render", &err);
    sc_frame_stats stats;
    sc_frame_get_stats(frame, &stats);
    printf("splinecast %s: %lld of %d pixels covered; wrote", sc_version(), stats.covered_pixels,
           stats.width * stats.height);
    for (int i = 0; i < files.count; ++i)
        printf(" %s", files.paths[i]);
    printf("\n");
    sc_renderer_destroy(renderer);
    sc_gpu_context_destroy(gpu);
    sc_scene_destroy(scene);
    return 0;
}
