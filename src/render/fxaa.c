#include "render/fxaa.h"

#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <string.h>

sc_status sc_fxaa_create(sc_fxaa *fx, sc_error *err)
{
    memset(fx, 0, sizeof *fx);
    sc_status st = sc_shader_program_create(
        &(sc_program_desc){.vertex = "render/fullscreen.glsl", .fragment = "render/fxaa.glsl"}, &fx->program,
        err);
    if (st != SC_OK)
        return st;
    glCreateSamplers(1, &fx->sampler);
    glSamplerParameteri(fx->sampler, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glSamplerParameteri(fx->sampler, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glSamplerParameteri(fx->sampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(fx->sampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glCreateVertexArrays(1, &fx->vao);
    return SC_OK;
}

void sc_fxaa_destroy(sc_fxaa *fx)
{
    if (!fx)
        return;
    if (fx->program)
        glDeleteProgram(fx->program);
    if (fx->sampler)
        glDeleteSamplers(1, &fx->sampler);
    if (fx->vao)
        glDeleteVertexArrays(1, &fx->vao);
    memset(fx, 0, sizeof *fx);
}

sc_status sc_fxaa_run(const sc_fxaa *fx, const sc_gpu_texture *source, sc_error *err)
{
    glUseProgram(fx->program);
    glBindTextureUnit(0, source->id);
    glBindSampler(0, fx->sampler);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindVertexArray(fx->vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glBindSampler(0, 0);
    return sc_gl_check("FXAA", err);
}
