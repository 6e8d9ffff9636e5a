#include "render/warp/raycast_gpu.h"

#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <stdlib.h>
#include <string.h>

/* SSBO bindings of shaders/warp/raycast.comp.glsl. */
enum { BINDING_FIRST = 13, BINDING_FRAGS, BINDING_RANGE, BINDING_TARGET_RGBA, BINDING_TARGET_W };

/* std430 warp_fragment of the shader. */
typedef struct gpu_fragment {
    float w, extent, rgb[3], alpha;
} gpu_fragment;

static void set_layout_uniforms(const sc_raycast_gpu *g)
{
    const GLuint p = g->program;
    for (int l = 0; l < SC_WARP_LEVELS; ++l) {
        char name[32];
        snprintf(name, sizeof name, "u_offset[%d]", l);
        glUniform1i(glGetUniformLocation(p, name), (int)g->layout.offset[l]);
        snprintf(name, sizeof name, "u_dims[%d]", l);
        glUniform2i(glGetUniformLocation(p, name), g->layout.level_w[l], g->layout.level_h[l]);
    }
    glUniform2i(glGetUniformLocation(p, "u_size"), g->layout.width, g->layout.height);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_FIRST, g->first.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_FRAGS, g->frags_buf.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_RANGE, g->range.id);
}

/* The fragments as the shader reads them; NULL when out of memory. */
static gpu_fragment *pack(const sc_warp_fragments *f)
{
    gpu_fragment *packed = malloc((f->count ? f->count : 1) * sizeof *packed);
    for (size_t i = 0; packed && i < f->count; ++i) {
        const sc_warp_fragment *a = &f->frags[i];
        packed[i] = (gpu_fragment){a->w, a->extent, {a->rgb[0], a->rgb[1], a->rgb[2]}, a->alpha};
    }
    return packed;
}

sc_status sc_raycast_gpu_upload_colours(sc_raycast_gpu *g, sc_error *err)
{
    if (!g->frags->count)
        return SC_OK;
    gpu_fragment *packed = pack(g->frags);
    sc_status st = packed
                       ? sc_gpu_buffer_upload(&g->frags_buf, 0, sizeof *packed * g->frags->count, packed, err)
                       : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the GPU ray caster");
    free(packed);
    return st;
}

sc_status sc_raycast_gpu_create(sc_raycast_gpu *g, const sc_warp_fragments *f, sc_error *err)
{
    memset(g, 0, sizeof *g);
    g->frags = f;
    const size_t pixels = (size_t)f->width * (size_t)f->height, n = f->count ? f->count : 1;
    gpu_fragment *packed = pack(f);
    /* the layout only: sizes and offsets, a zero tree to be overwritten by the read-back */
    sc_warp_fragments empty = {
        .width = f->width, .height = f->height, .first = calloc(pixels + 1, sizeof(uint32_t))};
    sc_status st = packed && empty.first && !sc_minmax_tree_build(&empty, &g->layout)
                       ? SC_OK
                       : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the GPU ray caster");
    free(empty.first);
    if (st == SC_OK)
        st = sc_shader_program_create(&(sc_program_desc){.compute = "warp/raycast.comp.glsl"}, &g->program,
                                      err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&g->first, sizeof(uint32_t) * (pixels + 1), f->first, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&g->frags_buf, sizeof(gpu_fragment) * n, packed, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&g->range, 2 * sizeof(float) * g->layout.count, NULL, err);
    free(packed);
    if (st != SC_OK)
        return sc_raycast_gpu_destroy(g), st;
    glUseProgram(g->program);
    set_layout_uniforms(g);
    glUniform1i(glGetUniformLocation(g->program, "u_stage"), 0);
    glDispatchCompute((GLuint)(f->width + 7) / 8, (GLuint)(f->height + 7) / 8, 1);
    glUniform1i(glGetUniformLocation(g->program, "u_stage"), 1);
    for (int l = 1; l < SC_WARP_LEVELS; ++l) {
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glUniform1i(glGetUniformLocation(g->program, "u_level"), l);
        glDispatchCompute((GLuint)(g->layout.level_w[l] + 7) / 8, (GLuint)(g->layout.level_h[l] + 7) / 8, 1);
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    /* the rays' start: the top level's largest hi, read back once per source */
    const size_t top = g->layout.offset[SC_WARP_TILE_LEVEL];
    st = sc_gpu_buffer_read(&g->range, 2 * sizeof(float) * top, 2 * sizeof(float) * (g->layout.count - top),
                            g->layout.range + 2 * top, err);
    if (st == SC_OK)
        g->front = sc_minmax_tree_front(&g->layout);
    if (st == SC_OK)
        st = sc_gl_check("warp min-max quadtree", err);
    if (st != SC_OK)
        sc_raycast_gpu_destroy(g);
    return st;
}

void sc_raycast_gpu_destroy(sc_raycast_gpu *g)
{
    if (!g)
        return;
    if (g->program)
        glDeleteProgram(g->program);
    sc_gpu_buffer_destroy(&g->first);
    sc_gpu_buffer_destroy(&g->frags_buf);
    sc_gpu_buffer_destroy(&g->range);
    sc_gpu_buffer_destroy(&g->target_rgba);
    sc_gpu_buffer_destroy(&g->target_w);
    sc_minmax_tree_free(&g->layout);
    memset(g, 0, sizeof *g);
}

sc_status sc_raycast_gpu_read_tree(sc_raycast_gpu *g, sc_error *err)
{
    return sc_gpu_buffer_read(&g->range, 0, 2 * sizeof(float) * g->layout.count, g->layout.range, err);
}

sc_status sc_raycast_gpu_run(sc_raycast_gpu *g, const float inv[16], sc_warp_target *dst, sc_error *err)
{
    const size_t n = (size_t)dst->width * (size_t)dst->height;
    sc_status st = SC_OK;
    if (g->target_rgba.size != 4 * n) {
        sc_gpu_buffer_destroy(&g->target_rgba);
        sc_gpu_buffer_destroy(&g->target_w);
        st = sc_gpu_buffer_create(&g->target_rgba, 4 * n, NULL, err);
        if (st == SC_OK)
            st = sc_gpu_buffer_create(&g->target_w, sizeof(float) * n, NULL, err);
    }
    if (st == SC_OK)
        st = sc_gpu_buffer_upload(&g->target_rgba, 0, 4 * n, dst->rgba, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_upload(&g->target_w, 0, sizeof(float) * n, dst->w, err);
    if (st != SC_OK)
        return st;
    const GLuint p = g->program;
    glUseProgram(p);
    set_layout_uniforms(g);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_TARGET_RGBA, g->target_rgba.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_TARGET_W, g->target_w.id);
    glUniform1i(glGetUniformLocation(p, "u_stage"), 2);
    glUniform2i(glGetUniformLocation(p, "u_target"), dst->width, dst->height);
    glUniform1fv(glGetUniformLocation(p, "u_inv"), 16, inv);
    glUniform1f(glGetUniformLocation(p, "u_front"), g->front);
    glUniform1i(glGetUniformLocation(p, "u_early_termination"), g->frags->rule.early_termination);
    glUniform1f(glGetUniformLocation(p, "u_saturation"), g->frags->rule.saturation);
    glDispatchCompute((GLuint)(dst->width + 7) / 8, (GLuint)(dst->height + 7) / 8, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    st = sc_gpu_buffer_read(&g->target_rgba, 0, 4 * n, dst->rgba, err);
    return st == SC_OK ? sc_gl_check("warp ray casting", err) : st;
}
