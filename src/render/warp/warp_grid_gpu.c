#include "render/warp/warp_grid_gpu.h"

#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* SSBO bindings of shaders/warp/grid.comp.glsl (14: the quadtree's nodes, as in quadtree.comp.glsl). */
enum { BINDING_NODES = 14, BINDING_LIST, BINDING_COUNTS, BINDING_CELLS, LOCAL_SIZE = 64 };

sc_status sc_warp_grid_gpu_create(sc_warp_grid_gpu *g, const sc_warp_quadtree_gpu *q, sc_error *err)
{
    memset(g, 0, sizeof *g);
    g->width = q->layout.width, g->height = q->layout.height;
    const size_t pixels = (size_t)g->width * (size_t)g->height;
    sc_status st =
        sc_shader_program_create(&(sc_program_desc){.compute = "warp/grid.comp.glsl"}, &g->program, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&g->list, sizeof(uint32_t) * q->layout.count, NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&g->counts, sizeof(uint32_t) * (1 + SC_WARP_LEVELS), NULL, err);
    if (st == SC_OK) /* every cell covers at least one pixel */
        st = sc_gpu_buffer_create(&g->cells, 4 * sizeof(int32_t) * pixels, NULL, err);
    if (st != SC_OK)
        sc_warp_grid_gpu_destroy(g);
    return st;
}

void sc_warp_grid_gpu_destroy(sc_warp_grid_gpu *g)
{
    if (!g)
        return;
    if (g->program)
        glDeleteProgram(g->program);
    sc_gpu_buffer_destroy(&g->list);
    sc_gpu_buffer_destroy(&g->counts);
    sc_gpu_buffer_destroy(&g->cells);
    memset(g, 0, sizeof *g);
}

sc_status sc_warp_grid_gpu_build(sc_warp_grid_gpu *g, const sc_warp_quadtree_gpu *q,
                                 sc_warp_reduction reduction, bool irregular, const sc_warp_params *params,
                                 float tolerance, sc_error *err)
{
    const sc_warp_pyramid *p = &q->layout;
    if (p->width != g->width || p->height != g->height)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "warp grid: a %dx%d quadtree for a %dx%d grid",
                            p->width, p->height, g->width, g->height);
    sc_gpu_buffer_fill_u32(&g->counts, 0);
    const GLuint prog = g->program;
    glUseProgram(prog);
    for (int l = 0; l < SC_WARP_LEVELS; ++l) {
        char name[32];
        snprintf(name, sizeof name, "u_offset[%d]", l);
        glUniform1i(glGetUniformLocation(prog, name), (int)p->offset[l]);
        snprintf(name, sizeof name, "u_dims[%d]", l);
        glUniform2i(glGetUniformLocation(prog, name), p->dims[l][0], p->dims[l][1]);
    }
    glUniform2i(glGetUniformLocation(prog, "u_size"), p->width, p->height);
    glUniform1f(glGetUniformLocation(prog, "u_k"), params->k);
    glUniform1f(glGetUniformLocation(prog, "u_tolerance"), tolerance > 0 ? tolerance : 0.25f);
    glUniform1i(glGetUniformLocation(prog, "u_didyk"), reduction == SC_WARP_REDUCTION_DIDYK);
    glUniform1i(glGetUniformLocation(prog, "u_irregular"), irregular);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_NODES, q->nodes.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_LIST, g->list.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_COUNTS, g->counts.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_CELLS, g->cells.id);
    /* A level's list holds at most all of its nodes: dispatch that many threads, the surplus
     * returns (the counts stay on the GPU, no read-back between iterations). */
    for (int l = SC_WARP_TILE_LEVEL; l >= 1; --l) {
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glUniform1i(glGetUniformLocation(prog, "u_level"), l);
        const size_t nodes = (size_t)p->dims[l][0] * (size_t)p->dims[l][1];
        glDispatchCompute((GLuint)((nodes + LOCAL_SIZE - 1) / LOCAL_SIZE), 1, 1);
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    glFinish();
    return sc_gl_check("warp grid", err);
}

sc_status sc_warp_grid_gpu_read(const sc_warp_grid_gpu *g, sc_warp_grid *grid, sc_error *err)
{
    uint32_t count = 0;
    sc_status st = sc_gpu_buffer_read(&g->counts, 0, sizeof count, &count, err);
    if (st != SC_OK)
        return st;
    if ((size_t)count > (size_t)g->width * (size_t)g->height)
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "warp grid: %u cells for %dx%d pixels", count,
                            g->width, g->height);
    if (count > grid->capacity) {
        sc_warp_cell *c = realloc(grid->cells, sizeof *c * (count ? count : 1));
        if (!c)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %u warp-grid cells",
                                count);
        grid->cells = c, grid->capacity = count;
    }
    grid->count = count;
    return count ? sc_gpu_buffer_read(&g->cells, 0, sizeof *grid->cells * count, grid->cells, err) : SC_OK;
}
