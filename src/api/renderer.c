/* sc_renderer (sc_renderer.h): one frame pipeline (render/frame.h) and, per scene object, the
 * geometry renderer that uploaded it — surface (ch. 3), mesh, or isosurface (ch. 4) — kept while
 * the object's revision stays the same. */
#include "api/renderer_state.h"

#include "core/alloc.h"
#include "core/error.h"
#include "render/frame.h"
#include "render/mesh/mesh_renderer.h"
#include "render/surface/surface_renderer.h"
#include "render/volume/iso_renderer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The background of `splinecast render` and of every renderer by default. */
static const float k_background[3] = {0.92f, 0.93f, 0.95f};

typedef struct gpu_object {
    sc_object_id id;
    unsigned revision;
    sc_object_kind kind;
    void *impl;  /* sc_surface_renderer / sc_mesh_renderer / sc_iso_renderer; NULL once dropped */
    int uploads; /* times this object's GPU data were built by this renderer (sidecar "uploads") */
    /* volumes: what the iso renderer was made for beyond its isovalues and opacity */
    int prepare_count;
    sc_volume_boundary boundary;
    float boundary_alpha;
} gpu_object;

struct sc_renderer {
    sc_gpu_context *gpu;
    sc_renderer_desc desc; /* defaults filled in; background points at bg */
    float bg[3];
    sc_frame *frame;
    double crack_tolerance; /* what the frame was created with */
    gpu_object *objects;
    int n_objects, cap_objects;
    sc_scene *scene;
    unsigned long long scene_serial; /* of `scene` when it was synchronised */
};

sc_scene *sc_renderer_scene(const sc_renderer *r)
{
    return r->scene;
}

static void destroy_impl(gpu_object *g)
{
    if (g->kind == SC_OBJECT_MODEL)
        sc_surface_renderer_destroy(g->impl);
    else if (g->kind == SC_OBJECT_MESH)
        sc_mesh_renderer_destroy(g->impl);
    else
        sc_iso_renderer_destroy(g->impl);
    g->impl = NULL;
}

/* Destroys every object's GPU data; the entries stay (impl NULL) so that the next sync counts
 * their uploads on. */
static void drop_objects(sc_renderer *r)
{
    for (int i = 0; i < r->n_objects; ++i)
        destroy_impl(&r->objects[i]);
}

static sc_status normalise(const sc_renderer_desc *in, sc_renderer_desc *d, float bg[3], sc_error *err)
{
    *d = in ? *in : (sc_renderer_desc){0};
    d->width = d->width ? d->width : 512;
    d->height = d->height ? d->height : 512;
    d->aa_samples = d->aa_samples ? d->aa_samples : 4;
    d->pixels_per_segment = d->pixels_per_segment > 0 ? d->pixels_per_segment : 4;
    memcpy(bg, d->background ? d->background : k_background, 3 * sizeof(float));
    d->background = bg;
    if (d->width < 1 || d->height < 1 || d->width > 16384 || d->height > 16384)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "renderer size %dx%d out of range (1..16384)",
                            d->width, d->height);
    if (d->aa < SC_ANTIALIAS_COVERAGE || d->aa > SC_ANTIALIAS_SSAA || d->aa_samples < 2 || d->aa_samples > 8)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "unknown anti-aliasing mode or samples not 2..8");
    if (d->trimming < SC_TRIMMING_KD || d->trimming > SC_TRIMMING_CURVE_LIST)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown trimming method %d", (int)d->trimming);
    if (!(d->pixels_per_segment >= 0.25 && d->pixels_per_segment <= 1000))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "pixels_per_segment outside 0.25..1000");
    if ((int)d->abuffer < 0 || d->abuffer >= SC_ABUFFER_INSERT_COUNT)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown A-buffer strategy %d",
                            (int)d->abuffer);
    if ((int)d->volume_backend < SC_VOLUME_BACKEND_AUTO || d->volume_backend > SC_VOLUME_BACKEND_CPU)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown volume backend %d",
                            (int)d->volume_backend);
    if ((int)d->tonemap < SC_TONEMAP_NONE || d->tonemap > SC_TONEMAP_ACES)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown tone mapping %d", (int)d->tonemap);
    if (!(d->exposure >= 0) || !isfinite(d->exposure))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "exposure %g is not a finite number >= 0",
                            (double)d->exposure);
    for (int k = 0; k < 3; ++k)
        if (!(d->outline_color[k] >= 0) || !isfinite(d->outline_color[k]))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "outline_color[%d] is not a finite number >= 0", k);
    if ((int)d->light_grid < 0 || d->light_grid >= SC_LIGHT_RASTER_COUNT)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown light-grid mode %d",
                            (int)d->light_grid);
    if (!(d->abuffer_saturation == 0 || (d->abuffer_saturation > 0 && d->abuffer_saturation < 1)))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "abuffer_saturation outside (0, 1)");
    for (int k = 0; k < 3; ++k)
        if (!isfinite(bg[k]))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "background[%d] is not finite", k);
    return SC_OK;
}

/* (Re)creates the frame pipeline for the desc and a crack-fill tolerance; drops GPU objects,
 * which are compiled for a frame's A-buffer variant. */
static sc_status make_frame(sc_renderer *r, double crack_tolerance, sc_error *err)
{
    drop_objects(r);
    sc_frame_destroy(r->frame);
    r->frame = NULL;
    const sc_frame_desc fd = {
        .width = r->desc.width,
        .height = r->desc.height,
        .no_fxaa = r->desc.aa != SC_ANTIALIAS_FXAA,
        .supersample = r->desc.aa == SC_ANTIALIAS_SSAA ? r->desc.aa_samples : 0,
        .crack_fill = !r->desc.no_crack_fill,
        .crack_tolerance = crack_tolerance,
        .background = {r->bg[0], r->bg[1], r->bg[2]},
        .insert = r->desc.abuffer,
        .abuffer_saturation = r->desc.abuffer_saturation,
        .light_raster = r->desc.light_grid,
        .tonemap = r->desc.tonemap,
        .exposure = r->desc.exposure,
        .outline = r->desc.outline,
        .outline_color = {r->desc.outline_color[0], r->desc.outline_color[1], r->desc.outline_color[2]}};
    const sc_gpu_caps *caps = sc_gpu_context_caps(r->gpu);
    if (!sc_abuffer_insert_available(caps, fd.insert))
        return sc_error_set(
            err, SC_ERR_UNSUPPORTED, NULL, 0, -1,
            "A-buffer strategy %s needs 64-bit atomics (GL_NV_shader_atomic_int64), which %s lacks",
            sc_abuffer_insert_name(fd.insert), caps->renderer);
    sc_status st = sc_frame_create(r->gpu, &fd, &r->frame, err);
    if (st == SC_OK)
        sc_frame_set_owner(r->frame, r);
    r->crack_tolerance = crack_tolerance;
    return st;
}

sc_status sc_renderer_create(sc_gpu_context *gpu, const sc_renderer_desc *desc, sc_renderer **out,
                             sc_error *err)
{
    if (!out || !gpu)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_renderer_create: gpu and out are required");
    *out = NULL;
    sc_renderer *r = sc_calloc(1, sizeof *r);
    if (!r)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the renderer");
    r->gpu = gpu;
    sc_status st = normalise(desc, &r->desc, r->bg, err);
    if (st == SC_OK)
        st = make_frame(r, 0, err);
    if (st != SC_OK) {
        sc_renderer_destroy(r);
        return st;
    }
    *out = r;
    return SC_OK;
}

void sc_renderer_destroy(sc_renderer *r)
{
    if (!r)
        return;
    drop_objects(r);
    free(r->objects);
    sc_frame_destroy(r->frame);
    free(r);
}

sc_status sc_renderer_configure(sc_renderer *r, const sc_renderer_desc *desc, sc_error *err)
{
    sc_renderer_desc d;
    float bg[3];
    sc_status st = normalise(desc, &d, bg, err);
    if (st != SC_OK)
        return st;
    const sc_renderer_desc old = r->desc;
    const int frame_changed =
        d.width != old.width || d.height != old.height || d.no_crack_fill != old.no_crack_fill ||
        (d.aa == SC_ANTIALIAS_FXAA) != (old.aa == SC_ANTIALIAS_FXAA) || memcmp(bg, r->bg, sizeof bg) ||
        (d.aa == SC_ANTIALIAS_SSAA) != (old.aa == SC_ANTIALIAS_SSAA) ||
        (d.aa == SC_ANTIALIAS_SSAA && d.aa_samples != old.aa_samples) || d.abuffer != old.abuffer ||
        d.abuffer_saturation != old.abuffer_saturation || d.light_grid != old.light_grid ||
        d.tonemap != old.tonemap || d.exposure != old.exposure || d.outline != old.outline ||
        memcmp(d.outline_color, old.outline_color, sizeof d.outline_color);
    const int surfaces_changed = d.aa != old.aa || d.aa_samples != old.aa_samples ||
                                 d.trimming != old.trimming || d.single_pass != old.single_pass ||
                                 d.pixels_per_segment != old.pixels_per_segment;
    r->desc = d;
    memcpy(r->bg, bg, sizeof bg);
    r->desc.background = r->bg;
    if (frame_changed)
        return make_frame(r, r->crack_tolerance, err);
    const int volumes_changed = d.volume_backend != old.volume_backend || !d.progress != !old.progress;
    for (int i = 0; i < r->n_objects; ++i) /* only the surface renderers depend on these, and the */
        if ((surfaces_changed && r->objects[i].kind == SC_OBJECT_MODEL) || /* volumes on the backend */
            (volumes_changed && r->objects[i].kind == SC_OBJECT_VOLUME))
            r->objects[i].revision = 0, r->objects[i].prepare_count = -1; /* -1: a rebuild */
    return SC_OK;
}

static const gpu_object *find_gpu(const sc_renderer *r, sc_object_id id)
{
    for (int i = 0; i < r->n_objects; ++i)
        if (r->objects[i].id == id && r->objects[i].impl)
            return &r->objects[i];
    return NULL;
}

/* The ray caster's fraction of rays done as the renderer's "render" progress. */
static void iso_progress(void *user, double fraction)
{
    const sc_renderer *r = user;
    r->desc.progress(r->desc.progress_user, "render", (long long)(1000 * fraction), 1000);
}

static void iso_alphas(const sc_scene_object *o, float alphas[SC_SCENE_MAX_ISOVALUES])
{
    for (int i = 0; i < o->desc.n_isovalues; ++i)
        alphas[i] = o->desc.alpha > 0 ? o->desc.alpha : 1;
}

/* A volume whose update changed only its isovalues or opacity (same prepared cells, same boundary):
 * its iso renderer takes the new values as uniforms — nothing is re-uploaded or recompiled. */
static bool update_iso_values(gpu_object *g, const sc_scene_object *o, sc_error *err)
{
    if (g->kind != SC_OBJECT_VOLUME || o->prepare_count != g->prepare_count ||
        o->desc.boundary != g->boundary || o->desc.boundary_alpha != g->boundary_alpha ||
        o->desc.n_isovalues < 1)
        return false;
    float alphas[SC_SCENE_MAX_ISOVALUES];
    iso_alphas(o, alphas);
    if (sc_iso_renderer_set_values(g->impl, o->desc.isovalues, alphas, o->desc.n_isovalues, err) != SC_OK)
        return false;
    g->revision = o->revision;
    return true;
}

static sc_surface_face_material face_material(const sc_material_desc *m)
{
    return m ? (sc_surface_face_material){m->alpha > 0 ? m->alpha : 1, sc_scene_material_roughness(m),
                                          m->metalness}
             : (sc_surface_face_material){1, 0.5f, 0};
}

/* A model's alpha, roughness and metalness per face: the object material's, then its face
 * materials' (the scene checked their ranges; their colours are in the model's faces). NULL
 * where the model has no faces. */
static sc_status face_materials(const sc_scene *scene, const sc_scene_object *o, const sc_material_desc *m,
                                sc_surface_face_material **out, sc_error *err)
{
    *out = NULL;
    const int n = o->model->n_faces;
    if (n <= 0)
        return SC_OK;
    sc_surface_face_material *f = sc_calloc((size_t)n, sizeof *f);
    if (!f)
        return sc_error_set(err, SC_ERR_NOMEM, o->file, 0, -1, "out of memory for face materials");
    for (int i = 0; i < n; ++i)
        f[i] = face_material(m);
    for (int k = 0; k < o->desc.n_face_materials; ++k) {
        const sc_face_material *fm = &o->desc.face_materials[k];
        for (int i = fm->first; i <= fm->last && i < n; ++i)
            f[i] = face_material(sc_scene_material(scene, fm->material));
    }
    *out = f;
    return SC_OK;
}

static sc_status create_impl(sc_renderer *r, sc_scene *scene, const sc_scene_object *o, gpu_object *g,
                             sc_error *err)
{
    g->id = o->id, g->revision = o->revision, g->kind = o->kind, g->impl = NULL;
    const sc_material_desc *m = sc_scene_material(scene, o->desc.material);
    if (o->kind == SC_OBJECT_MODEL) {
        /* SSAA is the frame's: its surfaces are drawn as without AA, at the samples' size */
        static const sc_aa_mode aa[] = {SC_AA_COVERAGE, SC_AA_NONE, SC_AA_FXAA, SC_AA_SUPERSAMPLE,
                                        SC_AA_NONE};
        static const sc_trim_method trim[] = {SC_TRIM_KD, SC_TRIM_DOUBLE_BINARY, SC_TRIM_CURVE_LIST};
        sc_surface_face_material *faces = NULL;
        sc_status st = face_materials(scene, o, m, &faces, err);
        if (st != SC_OK)
            return st;
        const sc_surface_renderer_desc d = {.trim = trim[r->desc.trimming],
                                            .aa = aa[r->desc.aa],
                                            .aa_samples = r->desc.aa_samples,
                                            .single_pass = r->desc.single_pass,
                                            .pixels_per_segment = r->desc.pixels_per_segment,
                                            .object_id = (int)o->id,
                                            .program = m ? m->program : NULL,
                                            .faces = faces};
        st = sc_surface_renderer_create(r->frame, o->model, &d, (sc_surface_renderer **)&g->impl, err);
        free(faces);
        return st;
    }
    if (o->kind == SC_OBJECT_MESH) {
        /* A scene material's program replaces the file's texture material. */
        sc_mesh_renderer_desc d = {.object_id = (int)o->id,
                                   .program = m && m->program ? m->program : o->file_material};
        if (m) {
            const sc_constant_material grey = sc_constant_material_default();
            const bool no_color = m->program && !m->color[0] && !m->color[1] && !m->color[2];
            memcpy(d.material.albedo, no_color ? grey.albedo : m->color, sizeof d.material.albedo);
            d.material.alpha = m->alpha > 0 ? m->alpha : 1;
            d.material.roughness = sc_scene_material_roughness(m);
            d.material.metalness = m->metalness;
        }
        return sc_mesh_renderer_create(r->frame, &o->mesh, &d, (sc_mesh_renderer **)&g->impl, err);
    }
    float alphas[SC_SCENE_MAX_ISOVALUES];
    iso_alphas(o, alphas);
    g->prepare_count = o->prepare_count, g->boundary = o->desc.boundary,
    g->boundary_alpha = o->desc.boundary_alpha;
    static const sc_iso_boundary boundary[] = {SC_ISO_BOUNDARY_OFF, SC_ISO_BOUNDARY_OPAQUE,
                                               SC_ISO_BOUNDARY_TRANSPARENT};
    static const sc_iso_backend backends[] = {SC_ISO_BACKEND_AUTO, SC_ISO_BACKEND_GPU, SC_ISO_BACKEND_CPU};
    const sc_iso_renderer_desc d = {.values = o->desc.isovalues,
                                    .alphas = alphas,
                                    .n_values = o->desc.n_isovalues,
                                    .boundary = boundary[o->desc.boundary],
                                    .boundary_alpha = o->desc.boundary_alpha,
                                    .object_id = (int)o->id,
                                    .backend = backends[r->desc.volume_backend],
                                    .progress = r->desc.progress ? iso_progress : NULL,
                                    .progress_user = r,
                                    .program = m ? m->program : NULL};
    return sc_iso_renderer_create(r->frame, o->cells, o->faces, o->hulls, &d, (sc_iso_renderer **)&g->impl,
                                  err);
}

/* Brings the GPU objects in line with the scene: drops those of removed or changed objects,
 * uploads new ones, and lists the visible ones in the frame — volumes last, since their ray
 * caster stops at the depth the rasterised geometry left (iso_renderer.h). */
static sc_status sync(sc_renderer *r, sc_scene *scene, sc_error *err)
{
    int n = 0;
    sc_scene_object *objs = sc_scene_object_list(scene, &n);
    gpu_object *next = sc_calloc((size_t)n + 1, sizeof *next);
    if (!next)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    for (int i = 0; i < r->n_objects; ++i) { /* keep what is unchanged, drop the rest */
        gpu_object *g = &r->objects[i];
        const sc_scene_object *o = sc_scene_object_find(scene, g->id);
        if (o && sc_scene_serial(scene) == r->scene_serial &&
            (o->revision == g->revision || update_iso_values(g, o, NULL)))
            continue;
        destroy_impl(g); /* impl NULL: dropped; the id stays for its upload count */
    }
    int todo = 0, done = 0;
    for (int i = 0; i < n; ++i)
        todo += !find_gpu(r, objs[i].id);
    sc_status st = SC_OK;
    for (int i = 0; i < n && st == SC_OK; ++i) {
        const gpu_object *have = find_gpu(r, objs[i].id);
        if (have) {
            next[i] = *have;
            continue;
        }
        if (r->desc.progress)
            r->desc.progress(r->desc.progress_user, "upload", done, todo);
        int uploads = 0;
        for (int k = 0; k < r->n_objects; ++k)
            if (r->objects[k].id == objs[i].id)
                uploads = r->objects[k].uploads;
        st = create_impl(r, scene, &objs[i], &next[i], err);
        next[i].uploads = uploads + 1;
        if (st != SC_OK)
            sc_error_prefix(err, "%s: ", objs[i].file);
        ++done;
    }
    if (st != SC_OK) { /* the objects created in this call are dropped with the old list */
        for (int i = 0; i < n; ++i)
            if (next[i].impl && !find_gpu(r, next[i].id))
                destroy_impl(&next[i]);
        for (int i = 0; i < r->n_objects; ++i)
            destroy_impl(&r->objects[i]);
        free(r->objects);
        r->objects = NULL, r->n_objects = r->cap_objects = 0;
        free(next);
        return st;
    }
    free(r->objects);
    r->objects = next, r->n_objects = n, r->cap_objects = n + 1;
    r->scene = scene;
    r->scene_serial = sc_scene_serial(scene);
    sc_frame_clear_geometry(r->frame);
    for (int pass = 0; pass < 2 && st == SC_OK; ++pass)
        for (int i = 0; i < n && st == SC_OK; ++i) {
            const gpu_object *g = &r->objects[i];
            if (objs[i].desc.hidden || (g->kind == SC_OBJECT_VOLUME) != (pass == 1))
                continue;
            if (g->kind == SC_OBJECT_MESH) {
                st = sc_mesh_renderer_add_to_frame(g->impl, r->frame, err);
                continue;
            }
            if (g->kind == SC_OBJECT_MODEL) {
                st = sc_surface_renderer_add_to_frame(g->impl, r->frame, err);
                continue;
            }
            st = sc_iso_renderer_add_to_frame(g->impl, r->frame, err);
        }
    return st;
}

sc_status sc_renderer_render(sc_renderer *r, sc_scene *scene, const sc_camera *camera, const sc_frame **frame,
                             sc_error *err)
{
    if (frame)
        *frame = NULL;
    if (!r || !scene || !camera)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "sc_renderer_render: renderer, scene and camera are required");
    sc_box3 box;
    sc_status st = sc_scene_bounds(scene, &box, err);
    if (st != SC_OK)
        return st;
    /* The crack fill moves filled pixels closer by an object-space tolerance: 1e-4 of the scene,
     * as `splinecast render` has always used; a new frame only when the scene's size changed. */
    const double tol = box.min.x <= box.max.x ? 1e-4 * sc_box3_diag(box) : 0;
    if (!r->desc.no_crack_fill && fabs(tol - r->crack_tolerance) > 1e-3 * fmax(tol, r->crack_tolerance))
        st = make_frame(r, tol, err);
    if (st == SC_OK)
        st = sync(r, scene, err);
    if (st != SC_OK)
        return st;
    sc_camera cam = *camera;
    cam.width = r->desc.width, cam.height = r->desc.height;
    sc_frame_set_camera(r->frame, &cam);
    sc_light_rig rig;
    st = sc_scene_light_rig(scene, &cam, &rig, err);
    if (st == SC_OK)
        st = sc_frame_set_lights(r->frame, &rig, err);
    if (st != SC_OK)
        return st;
    if (r->desc.progress)
        r->desc.progress(r->desc.progress_user, "render", 0, 1);
    st = sc_frame_render(r->frame, err);
    if (st == SC_OK && r->desc.target == SC_TARGET_WINDOW)
        st = sc_frame_present(r->frame, err);
    if (r->desc.progress)
        r->desc.progress(r->desc.progress_user, "render", 1, 1);
    if (st == SC_OK && frame)
        *frame = r->frame;
    return st;
}

cJSON *sc_renderer_objects_json(const sc_renderer *r)
{
    static const char *const kinds[] = {"model", "mesh", "volume"};
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && r->scene && i < r->n_objects; ++i) {
        const gpu_object *g = &r->objects[i];
        const sc_scene_object *o = sc_scene_object_find(r->scene, g->id);
        if (!o || !g->impl) /* dropped with a new frame, not rendered since */
            continue;
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "id", g->id);
        cJSON_AddStringToObject(e, "kind", kinds[g->kind]);
        cJSON_AddStringToObject(e, "file", o->file);
        cJSON_AddBoolToObject(e, "visible", !o->desc.hidden);
        cJSON_AddNumberToObject(e, "uploads", g->uploads);
        if (g->kind == SC_OBJECT_MODEL) {
            const sc_surface_stats *s = sc_surface_renderer_stats(g->impl);
            cJSON_AddNumberToObject(e, "faces", o->model->n_faces);
            cJSON_AddNumberToObject(e, "patches", s->patches);
            cJSON_AddNumberToObject(e, "subpatches", s->subpatches);
            cJSON_AddNumberToObject(e, "subpatch_grows", s->subpatch_grows);
            cJSON_AddNumberToObject(e, "estimate_ms", s->estimate_ms);
            cJSON_AddNumberToObject(e, "tessellate_ms", s->tessellate_ms);
            cJSON_AddNumberToObject(e, "trim_bytes", (double)s->trim_bytes);
            cJSON_AddNumberToObject(e, "patch_bytes", (double)s->patch_bytes);
        } else if (g->kind == SC_OBJECT_MESH) {
            cJSON_AddNumberToObject(e, "triangles", (double)o->mesh.triangle_count);
        } else {
            sc_iso_renderer_stats s;
            sc_iso_renderer_get_stats(g->impl, &s);
            cJSON_AddStringToObject(e, "field", o->field);
            cJSON_AddItemToObject(e, "isovalues",
                                  cJSON_CreateDoubleArray(o->desc.isovalues, o->desc.n_isovalues));
            cJSON_AddNumberToObject(e, "field_min", o->cells->attr_min);
            cJSON_AddNumberToObject(e, "field_max", o->cells->attr_max);
            cJSON_AddNumberToObject(e, "cells", o->cells->n_cells);
            cJSON_AddNumberToObject(e, "faces", o->faces->n_faces);
            cJSON_AddNumberToObject(e, "faces_drawn", s.faces_drawn);
            cJSON_AddNumberToObject(e, "list_fragments", (double)s.ilist.fragments);
            cJSON_AddNumberToObject(e, "list_reruns", s.reruns);
            cJSON_AddNumberToObject(e, "lists_ms", s.ms_lists);
            cJSON_AddNumberToObject(e, "sort_ms", s.ms_sort);
            cJSON_AddNumberToObject(e, "raycast_ms", s.ms_raycast);
        }
        cJSON_AddItemToArray(a, e);
    }
    return a;
}
