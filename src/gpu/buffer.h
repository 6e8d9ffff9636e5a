/* GPU buffers (SSBOs, vertex/index data) and 2D textures: create, upload, read back. Thin over
 * GL 4.5 direct state access; sizes are checked against the driver limits so that an absurd
 * request becomes an sc_error instead of a GL error later. */
#ifndef SC_GPU_BUFFER_H
#define SC_GPU_BUFFER_H

#include "splinecast/sc_status.h"

#include <epoxy/gl.h>

#include <stddef.h>

typedef struct sc_gpu_buffer {
    GLuint id;
    size_t size; /* bytes */
} sc_gpu_buffer;

/* Immutable storage of `size` bytes, initialised from data (or zero when data is NULL), updatable
 * with sc_gpu_buffer_upload. */
sc_status sc_gpu_buffer_create(sc_gpu_buffer *buf, size_t size, const void *data, sc_error *err);
void sc_gpu_buffer_destroy(sc_gpu_buffer *buf);
sc_status sc_gpu_buffer_upload(sc_gpu_buffer *buf, size_t offset, size_t size, const void *data,
                               sc_error *err);
/* Fills the whole buffer with the 32-bit value `word`. */
void sc_gpu_buffer_fill_u32(sc_gpu_buffer *buf, unsigned word);
/* Copies [offset, offset+size) to out (waits for the GPU). */
sc_status sc_gpu_buffer_read(const sc_gpu_buffer *buf, size_t offset, size_t size, void *out, sc_error *err);

typedef struct sc_gpu_texture {
    GLuint id;
    int width, height;
    GLenum format; /* sized internal format, e.g. GL_RGBA8, GL_R32F */
} sc_gpu_texture;

/* A 2D texture with one level and nearest filtering (the render targets are read with texelFetch). */
sc_status sc_gpu_texture_create(sc_gpu_texture *tex, int width, int height, GLenum format, sc_error *err);
void sc_gpu_texture_destroy(sc_gpu_texture *tex);
/* Reads the whole level 0 as (format, type) into out of `size` bytes, rows bottom-up (GL order). */
sc_status sc_gpu_texture_read(const sc_gpu_texture *tex, GLenum format, GLenum type, size_t size, void *out,
                              sc_error *err);

#endif
