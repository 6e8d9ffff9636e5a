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
    BINDING_CONES = 14,
    COVERAGE_UNIT = 8 /* above the G-buffer's units 0..5 used by compositing */
};

/* Per bin the sub-patches written and needed, and the patches culled
 * (shaders/surface/estimate.comp.glsl). */
typedef struct draw_record {
    uint32_t count[SC_SURFACE_BINS], needed[SC_SURFACE_BINS], culled;
} draw_record;

struct sc_surface_renderer {
    sc_surface_renderer_desc desc;
    sc_surface_stats stats;
    double origin[3];
    int n_patches;
    int max_level;
    /* Capacity of each bin of the sub-patch list (bins follow each other in the buffer) and the
     * most one SSBO holds. */
    size_t bin_capacity[SC_SURFACE_BINS], subpatch_max;
    /* Sub-patches per tessellation draw; 0: one draw per bin. */
    uint32_t draw_batch;
    sc_gpu_buffer patches, points, cones, subpatches, draw, trim_words, trim_faces, face_colors;
    sc_gpu_texture coverage;
    GLuint estimate_program, vao;
    GLuint tess_program[SC_SURFACE_BINS]; /* per bin, compiled when the bin is first drawn */
    GLuint tess_twin[SC_SURFACE_BINS];    /* their opaque-speculative twins (frame.c), likewise */
    sc_shader_define defines[SC_ABUFFER_DEFINE_COUNT + 4 + SC_MATERIAL_DEFINE_COUNT];
    char define_values[4][8];
    sc_material_splice splice; /* the object's material, spliced into every bin's program */
    sc_material_gpu material;
    bool transparent;           /* tessellation programs compiled with the A-buffer path */
    sc_program_cache *programs; /* the tessellation programs come from the frame's cache */
    sc_gpu_timer *timer;
};

void sc_surface_renderer_destroy(sc_surface_renderer *r)
{
    if (!r)
        return;
    sc_gpu_buffer *bufs[] = {&r->cones, &r->patches,    &r->points,     &r->subpatches,
                             &r->draw,  &r->trim_words, &r->trim_faces, &r->face_colors};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; ++i)
        sc_gpu_buffer_destroy(bufs[i]);
    sc_gpu_texture_destroy(&r->coverage);
    if (r->estimate_program)
        glDeleteProgram(r->estimate_program);
    for (int b = 0; b < SC_SURFACE_BINS; ++b)
        if (r->tess_program[b])
            sc_program_cache_release(r->programs, r->tess_program[b]);
    for (int b = 0; b < SC_SURFACE_BINS; ++b)
        if (r->tess_twin[b])
            sc_program_cache_release(r->programs, r->tess_twin[b]);
    sc_material_splice_free(&r->splice);
    sc_material_gpu_destroy(&r->material);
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

bool sc_surface_renderer_speculative(const sc_surface_renderer *r)
{
    return r->splice.speculative;
}

GLuint sc_surface_renderer_program(const sc_surface_renderer *r, int bin, bool twin)
{
    if (bin < 0 || bin >= SC_SURFACE_BINS)
        return 0;
    return twin ? r->tess_twin[bin] : r->tess_program[bin];
}

static int aa_mode(const sc_surface_renderer *r)
{
    return r->desc.aa == SC_AA_COVERAGE ? 1 : r->desc.aa == SC_AA_SUPERSAMPLE ? 2 : 0;
}

sc_status sc_surface_renderer_add_to_frame(sc_surface_renderer *r, sc_frame *frame, sc_error *err)
{
    if (r->splice.speculative)
        return (aa_mode(r) != 0 ? sc_frame_add_edge_geometry
                                : sc_frame_add_speculative_geometry)(frame, sc_surface_renderer_draw, r, err);
    return (r->transparent ? sc_frame_add_geometry
                           : sc_frame_add_opaque_geometry)(frame, sc_surface_renderer_draw, r, err);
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

/* Two vec4 per face (shaders/surface/surface.frag.glsl): albedo and alpha, roughness and
 * metalness. Returns in *transparent whether a face has alpha < 1. */
static sc_status upload_colors(sc_surface_renderer *r, const sc_model *m, bool *transparent, sc_error *err)
{
    *transparent = false;
    size_t n = m->n_faces ? (size_t)m->n_faces : 1;
    float *c = sc_calloc(n, 8 * sizeof(float));
    if (!c)
        return sc_error_set(err, SC_ERR_NOMEM, m->source, 0, -1, "out of memory for face colours");
    for (int f = 0; f < m->n_faces; ++f) {
        static const float grey[3] = {0.62f, 0.64f, 0.68f};
        const float *src = m->faces[f].has_color ? m->faces[f].color : grey;
        const sc_surface_face_material fm =
            r->desc.faces ? r->desc.faces[f] : (sc_surface_face_material){1.0f, 0.5f, 0.0f};
        memcpy(c + 8 * f, src, 3 * sizeof(float));
        c[8 * f + 3] = fm.alpha;
        c[8 * f + 4] = fm.roughness;
        c[8 * f + 5] = fm.metalness;
        *transparent |= fm.alpha < 1.0f;
    }
    sc_status st = sc_gpu_buffer_create(&r->face_colors, n * 8 * sizeof(float), c, err);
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

/* The estimation program, and the defines of the tessellation programs (the frame's A-buffer
 * variant, trim method, AA mode and samples; SC_TRIMMED is set per bin). */
static sc_status compile(sc_surface_renderer *r, const sc_frame *frame, bool faces_transparent, sc_error *err)
{
    snprintf(r->define_values[0], sizeof r->define_values[0], "%d", (int)r->desc.trim);
    snprintf(r->define_values[1], sizeof r->define_values[1], "%d", aa_mode(r));
    snprintf(r->define_values[2], sizeof r->define_values[2], "%d", r->desc.aa_samples);
    sc_frame_shader_defines(frame, r->defines);
    r->defines[SC_ABUFFER_DEFINE_COUNT] = (sc_shader_define){"SC_TRIM_METHOD", r->define_values[0]};
    r->defines[SC_ABUFFER_DEFINE_COUNT + 1] = (sc_shader_define){"SC_AA_MODE", r->define_values[1]};
    r->defines[SC_ABUFFER_DEFINE_COUNT + 2] = (sc_shader_define){"SC_AA_SAMPLES", r->define_values[2]};
    /* Coverage and supersampled trimming make partially covered fragments of any material, at
     * edges only; faces of a transparent material make transparent fragments everywhere. */
    sc_status st =
        sc_material_splice_build(&(sc_material_splice_desc){.program = r->desc.program,
                                                            .renderer_transparent = faces_transparent,
                                                            .renderer_edges = aa_mode(r) != 0},
                                 &r->splice, err);
    if (st != SC_OK)
        return st;
    memcpy(r->defines + SC_ABUFFER_DEFINE_COUNT + 4, r->splice.defines, sizeof r->splice.defines);
    r->transparent = r->splice.transparent;
    r->programs = sc_frame_program_cache(frame);
    return sc_shader_program_create(&(sc_program_desc){.compute = "surface/estimate.comp.glsl"},
                                    &r->estimate_program, err);
}

/* The tessellation program of bin b (estimate.h): trim code only for trimmed patches, the
 * geometry stage's silhouette fins only where a silhouette is possible; twin: its
 * opaque-speculative twin (only where r->splice.speculative). */
static sc_status bin_program(sc_surface_renderer *r, unsigned b, bool twin, sc_error *err)
{
    GLuint *program = twin ? &r->tess_twin[b] : &r->tess_program[b];
    if (*program)
        return SC_OK;
    sc_material_splice splice = r->splice; /* a copy: only its defines change */
    if (twin)
        sc_material_splice_speculate(&splice);
    memcpy(r->defines + SC_ABUFFER_DEFINE_COUNT + 4, splice.defines, sizeof splice.defines);
    snprintf(r->define_values[3], sizeof r->define_values[3], "%u", b & 1u);
    r->defines[SC_ABUFFER_DEFINE_COUNT + 3] = (sc_shader_define){"SC_TRIMMED", r->define_values[3]};
    sc_program_desc pd = {
        .vertex = "surface/surface.vert.glsl",
        .tess_control = "surface/surface.tesc.glsl",
        .tess_eval = "surface/surface.tese.glsl",
        /* coverage AA: one-pixel fins along silhouettes (surface.geom.glsl) */
        .geometry = (b & 2u) ? "surface/surface.geom.glsl" : NULL,
        .fragment = "surface/surface.frag.glsl",
        .compose = {.defines = r->defines,
                    .define_count = SC_ABUFFER_DEFINE_COUNT + 4 + SC_MATERIAL_DEFINE_COUNT}};
    sc_material_splice_compose(&splice, &pd.compose);
    return sc_program_cache_get(r->programs, &pd, program, err);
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
    unsigned bins_used = 0;
    for (int i = 0; i < pb.n_patches; ++i)
        bins_used |= 1u << sc_surface_bin(pb.patches[i].flags, r->desc.aa == SC_AA_COVERAGE);
    r->n_patches = pb.n_patches;
    r->stats.patches = pb.n_patches;
    r->stats.patch_bytes = sizeof(sc_gpu_patch) * (size_t)pb.n_patches + 16 * pb.n_points;
    size_t n_patch_bytes = sizeof(sc_gpu_patch) * (size_t)(pb.n_patches ? pb.n_patches : 1);
    size_t n_point_bytes = 16 * (pb.n_points ? pb.n_points : 1);
    st = sc_gpu_buffer_create(&r->patches, n_patch_bytes, pb.n_patches ? pb.patches : NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->points, n_point_bytes, pb.n_points ? pb.points : NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->cones, 16 * (size_t)(pb.n_patches ? pb.n_patches : 1),
                                  pb.n_patches ? pb.cones : NULL, err);
    sc_patch_buffer_free(&pb);
    /* the initial budget split over the bins; a bin that overflows grows alone */
    size_t budget = r->desc.subpatch_budget ? r->desc.subpatch_budget : 4 * (size_t)(r->n_patches + 1);
    for (int b = 0; b < SC_SURFACE_BINS; ++b)
        r->bin_capacity[b] = budget / SC_SURFACE_BINS + 1;
    if (st == SC_OK)
        st =
            sc_gpu_buffer_create(&r->subpatches, (budget + SC_SURFACE_BINS) * sizeof(sc_subpatch), NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->draw, sizeof(draw_record), NULL, err);
    if (st == SC_OK)
        st = upload_trim(r, model, err);
    bool faces_transparent = false;
    if (st == SC_OK)
        st = upload_colors(r, model, &faces_transparent, err);
    r->desc.faces = NULL; /* uploaded; the caller's array need not outlive the call */
    if (st == SC_OK)
        st = upload_coverage_table(r, err);
    if (st == SC_OK)
        st = compile(r, frame, faces_transparent, err);
    /* the bins the model's patches can fall into, compiled now so that a shader error shows at
     * creation (bins a view never needs are not compiled). The twins of coverage / supersampled
     * AA are compiled at their first speculative frame instead: most frames show an edge and
     * never draw them (a single `render` of samples/bracket.igs spent ~7 % more CPU compiling
     * them), and they splice the same material code as the programs just compiled. */
    for (int b = 0; st == SC_OK && b < SC_SURFACE_BINS; ++b)
        if (bins_used >> b & 1) {
            st = bin_program(r, (unsigned)b, false, err);
            if (st == SC_OK && r->splice.speculative && aa_mode(r) == 0)
                st = bin_program(r, (unsigned)b, true, err);
        }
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

/* The eye in the renderer's recentred model space (w = 1), or for an orthographic view the
 * direction towards the viewer (w = 0): mv maps it to the eye-space origin, resp. to +z. */
static void model_eye(const float mv[16], int perspective, float eye[4])
{
    const double a = mv[0], b = mv[4], c = mv[8], d = mv[1], e = mv[5], f = mv[9], g = mv[2], h = mv[6],
                 i = mv[10];
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    const double inv[9] = {(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det,
                           (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
                           (d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det};
    const double rhs[3] = {perspective ? -mv[12] : 0, perspective ? -mv[13] : 0, perspective ? -mv[14] : 1};
    for (int k = 0; k < 3; ++k)
        eye[k] = (float)(inv[3 * k] * rhs[0] + inv[3 * k + 1] * rhs[1] + inv[3 * k + 2] * rhs[2]);
    eye[3] = perspective ? 1.0f : 0.0f;
}

/* First slot of each bin in the sub-patch list. */
static void bin_first(const sc_surface_renderer *r, GLuint first[SC_SURFACE_BINS])
{
    size_t at = 0;
    for (int b = 0; b < SC_SURFACE_BINS; ++b)
        first[b] = (GLuint)at, at += r->bin_capacity[b];
}

/* Estimation pass; grows the bins of the sub-patch list until everything the view needs fits. */
static sc_status estimate(sc_surface_renderer *r, const float mvp[16], const float eye[4], int width,
                          int height, uint32_t drawn[SC_SURFACE_BINS], sc_error *err)
{
    for (int attempt = 0;; ++attempt) {
        const draw_record zero = {{0}, {0}, 0};
        sc_status st = sc_gpu_buffer_upload(&r->draw, 0, sizeof zero, &zero, err);
        if (st != SC_OK)
            return st;
        GLuint first[SC_SURFACE_BINS], capacity[SC_SURFACE_BINS];
        bin_first(r, first);
        for (int b = 0; b < SC_SURFACE_BINS; ++b)
            capacity[b] = (GLuint)r->bin_capacity[b];
        glUseProgram(r->estimate_program);
        GLuint p = r->estimate_program;
        glUniformMatrix4fv(glGetUniformLocation(p, "u_mvp"), 1, GL_FALSE, mvp);
        glUniform2f(glGetUniformLocation(p, "u_viewport"), (float)width, (float)height);
        glUniform1f(glGetUniformLocation(p, "u_pixels_per_segment"), (float)r->desc.pixels_per_segment);
        glUniform1f(glGetUniformLocation(p, "u_max_level"), (float)r->max_level);
        glUniform1i(glGetUniformLocation(p, "u_pretessellate"), !r->desc.single_pass);
        glUniform1ui(glGetUniformLocation(p, "u_patch_count"), (GLuint)r->n_patches);
        glUniform1uiv(glGetUniformLocation(p, "u_bin_first"), SC_SURFACE_BINS, first);
        glUniform1uiv(glGetUniformLocation(p, "u_bin_capacity"), SC_SURFACE_BINS, capacity);
        glUniform1i(glGetUniformLocation(p, "u_fins"), aa_mode(r) == 1);
        glUniform4fv(glGetUniformLocation(p, "u_eye"), 1, eye);
        glUniform1i(glGetUniformLocation(p, "u_no_cull"), r->desc.no_cull != 0);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_PATCHES, r->patches.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_POINTS, r->points.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SUBPATCHES, r->subpatches.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_DRAW, r->draw.id);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_CONES, r->cones.id);
        glDispatchCompute((GLuint)(r->n_patches + 63) / 64, 1, 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT |
                        GL_BUFFER_UPDATE_BARRIER_BIT);
        draw_record rec;
        st = sc_gpu_buffer_read(&r->draw, 0, sizeof rec, &rec, err);
        if (st != SC_OK)
            return st;
        int overflow = 0;
        size_t total = 0;
        for (int b = 0; b < SC_SURFACE_BINS; ++b) {
            overflow |= rec.needed[b] > r->bin_capacity[b];
            total +=
                rec.needed[b] > r->bin_capacity[b] ? rec.needed[b] + rec.needed[b] / 4 : r->bin_capacity[b];
        }
        if (!overflow) {
            memcpy(drawn, rec.count, sizeof rec.count);
            r->stats.culled = rec.culled;
            return SC_OK;
        }
        /* Overflow: grow the bins that overflowed to what this view needs (plus slack for small
         * camera moves) and rerun. */
        if (total > r->subpatch_max || attempt >= 3)
            return sc_error_set(err, SC_ERR_BUDGET, NULL, 0, -1,
                                "estimation needs %zu sub-patches, more than one SSBO holds (%zu)", total,
                                r->subpatch_max);
        for (int b = 0; b < SC_SURFACE_BINS; ++b)
            if (rec.needed[b] > r->bin_capacity[b])
                r->bin_capacity[b] = (size_t)rec.needed[b] + rec.needed[b] / 4;
        sc_gpu_buffer_destroy(&r->subpatches);
        st = sc_gpu_buffer_create(&r->subpatches, total * sizeof(sc_subpatch), NULL, err);
        if (st != SC_OK)
            return st;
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
    const bool twin = r->splice.speculative && sc_frame_speculating(frame);
    float mv[16], mvp[16], projection[16]; /* double-precision composition with the recentring offset */
    sc_camera_gl_matrices(cam, r->origin, mv, mvp);
    sc_camera_gl_projection(cam, projection);
    uint32_t drawn[SC_SURFACE_BINS] = {0};
    float eye[4];
    model_eye(mv, sc_frame_camera(frame)->projection == SC_PROJECTION_PERSPECTIVE, eye);
    sc_gpu_timer_begin(r->timer, 0);
    sc_status st = estimate(r, mvp, eye, gb->width, gb->height, drawn, err);
    sc_gpu_timer_end(r->timer, 0);
    if (st != SC_OK)
        return st;
    r->stats.subpatches = r->stats.finned = 0;
    for (int b = 0; b < SC_SURFACE_BINS; ++b) {
        r->stats.subpatches += drawn[b];
        r->stats.finned += (b & 2) ? drawn[b] : 0;
        if (drawn[b] && (st = bin_program(r, (unsigned)b, twin, err)) != SC_OK)
            return st;
    }
    /* the estimation pass bound its own program; restore the G-buffer target state */
    sc_gbuffer_bind(gb);
    sc_gpu_timer_begin(r->timer, 1);
    glBindTextureUnit(COVERAGE_UNIT, r->coverage.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_PATCHES, r->patches.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_POINTS, r->points.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SUBPATCHES, r->subpatches.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_TRIM_WORDS, r->trim_words.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_TRIM_FACES, r->trim_faces.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_FACE_COLORS, r->face_colors.id);
    glPatchParameteri(GL_PATCH_VERTICES, 1);
    glBindVertexArray(r->vao);
    GLuint first[SC_SURFACE_BINS];
    bin_first(r, first);
    /* the counts are known on the host: the estimation read them back */
    for (int b = 0; b < SC_SURFACE_BINS; ++b) {
        if (!drawn[b])
            continue;
        GLuint p = twin ? r->tess_twin[b] : r->tess_program[b];
        glUseProgram(p);
        glUniformMatrix4fv(glGetUniformLocation(p, "u_mvp"), 1, GL_FALSE, mvp);
        glUniformMatrix4fv(glGetUniformLocation(p, "u_model_view"), 1, GL_FALSE, mv);
        glUniformMatrix4fv(glGetUniformLocation(p, "u_projection"), 1, GL_FALSE, projection);
        if ((st = sc_material_gpu_bind(&r->material, r->desc.program, p, cam, gb->width, gb->height, err)) !=
            SC_OK)
            return st;
        glUniform1i(glGetUniformLocation(p, "u_coverage_table"), COVERAGE_UNIT);
        glUniform1i(glGetUniformLocation(p, "u_object_id"), r->desc.object_id);
        glUniform2f(glGetUniformLocation(p, "u_viewport"), (float)gb->width, (float)gb->height);
        const uint32_t batch = r->draw_batch ? r->draw_batch : drawn[b];
        for (uint32_t k = 0; k < drawn[b]; k += batch)
            glDrawArrays(GL_PATCHES, (GLint)(first[b] + k),
                         (GLsizei)(drawn[b] - k < batch ? drawn[b] - k : batch));
    }
    glBindVertexArray(0);
    sc_gpu_timer_end(r->timer, 1);
    r->stats.estimate_ms = sc_gpu_timer_ms(r->timer, 0);
    r->stats.tessellate_ms = sc_gpu_timer_ms(r->timer, 1);
    return sc_gl_check("surface draw", err);
}
