#include "render/warp/quadtree_gpu.h"

#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <string.h>

/* SSBO bindings of shaders/warp/quadtree.comp.glsl. */
enum { BINDING_W = 13, BINDING_NODES = 14 };

sc_status sc_warp_quadtree_gpu_create(sc_warp_quadtree_gpu *q, int width, int height, sc_error *err)
{
    memset(q, 0, sizeof *q);
    if (sc_warp_pyramid_init(&q->layout, width, height))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a %dx%d quadtree", width,
                            height);
    sc_status st =
        sc_shader_program_create(&(sc_program_desc){.compute = "warp/quadtree.comp.glsl"}, &q->program, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&q->w, sizeof(float) * (size_t)width * (size_t)height, NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&q->nodes, sizeof(sc_warp_node) * q->layout.count, NULL, err);
    if (st != SC_OK)
        sc_warp_quadtree_gpu_destroy(q);
    return st;
}

void sc_warp_quadtree_gpu_destroy(sc_warp_quadtree_gpu *q)
{
    if (!q)
        return;
    if (q->program)
        glDeleteProgram(q->program);
    sc_gpu_buffer_destroy(&q->w);
    sc_gpu_buffer_destroy(&q->nodes);
    sc_warp_pyramid_free(&q->layout);
    memset(q, 0, sizeof *q);
}

sc_status sc_warp_quadtree_gpu_build(sc_warp_quadtree_gpu *q, const float *w, const sc_warp_params *params,
                                     sc_warp_reduction reduction, sc_error *err)
{
    const sc_warp_pyramid *p = &q->layout;
    sc_status st = sc_gpu_buffer_upload(&q->w, 0, q->w.size, w, err);
    if (st != SC_OK)
        return st;
    const GLuint prog = q->program;
    glUseProgram(prog);
    glUniform2i(glGetUniformLocation(prog, "u_size"), p->width, p->height);
    glUniform1f(glGetUniformLocation(prog, "u_k"), params->k);
    glUniform1f(glGetUniformLocation(prog, "u_eps"), sc_warp_epsilon(params));
    glUniform1f(glGetUniformLocation(prog, "u_didyk_range"), sc_warp_didyk_range(params));
    glUniform1i(glGetUniformLocation(prog, "u_reduction"), (int)reduction);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_W, q->w.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_NODES, q->nodes.id);
    glUniform1i(glGetUniformLocation(prog, "u_stage"), 0);
    glDispatchCompute((GLuint)(p->width + 7) / 8, (GLuint)(p->height + 7) / 8, 1);
    glUniform1i(glGetUniformLocation(prog, "u_stage"), 1);
    for (int l = 0; l < SC_WARP_TILE_LEVEL; ++l) {
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glUniform1i(glGetUniformLocation(prog, "u_child_level"), l);
        glUniform2i(glGetUniformLocation(prog, "u_child_dims"), p->dims[l][0], p->dims[l][1]);
        glUniform2i(glGetUniformLocation(prog, "u_parent_dims"), p->dims[l + 1][0], p->dims[l + 1][1]);
        glUniform1i(glGetUniformLocation(prog, "u_child_offset"), (int)p->offset[l]);
        glUniform1i(glGetUniformLocation(prog, "u_parent_offset"), (int)p->offset[l + 1]);
        glDispatchCompute((GLuint)(p->dims[l + 1][0] + 7) / 8, (GLuint)(p->dims[l + 1][1] + 7) / 8, 1);
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    glFinish();
    return sc_gl_check("warp quadtree", err);
}

sc_status sc_warp_quadtree_gpu_read(sc_warp_quadtree_gpu *q, sc_error *err)
{
    return sc_gpu_buffer_read(&q->nodes, 0, sizeof(sc_warp_node) * q->layout.count, q->layout.nodes, err);
}
