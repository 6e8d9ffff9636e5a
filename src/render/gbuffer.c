#include "render/gbuffer.h"

#include "core/error.h"
#include "gpu/gl_error.h"

#include <string.h>

static const struct {
    sc_gbuffer_channel_info info;
    GLenum format;
} layout[SC_GBUFFER_CHANNELS] = {
    {{"depth", 1, GL_RED, GL_FLOAT, 4}, GL_R32F},
    {{"normal", 3, GL_RGB, GL_FLOAT, 4}, GL_RGBA16F},
    {{"albedo", 4, GL_RGBA, GL_UNSIGNED_BYTE, 1}, GL_RGBA8},
    {{"material", 2, GL_RG, GL_UNSIGNED_BYTE, 1}, GL_RG8},
    {{"ids", 2, GL_RG_INTEGER, GL_INT, 4}, GL_RG32I},
    {{"uv", 2, GL_RG, GL_FLOAT, 4}, GL_RG32F},
};

sc_gbuffer_channel_info sc_gbuffer_channel_describe(sc_gbuffer_channel channel)
{
    return channel >= 0 && channel < SC_GBUFFER_CHANNELS ? layout[channel].info
                                                         : (sc_gbuffer_channel_info){"?", 0, 0, 0, 0};
}

sc_status sc_gbuffer_create(sc_gbuffer *gb, int width, int height, sc_error *err)
{
    memset(gb, 0, sizeof *gb);
    sc_status st = SC_OK;
    for (int i = 0; i < SC_GBUFFER_CHANNELS && st == SC_OK; ++i)
        st = sc_gpu_texture_create(&gb->channels[i], width, height, layout[i].format, err);
    if (st == SC_OK)
        st = sc_gpu_texture_create(&gb->depth_test, width, height, GL_DEPTH_COMPONENT32F, err);
    if (st != SC_OK) {
        sc_gbuffer_destroy(gb);
        return st;
    }
    gb->width = width, gb->height = height;
    glCreateFramebuffers(1, &gb->fbo);
    GLenum draw[SC_GBUFFER_CHANNELS];
    for (int i = 0; i < SC_GBUFFER_CHANNELS; ++i) {
        glNamedFramebufferTexture(gb->fbo, GL_COLOR_ATTACHMENT0 + (GLenum)i, gb->channels[i].id, 0);
        draw[i] = GL_COLOR_ATTACHMENT0 + (GLenum)i;
    }
    glNamedFramebufferTexture(gb->fbo, GL_DEPTH_ATTACHMENT, gb->depth_test.id, 0);
    glNamedFramebufferDrawBuffers(gb->fbo, SC_GBUFFER_CHANNELS, draw);
    GLenum status = glCheckNamedFramebufferStatus(gb->fbo, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        sc_gbuffer_destroy(gb);
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "G-buffer framebuffer incomplete (0x%04x)", status);
    }
    return sc_gl_check("G-buffer creation", err);
}

void sc_gbuffer_destroy(sc_gbuffer *gb)
{
    if (!gb)
        return;
    if (gb->fbo)
        glDeleteFramebuffers(1, &gb->fbo);
    for (int i = 0; i < SC_GBUFFER_CHANNELS; ++i)
        sc_gpu_texture_destroy(&gb->channels[i]);
    sc_gpu_texture_destroy(&gb->depth_test);
    memset(gb, 0, sizeof *gb);
}

void sc_gbuffer_clear(sc_gbuffer *gb)
{
    /* Clears obey scissor and write masks; a renderer may have left either set. */
    glDisable(GL_SCISSOR_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    const GLfloat zero[4] = {0, 0, 0, 0};
    const GLint no_id[4] = {-1, -1, 0, 0};
    for (int i = 0; i < SC_GBUFFER_CHANNELS; ++i)
        if (i == SC_GBUFFER_IDS)
            glClearNamedFramebufferiv(gb->fbo, GL_COLOR, i, no_id);
        else
            glClearNamedFramebufferfv(gb->fbo, GL_COLOR, i, zero);
    const GLfloat far_depth = 1.0f;
    glClearNamedFramebufferfv(gb->fbo, GL_DEPTH, 0, &far_depth);
}

void sc_gbuffer_bind(const sc_gbuffer *gb)
{
    glBindFramebuffer(GL_FRAMEBUFFER, gb->fbo);
    glViewport(0, 0, gb->width, gb->height);
}

sc_status sc_gbuffer_read(const sc_gbuffer *gb, sc_gbuffer_channel channel, void *out, size_t size,
                          sc_error *err)
{
    if (channel < 0 || channel >= SC_GBUFFER_CHANNELS)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no G-buffer channel %d", (int)channel);
    const sc_gbuffer_channel_info *info = &layout[channel].info;
    size_t need =
        (size_t)gb->width * (size_t)gb->height * (size_t)info->components * (size_t)info->bytes_per_component;
    if (size < need)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "%s read-back needs %zu bytes, got %zu",
                            info->name, need, size);
    return sc_gpu_texture_read(&gb->channels[channel], info->read_format, info->read_type, size, out, err);
}

void sc_gbuffer_bind_textures(const sc_gbuffer *gb, GLuint first_unit)
{
    for (int i = 0; i < SC_GBUFFER_CHANNELS; ++i)
        glBindTextureUnit(first_unit + (GLuint)i, gb->channels[i].id);
}
