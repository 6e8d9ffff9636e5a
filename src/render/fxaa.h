/* FXAA as a post pass (shaders/render/fxaa.glsl): reads an sRGB-encoded RGBA8 image with bilinear
 * filtering and writes the anti-aliased image into the bound framebuffer. */
#ifndef SC_RENDER_FXAA_H
#define SC_RENDER_FXAA_H

#include "gpu/buffer.h"

typedef struct sc_fxaa {
    GLuint program;
    GLuint sampler; /* bilinear, clamp to edge: the edge search samples between pixels */
    GLuint vao;
} sc_fxaa;

sc_status sc_fxaa_create(sc_fxaa *fx, sc_error *err);
void sc_fxaa_destroy(sc_fxaa *fx);
sc_status sc_fxaa_run(const sc_fxaa *fx, const sc_gpu_texture *source, sc_error *err);

#endif
