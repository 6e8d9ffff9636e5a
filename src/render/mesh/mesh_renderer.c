#include "render/mesh/mesh_renderer.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"
#include "render/material/material_splice.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* SSBO bindings after the A-buffer's 0..2; the shaders get them as defines. */
#define BINDING_POSITIONS 3
#define BINDING_INDICES   4
#define BINDING_NORMALS   5
#define BINDING_UVS       6
#define STR_(x)           #x
#define STR(x)            STR_(x)

struct sc_mesh_renderer {
    sc_mesh_renderer_desc desc;
    size_t triangles;
    double origin[3];                               /* uploaded positions are relative to this */
    sc_gpu_buffer positions, indices, normals, uvs; /* normals, uvs: id 0 when the mesh has none */
    GLuint program, vao;
    GLuint program_speculative; /* opaque-speculative twin (frame.c); 0 = none */
    sc_material_gpu material;
    bool transparent;           /* compiled with the A-buffer path */
    sc_program_cache *programs; /* program comes from (and goes back to) the frame's cache */
};

static bool all_zero(const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; ++i)
        if (b[i])
            return false;
    return true;
}

sc_status sc_mesh_renderer_create(const sc_frame *frame, const sc_mesh *mesh,
                                  const sc_mesh_renderer_desc *desc, sc_mesh_renderer **out, sc_error *err)
{
    *out = NULL;
    if (!mesh->triangle_count || !mesh->vertex_count)
        return sc_error_set(err, SC_ERR_INVALID, mesh->source, 0, -1, "empty mesh");
    if (3 * mesh->triangle_count > INT32_MAX)
        return sc_error_set(err, SC_ERR_UNSUPPORTED, mesh->source, 0, -1,
                            "%zu triangles exceed one draw call", mesh->triangle_count);
    sc_status st = sc_mesh_validate(mesh, err);
    if (st != SC_OK)
        return st;
    sc_mesh_renderer *r = sc_calloc(1, sizeof *r);
    if (!r)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a mesh renderer");
    r->desc = desc ? *desc : (sc_mesh_renderer_desc){0};
    if (all_zero(&r->desc.material, sizeof r->desc.material))
        r->desc.material = sc_constant_material_default();
    r->triangles = mesh->triangle_count;
    float *local = sc_calloc(3 * mesh->vertex_count, sizeof(float));
    if (!local) {
        sc_mesh_renderer_destroy(r);
        return sc_error_set(err, SC_ERR_NOMEM, mesh->source, 0, -1, "out of memory uploading the mesh");
    }
    for (int k = 0; k < 3; ++k) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < mesh->vertex_count; ++i)
            lo = fmin(lo, mesh->positions[3 * i + (size_t)k]),
            hi = fmax(hi, mesh->positions[3 * i + (size_t)k]);
        r->origin[k] = 0.5 * (lo + hi);
        for (size_t i = 0; i < mesh->vertex_count; ++i)
            local[3 * i + (size_t)k] = (float)(mesh->positions[3 * i + (size_t)k] - r->origin[k]);
    }
    st = sc_gpu_buffer_create(&r->positions, 3 * mesh->vertex_count * sizeof(float), local, err);
    free(local);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->indices, 3 * mesh->triangle_count * sizeof(uint32_t), mesh->indices,
                                  err);
    if (st == SC_OK && mesh->normals)
        st = sc_gpu_buffer_create(&r->normals, 3 * mesh->vertex_count * sizeof(float), mesh->normals, err);
    if (st == SC_OK && mesh->uvs)
        st = sc_gpu_buffer_create(&r->uvs, 2 * mesh->vertex_count * sizeof(float), mesh->uvs, err);
    if (st == SC_OK) {
        sc_material_splice splice;
        st = sc_material_splice_build(
            &(sc_material_splice_desc){.constant = &r->desc.material, .program = r->desc.program}, &splice,
            err);
        if (st == SC_OK) {
            enum { OWN = 6, N = SC_ABUFFER_DEFINE_COUNT + OWN + SC_MATERIAL_DEFINE_COUNT };
            sc_shader_define defines[N] = {
                [SC_ABUFFER_DEFINE_COUNT] = {"SC_MESH_BINDING_POSITIONS", STR(BINDING_POSITIONS)},
                {"SC_MESH_BINDING_INDICES", STR(BINDING_INDICES)},
                {"SC_MESH_BINDING_NORMALS", STR(BINDING_NORMALS)},
                {"SC_MESH_BINDING_UVS", STR(BINDING_UVS)},
                {"SC_MESH_HAS_NORMALS", mesh->normals ? "1" : "0"},
                {"SC_MESH_HAS_UVS", mesh->uvs ? "1" : "0"}};
            sc_frame_shader_defines(frame, defines);
            memcpy(defines + SC_ABUFFER_DEFINE_COUNT + OWN, splice.defines, sizeof splice.defines);
            sc_program_desc pd = {.vertex = "mesh/vertex.glsl",
                                  .fragment = "mesh/fragment.glsl",
                                  .compose = {.defines = defines, .define_count = N}};
            sc_material_splice_compose(&splice, &pd.compose);
            r->programs = sc_frame_program_cache(frame);
            st = sc_program_cache_get(r->programs, &pd, &r->program, err);
            r->transparent = splice.transparent;
            if (st == SC_OK && splice.speculative) {
                sc_material_splice_speculate(&splice);
                memcpy(defines + SC_ABUFFER_DEFINE_COUNT + OWN, splice.defines, sizeof splice.defines);
                st = sc_program_cache_get(r->programs, &pd, &r->program_speculative, err);
            }
            sc_material_splice_free(&splice);
        }
    }
    if (st != SC_OK) {
        sc_mesh_renderer_destroy(r);
        return st;
    }
    glCreateVertexArrays(1, &r->vao);
    *out = r;
    return SC_OK;
}

void sc_mesh_renderer_destroy(sc_mesh_renderer *r)
{
    if (!r)
        return;
    sc_gpu_buffer_destroy(&r->positions);
    sc_gpu_buffer_destroy(&r->indices);
    sc_gpu_buffer_destroy(&r->normals);
    sc_gpu_buffer_destroy(&r->uvs);
    sc_material_gpu_destroy(&r->material);
    if (r->program)
        sc_program_cache_release(r->programs, r->program);
    if (r->program_speculative)
        sc_program_cache_release(r->programs, r->program_speculative);
    if (r->vao)
        glDeleteVertexArrays(1, &r->vao);
    free(r);
}

GLuint sc_mesh_renderer_program(const sc_mesh_renderer *r)
{
    return r->program;
}

bool sc_mesh_renderer_transparent(const sc_mesh_renderer *r)
{
    return r->transparent;
}

bool sc_mesh_renderer_speculative(const sc_mesh_renderer *r)
{
    return r->program_speculative != 0;
}

sc_status sc_mesh_renderer_add_to_frame(sc_mesh_renderer *r, sc_frame *frame, sc_error *err)
{
    if (r->program_speculative)
        return sc_frame_add_speculative_geometry(frame, sc_mesh_renderer_draw, r, err);
    return (r->transparent ? sc_frame_add_geometry
                           : sc_frame_add_opaque_geometry)(frame, sc_mesh_renderer_draw, r, err);
}

sc_status sc_mesh_renderer_draw(void *renderer, const sc_frame *frame, sc_error *err)
{
    sc_mesh_renderer *r = renderer;
    const sc_camera *cam = sc_frame_camera(frame);
    float model_view[16], mvp[16], projection[16];
    sc_camera_gl_matrices(cam, r->origin, model_view, mvp);
    sc_camera_gl_projection(cam, projection);
    const GLuint p =
        r->program_speculative && sc_frame_speculating(frame) ? r->program_speculative : r->program;
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "sc_model_view"), 1, GL_FALSE, model_view);
    glUniformMatrix4fv(glGetUniformLocation(p, "sc_mvp"), 1, GL_FALSE, mvp);
    glUniform1i(glGetUniformLocation(p, "sc_mesh_object_id"), r->desc.object_id);
    glUniformMatrix4fv(glGetUniformLocation(p, "sc_projection"), 1, GL_FALSE, projection);
    sc_constant_material_apply(&r->desc.material, p);
    sc_status st = sc_material_gpu_bind(&r->material, r->desc.program, p, cam, cam->width, cam->height, err);
    if (st != SC_OK)
        return st;
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_POSITIONS, r->positions.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_INDICES, r->indices.id);
    if (r->normals.id)
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_NORMALS, r->normals.id);
    if (r->uvs.id)
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_UVS, r->uvs.id);
    glBindVertexArray(r->vao);
    glDrawArrays(GL_TRIANGLES, 0, (GLsizei)(3 * r->triangles));
    glBindVertexArray(0);
    return sc_gl_check("mesh draw", err);
}
