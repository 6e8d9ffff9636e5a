#include "render/outline.h"

#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"
#include "render/shading.h"

#include <string.h>

sc_status sc_outline_create(sc_outline *o, sc_error *err)
{
    memset(o, 0, sizeof *o);
    sc_status st = sc_shader_program_create(
        &(sc_program_desc){.vertex = "render/fullscreen.glsl", .fragment = "render/outline.glsl"},
        &o->program, err);
    if (st != SC_OK)
        return st;
    glCreateVertexArrays(1, &o->vao);
    return SC_OK;
}

void sc_outline_destroy(sc_outline *o)
{
    if (!o)
        return;
    if (o->program)
        glDeleteProgram(o->program);
    if (o->vao)
        glDeleteVertexArrays(1, &o->vao);
    memset(o, 0, sizeof *o);
}

sc_status sc_outline_run(const sc_outline *o, const sc_gpu_texture *source, const sc_gbuffer *gb,
                         const float color[3], sc_error *err)
{
    glUseProgram(o->program);
    const float encoded[3] = {(float)sc_srgb_encode(color[0]), (float)sc_srgb_encode(color[1]),
                              (float)sc_srgb_encode(color[2])};
    glUniform3fv(glGetUniformLocation(o->program, "sc_outline_color"), 1, encoded);
    glBindTextureUnit(0, source->id);
    glBindTextureUnit(1, gb->channels[SC_GBUFFER_DEPTH].id);
    glBindTextureUnit(2, gb->channels[SC_GBUFFER_IDS].id);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindVertexArray(o->vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    return sc_gl_check("outline", err);
}

/* Whether neighbour q of covered pixel p (object, face, depth) puts p on the line. */
static int marks(const int *object, const int *face, const float *depth, int p, int q)
{
    if (object[q] == object[p] && face[q] == face[p])
        return 0;
    return object[q] <= 0 || depth[q] >= depth[p];
}

void sc_outline_reference(const int *object, const int *face, const float *depth, int w, int h, uint8_t *mask)
{
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int p = y * w + x;
            mask[p] = object[p] > 0 && ((x > 0 && marks(object, face, depth, p, p - 1)) ||
                                        (x + 1 < w && marks(object, face, depth, p, p + 1)) ||
                                        (y > 0 && marks(object, face, depth, p, p - w)) ||
                                        (y + 1 < h && marks(object, face, depth, p, p + w)));
        }
}
