/* pick MODEL.igs X Y — renders the model (256 x 256, iso view) and prints the face and surface
 * parameters (u, v) under pixel (X, Y), with its world position and depth. */
#include <splinecast/sc_camera.h>
#include <splinecast/sc_frame.h>
#include <splinecast/sc_gpu.h>
#include <splinecast/sc_renderer.h>
#include <splinecast/sc_scene.h>

#include <stdio.h>
#include <stdlib.h>

enum { SIZE = 256 };

/* Everything a pick needs lives only as long as this call: the frame belongs to the renderer. */
static sc_status pick_pixel(const char *model, int x, int y, sc_pick *p, sc_error *err)
{
    sc_scene *scene = NULL;
    sc_gpu_context *gpu = NULL;
    sc_renderer *renderer = NULL;
    const sc_frame *frame = NULL;
    sc_box3 bounds;
    sc_camera cam;
    sc_status st = sc_scene_create(NULL, &scene, err);
    if (st == SC_OK)
        st = sc_scene_add(scene, &(sc_object_desc){.file = model}, NULL, err);
    if (st == SC_OK)
        st = sc_scene_bounds(scene, &bounds, err);
    if (st == SC_OK)
        st = sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, SIZE, SIZE, &cam, err);
    if (st == SC_OK) {
        sc_camera_fit_bounds(&cam, bounds);
        st = sc_gpu_context_create(NULL, &gpu, err);
    }
    if (st == SC_OK)
        st = sc_renderer_create(gpu, &(sc_renderer_desc){.width = SIZE, .height = SIZE}, &renderer, err);
    if (st == SC_OK)
        st = sc_renderer_render(renderer, scene, &cam, &frame, err);
    if (st == SC_OK)
        st = sc_frame_pick(frame, x, y, p, err);
    sc_renderer_destroy(renderer);
    sc_gpu_context_destroy(gpu);
    sc_scene_destroy(scene);
    return st;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: pick MODEL.igs X Y\n");
        return 2;
    }
    const int x = atoi(argv[2]), y = atoi(argv[3]);
    sc_error err = {0};
    sc_pick p;
    if (pick_pixel(argv[1], x, y, &p, &err) != SC_OK)
        return sc_error_report("pick", &err);
    if (p.hit)
        printf("pixel %d %d: object %u face %d uv %.9g %.9g position %.9g %.9g %.9g depth %.9g\n", x, y,
               p.object, p.face, p.u, p.v, p.position.x, p.position.y, p.position.z, p.depth);
    else
        printf("pixel %d %d: background\n", x, y);
    return 0;
}
