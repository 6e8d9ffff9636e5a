/* iso_volume VOLUME.xml FIELD OUT.png — the isosurface at the middle of the field's range of a
 * NURBS volume (G+Smo XML or VTU), ray cast on the GPU, to a PNG; prints the field's range and
 * the field value under the image centre. */
#include <splinecast/sc_camera.h>
#include <splinecast/sc_frame.h>
#include <splinecast/sc_gpu.h>
#include <splinecast/sc_output.h>
#include <splinecast/sc_renderer.h>
#include <splinecast/sc_scene.h>

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: iso_volume VOLUME.xml FIELD OUT.png\n");
        return 2;
    }
    sc_object_desc desc = {.file = argv[1], .field = argv[2]};
    sc_object_id volume = 0;
    sc_object_info info;
    sc_error err = {0};
    sc_scene *scene = NULL;
    if (sc_scene_create(NULL, &scene, &err) != SC_OK || sc_scene_add(scene, &desc, &volume, &err) != SC_OK ||
        sc_scene_object_info(scene, volume, &info, &err) != SC_OK)
        return sc_error_report("iso_volume", &err);
    /* one opaque isosurface at mid-range: changing it re-prepares nothing */
    desc.isovalues[0] = 0.5 * (info.field_min + info.field_max);
    desc.n_isovalues = 1;
    sc_camera cam;
    if (sc_scene_update(scene, volume, &desc, &err) != SC_OK ||
        sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, 192, 192, &cam, &err) != SC_OK)
        return sc_error_report("iso_volume", &err);
    sc_camera_fit_bounds(&cam, info.bounds);
    /* .volumes: the context will ray cast isosurfaces (sc_gpu.h) */
    sc_gpu_context *gpu = NULL;
    sc_renderer *renderer = NULL;
    const sc_frame *frame = NULL;
    sc_pick p;
    if (sc_gpu_context_create(&(sc_gpu_desc){.volumes = true}, &gpu, &err) != SC_OK ||
        sc_renderer_create(gpu, &(sc_renderer_desc){.width = 192, .height = 192}, &renderer, &err) != SC_OK ||
        sc_renderer_render(renderer, scene, &cam, &frame, &err) != SC_OK ||
        sc_frame_write(frame, &(sc_output_desc){.png = argv[3]}, NULL, &err) != SC_OK ||
        sc_frame_pick(frame, 96, 96, &p, &err) != SC_OK)
        return sc_error_report("iso_volume", &err);
    printf("field %s: range [%.9g, %.9g], isovalue %.9g, %d cells\n", argv[2], info.field_min, info.field_max,
           desc.isovalues[0], info.cells);
    if (p.has_field)
        printf("centre pixel: field %.9g at depth %.9g\n", p.field, p.depth);
    else
        printf("centre pixel: %s\n", p.hit ? "no field value" : "background");
    sc_renderer_destroy(renderer);
    sc_gpu_context_destroy(gpu);
    sc_scene_destroy(scene);
    return 0;
}
