/* The procedural stress scenes (render/mesh/stress_scene.h) as a renderer of the stereo pipeline:
 * each camera is drawn by a frame of its size (bench warp's hairball and gallery, the A-buffer
 * ray-casting tests). */
#ifndef SC_RENDER_WARP_STEREO_STRESS_H
#define SC_RENDER_WARP_STEREO_STRESS_H

#include "render/mesh/stress_scene.h"
#include "render/warp/stereo_pipeline.h"

typedef struct sc_stereo_stress_renderer {
    sc_gpu_context *gpu;
    sc_stress_scene *scene;
    sc_frame_desc frame; /* width and height are the camera's */
} sc_stereo_stress_renderer;

/* An sc_stereo_render_fn for user = sc_stereo_stress_renderer. */
sc_status sc_stereo_render_stress(void *user, const sc_camera *camera, uint8_t *rgba, float *depth,
                                  sc_warp_fragments *frags, sc_error *err);

#endif
