#include "render/downsample.h"

#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <string.h>

sc_status sc_downsample_create(sc_downsample *ds, sc_error *err)
{
    memset(ds, 0, sizeof *ds);
    sc_status st = sc_shader_program_create(
        &(sc_program_desc){.vertex = "render/fullscreen.glsl", .fragment = "render/downsample.frag.glsl"},
        &ds->program, err);
    if (st != SC_OK)
        return st;
    glCreateVertexArrays(1, &ds->vao);
    return SC_OK;
}

void sc_downsample_destroy(sc_downsample *ds)
{
    if (!ds)
        return;
    if (ds->program)
        glDeleteProgram(ds->program);
    if (ds->vao)
        glDeleteVertexArrays(1, &ds->vao);
    memset(ds, 0, sizeof *ds);
}

sc_status sc_downsample_run(const sc_downsample *ds, const sc_gpu_texture *source, int k, sc_error *err)
{
    glUseProgram(ds->program);
    glUniform1i(glGetUniformLocation(ds->program, "u_k"), k);
    glBindTextureUnit(0, source->id);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindVertexArray(ds->vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    return sc_gl_check("SSAA downsample", err);
}
