#include "render/light/light_grid.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_SAMPLES = 8 };

sc_status sc_light_grid_create(sc_light_grid *g, const sc_gpu_caps *caps, sc_light_raster mode, int tile,
                               sc_error *err)
{
    memset(g, 0, sizeof *g);
    g->mode = mode == SC_LIGHT_RASTER_AUTO ? caps->light_raster : mode;
    g->layout.tile = tile > 0 ? tile : SC_LIGHT_TILE;
    if (!sc_light_raster_available(caps, g->mode))
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1,
                            "light grid '%s': the driver has neither GL_NV_conservative_raster nor "
                            "GL_INTEL_conservative_rasterization (info --gpu)",
                            sc_light_raster_name(g->mode));
    if (g->mode == SC_LIGHT_RASTER_CONSERVATIVE)
        g->conservative = !strcmp(caps->conservative_raster_ext, "GL_NV_conservative_raster")
                              ? GL_CONSERVATIVE_RASTERIZATION_NV
                              : GL_CONSERVATIVE_RASTERIZATION_INTEL;
    g->samples = g->mode == SC_LIGHT_RASTER_MULTISAMPLE
                     ? (caps->max_samples < MAX_SAMPLES ? caps->max_samples : MAX_SAMPLES)
                     : 1;
    if (g->samples < 1)
        g->samples = 1;
    sc_status st = sc_shader_program_create(&(sc_program_desc){.vertex = "render/light_proxy.vert.glsl",
                                                               .fragment = "render/light_proxy.frag.glsl"},
                                            &g->program_raster, err);
    if (st == SC_OK)
        st = sc_shader_program_create(&(sc_program_desc){.vertex = "render/fullscreen.glsl",
                                                         .fragment = "render/light_fullscreen.frag.glsl"},
                                      &g->program_fullscreen, err);
    if (st != SC_OK) {
        sc_light_grid_destroy(g);
        return st;
    }
    glCreateVertexArrays(1, &g->vao);
    return SC_OK;
}

void sc_light_grid_destroy(sc_light_grid *g)
{
    if (!g)
        return;
    if (g->program_raster)
        glDeleteProgram(g->program_raster);
    if (g->program_fullscreen)
        glDeleteProgram(g->program_fullscreen);
    if (g->fbo)
        glDeleteFramebuffers(1, &g->fbo);
    if (g->rbo)
        glDeleteRenderbuffers(1, &g->rbo);
    if (g->vao)
        glDeleteVertexArrays(1, &g->vao);
    sc_gpu_buffer_destroy(&g->lights);
    sc_gpu_buffer_destroy(&g->grid);
    sc_gpu_buffer_destroy(&g->proxy_buffer);
    free(g->visible_index), free(g->proxies), free(g->records), free(g->words);
    memset(g, 0, sizeof *g);
}

/* The largest L-infinity distance from a point of the pixel square to its nearest sample, on a
 * 64 x 64 raster of the square plus that raster's half spacing: a rectangle grown by this covers
 * a sample of every pixel it touched before. */
static double covering_radius(const float *positions, int samples)
{
    enum { N = 64 };
    double worst = 0;
    for (int j = 0; j <= N; ++j)
        for (int i = 0; i <= N; ++i) {
            double best = 1;
            for (int s = 0; s < samples; ++s) {
                double d =
                    fmax(fabs((double)i / N - positions[2 * s]), fabs((double)j / N - positions[2 * s + 1]));
                best = fmin(best, d);
            }
            worst = fmax(worst, best);
        }
    return worst + 0.5 / N;
}

/* The pass's target at grid resolution: multisampled for that fallback, else without attachments. */
static sc_status grid_framebuffer(sc_light_grid *g, sc_error *err)
{
    const int w = g->layout.tiles_x, h = g->layout.tiles_y;
    if (g->fbo && g->fbo_width == w && g->fbo_height == h)
        return SC_OK;
    if (g->fbo)
        glDeleteFramebuffers(1, &g->fbo);
    if (g->rbo)
        glDeleteRenderbuffers(1, &g->rbo);
    g->rbo = 0;
    glCreateFramebuffers(1, &g->fbo);
    if (g->mode == SC_LIGHT_RASTER_MULTISAMPLE) {
        /* A multisampled attachment, never written (the shader has no output): llvmpipe ignores
         * GL_FRAMEBUFFER_DEFAULT_SAMPLES and would rasterise at the pixel centres only. */
        glCreateRenderbuffers(1, &g->rbo);
        glNamedRenderbufferStorageMultisample(g->rbo, g->samples > 1 ? g->samples : 0, GL_RGBA8, w, h);
        glNamedFramebufferRenderbuffer(g->fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g->rbo);
    } else {
        glNamedFramebufferParameteri(g->fbo, GL_FRAMEBUFFER_DEFAULT_WIDTH, w);
        glNamedFramebufferParameteri(g->fbo, GL_FRAMEBUFFER_DEFAULT_HEIGHT, h);
    }
    if (glCheckNamedFramebufferStatus(g->fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "light grid: framebuffer incomplete");
    g->fbo_width = w, g->fbo_height = h;
    glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
    GLint samples = 0, subpixel_bits = 4;
    glGetIntegerv(GL_SAMPLES, &samples);
    glGetIntegerv(GL_SUBPIXEL_BITS, &subpixel_bits);
    float positions[2 * 32] = {0.5f, 0.5f};
    if (samples < 1)
        samples = 1;
    if (samples > 32)
        samples = 32;
    for (int s = 0; s < samples && samples > 1; ++s)
        glGetMultisamplefv(GL_SAMPLE_POSITION, (GLuint)s, positions + 2 * s);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    g->samples = samples;
    /* Conservative raster needs no growth; the others grow by the covering radius. Both add two
     * units of the rasteriser's vertex snapping (subpixel_bits, at least 4 by the GL spec). */
    const double snap = 2.0 / (double)(1 << (subpixel_bits > 4 ? subpixel_bits : 4));
    g->dilation = (float)((g->conservative ? 0.0 : covering_radius(positions, samples)) + snap);
    return sc_gl_check("light grid framebuffer", err);
}

/* Buffers and arrays for n lights and the layout's words. */
static sc_status reserve(sc_light_grid *g, int n, sc_error *err)
{
    const size_t need = n > 0 ? (size_t)n : 1, words = sc_light_grid_words(&g->layout);
    sc_status st = SC_OK;
    if (need > g->capacity) {
        size_t cap = need < 64 ? 64 : need + need / 2;
        int *vi = realloc(g->visible_index, cap * sizeof *vi);
        if (vi)
            g->visible_index = vi;
        sc_light_proxy *px = realloc(g->proxies, cap * sizeof *px);
        if (px)
            g->proxies = px;
        sc_light_record *rc = realloc(g->records, cap * sizeof *rc);
        if (rc)
            g->records = rc;
        if (!vi || !px || !rc)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %zu lights", cap);
        g->capacity = cap;
        sc_gpu_buffer_destroy(&g->lights);
        sc_gpu_buffer_destroy(&g->proxy_buffer);
        st = sc_gpu_buffer_create(&g->lights, cap * sizeof(sc_light_record), NULL, err);
        if (st == SC_OK)
            st = sc_gpu_buffer_create(&g->proxy_buffer, cap * sizeof(sc_light_proxy), NULL, err);
    }
    if (st == SC_OK && words * sizeof(uint32_t) > g->grid.size) {
        sc_gpu_buffer_destroy(&g->grid);
        st = sc_gpu_buffer_create(&g->grid, words * sizeof(uint32_t), NULL, err);
        uint32_t *w = realloc(g->words, words * sizeof *w);
        if (!w && st == SC_OK)
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the light grid");
        if (w)
            g->words = w;
    }
    return st;
}

static sc_light_record record(const sc_light *l)
{
    return (sc_light_record){
        {(float)l->position.x, (float)l->position.y, (float)l->position.z, (float)l->type},
        {(float)l->direction.x, (float)l->direction.y, (float)l->direction.z, (float)l->range},
        {(float)l->radiance.x, (float)l->radiance.y, (float)l->radiance.z, (float)l->cos_outer},
        {(float)l->cos_inner, 0, 0, 0}};
}

/* "off": every light in every tile (the bits past the last light clear). */
static void fill_all(sc_light_grid *g)
{
    const size_t layer = (size_t)g->layout.tiles_x * (size_t)g->layout.tiles_y;
    for (int k = 0; k < g->layout.layers; ++k) {
        const int n = g->visible - 32 * k;
        const uint32_t word = n >= 32 ? 0xffffffffu : n > 0 ? (1u << n) - 1u : 0u;
        for (size_t i = 0; i < layer; ++i)
            g->words[(size_t)k * layer + i] = word;
    }
}

sc_status sc_light_grid_build(sc_light_grid *g, const sc_light_rig *rig, const sc_camera *camera,
                              sc_error *err)
{
    g->ambient = rig->ambient;
    /* Count the visible lights first: the layout (layers) depends on it. */
    int visible = 0;
    sc_status st = reserve(g, rig->count, err);
    for (int i = 0; st == SC_OK && i < rig->count; ++i) {
        sc_light_proxy q;
        if (g->mode != SC_LIGHT_RASTER_OFF &&
            !sc_light_proxy_bounds(&rig->lights[i], camera, g->layout.tile, &q))
            continue;
        if (g->mode == SC_LIGHT_RASTER_OFF)
            q = (sc_light_proxy){0, 0, 0, 0};
        g->visible_index[visible] = i;
        g->proxies[visible] = q;
        g->records[visible++] = record(&rig->lights[i]);
    }
    if (st != SC_OK)
        return st;
    g->visible = visible;
    g->layout = sc_light_grid_layout_make(camera->width, camera->height, g->layout.tile, visible);
    if ((st = reserve(g, visible, err)) != SC_OK)
        return st;
    const size_t words = sc_light_grid_words(&g->layout);
    if (visible && (st = sc_gpu_buffer_upload(&g->lights, 0, (size_t)visible * sizeof(sc_light_record),
                                              g->records, err)) != SC_OK)
        return st;
    if (g->mode == SC_LIGHT_RASTER_OFF) {
        fill_all(g);
        return sc_gpu_buffer_upload(&g->grid, 0, words * sizeof(uint32_t), g->words, err);
    }
    if (visible && (st = sc_gpu_buffer_upload(&g->proxy_buffer, 0, (size_t)visible * sizeof(sc_light_proxy),
                                              g->proxies, err)) != SC_OK)
        return st;
    if ((st = grid_framebuffer(g, err)) != SC_OK)
        return st;
    glClearNamedBufferSubData(g->grid.id, GL_R32UI, 0, (GLsizeiptr)(words * sizeof(uint32_t)), GL_RED_INTEGER,
                              GL_UNSIGNED_INT, NULL);
    if (!visible)
        return sc_gl_check("light grid", err);
    const bool fullscreen = g->mode == SC_LIGHT_RASTER_FULLSCREEN;
    const GLuint p = fullscreen ? g->program_fullscreen : g->program_raster;
    glUseProgram(p);
    glUniform3i(glGetUniformLocation(p, "sc_light_grid_size"), g->layout.tiles_x, g->layout.tiles_y,
                g->layout.layers);
    glUniform2f(glGetUniformLocation(p, "sc_light_grid_extent"), (float)g->layout.tiles_x,
                (float)g->layout.tiles_y);
    glUniform1f(glGetUniformLocation(p, "sc_light_dilation"), g->dilation);
    glUniform1i(glGetUniformLocation(p, "sc_light_count"), visible);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_LIGHT_GRID_BINDING, g->grid.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_LIGHT_PROXY_BINDING, g->proxy_buffer.id);
    glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
    glViewport(0, 0, g->layout.tiles_x, g->layout.tiles_y);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    if (g->conservative)
        glEnable(g->conservative);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glBindVertexArray(g->vao);
    glDrawArrays(GL_TRIANGLES, 0, fullscreen ? 3 : 6 * visible);
    glBindVertexArray(0);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    if (g->conservative)
        glDisable(g->conservative);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    return sc_gl_check("light grid", err);
}

void sc_light_grid_bind(const sc_light_grid *g, GLuint p)
{
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_LIGHT_BUFFER_BINDING, g->lights.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_LIGHT_GRID_BINDING, g->grid.id);
    glUniform3i(glGetUniformLocation(p, "sc_light_grid_size"), g->layout.tiles_x, g->layout.tiles_y,
                g->layout.layers);
    glUniform1i(glGetUniformLocation(p, "sc_light_tile"), g->layout.tile);
    glUniform1f(glGetUniformLocation(p, "sc_light_ambient"), (float)g->ambient);
}

sc_status sc_light_grid_read(const sc_light_grid *g, uint32_t *bits, size_t count, sc_error *err)
{
    const size_t words = sc_light_grid_words(&g->layout);
    if (count < words)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "light grid: %zu words needed", words);
    return sc_gpu_buffer_read(&g->grid, 0, words * sizeof(uint32_t), bits, err);
}
