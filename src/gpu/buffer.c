#include "gpu/buffer.h"

#include "core/error.h"
#include "gpu/gl_error.h"

#include <stdint.h>
#include <string.h>

sc_status sc_gpu_buffer_create(sc_gpu_buffer *buf, size_t size, const void *data, sc_error *err)
{
    memset(buf, 0, sizeof *buf);
    if (size == 0 || size > (size_t)PTRDIFF_MAX)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "GPU buffer size %zu is invalid", size);
    glGetError(); /* report only what this call causes */
    glCreateBuffers(1, &buf->id);
    glNamedBufferStorage(buf->id, (GLsizeiptr)size, data, GL_DYNAMIC_STORAGE_BIT);
    if (!data) {
        const GLuint zero = 0;
        glClearNamedBufferData(buf->id, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    }
    sc_status st = sc_gl_check("GPU buffer allocation", err);
    if (st != SC_OK) {
        sc_error_prefix(err, "%zu bytes", size);
        sc_gpu_buffer_destroy(buf);
        return st;
    }
    buf->size = size;
    return SC_OK;
}

void sc_gpu_buffer_destroy(sc_gpu_buffer *buf)
{
    if (buf && buf->id)
        glDeleteBuffers(1, &buf->id);
    if (buf)
        memset(buf, 0, sizeof *buf);
}

static sc_status check_range(const sc_gpu_buffer *buf, size_t offset, size_t size, sc_error *err)
{
    if (!buf->id || offset > buf->size || size > buf->size - offset)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "range [%zu, +%zu) outside GPU buffer of %zu bytes", offset, size, buf->size);
    return SC_OK;
}

sc_status sc_gpu_buffer_upload(sc_gpu_buffer *buf, size_t offset, size_t size, const void *data,
                               sc_error *err)
{
    sc_status st = check_range(buf, offset, size, err);
    if (st == SC_OK && size)
        glNamedBufferSubData(buf->id, (GLintptr)offset, (GLsizeiptr)size, data);
    return st;
}

void sc_gpu_buffer_fill_u32(sc_gpu_buffer *buf, unsigned word)
{
    if (buf->id)
        glClearNamedBufferData(buf->id, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &word);
}

sc_status sc_gpu_buffer_read(const sc_gpu_buffer *buf, size_t offset, size_t size, void *out, sc_error *err)
{
    sc_status st = check_range(buf, offset, size, err);
    if (st != SC_OK || !size)
        return st;
    /* Shader writes become visible to the read only after this barrier. */
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    glGetNamedBufferSubData(buf->id, (GLintptr)offset, (GLsizeiptr)size, out);
    return sc_gl_check("GPU buffer read", err);
}

sc_status sc_gpu_texture_create(sc_gpu_texture *tex, int width, int height, GLenum format, sc_error *err)
{
    memset(tex, 0, sizeof *tex);
    GLint max = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max);
    if (width <= 0 || height <= 0 || width > max || height > max)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "texture size %d x %d outside 1..%d", width,
                            height, max);
    glGetError();
    glCreateTextures(GL_TEXTURE_2D, 1, &tex->id);
    glTextureStorage2D(tex->id, 1, format, width, height);
    glTextureParameteri(tex->id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex->id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTextureParameteri(tex->id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(tex->id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    sc_status st = sc_gl_check("texture allocation", err);
    if (st != SC_OK) {
        sc_gpu_texture_destroy(tex);
        return st;
    }
    tex->width = width, tex->height = height, tex->format = format;
    return SC_OK;
}

void sc_gpu_texture_destroy(sc_gpu_texture *tex)
{
    if (tex && tex->id)
        glDeleteTextures(1, &tex->id);
    if (tex)
        memset(tex, 0, sizeof *tex);
}

sc_status sc_gpu_texture_read(const sc_gpu_texture *tex, GLenum format, GLenum type, size_t size, void *out,
                              sc_error *err)
{
    if (!tex->id)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "reading an empty texture");
    glGetError();
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTextureImage(tex->id, 0, format, type, (GLsizei)size, out);
    return sc_gl_check("texture read-back", err);
}
