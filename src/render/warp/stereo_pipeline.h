/* The stereo strategies of thesis §6.7 over any renderer: both eyes rendered (ground truth),
 * cyclops (the centre view warped to both eyes) or one frame of alternate-frame warping (the
 * left eye rendered, the right warped from it). The renderer is a callback that draws a camera
 * (an eye's wider symmetric camera, stereo_camera.h) and reads back its image and eye depth,
 * so the public renderer (src/api/stereo.c) and the benchmark's stress scenes share it. */
#ifndef SC_RENDER_WARP_STEREO_PIPELINE_H
#define SC_RENDER_WARP_STEREO_PIPELINE_H

#include "render/warp/warp_fragments.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_stereo.h"

/* Renders camera (camera->width x height) into rgba (sRGB RGBA8, top row first) and, when depth
 * is not NULL, its eye depth (0 = background), and when frags is not NULL its A-buffer
 * (sc_warp_fragments_read of the frame). */
typedef sc_status (*sc_stereo_render_fn)(void *user, const sc_camera *camera, uint8_t *rgba, float *depth,
                                         sc_warp_fragments *frags, sc_error *err);

/* What a render callback returns, read from the rendered frame: its image, depth (may be NULL)
 * and A-buffer (frags, may be NULL). */
sc_status sc_stereo_read_frame(const sc_frame *frame, uint8_t *rgba, float *depth, sc_warp_fragments *frags,
                               sc_error *err);

/* The public renderer as the callback's user: each camera renders with desc resized to it. */
typedef struct sc_stereo_public_renderer {
    sc_renderer *renderer;
    const sc_renderer_desc *desc;
    sc_scene *scene;
} sc_stereo_public_renderer;

/* An sc_stereo_render_fn for user = sc_stereo_public_renderer (sc_stereo_render and bench warp). */
sc_status sc_stereo_render_public(void *user, const sc_camera *camera, uint8_t *rgba, float *depth,
                                  sc_warp_fragments *frags, sc_error *err);

/* sc_stereo_render's work with a render callback (validation included). */
sc_status sc_stereo_run(const sc_camera *camera, const sc_stereo_desc *desc, sc_stereo_render_fn render,
                        void *user, sc_stereo_pair *out, sc_error *err);

#endif
