/* Isosurface renderer: passes 1-3 of the volume ray caster as a frame geometry renderer. */
#include "render/volume/iso_renderer.h"

#include "core/alloc.h"
#include "core/clock.h"
#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/timer.h"
#include "render/material/material_splice.h"
#include "render/volume/pass1.h"
#include "volume/folds.h"
#include "volume/ray_intervals.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* SSBO bindings of pass 3: 0-4 are the interval lists (volume/interval_list.glsl), then the
 * model, then the A-buffer moved off its usual 0-2 (restored after the pass). */
#define BINDING_CELLS    5
#define BINDING_POINTS   6
#define BINDING_FACES    7
#define BINDING_AB_PIX   8
#define BINDING_AB_NODES 9
#define BINDING_AB_CNT   10
#define STR_(x)          #x
#define STR(x)           STR_(x)
#define BINDING_SCRATCH  11 /* 11..14: per-ray scratch arrays */
#define MAX_DEGREE       7  /* MAXP - 1 in the shader */
/* Pass 3 runs in tiles of TILE x TILE pixels, one scratch slot per pixel (TILE in the shader).
 * Per slot: face hits (16 + 32 records), isosurface hits and transparent records (16 each); the
 * byte sizes are upper bounds of the std430 strides (96, 128 and 160 bytes). */
#define TILE 64
static const size_t k_scratch_bytes[4] = {16 * 128, 32 * 128, 16 * 160, 16 * 192};
#define SLOTS 3

/* std430 layout of `Cell` and `Face` in pass3_raycast.comp.glsl. */
typedef struct gpu_cell {
    int32_t deg[3], offset;
    int32_t degree_max, pad[3];
    double size, attr_min, attr_max, pad1;
} gpu_cell;
typedef struct gpu_face {
    int32_t cell, side, neighbor, neighbor_side, neighbor_sym, degree_u, degree_v, pad;
} gpu_face;

struct sc_iso_renderer {
    sc_iso_renderer_desc desc;
    sc_iso_backend backend; /* resolved: GPU or CPU */
    const sc_volume_cells *cells;
    const sc_volume_faces *faces;
    const sc_volume_hull *hulls;
    sc_iso_layer layers[SC_ISO_MAX_VALUES];
    GLuint write_program[2];               /* C backend: iso_cpu_write.comp.glsl; [1] its twin */
    sc_gpu_buffer cpu_pixels, cpu_records; /* C backend: its last frame */
    sc_camera cpu_camera;                  /* ... and the camera it was traced for */
    int cpu_valid;
    double values[SC_ISO_MAX_VALUES];
    float alphas[SC_ISO_MAX_VALUES];
    double range_min, range_max, origin[3];
    sc_box3 aabb;
    sc_gpu_buffer cells_gpu, points, faces_gpu, scratch[4];
    sc_hull_mesh *mesh;
    uint32_t *visible;
    uint32_t n_visible;
    sc_pass1 *pass1;
    sc_pass2 *pass2;
    sc_ilist *list;
    uint32_t budget;
    GLuint program[2]; /* GPU backend: pass 3; [1] its opaque-speculative twin (0 = none) */
    int variant;       /* 1 while a speculative frame draws the twins (render/frame.c) */
    sc_gpu_timer *timer;
    sc_iso_renderer_stats stats;
    sc_material_gpu material;
    sc_program_cache *programs; /* program / write_program come from the frame's cache */
};

double sc_iso_renderer_pixel(const sc_camera *c, sc_box3 model_box)
{
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC) /* the same footprint at every depth */
        return c->ortho_height / c->height;
    const sc_vec3 centre = sc_v3_scale(sc_v3_add(model_box.min, model_box.max), 0.5);
    const double dist = sc_v3_len(sc_v3_sub(centre, c->eye));
    return dist * 2 * tan(0.5 * c->fov_y_deg * 3.14159265358979323846 / 180.0) / c->height;
}

static sc_status upload_model(sc_iso_renderer *r, const sc_volume_cells *cells, const sc_volume_faces *faces,
                              sc_error *err)
{
    size_t n_points = 0;
    for (int c = 0; c < cells->n_cells; ++c) {
        const sc_volume_cell *cl = &cells->cells[c];
        for (int d = 0; d < 3; ++d)
            if (cl->geom.degree[d] < 1 || cl->geom.degree[d] > MAX_DEGREE ||
                cl->attr.degree[d] != cl->geom.degree[d])
                return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, c,
                                    "cell %d: degree %d in direction %d (the GPU ray caster takes 1..%d)", c,
                                    cl->geom.degree[d], d, MAX_DEGREE);
        if (cl->geom.dim != 3 || cl->attr.dim != 1)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, c, "cell %d: geometry/field dimensions", c);
        n_points += (size_t)(cl->geom.degree[0] + 1) * (cl->geom.degree[1] + 1) * (cl->geom.degree[2] + 1);
    }
    if (n_points > INT32_MAX / 5)
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1, "%zu control points exceed the GPU layout",
                            n_points);
    gpu_cell *gc = sc_calloc((size_t)cells->n_cells, sizeof *gc);
    double *pts = sc_calloc(5 * n_points, sizeof *pts);
    gpu_face *gf = sc_calloc((size_t)faces->n_faces, sizeof *gf);
    sc_status st = SC_OK;
    if (!gc || !pts || !gf) {
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory uploading the volume");
        goto done;
    }
    size_t at = 0;
    for (int c = 0; c < cells->n_cells; ++c) {
        const sc_volume_cell *cl = &cells->cells[c];
        const int n = (cl->geom.degree[0] + 1) * (cl->geom.degree[1] + 1) * (cl->geom.degree[2] + 1);
        gc[c] = (gpu_cell){.deg = {cl->geom.degree[0], cl->geom.degree[1], cl->geom.degree[2]},
                           .offset = (int32_t)at,
                           .degree_max = cl->degree_max,
                           .size = cl->size,
                           .attr_min = cl->attr_min,
                           .attr_max = cl->attr_max};
        /* Geometry (w x, w y, w z, w) and field (w f, w) share the weights (§4.2). */
        for (int i = 0; i < n; ++i, ++at) {
            memcpy(&pts[5 * at], &cl->geom.pw[4 * i], 4 * sizeof(double));
            pts[5 * at + 4] = cl->attr.pw[2 * i];
        }
    }
    for (int f = 0; f < faces->n_faces; ++f) {
        const sc_volume_face *fc = &faces->faces[f];
        gf[f] = (gpu_face){fc->cell,         fc->side,          fc->neighbor,      fc->neighbor_side,
                           fc->neighbor_sym, fc->surf.degree_u, fc->surf.degree_v, 0};
    }
    st = sc_gpu_buffer_create(&r->cells_gpu, sizeof *gc * (size_t)cells->n_cells, gc, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->points, sizeof *pts * 5 * n_points, pts, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&r->faces_gpu, sizeof *gf * (size_t)faces->n_faces, gf, err);
done:
    free(gc), free(pts), free(gf);
    return st;
}

/* The hulls as one triangle mesh, positions recentred on the model centre (float on the GPU),
 * guesses in owner-cell parameters. */
static sc_status upload_hulls(sc_iso_renderer *r, const sc_volume_faces *faces, const sc_volume_hull *hulls,
                              sc_error *err)
{
    size_t nv = 0, nt = 0;
    for (int f = 0; f < faces->n_faces; ++f)
        nv += (size_t)hulls[f].n_verts, nt += (size_t)hulls[f].n_tris;
    if (nv > (1u << 28) || nt > (1u << 28))
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1, "hull mesh too large");
    float *pos = sc_calloc(3 * nv + 1, sizeof *pos), *guess = sc_calloc(3 * nv + 1, sizeof *guess);
    uint32_t *idx = sc_calloc(3 * nt + 1, sizeof *idx), *tf = sc_calloc(nt + 1, sizeof *tf);
    sc_status st = SC_OK;
    if (!pos || !guess || !idx || !tf) {
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the hull mesh");
        goto done;
    }
    size_t v = 0, t = 0;
    for (int f = 0; f < faces->n_faces; ++f) {
        const sc_volume_hull *h = &hulls[f];
        const size_t base = v;
        for (int i = 0; i < h->n_verts; ++i, ++v) {
            double uvw[3];
            sc_volume_face_to_cell(faces->faces[f].side, &h->uv[2 * i], uvw);
            for (int k = 0; k < 3; ++k)
                pos[3 * v + k] = (float)(h->pos[3 * i + k] - r->origin[k]), guess[3 * v + k] = (float)uvw[k];
        }
        for (int i = 0; i < h->n_tris; ++i, ++t) {
            for (int k = 0; k < 3; ++k)
                idx[3 * t + k] = (uint32_t)(base + (size_t)h->tris[3 * i + k]);
            tf[t] = (uint32_t)f;
        }
    }
    const sc_hull_mesh_desc md = {.positions = pos,
                                  .guesses = guess,
                                  .vertex_count = (uint32_t)nv,
                                  .indices = idx,
                                  .triangle_face = tf,
                                  .triangle_count = (uint32_t)nt};
    st = sc_hull_mesh_create(&md, &r->mesh, err);
done:
    free(pos), free(guess), free(idx), free(tf);
    return st;
}

/* Compiles `path` with the frame's A-buffer defines, the A-buffer moved to bindings 8-10, and
 * the object's material spliced into volume/iso_output.glsl: program[0]; where the material may
 * write alpha also its opaque-speculative twin, program[1] (iso_output.glsl writes every hit to
 * the G-buffer and marks the transparent ones). The layers' own opacities may change without a
 * recompile, so the A-buffer path stays in program[0] regardless. */
static sc_status make_program(const sc_frame *frame, const sc_material *material, const char *path,
                              GLuint program[2], sc_error *err)
{
    sc_material_splice splice;
    sc_status st = sc_material_splice_build(&(sc_material_splice_desc){.program = material}, &splice, err);
    if (st != SC_OK)
        return st;
    const bool twin = splice.speculative;
    sc_material_splice_free(&splice);
    st = sc_material_splice_build(
        &(sc_material_splice_desc){.program = material, .renderer_transparent = true}, &splice, err);
    if (st != SC_OK)
        return st;
    enum { N = SC_ABUFFER_DEFINE_COUNT + SC_MATERIAL_DEFINE_COUNT };
    sc_shader_define defs[N];
    sc_frame_shader_defines(frame, defs);
    for (int i = 0; i < SC_ABUFFER_DEFINE_COUNT; ++i) {
        if (!strcmp(defs[i].name, "SC_ABUFFER_BINDING_PIXELS"))
            defs[i].value = STR(BINDING_AB_PIX);
        else if (!strcmp(defs[i].name, "SC_ABUFFER_BINDING_NODES"))
            defs[i].value = STR(BINDING_AB_NODES);
        else if (!strcmp(defs[i].name, "SC_ABUFFER_BINDING_COUNTERS"))
            defs[i].value = STR(BINDING_AB_CNT);
    }
    memcpy(defs + SC_ABUFFER_DEFINE_COUNT, splice.defines, sizeof splice.defines);
    sc_program_desc pd = {.compute = path, .compose = {.defines = defs, .define_count = N}};
    sc_material_splice_compose(&splice, &pd.compose);
    st = sc_program_cache_get(sc_frame_program_cache(frame), &pd, &program[0], err);
    if (st == SC_OK && twin) {
        sc_material_splice_speculate(&splice);
        memcpy(defs + SC_ABUFFER_DEFINE_COUNT, splice.defines, sizeof splice.defines);
        st = sc_program_cache_get(sc_frame_program_cache(frame), &pd, &program[1], err);
    }
    sc_material_splice_free(&splice);
    return st;
}

/* Isovalues, opacities and the face culling of §4.6.1.1 that depends on them: the faces whose
 * cells' field range holds an isovalue (or every boundary face with the boundary shown). Pass 3
 * reads the values as uniforms, pass 1 draws the visible list at every draw. */
static void set_values(sc_iso_renderer *r, const double *values, const float *alphas, int n)
{
    r->desc.n_values = n;
    for (int i = 0; i < n; ++i) {
        r->values[i] = values[i];
        r->alphas[i] = alphas ? fminf(fmaxf(alphas[i], 0.0f), 1.0f) : 1.0f;
        r->layers[i] = (sc_iso_layer){.value = r->values[i], .opaque = r->alphas[i] >= 1.0f};
    }
    r->desc.values = r->values, r->desc.alphas = r->alphas;
    const int boundary = r->desc.boundary != SC_ISO_BOUNDARY_OFF;
    r->n_visible = 0;
    for (int f = 0; f < r->faces->n_faces; ++f)
        if (sc_volume_face_needed(r->faces, r->cells, f, r->values, n, boundary) && r->hulls[f].n_tris > 0)
            r->visible[r->n_visible++] = (uint32_t)f;
    r->stats.faces_drawn = (int)r->n_visible;
    r->cpu_valid = 0; /* the C backend's cached hits were for the old values */
}

sc_status sc_iso_renderer_set_values(sc_iso_renderer *r, const double *values, const float *alphas, int n,
                                     sc_error *err)
{
    if (n < 1 || n > SC_ISO_MAX_VALUES || !values)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "1..%d isovalues required", SC_ISO_MAX_VALUES);
    set_values(r, values, alphas, n);
    return SC_OK;
}

sc_status sc_iso_renderer_create(const sc_frame *frame, const sc_volume_cells *cells,
                                 const sc_volume_faces *faces, const sc_volume_hull *hulls,
                                 const sc_iso_renderer_desc *desc, sc_iso_renderer **out, sc_error *err)
{
    *out = NULL;
    if (!desc || desc->n_values < 1 || desc->n_values > SC_ISO_MAX_VALUES || !desc->values)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "1..%d isovalues required", SC_ISO_MAX_VALUES);
    if (!cells->n_cells || !faces->n_faces)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "empty volume");
    sc_iso_renderer *r = sc_calloc(1, sizeof *r);
    if (!r)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the iso renderer");
    r->desc = *desc;
    r->programs = sc_frame_program_cache(frame);
    r->cells = cells, r->faces = faces, r->hulls = hulls;
    r->backend = desc->backend != SC_ISO_BACKEND_AUTO ? desc->backend
                 : sc_frame_caps(frame)->software     ? SC_ISO_BACKEND_CPU
                                                      : SC_ISO_BACKEND_GPU;
    if (!(r->desc.boundary_alpha > 0))
        r->desc.boundary_alpha = 0.3f;
    r->range_min = desc->range_min, r->range_max = desc->range_max;
    if (r->range_min == 0 && r->range_max == 0)
        r->range_min = cells->attr_min, r->range_max = cells->attr_max;
    r->aabb = cells->aabb;
    r->origin[0] = 0.5 * (cells->aabb.min.x + cells->aabb.max.x);
    r->origin[1] = 0.5 * (cells->aabb.min.y + cells->aabb.max.y);
    r->origin[2] = 0.5 * (cells->aabb.min.z + cells->aabb.max.z);
    r->budget = desc->ilist_budget_pages;
    r->visible = sc_calloc((size_t)faces->n_faces, sizeof *r->visible);
    sc_status st = r->visible ? SC_OK : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        set_values(r, desc->values, desc->alphas, desc->n_values);
    /* The C backend needs only its output program: no model on the GPU, no pass-3 compile
     * (on llvmpipe the slow part). */
    const int gpu = r->backend == SC_ISO_BACKEND_GPU;
    if (st == SC_OK && gpu)
        st = upload_model(r, cells, faces, err);
    if (st == SC_OK && gpu)
        st = upload_hulls(r, faces, hulls, err);
    if (st == SC_OK && gpu)
        st = sc_pass1_create(&r->pass1, err);
    if (st == SC_OK && gpu)
        st = sc_pass2_create(&r->pass2, err);
    if (st == SC_OK && gpu)
        st = sc_gpu_timer_create(SLOTS, &r->timer, err);
    for (int i = 0; st == SC_OK && gpu && i < 4; ++i)
        st = sc_gpu_buffer_create(&r->scratch[i], k_scratch_bytes[i] * TILE * TILE, NULL, err);
    if (st == SC_OK)
        st =
            gpu ? make_program(frame, desc->program, "volume/pass3_raycast.comp.glsl", r->program, err)
                : make_program(frame, desc->program, "volume/iso_cpu_write.comp.glsl", r->write_program, err);
    if (st != SC_OK) {
        sc_iso_renderer_destroy(r);
        return st;
    }
    r->stats.backend = r->backend;
    *out = r;
    return SC_OK;
}

void sc_iso_renderer_destroy(sc_iso_renderer *r)
{
    if (!r)
        return;
    sc_gpu_buffer_destroy(&r->cells_gpu), sc_gpu_buffer_destroy(&r->points),
        sc_gpu_buffer_destroy(&r->faces_gpu);
    for (int i = 0; i < 4; ++i)
        sc_gpu_buffer_destroy(&r->scratch[i]);
    sc_hull_mesh_destroy(r->mesh);
    sc_material_gpu_destroy(&r->material);
    sc_pass1_destroy(r->pass1), sc_pass2_destroy(r->pass2);
    sc_ilist_destroy(r->list);
    sc_gpu_timer_destroy(r->timer);
    for (int k = 0; k < 2; ++k) {
        if (r->program[k])
            sc_program_cache_release(r->programs, r->program[k]);
        if (r->write_program[k])
            sc_program_cache_release(r->programs, r->write_program[k]);
    }
    sc_gpu_buffer_destroy(&r->cpu_pixels), sc_gpu_buffer_destroy(&r->cpu_records);
    free(r->visible);
    free(r);
}

void sc_iso_renderer_get_stats(const sc_iso_renderer *r, sc_iso_renderer_stats *stats)
{
    *stats = r->stats;
}

sc_status sc_iso_renderer_check(const sc_iso_renderer *r, sc_error *warning)
{
    for (int i = 0; i < r->desc.n_values; ++i)
        if (r->values[i] < r->cells->attr_min || r->values[i] > r->cells->attr_max)
            return sc_error_set(warning, SC_ERR_INVALID, NULL, 0, -1,
                                "isovalue %g lies outside the field's range [%g, %g]: it has no isosurface",
                                r->values[i], r->cells->attr_min, r->cells->attr_max);
    int first;
    const int folded = sc_volume_cells_folded(r->cells, &first);
    if (folded > 0)
        return sc_error_set(
            warning, SC_ERR_INVALID, NULL, 0, first,
            "the geometry folds over itself in %d of %d cells (first: cell %d, patch %d): the "
            "Jacobian changes sign, isosurfaces and boundary are ill-defined there",
            folded, r->cells->n_cells, first, r->cells->cells[first].patch);
    return SC_OK;
}

sc_iso_backend sc_iso_renderer_backend(const sc_iso_renderer *r)
{
    return r->backend;
}

static sc_status ensure_list(sc_iso_renderer *r, int w, int h, sc_error *err)
{
    if (r->list) {
        int lw, lh;
        sc_ilist_size(r->list, &lw, &lh);
        if (lw == w && lh == h)
            return SC_OK;
        sc_ilist_destroy(r->list);
        r->list = NULL;
    }
    /* An 8 x 8 grid at small sizes: counters should serve a few hundred pixels
     * (docs/interval-lists.md); 64 x 64 from full HD on. */
    const int grid = w * h >= 1920 * 1080 ? 64 : w * h >= 512 * 512 ? 32 : 8;
    const sc_ilist_desc d = {
        .width = w, .height = h, .grid_x = grid, .grid_y = grid, .budget_pages = r->budget};
    return sc_ilist_create(&d, &r->list, err);
}

/* The uniforms of volume/iso_output.glsl and of the object's material. */
static sc_status set_output_uniforms(sc_iso_renderer *r, GLuint p, const sc_camera *cam, int w, int h,
                                     sc_error *err)
{
    glUniform1i(glGetUniformLocation(p, "u_object_id"), r->desc.object_id);
    glUniform1f(glGetUniformLocation(p, "u_roughness"), 0.45f);
    glUniform1f(glGetUniformLocation(p, "u_metalness"), 0.0f);
    /* Eye-space x, y of a hit from its pixel and depth: per unit depth (perspective), or the
     * fixed half extent of the view (orthographic). */
    const bool ortho = cam->projection == SC_PROJECTION_ORTHOGRAPHIC;
    const double t =
        ortho ? 0.5 * cam->ortho_height : tan(0.5 * cam->fov_y_deg * 3.14159265358979323846 / 180.0);
    glUniform2f(glGetUniformLocation(p, "u_eye_per_depth"), (float)(t * w / h), (float)t);
    glUniform1i(glGetUniformLocation(p, "u_eye_orthographic"), ortho);
    return sc_material_gpu_bind(&r->material, r->desc.program, p, cam, w, h, err);
}

static sc_status set_uniforms(sc_iso_renderer *r, const sc_camera *cam, int w, int h, sc_error *err)
{
    const GLuint p = r->program[r->variant];
    double view[16];
    sc_camera_view_matrix(cam, view); /* rows: right, up, back */
    glUniform2i(glGetUniformLocation(p, "u_size"), w, h);
    glUniform3d(glGetUniformLocation(p, "u_eye"), cam->eye.x, cam->eye.y, cam->eye.z);
    glUniform3d(glGetUniformLocation(p, "u_right"), view[0], view[1], view[2]);
    glUniform3d(glGetUniformLocation(p, "u_up"), view[4], view[5], view[6]);
    glUniform3d(glGetUniformLocation(p, "u_back"), view[8], view[9], view[10]);
    glUniform1d(glGetUniformLocation(p, "u_tan_half_fov"),
                tan(0.5 * cam->fov_y_deg * 3.14159265358979323846 / 180.0));
    glUniform1d(glGetUniformLocation(p, "u_aspect"), (double)cam->width / (double)cam->height);
    glUniform1d(glGetUniformLocation(p, "u_ortho_half_height"),
                cam->projection == SC_PROJECTION_ORTHOGRAPHIC ? 0.5 * cam->ortho_height : 0.0);
    glUniform1d(glGetUniformLocation(p, "u_pixel"), sc_iso_renderer_pixel(cam, r->aabb));
    glUniform1i(glGetUniformLocation(p, "u_n_layers"), r->desc.n_values);
    glUniform1dv(glGetUniformLocation(p, "u_iso"), r->desc.n_values, r->values);
    glUniform1fv(glGetUniformLocation(p, "u_alpha"), r->desc.n_values, r->alphas);
    glUniform1i(glGetUniformLocation(p, "u_boundary"), (int)r->desc.boundary);
    glUniform1f(glGetUniformLocation(p, "u_boundary_alpha"), r->desc.boundary_alpha);
    glUniform1d(glGetUniformLocation(p, "u_range_min"), r->range_min);
    glUniform1d(glGetUniformLocation(p, "u_range_max"), r->range_max);
    glUniform1i(glGetUniformLocation(p, "u_face_method"), (int)r->desc.face_method);
    glUniform1i(glGetUniformLocation(p, "u_iso_method"), (int)r->desc.iso_method);
    glUniform1d(glGetUniformLocation(p, "u_equidistant_step"), r->desc.equidistant_step);
    sc_status st = set_output_uniforms(r, p, cam, w, h, err);
    /* The iteration limits of the C references' defaults (point_eval.h, ray_face.h, iso_search.h). */
    glUniform1i(glGetUniformLocation(p, "u_point_eval_iters"), 24);
    glUniform1i(glGetUniformLocation(p, "u_newton_iters"), 16);
    glUniform1i(glGetUniformLocation(p, "u_face_samples"), 64);
    glUniform1i(glGetUniformLocation(p, "u_iso_samples"), 4096);
    glUniform1i(glGetUniformLocation(p, "u_guess_tries"), 2);
    return st;
}

/* The A-buffer at pass 3's bindings and the G-buffer channels as images 0-5. */
static void bind_outputs(const sc_gbuffer *gb, const sc_abuffer *ab)
{
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_AB_PIX, ab->pixels.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_AB_NODES, ab->nodes.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_AB_CNT, ab->counters.id);
    for (int c = 0; c < SC_GBUFFER_CHANNELS; ++c)
        glBindImageTexture((GLuint)c, gb->channels[c].id, 0, GL_FALSE, 0, GL_READ_WRITE,
                           gb->channels[c].format);
}

static void unbind_images(void)
{
    for (int c = 0; c < SC_GBUFFER_CHANNELS; ++c)
        glBindImageTexture((GLuint)c, 0, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32F);
}

static sc_status draw_gpu(sc_iso_renderer *r, const sc_frame *frame, sc_error *err)
{
    const sc_camera *cam = sc_frame_camera(frame);
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    const sc_abuffer *ab = sc_frame_abuffer(frame);
    sc_status st = ensure_list(r, gb->width, gb->height, err);
    if (st != SC_OK)
        return st;
    float mv[16], mvp[16];
    sc_camera_gl_matrices(cam, r->origin, mv, mvp);
    sc_gpu_timer_begin(r->timer, 0);
    st = sc_pass1_build(r->pass1, r->mesh, r->visible, r->n_visible, mv, mvp, r->list, &r->stats.ilist,
                        &r->stats.reruns, err);
    sc_gpu_timer_end(r->timer, 0);
    if (st == SC_OK) {
        sc_gpu_timer_begin(r->timer, 1);
        st = sc_pass2_sort(r->pass2, r->list, r->desc.sort, err);
        sc_gpu_timer_end(r->timer, 1);
    }
    if (st != SC_OK)
        return st;
    sc_gpu_timer_begin(r->timer, 2);
    glUseProgram(r->program[r->variant]);
    sc_ilist_bind(r->list, r->program[r->variant]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_CELLS, r->cells_gpu.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_POINTS, r->points.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_FACES, r->faces_gpu.id);
    bind_outputs(gb, ab);
    st = set_uniforms(r, cam, gb->width, gb->height, err);
    if (st != SC_OK)
        return st;
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_FRAMEBUFFER_BARRIER_BIT);
    for (int i = 0; i < 4; ++i)
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SCRATCH + (GLuint)i, r->scratch[i].id);
    const GLint tile_loc = glGetUniformLocation(r->program[r->variant], "u_tile_origin");
    for (int ty = 0; ty < gb->height; ty += TILE) {
        for (int tx = 0; tx < gb->width; tx += TILE) {
            glUniform2i(tile_loc, tx, ty);
            glDispatchCompute(TILE / 8, TILE / 8, 1);
            /* The next tile reuses the scratch slots. */
            glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        }
        if (r->desc.progress) { /* waiting for each row of tiles is the price of reporting */
            glFinish();
            r->desc.progress(r->desc.progress_user, fmin(1.0, (double)(ty + TILE) / gb->height));
        }
    }
    glMemoryBarrier(GL_ALL_BARRIER_BITS);
    sc_gpu_timer_end(r->timer, 2);
    unbind_images();
    glUseProgram(0);
    r->stats.budget = sc_ilist_budget(r->list);
    r->stats.ms_lists = sc_gpu_timer_ms(r->timer, 0);
    r->stats.ms_sort = sc_gpu_timer_ms(r->timer, 1);
    r->stats.ms_raycast = sc_gpu_timer_ms(r->timer, 2);
    return SC_OK;
}

/* (Re)creates buf with at least `size` bytes and uploads data. */
static sc_status upload_grow(sc_gpu_buffer *buf, size_t size, const void *data, sc_error *err)
{
    if (buf->id && buf->size >= size)
        return sc_gpu_buffer_upload(buf, 0, size, data, err);
    sc_gpu_buffer_destroy(buf);
    return sc_gpu_buffer_create(buf, size, data, err);
}

/* The C backend: passes 1-3 on the CPU (iso_cpu.c), then the output program writes the hits.
 * The hits do not depend on other renderers (earlier geometry is compared in the output
 * program), so a re-draw with the same camera (an A-buffer overflow restart) reuses them. */
static sc_status draw_cpu(sc_iso_renderer *r, const sc_frame *frame, sc_error *err)
{
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    const sc_abuffer *ab = sc_frame_abuffer(frame);
    sc_camera cam = *sc_frame_camera(frame);
    cam.width = gb->width, cam.height = gb->height;
    if (!r->cpu_valid || memcmp(&cam, &r->cpu_camera, sizeof cam)) {
        const sc_iso_cpu_desc d = {.camera = &cam,
                                   .layers = r->layers,
                                   .n_layers = r->desc.n_values,
                                   .boundary = (sc_raycast_boundary)r->desc.boundary,
                                   .pixel = sc_iso_renderer_pixel(&cam, r->aabb),
                                   .range_min = r->range_min,
                                   .range_max = r->range_max,
                                   .face_method = r->desc.face_method,
                                   .iso_method = r->desc.iso_method,
                                   .equidistant_step = r->desc.equidistant_step,
                                   .threads = r->desc.threads,
                                   .progress = r->desc.progress,
                                   .progress_user = r->desc.progress_user};
        const double t0 = (1e3 * sc_clock_now());
        sc_iso_cpu_image im;
        sc_status st = sc_iso_cpu_render(r->cells, r->faces, r->hulls, &d, &im, err);
        r->stats.ms_lists = r->stats.ms_sort = 0;
        r->stats.ms_raycast = (1e3 * sc_clock_now()) - t0;
        if (st == SC_OK)
            st = upload_grow(&r->cpu_pixels, sizeof *im.pixels * (size_t)im.width * (size_t)im.height,
                             im.pixels, err);
        if (st == SC_OK)
            st = upload_grow(&r->cpu_records, sizeof *im.records * (im.n_records + 1), im.records, err);
        r->stats.threads = im.threads;
        sc_iso_cpu_image_free(&im);
        if (st != SC_OK)
            return st;
        r->cpu_camera = cam, r->cpu_valid = 1;
    }
    const GLuint p = r->write_program[r->variant];
    glUseProgram(p);
    bind_outputs(gb, ab);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SCRATCH, r->cpu_pixels.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_SCRATCH + 1, r->cpu_records.id);
    glUniform2i(glGetUniformLocation(p, "u_size"), gb->width, gb->height);
    glUniform1fv(glGetUniformLocation(p, "u_alpha"), r->desc.n_values, r->alphas);
    glUniform1f(glGetUniformLocation(p, "u_boundary_alpha"), r->desc.boundary_alpha);
    sc_status st = set_output_uniforms(r, p, &cam, gb->width, gb->height, err);
    if (st != SC_OK)
        return st;
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_FRAMEBUFFER_BARRIER_BIT);
    glDispatchCompute((GLuint)(gb->width + 7) / 8, (GLuint)(gb->height + 7) / 8, 1);
    glMemoryBarrier(GL_ALL_BARRIER_BITS);
    unbind_images();
    glUseProgram(0);
    return SC_OK;
}

sc_status sc_iso_renderer_add_to_frame(sc_iso_renderer *r, sc_frame *frame, sc_error *err)
{
    bool opaque = r->desc.boundary != SC_ISO_BOUNDARY_TRANSPARENT;
    for (int i = 0; i < r->desc.n_values; ++i)
        opaque &= !(r->alphas[i] < 1.0f);
    /* A twin drawn while a layer is transparent would only miss (correctly, but every time). */
    if (opaque && (r->program[1] || r->write_program[1]))
        return sc_frame_add_speculative_geometry(frame, sc_iso_renderer_draw, r, err);
    return sc_frame_add_geometry(frame, sc_iso_renderer_draw, r, err);
}

sc_status sc_iso_renderer_draw(void *renderer, const sc_frame *frame, sc_error *err)
{
    sc_iso_renderer *r = renderer;
    r->variant = sc_frame_speculating(frame) && (r->program[1] || r->write_program[1]) ? 1 : 0;
    const sc_status st = r->backend == SC_ISO_BACKEND_CPU ? draw_cpu(r, frame, err) : draw_gpu(r, frame, err);
    /* The frame's state for the next renderer: A-buffer at its bindings, G-buffer bound. */
    sc_abuffer_bind(sc_frame_abuffer(frame));
    sc_gbuffer_bind(sc_frame_gbuffer(frame));
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    if (st != SC_OK)
        return st;
    return sc_gl_check("iso renderer", err);
}
