#include "render/material/material_gpu.h"

#include "gpu/gl_error.h"

#include <string.h>

static void upload(sc_material_gpu *g, int i, const sc_material_uniform *u)
{
    if (g->textures[i])
        glDeleteTextures(1, &g->textures[i]);
    glCreateTextures(GL_TEXTURE_2D, 1, &g->textures[i]);
    GLuint t = g->textures[i];
    int levels = 1;
    for (int s = u->width > u->height ? u->width : u->height; s > 1; s >>= 1)
        ++levels;
    glTextureStorage2D(t, levels, GL_RGBA8, u->width, u->height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(t, 0, 0, 0, u->width, u->height, GL_RGBA, GL_UNSIGNED_BYTE, u->pixels);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glGenerateTextureMipmap(t);
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_REPEAT);
    g->revisions[i] = u->revision;
}

sc_status sc_material_gpu_bind(sc_material_gpu *g, const sc_material *m, GLuint p, const sc_camera *cam,
                               int width, int height, sc_error *err)
{
    glUniform2f(glGetUniformLocation(p, "sc_material_viewport"), (float)width, (float)height);
    glUniform1i(glGetUniformLocation(p, "sc_material_orthographic"),
                cam->projection == SC_PROJECTION_ORTHOGRAPHIC);
    /* The view matrix is rigid (rows right, up, back; eye at cam->eye): its inverse is the
     * transpose plus the eye, column-major for GL. */
    double v[16];
    sc_camera_view_matrix(cam, v);
    const float eye_to_world[16] = {(float)v[0],       (float)v[1],       (float)v[2],       0,
                                    (float)v[4],       (float)v[5],       (float)v[6],       0,
                                    (float)v[8],       (float)v[9],       (float)v[10],      0,
                                    (float)cam->eye.x, (float)cam->eye.y, (float)cam->eye.z, 1};
    glUniformMatrix4fv(glGetUniformLocation(p, "sc_material_eye_to_world"), 1, GL_FALSE, eye_to_world);
    int unit = SC_MATERIAL_FIRST_UNIT;
    for (int i = 0; m && i < m->n_uniforms; ++i) {
        const sc_material_uniform *u = &m->uniforms[i];
        const GLint at = glGetUniformLocation(p, u->name);
        const float *v = u->value;
        switch (u->type) {
        case SC_UNIFORM_FLOAT: glUniform1f(at, v[0]); break;
        case SC_UNIFORM_VEC2: glUniform2f(at, v[0], v[1]); break;
        case SC_UNIFORM_VEC3: glUniform3f(at, v[0], v[1], v[2]); break;
        case SC_UNIFORM_VEC4: glUniform4f(at, v[0], v[1], v[2], v[3]); break;
        case SC_UNIFORM_INT: glUniform1i(at, (GLint)v[0]); break;
        case SC_UNIFORM_BOOL: glUniform1i(at, v[0] != 0.0f); break;
        case SC_UNIFORM_SAMPLER2D:
            /* Stored as they are (RGBA8, no sRGB decoding): a texture may hold data such as
             * roughness or opacity; colour textures go through sc_srgb_to_linear(). */
            if (!g->textures[i] || g->revisions[i] != u->revision)
                upload(g, i, u);
            glBindTextureUnit((GLuint)unit, g->textures[i]);
            glUniform1i(at, unit++);
            break;
        }
    }
    return sc_gl_check("material uniforms", err);
}

void sc_material_gpu_destroy(sc_material_gpu *g)
{
    for (int i = 0; i < SC_MATERIAL_MAX_UNIFORMS; ++i)
        if (g->textures[i])
            glDeleteTextures(1, &g->textures[i]);
    memset(g, 0, sizeof *g);
}
