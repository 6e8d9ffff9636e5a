#include "render/composite.h"

#include "core/error.h"
#include "gpu/gl_error.h"

#include <string.h>

sc_status sc_composite_create(sc_composite *c, const sc_abuffer *ab, sc_error *err)
{
    memset(c, 0, sizeof *c);
    sc_shader_define defines[SC_ABUFFER_DEFINE_COUNT + 1];
    sc_abuffer_defines(ab, defines);
    sc_status st = SC_OK;
    for (int k = 0; k < 2 && st == SC_OK; ++k) {
        defines[SC_ABUFFER_DEFINE_COUNT] =
            (sc_shader_define){.name = "SC_COMPOSITE_ABUFFER", .value = k ? "0" : "1"};
        st = sc_shader_program_create(
            &(sc_program_desc){.vertex = "render/fullscreen.glsl",
                               .fragment = "render/composite.glsl",
                               .compose = {.defines = defines, .define_count = SC_ABUFFER_DEFINE_COUNT + 1}},
            k ? &c->program_opaque : &c->program, err);
    }
    if (st != SC_OK) {
        sc_composite_destroy(c);
        return st;
    }
    glCreateVertexArrays(1, &c->vao);
    return SC_OK;
}

void sc_composite_destroy(sc_composite *c)
{
    if (!c)
        return;
    if (c->program)
        glDeleteProgram(c->program);
    if (c->program_opaque)
        glDeleteProgram(c->program_opaque);
    if (c->vao)
        glDeleteVertexArrays(1, &c->vao);
    memset(c, 0, sizeof *c);
}

/* Inverse of the camera's perspective projection, column-major for GL. The projection has five
 * entries (row-major a, b, c, d at [0], [5], [10], [11], -1 at [14]), so the inverse is closed-form:
 * x/a, y/b, z_eye = -w, w_eye = (z + c w) / d. */
static void inverse_projection(const sc_camera *camera, float inv[16])
{
    double p[16];
    sc_camera_projection_matrix(camera, p);
    for (int i = 0; i < 16; ++i)
        inv[i] = 0.0f;
    inv[0] = (float)(1.0 / p[0]);
    inv[5] = (float)(1.0 / p[5]);
    inv[11] = (float)(1.0 / p[11]); /* column 2, row 3 */
    inv[14] = -1.0f;                /* column 3, row 2 */
    inv[15] = (float)(p[10] / p[11]);
}

sc_status sc_composite_run(const sc_composite *c, const sc_gbuffer *gb, const sc_abuffer *ab, bool lists,
                           const sc_camera *camera, sc_shading shading, const float background[3],
                           const sc_light_grid *lights, sc_tonemap tonemap, float exposure, sc_error *err)
{
    /* The geometry pass wrote the A-buffer with SSBO stores and the G-buffer as render targets. */
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    const GLuint p = lists ? c->program : c->program_opaque;
    glUseProgram(p);
    float inv[16];
    inverse_projection(camera, inv);
    glUniformMatrix4fv(glGetUniformLocation(p, "sc_inverse_projection"), 1, GL_FALSE, inv);
    glUniform2f(glGetUniformLocation(p, "sc_viewport"), (float)gb->width, (float)gb->height);
    glUniform3fv(glGetUniformLocation(p, "sc_background"), 1, background);
    glUniform1i(glGetUniformLocation(p, "sc_unlit"), shading == SC_SHADING_UNLIT);
    sc_light_grid_bind(lights, p);
    glUniform1i(glGetUniformLocation(p, "sc_tonemap"), (int)tonemap);
    glUniform1f(glGetUniformLocation(p, "sc_exposure"), exposure);
    sc_gbuffer_bind_textures(gb, 0);
    sc_abuffer_bind(ab);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindVertexArray(c->vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    return sc_gl_check("composite", err);
}
