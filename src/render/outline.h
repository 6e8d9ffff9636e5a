/* Outline post pass (thesis §5.5.5, with access to the G-buffer): a one-pixel line on the nearer
 * side of every change of object or face id between 4-neighbours — silhouettes against the
 * background or against what lies behind, and the borders between faces (the CAD look). A
 * covered pixel is on the line when a 4-neighbour inside the image has another (object, face)
 * and is background or at least as far (ties mark both sides). shaders/render/outline.glsl;
 * sc_outline_reference is its C reference. */
#ifndef SC_RENDER_OUTLINE_H
#define SC_RENDER_OUTLINE_H

#include "gpu/buffer.h"
#include "render/gbuffer.h"

#include <stdint.h>

typedef struct sc_outline {
    GLuint program, vao;
} sc_outline;

sc_status sc_outline_create(sc_outline *o, sc_error *err);
void sc_outline_destroy(sc_outline *o);
/* Draws source (the composited image) with the outline in color (linear RGB) into the bound
 * framebuffer (viewport = G-buffer size). */
sc_status sc_outline_run(const sc_outline *o, const sc_gpu_texture *source, const sc_gbuffer *gb,
                         const float color[3], sc_error *err);
/* mask[i] = 1 where the pass draws the line, for per-pixel object ids (<= 0: background), face
 * ids and eye depths of a w x h image (any row order). */
void sc_outline_reference(const int *object, const int *face, const float *depth, int w, int h,
                          uint8_t *mask);

#endif
