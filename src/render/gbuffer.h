/* The G-buffer (thesis §2.2.2, §5.4): a fixed layout every renderer writes through the shared
 * shader interface (shaders/common/fragment_interface.glsl, outputs in this order):
 *   0 depth     R32F   linear eye depth (-z_eye); 0 where no surface was drawn
 *   1 normal    RGBA16F eye-space unit normal (xyz), facing the viewer
 *   2 albedo    RGBA8  linear albedo (rgb)
 *   3 material  RG8    roughness, metalness
 *   4 ids       RG32I  object id, face id; (-1, -1) where no surface was drawn
 *   5 uv        RG32F  surface parameters (u, v) of the visible point
 * plus a DEPTH32F attachment for the hardware depth test. */
#ifndef SC_RENDER_GBUFFER_H
#define SC_RENDER_GBUFFER_H

#include "gpu/buffer.h"

typedef enum sc_gbuffer_channel {
    SC_GBUFFER_DEPTH = 0,
    SC_GBUFFER_NORMAL,
    SC_GBUFFER_ALBEDO,
    SC_GBUFFER_MATERIAL,
    SC_GBUFFER_IDS,
    SC_GBUFFER_UV,
    SC_GBUFFER_CHANNELS
} sc_gbuffer_channel;

typedef struct sc_gbuffer {
    int width, height;
    GLuint fbo;
    sc_gpu_texture channels[SC_GBUFFER_CHANNELS];
    sc_gpu_texture depth_test; /* DEPTH32F, hardware depth of the nearest opaque fragment */
} sc_gbuffer;

/* How a channel reads back: name (for --buffers), components, and the GL read format/type. */
typedef struct sc_gbuffer_channel_info {
    const char *name;
    int components;
    GLenum read_format, read_type;
    int bytes_per_component;
} sc_gbuffer_channel_info;

sc_gbuffer_channel_info sc_gbuffer_channel_describe(sc_gbuffer_channel channel);

sc_status sc_gbuffer_create(sc_gbuffer *gb, int width, int height, sc_error *err);
void sc_gbuffer_destroy(sc_gbuffer *gb);
/* Clears every channel to its "no surface" value and the depth test to the far plane. */
void sc_gbuffer_clear(sc_gbuffer *gb);
/* Binds the FBO with all channels as draw buffers and the viewport set. */
void sc_gbuffer_bind(const sc_gbuffer *gb);
/* Reads a channel (components x width x height of the info's type, rows bottom-up) into out. */
sc_status sc_gbuffer_read(const sc_gbuffer *gb, sc_gbuffer_channel channel, void *out, size_t size,
                          sc_error *err);
/* Binds the channels as textures to units first..first+5 (in channel order) for a shading pass. */
void sc_gbuffer_bind_textures(const sc_gbuffer *gb, GLuint first_unit);

#endif
