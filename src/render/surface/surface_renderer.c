#include "render/surface/surface_renderer.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/buffer.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"
#include "gpu/timer.h"
#include "render/material/material_splice.h"
#include "render/surface/estimate.h"
#include "render/surface/patch_buffer.h"
#include "trim/coverage.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Bindings as in shaders/surface/patch.glsl. */
enum {
    BINDING_PATCHES = 3,
    BINDING_POINTS = 4,
    BINDING_SUBPATCHES = 5,
    BINDING_DRAW = 6,
    BINDING_TRIM_WORDS = 7,
    BINDING_TRIM_FACES = 8,
    BINDING_FACE_COLORS = 9,
    COVERAGE_UNIT = 8 /* above the G-buffer's units 0..5 used by compositing */
};

/* Indirect draw command + the count the estimation needed + the patches it culled
 * (shaders/surface/estimate.comp.glsl). */
typedef struct draw_record {
    uint32_t count, instances, first, base_instance, needed, culled;
} draw_record;

struct sc_surface_renderer {
    sc_surface_renderer_desc desc;
    sc_surface_stats stats;
    double origin[3];
    int n_patches;
    int max_level;
    size_t subpatch_capacity, subpatch_max;
    /* Sub-patches per tessellation draw; 0: one indirect draw for the whole list. */
    uint32_t draw_batch;
    sc_gpu_buffer patches, points, subpatches, draw, trim_words, trim_faces, face_colors;
    sc_gpu_texture coverage;
    GLuint estimate_program, tess_program, vao;
    sc_gpu_timer *timer;
    sc_material_gpu material;
    bool transparent;           /* tessellation program compiled with the A-buffer path */
    sc_program_cache *programs; /* the tessellation program comes from the frame's cache */
};

void sc_surface_renderer_destroy(sc_surface_renderer *r)
{
    if (!r)
        return;
    sc_gpu_buffer *bufs[] = {&r->patches,    &r->points,     &r->subpatches, &r->draw,
                             &r->trim_words, &r->trim_faces, &r->face_colors};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; ++i)
        sc_gpu_buffer_destroy(bufs[i]);
    sc_gpu_texture_destroy(&r->coverage);
    sc_material_gpu_destroy(&r->material);
    if (r->estimate_program)
        glDeleteProgram(r->estimate_program);
    if (r->tess_program)
        sc_program_cache_release(r->programs, r->tess_program);
    if (r->vao)
        glDeleteVertexArrays(1, &r->vao);
    sc_gpu_timer_destroy(r->timer);
    free(r);
}

const sc_surface_stats *sc_surface_renderer_stats(const sc_surface_renderer *r)
{
    return &r->stats;
}

bool sc_surface_renderer_transparent(const sc_surface_renderer *r)
{
    return r->transparent;
}

void sc_surface_renderer_origin(const sc_surface_renderer *r, double origin[3])
{
    memcpy(origin, r->origin, sizeof r->origin);
}

/* Trim partitions of all faces with the chosen method, uploaded as words + per-face offsets. */
static sc_status upload_trim(sc_surface_renderer *r, const sc_model *m, sc_error *err)
{
    sc_trim_buffer tb;
    int failed = -1;
    sc_status st = sc_trim_buffer_init(&tb, r->desc.trim);
    if (st == SC_OK)
        st = sc_trim_buffer_add_faces(&tb, m->faces, m->n_faces, NULL, 0, &failed, err);
    if (st != SC_OK && failed >= 0)
        sc_error_prefix(err, "face %d (entity %d)", failed, m->faces[failed].entity);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->trim_words, tb.n_words ? tb.n_words * 4 : 4, tb.words, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->trim_faces, m->n_faces ? (size_t)m->n_faces * 4 : 4, tb.face_offset,
                                  err);
    r->stats.trim_bytes = sc_trim_buffer_bytes(&tb);
    sc_trim_buffer_free(&tb);
    return st;
}

static sc_status upload_colors(sc_surface_renderer *r, const sc_model *m, sc_error *err)
{
    size_t n = m->n_faces ? (size_t)m->n_faces : 1;
    float *c = sc_calloc(n, 4 * sizeof(float));
    if (!c)
        return sc_error_set(err, SC_ERR_NOMEM, m->source, 0, -1, "out of memory for face colours");
    for (int f = 0; f < m->n_faces; ++f) {
        static const float grey[3] = {0.62f, 0.64f, 0.68f};
        const float *src = m->faces[f].has_color ? m->faces[f].color : grey;
        memcpy(c + 4 * f, src, 3 * sizeof(float));
        c[4 * f + 3] = 1.0f;
    }
    sc_status st = sc_gpu_buffer_create(&r->face_colors, n * 4 * sizeof(float), c, err);
    free(c);
    return st;
}

static sc_status upload_coverage_table(sc_surface_renderer *r, sc_error *err)
{
    sc_coverage_table t;
    sc_status st = sc_coverage_table_init(&t, NULL, err);
    if (st != SC_OK)
        return st;
    st = sc_gpu_texture_create(&r->coverage, t.n_dist, t.n_angles, GL_R32F, err);
    if (st == SC_OK) {
        glTextureSubImage2D(r->coverage.id, 0, 0, 0, t.n_dist, t.n_angles, GL_RED, GL_FLOAT, t.data);
        /* linear filtering + clamping is the lookup sc_coverage_table_lookup mirrors */
        glTextureParameteri(r->coverage.id, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(r->coverage.id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(r->coverage.id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(r->coverage.id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    sc_coverage_table_free(&t);
    return st;
}

static sc_status compile(sc_surface_renderer *r, const sc_frame *frame, sc_error *err)
{
    sc_status st = sc_shader_program_create(&(sc_program_desc){.compute = "surface/estimate.comp.glsl"},
                                            &r->estimate_program, err);
    if (st != SC_OK)
        return st;
    char method[8], aa[8], samples[8];
    snprintf(method, sizeof method, "%d", (int)r->desc.trim);
    int aa_mode = r->desc.aa == SC_AA_COVERAGE ? 1 : r->desc.aa == SC_AA_SUPERSAMPLE ? 2 : 0;
    snprintf(aa, sizeof aa, "%d", aa_mode);
    snprintf(samples, sizeof samples, "%d", r->desc.aa_samples);
    /* Coverage and supersampled trimming make partially covered fragments of any material. */
    sc_material_splice splice;
    st = sc_material_splice_build(
        &(sc_material_splice_desc){.program = r->desc.program, .renderer_transparent = aa_mode != 0}, &splice,
        err);
    if (st != SC_OK)
        return st;
    enum { N = SC_ABUFFER_DEFINE_COUNT + 3 + SC_MATERIAL_DEFINE_COUNT };
    sc_shader_define defines[N] = {[SC_ABUFFER_DEFINE_COUNT] = {"SC_TRIM_METHOD", method},
                                   {"SC_AA_MODE", aa},
                                   {"SC_AA_SAMPLES", samples}};
    sc_frame_shader_defines(frame, defines);
    memcpy(defines + SC_ABUFFER_DEFINE_COUNT + 3, splice.defines, sizeof splice.defines);
    sc_program_desc pd = {.vertex = "surface/surface.vert.glsl",
                          .tess_control = "surface/surface.tesc.glsl",
                          .tess_eval = "surface/surface.tese.glsl",
                          /* coverage AA: one-pixel fins along silhouettes (surface.geom.glsl) */
                          .geometry = aa_mode == 1 ? "surface/surface.geom.glsl" : NULL,
                          .fragment = "surface/surface.frag.glsl",
                          .compose = {.defines = defines, .define_count = N}};
    sc_material_splice_compose(&splice, &pd.compose);
    r->programs = sc_frame_program_cache(frame);
    st = sc_program_cache_get(r->programs, &pd, &r->tess_program, err);
    r->transparent = splice.transparent;
    sc_material_splice_free(&splice);
    return st;
}

sc_status sc_surface_renderer_create(const sc_frame *frame, const sc_model *model,
                                     const sc_surface_renderer_desc *desc, sc_surface_renderer **out,
                                     sc_error *err)
{
    *out = NULL;
    sc_surface_renderer *r = sc_calloc(1, sizeof *r);
    if (!r)
        return sc_error_set(err, SC_ERR_NOMEM, model->source, 0, -1, "out of memory for a surface renderer");
    r->desc = desc ? *desc : (sc_surface_renderer_desc){.aa = SC_AA_COVERAGE};
    if (r->desc.aa == SC_AA_SUPERSAMPLE && (r->desc.aa_samples < 2 || r->desc.aa_samples > 8)) {
        int k = r->desc.aa_samples;
        free(r);
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "supersampling needs 2..8 samples per axis, got %d", k);
    }
    if (!(r->desc.pixels_per_segment > 0))
        r->desc.pixels_per_segment = 4.0;
    GLint max_level = 0, max_ssbo = 0;
    glGetIntegerv(GL_MAX_TESS_GEN_LEVEL, &max_level);
    glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_ssbo);
    r->max_level = max_level > 0 ? max_level : 64;
    /* llvmpipe's draw module loses or scrambles tessellated output when one draw generates
     * too many vertices (measured: 63 sub-patches at levels ~60 drew the near patch nowhere and
     * the rest tens of pixels off, while the same list drawn 16 sub-patches at a time is exact —
     * tests/test_render_pretess.c). Its tessellator output is indexed with 16 bits, so draw at
     * most 65535 / (max_level + 1)^2 sub-patches at once there; hardware drivers take the single
     * indirect draw. */
    const char *gl_renderer = (const char *)glGetString(GL_RENDERER);
    if (gl_renderer && strstr(gl_renderer, "llvmpipe")) {
        uint32_t per = (uint32_t)((r->max_level + 1) * (r->max_level + 1));
        r->draw_batch = per < 65535u ? 65535u / per : 1u;
    }
    r->subpatch_max = (size_t)(unsigned)max_ssbo / sizeof(sc_subpatch);

    sc_patch_buffer pb;
    sc_status st = sc_patch_buffer_build(model, &pb, err);
    if (st != SC_OK) {
        free(r);
        return st;
    }
    memcpy(r->origin, pb.origin, sizeof r->origin);
    r->n_patches = pb.n_patches;
    r->stats.patches = pb.n_patches;
    r->stats.patch_bytes = sizeof(sc_gpu_patch) * (size_t)pb.n_patches + 16 * pb.n_points;
    size_t n_patch_bytes = sizeof(sc_gpu_patch) * (size_t)(pb.n_patches ? pb.n_patches : 1);
    size_t n_point_bytes = 16 * (pb.n_points ? pb.n_points : 1);
    st = sc_gpu_buffer_create(&r->patches, n_patch_bytes, pb.n_patches ? pb.patches : NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->points, n_point_bytes, pb.n_points ? pb.points : NULL, err);
    sc_patch_buffer_free(&pb);
    r->subpatch_capacity = r->desc.subpatch_budget ? r->desc.subpatch_budget : 4 * (size_t)(r->n_patches + 1);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->subpatches, r->subpatch_capacity * sizeof(sc_subpatch), NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->draw, sizeof(draw_record), NULL, err);
    if (st == SC_OK)
        st = upload_trim(r, model, err);
    if (st == SC_OK)
        st = upload_colors(r, model, err);
    if (st == SC_OK)
        st = upload_coverage_table(r, err);
    if (st == SC_OK)
        st = compile(r, frame, err);
    if (st == SC_OK)
        st = sc_gpu_timer_create(2, &r->timer, err);
    if (st != SC_OK) {
        sc_surface_renderer_destroy(r);
        return st;
    }
    glCreateVertexArrays(1, &r->vao);
    *out = r;
    return SC_OK;
}

/* Estimation pass; grows the sub-patch list until everything the view needs fits. */
static sc_status estimate(sc_surface_renderer *r, const float mvp[16], int width, int height, uint32_t *drawn,
                          sc_error *err)
{
    for (int attempt = 0;; ++attempt) {
        const draw_record zero = {0, 1, 0, 0, 0, 0};
        sc_status st = sc_gpu_buffer_upload(&r->draw, 0, sizeof zero, &zero, err);
        if (st != SC_OK)
            return st;
        glUseProgram(r->estimate_program);
        GLuint p = r->estimate_program;
        glUniformMatrix4fv(glGetUniformLocation(p, "u_mvp"), 1, GL_FALSE, mvp);
        glUniform2f(glGetUniformLocation(p, "u_viewport"), (float)width, (float)height);
        glUniform1f(glGetUniformLocation(p, "u_pixels_per_segment"), (float)r->desc.pixels_per_segment);
        glUniform1f(glGetUniformLocation(p, "u_max_level"), (float)r->max_level);
        glUniform1i(glGetUniformLocation(p, "u_pretessellate"), !r->desc.single_pass);
        glUniform1ui(glGetUniformLocation(p, "u_patch_count"), (GLuint)r->n_patches);
        glUniform1ui(glGetUniformLocation(p, "u_capacity"), (GLuint)r->subpatch_capacity);
        glUniform1i(glGetUniformLocation(p, "u_no_cull"), r->desc.no_cull != 0);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_PATCHES, r->patches.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_POINTS, r->points.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SUBPATCHES, r->subpatches.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_DRAW, r->draw.id);
        glDispatchCompute((GLuint)(r->n_patches + 63) / 64, 1, 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT |
                        GL_BUFFER_UPDATE_BARRIER_BIT);
        draw_record rec;
        st = sc_gpu_buffer_read(&r->draw, 0, sizeof rec, &rec, err);
        if (st != SC_OK)
            return st;
        if (rec.needed <= r->subpatch_capacity) {
            *drawn = rec.count;
            r->stats.culled = rec.culled;
            return SC_OK;
        }
        /* Overflow: grow to what this view needs (plus slack for small camera moves) and rerun. */
        size_t want = (size_t)rec.needed + rec.needed / 4;
        if (want > r->subpatch_max || attempt >= 3)
            return sc_error_set(err, SC_ERR_BUDGET, NULL, 0, -1,
                                "estimation needs %u sub-patches, more than one SSBO holds (%zu)", rec.needed,
                                r->subpatch_max);
        sc_gpu_buffer_destroy(&r->subpatches);
        st = sc_gpu_buffer_create(&r->subpatches, want * sizeof(sc_subpatch), NULL, err);
        if (st != SC_OK)
            return st;
        r->subpatch_capacity = want;
        r->stats.subpatch_grows++;
    }
}

sc_status sc_surface_renderer_draw(void *renderer, const sc_frame *frame, sc_error *err)
{
    sc_surface_renderer *r = renderer;
    if (r->n_patches == 0)
        return SC_OK;
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    const sc_camera *cam = sc_frame_camera(frame);
    float mv[16], mvp[16], projection[16]; /* double-precision composition with the recentring offset */
    sc_camera_gl_matrices(cam, r->origin, mv, mvp);
    sc_camera_gl_projection(cam, projection);
    uint32_t drawn = 0;
    sc_gpu_timer_begin(r->timer, 0);
    sc_status st = estimate(r, mvp, gb->width, gb->height, &drawn, err);
    sc_gpu_timer_end(r->timer, 0);
    if (st != SC_OK)
        return st;
    r->stats.subpatches = drawn;
    /* the estimation pass bound its own program; restore the G-buffer target state */
    sc_gbuffer_bind(gb);
    sc_gpu_timer_begin(r->timer, 1);
    GLuint p = r->tess_program;
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_mvp"), 1, GL_FALSE, mvp);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_model_view"), 1, GL_FALSE, mv);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_projection"), 1, GL_FALSE, projection);
    st = sc_material_gpu_bind(&r->material, r->desc.program, p, cam, gb->width, gb->height, err);
    if (st != SC_OK)
        return st;
    glUniform1i(glGetUniformLocation(p, "u_coverage_table"), COVERAGE_UNIT);
    glUniform1i(glGetUniformLocation(p, "u_object_id"), r->desc.object_id);
    glUniform2f(glGetUniformLocation(p, "u_viewport"), (float)gb->width, (float)gb->height);
    glBindTextureUnit(COVERAGE_UNIT, r->coverage.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_PATCHES, r->patches.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_POINTS, r->points.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SUBPATCHES, r->subpatches.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_TRIM_WORDS, r->trim_words.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_TRIM_FACES, r->trim_faces.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_FACE_COLORS, r->face_colors.id);
    glPatchParameteri(GL_PATCH_VERTICES, 1);
    glBindVertexArray(r->vao);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, r->draw.id);
    if (r->draw_batch == 0)
        glDrawArraysIndirect(GL_PATCHES, 0);
    else /* the count is known on the host: the estimation read it back */
        for (uint32_t first = 0; first < drawn; first += r->draw_batch)
            glDrawArrays(GL_PATCHES, (GLint)first,
                         (GLsizei)(drawn - first < r->draw_batch ? drawn - first : r->draw_batch));
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
    glBindVertexArray(0);
    sc_gpu_timer_end(r->timer, 1);
    r->stats.estimate_ms = sc_gpu_timer_ms(r->timer, 0);
    r->stats.tessellate_ms = sc_gpu_timer_ms(r->timer, 1);
    return sc_gl_check("surface draw", err);
}
