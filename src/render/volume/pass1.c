#include "render/volume/pass1.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <epoxy/gl.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct sc_hull_mesh {
    GLuint vao;
    sc_gpu_buffer vertices, indices, face_ids;
    uint32_t face_count;
    uint32_t *face_id;           /* ascending */
    uint32_t *first, *tri_count; /* triangle range of each face in the grouped index buffer */
};

struct sc_pass1 {
    GLuint program;
    GLint loc_model_view, loc_mvp;
};

typedef struct tri_key {
    uint32_t face, tri;
} tri_key;

static int cmp_tri(const void *a, const void *b)
{
    const tri_key *x = a, *y = b;
    if (x->face != y->face)
        return x->face < y->face ? -1 : 1;
    return x->tri < y->tri ? -1 : x->tri > y->tri;
}

static sc_status validate(const sc_hull_mesh_desc *d, sc_error *err)
{
    if (!d->positions || !d->guesses || !d->indices || !d->triangle_face || !d->vertex_count ||
        !d->triangle_count || d->vertex_count > (1u << 28) || d->triangle_count > (1u << 28))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "hull mesh with %u vertices, %u triangles is invalid", d->vertex_count,
                            d->triangle_count);
    for (uint32_t v = 0; v < d->vertex_count; ++v)
        for (int k = 0; k < 3; ++k)
            if (!isfinite(d->positions[3 * v + k]) || !isfinite(d->guesses[3 * v + k]))
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, (int)v, "hull vertex %u is not finite", v);
    for (uint32_t t = 0; t < d->triangle_count; ++t) {
        if (d->triangle_face[t] > SC_ILIST_MAX_FACE)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, (int)t, "triangle %u: face id %u too large", t,
                                d->triangle_face[t]);
        for (int k = 0; k < 3; ++k)
            if (d->indices[3 * t + k] >= d->vertex_count)
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, (int)t,
                                    "triangle %u: vertex %u out of range", t, d->indices[3 * t + k]);
    }
    return SC_OK;
}

sc_status sc_hull_mesh_create(const sc_hull_mesh_desc *d, sc_hull_mesh **out, sc_error *err)
{
    *out = NULL;
    sc_status st = validate(d, err);
    if (st != SC_OK)
        return st;
    uint32_t nt = d->triangle_count, nv = d->vertex_count;
    sc_hull_mesh *m = sc_calloc(1, sizeof *m);
    tri_key *keys = sc_calloc(nt, sizeof *keys);
    uint32_t *idx = sc_calloc((size_t)nt * 3, sizeof *idx);
    float *vtx = sc_calloc((size_t)nv * 6, sizeof *vtx);
    if (m) {
        m->face_id = sc_calloc(nt, sizeof *m->face_id);
        m->first = sc_calloc(nt, sizeof *m->first);
        m->tri_count = sc_calloc(nt, sizeof *m->tri_count);
    }
    if (!m || !keys || !idx || !vtx || !m->face_id || !m->first || !m->tri_count) {
        st =
            sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a hull mesh of %u triangles", nt);
        goto done;
    }
    for (uint32_t t = 0; t < nt; ++t)
        keys[t] = (tri_key){d->triangle_face[t], t};
    qsort(keys, nt, sizeof *keys, cmp_tri);
    for (uint32_t t = 0; t < nt; ++t) {
        memcpy(&idx[3 * t], &d->indices[3 * keys[t].tri], 3 * sizeof *idx);
        if (t == 0 || keys[t].face != keys[t - 1].face) {
            m->face_id[m->face_count] = keys[t].face;
            m->first[m->face_count++] = t;
        }
        m->tri_count[m->face_count - 1]++;
    }
    for (uint32_t v = 0; v < nv; ++v) {
        memcpy(&vtx[6 * v], &d->positions[3 * v], 3 * sizeof(float));
        memcpy(&vtx[6 * v + 3], &d->guesses[3 * v], 3 * sizeof(float));
    }
    st = sc_gpu_buffer_create(&m->vertices, (size_t)nv * 6 * sizeof(float), vtx, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&m->indices, (size_t)nt * 3 * sizeof(uint32_t), idx, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&m->face_ids, (size_t)m->face_count * sizeof(uint32_t), m->face_id, err);
    if (st != SC_OK)
        goto done;
    glCreateVertexArrays(1, &m->vao);
    glVertexArrayVertexBuffer(m->vao, 0, m->vertices.id, 0, 6 * sizeof(float));
    glVertexArrayVertexBuffer(m->vao, 1, m->face_ids.id, 0, sizeof(uint32_t));
    glVertexArrayBindingDivisor(m->vao, 1, 1);
    glVertexArrayElementBuffer(m->vao, m->indices.id);
    for (GLuint a = 0; a < 3; ++a)
        glEnableVertexArrayAttrib(m->vao, a);
    glVertexArrayAttribFormat(m->vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribFormat(m->vao, 1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float));
    glVertexArrayAttribIFormat(m->vao, 2, 1, GL_UNSIGNED_INT, 0);
    glVertexArrayAttribBinding(m->vao, 0, 0);
    glVertexArrayAttribBinding(m->vao, 1, 0);
    glVertexArrayAttribBinding(m->vao, 2, 1);
    st = sc_gl_check("hull mesh upload", err);
done:
    free(keys);
    free(idx);
    free(vtx);
    if (st != SC_OK)
        sc_hull_mesh_destroy(m);
    else
        *out = m;
    return st;
}

void sc_hull_mesh_destroy(sc_hull_mesh *m)
{
    if (!m)
        return;
    if (m->vao)
        glDeleteVertexArrays(1, &m->vao);
    sc_gpu_buffer_destroy(&m->vertices);
    sc_gpu_buffer_destroy(&m->indices);
    sc_gpu_buffer_destroy(&m->face_ids);
    free(m->face_id);
    free(m->first);
    free(m->tri_count);
    free(m);
}

sc_status sc_pass1_create(sc_pass1 **out, sc_error *err)
{
    *out = NULL;
    sc_pass1 *p = sc_calloc(1, sizeof *p);
    if (!p)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for pass 1");
    sc_status st = sc_shader_program_create(&(sc_program_desc){.vertex = "volume/pass1_hulls.vert.glsl",
                                                               .fragment = "volume/pass1_hulls.frag.glsl"},
                                            &p->program, err);
    if (st != SC_OK) {
        free(p);
        return st;
    }
    p->loc_model_view = glGetUniformLocation(p->program, "u_model_view");
    p->loc_mvp = glGetUniformLocation(p->program, "u_mvp");
    *out = p;
    return SC_OK;
}

void sc_pass1_destroy(sc_pass1 *p)
{
    if (!p)
        return;
    glDeleteProgram(p->program);
    free(p);
}

typedef struct draw_cmd {
    GLuint count, instance_count, first_index;
    GLint base_vertex;
    GLuint base_instance;
} draw_cmd;

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

sc_status sc_pass1_draw(sc_pass1 *p, const sc_hull_mesh *m, const uint32_t *faces, uint32_t face_count,
                        const float model_view[16], const float mvp[16], sc_ilist *list, sc_error *err)
{
    if (face_count == 0)
        return SC_OK;
    draw_cmd *cmd = sc_calloc(face_count, sizeof *cmd);
    if (!cmd)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %u face draws", face_count);
    /* One indirect command per face; baseInstance picks its id from the instanced attribute. */
    for (uint32_t i = 0; i < face_count; ++i) {
        const uint32_t *hit = bsearch(&faces[i], m->face_id, m->face_count, sizeof *m->face_id, cmp_u32);
        if (!hit) {
            free(cmd);
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, (int)faces[i], "face %u has no hull", faces[i]);
        }
        uint32_t f = (uint32_t)(hit - m->face_id);
        cmd[i] = (draw_cmd){3 * m->tri_count[f], 1, 3 * m->first[f], 0, f};
    }
    sc_gpu_buffer indirect;
    sc_status st = sc_gpu_buffer_create(&indirect, face_count * sizeof *cmd, cmd, err);
    free(cmd);
    if (st != SC_OK)
        return st;
    int w, h;
    sc_ilist_size(list, &w, &h);
    /* A framebuffer without attachments: the fragments only write the SSBOs. */
    GLuint fbo;
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferParameteri(fbo, GL_FRAMEBUFFER_DEFAULT_WIDTH, w);
    glNamedFramebufferParameteri(fbo, GL_FRAMEBUFFER_DEFAULT_HEIGHT, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_MULTISAMPLE);
    glFrontFace(GL_CCW);
    glUseProgram(p->program);
    glProgramUniformMatrix4fv(p->program, p->loc_model_view, 1, GL_FALSE, model_view);
    glProgramUniformMatrix4fv(p->program, p->loc_mvp, 1, GL_FALSE, mvp);
    sc_ilist_bind(list, p->program);
    glBindVertexArray(m->vao);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, indirect.id);
    glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT, NULL, (GLsizei)face_count, 0);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
    glBindVertexArray(0);
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    sc_gpu_buffer_destroy(&indirect);
    return sc_gl_check("pass 1 hull rasterisation", err);
}

sc_status sc_pass1_build(sc_pass1 *p, const sc_hull_mesh *m, const uint32_t *faces, uint32_t face_count,
                         const float model_view[16], const float mvp[16], sc_ilist *list,
                         sc_ilist_stats *stats, int *reruns, sc_error *err)
{
    if (reruns)
        *reruns = 0;
    for (int attempt = 0; attempt < 3; ++attempt) {
        sc_ilist_clear(list);
        sc_status st = sc_pass1_draw(p, m, faces, face_count, model_view, mvp, list, err);
        bool overflowed = false;
        if (st == SC_OK)
            st = sc_ilist_finish(list, stats, &overflowed, err);
        if (st != SC_OK || !overflowed)
            return st;
        if (reruns)
            ++*reruns;
    }
    return sc_error_set(err, SC_ERR_BUDGET, NULL, 0, -1, "interval lists still overflow after growing twice");
}
