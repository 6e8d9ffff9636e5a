/* Box-filter resolve of whole-image supersampling (`--aa ssaa:K`, frame.h's supersample): every
 * K x K block of the sRGB-encoded RGBA8 colour target is decoded to linear light, averaged and
 * encoded into one pixel of the bound framebuffer (shaders/render/downsample.frag.glsl). C
 * reference: sc_image_downsample_rgba8 (render/image_metrics.h), which bench aa also uses for its
 * supersampled reference; tests/test_ssaa.c runs both on the same image. */
#ifndef SC_RENDER_DOWNSAMPLE_H
#define SC_RENDER_DOWNSAMPLE_H

#include "gpu/buffer.h"

typedef struct sc_downsample {
    GLuint program;
    GLuint vao;
} sc_downsample;

sc_status sc_downsample_create(sc_downsample *ds, sc_error *err);
void sc_downsample_destroy(sc_downsample *ds);
/* Draws the k x k box filter of `source` into the bound framebuffer (viewport: source / k). */
sc_status sc_downsample_run(const sc_downsample *ds, const sc_gpu_texture *source, int k, sc_error *err);

#endif
