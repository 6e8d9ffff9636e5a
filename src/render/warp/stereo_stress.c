#include "render/warp/stereo_stress.h"

sc_status sc_stereo_render_stress(void *user, const sc_camera *camera, uint8_t *rgba, float *depth,
                                  sc_warp_fragments *frags, sc_error *err)
{
    sc_stereo_stress_renderer *s = user;
    sc_frame *frame = NULL;
    sc_frame_desc d = s->frame;
    d.width = camera->width, d.height = camera->height;
    sc_status st = sc_frame_create(s->gpu, &d, &frame, err);
    if (st == SC_OK)
        st = sc_stress_scene_attach(s->scene, frame, err);
    if (st == SC_OK) {
        sc_frame_set_camera(frame, camera);
        st = sc_frame_render(frame, err);
    }
    if (st == SC_OK)
        st = sc_stereo_read_frame(frame, rgba, depth, frags, err);
    sc_stress_scene_detach(s->scene);
    sc_frame_destroy(frame);
    return st;
}
