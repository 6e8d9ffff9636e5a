/* sc_scene (sc_scene.h): objects imported once, prepared (transform, Bézier extraction, volume
 * cells / faces / hulls) on demand and cached until their transform or field changes. */
#include "api/scene_object.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/gismo_xml.h"
#include "io/mesh_import.h"
#include "io/text_file.h"
#include "io/vtu.h"
#include "math/affine.h"
#include "render/material/material_texture.h"
#include "splinecast/sc_model.h"

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct material {
    sc_material_id id;
    sc_material_desc desc;
} material;

typedef struct light {
    sc_light_id id;
    sc_light_desc desc;
} light;

struct sc_scene {
    sc_scene_desc desc;
    sc_scene_object *objects;
    int n_objects, cap_objects;
    material *materials;
    int n_materials;
    sc_material **owned; /* programmable materials the scene file loaded */
    int n_owned;
    light *lights;
    int n_lights;
    size_t cap_lights;
    sc_light *eye_lights; /* sc_scene_light_rig's output */
    size_t cap_eye_lights;
    float ambient;
    unsigned next_id, light_revision;
    unsigned long long serial; /* sc_scene_serial */
};

static void progress(const sc_scene *s, const char *stage, long long done, long long total)
{
    if (s->desc.progress)
        s->desc.progress(s->desc.progress_user, stage, done, total);
}

sc_status sc_scene_create(const sc_scene_desc *desc, sc_scene **out, sc_error *err)
{
    if (!out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_scene_create: out is NULL");
    sc_scene *s = sc_calloc(1, sizeof *s);
    if (!(*out = s))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the scene");
    if (desc)
        s->desc = *desc;
    s->ambient = 0.06f;
    static atomic_ullong scenes_created;
    s->serial = atomic_fetch_add(&scenes_created, 1) + 1;
    return SC_OK;
}

static void free_prepared(sc_scene_object *o)
{
    if (o->hulls)
        sc_volume_hulls_free(o->hulls, o->faces->n_faces);
    sc_volume_faces_destroy(o->faces);
    sc_volume_cells_destroy(o->cells);
    o->hulls = NULL, o->faces = NULL, o->cells = NULL;
}

static void free_object(sc_scene_object *o)
{
    free_prepared(o);
    sc_volume_model_destroy(o->volume);
    sc_model_destroy(o->model);
    sc_mesh_free(&o->mesh);
    sc_material_destroy(o->file_material);
    free(o->file_positions);
    free(o->file_colors);
    free(o->file);
    free(o->field);
    memset(o, 0, sizeof *o);
}

void sc_scene_destroy(sc_scene *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->n_objects; ++i)
        free_object(&s->objects[i]);
    free(s->objects);
    free(s->materials);
    free(s->lights);
    free(s->eye_lights);
    for (int i = 0; i < s->n_owned; ++i)
        sc_material_destroy(s->owned[i]);
    free(s->owned);
    free(s);
}

sc_status sc_scene_own_material(sc_scene *s, sc_material *m, sc_error *err)
{
    sc_material **grown = realloc(s->owned, (size_t)(s->n_owned + 1) * sizeof *grown);
    if (!grown) {
        sc_material_destroy(m);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a material");
    }
    s->owned = grown;
    s->owned[s->n_owned++] = m;
    return SC_OK;
}

sc_scene_object *sc_scene_object_list(sc_scene *s, int *n)
{
    *n = s->n_objects;
    return s->objects;
}

sc_scene_object *sc_scene_object_find(sc_scene *s, sc_object_id id)
{
    for (int i = 0; id && i < s->n_objects; ++i)
        if (s->objects[i].id == id)
            return &s->objects[i];
    return NULL;
}

static sc_status find(const sc_scene *s, sc_object_id id, sc_scene_object **o, sc_error *err)
{
    *o = s ? sc_scene_object_find((sc_scene *)s, id) : NULL;
    return *o ? SC_OK : sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no object %u in the scene", id);
}

const sc_material_desc *sc_scene_material(const sc_scene *s, sc_material_id id)
{
    for (int i = 0; id && i < s->n_materials; ++i)
        if (s->materials[i].id == id)
            return &s->materials[i].desc;
    return NULL;
}

float sc_scene_material_roughness(const sc_material_desc *m)
{
    return m->roughness_set || m->roughness > 0 ? m->roughness : 0.5f;
}

/* Per-face materials name existing constant materials and faces the model has. */
static sc_status check_faces(const sc_scene *s, const sc_scene_object *o, const sc_object_desc *d,
                             sc_error *err)
{
    if (d->n_face_materials < 0 || d->n_face_materials > SC_SCENE_MAX_FACE_MATERIALS)
        return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1, "%d face materials (0..%d)",
                            d->n_face_materials, SC_SCENE_MAX_FACE_MATERIALS);
    if (d->n_face_materials && o->kind != SC_OBJECT_MODEL)
        return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1, "face materials apply to NURBS models only");
    for (int i = 0; i < d->n_face_materials; ++i) {
        const sc_face_material *f = &d->face_materials[i];
        const sc_material_desc *m = sc_scene_material(s, f->material);
        if (f->first < 0 || f->last < f->first || f->last >= o->model->n_faces)
            return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1,
                                "face material %d: faces %d..%d, the model has faces 0..%d", i, f->first,
                                f->last, o->model->n_faces - 1);
        if (!m)
            return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1,
                                "face material %d: no material %u in the scene", i, f->material);
        if (m->program)
            return sc_error_set(err, SC_ERR_UNSUPPORTED, o->file, 0, -1,
                                "face material %d: material %u has a program; programs apply per object", i,
                                f->material);
    }
    return SC_OK;
}

static bool uses_face_material(const sc_scene_object *o, sc_material_id id)
{
    for (int i = 0; i < o->desc.n_face_materials; ++i)
        if (o->desc.face_materials[i].material == id)
            return true;
    return false;
}

/* The field the object shows: desc.field or the model's first; SC_ERR_INVALID lists the fields. */
static sc_status pick_field(sc_scene_object *o, const char *want, sc_error *err)
{
    const sc_volume_model *m = o->volume;
    if (m->n_fields == 0)
        return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1, "the volume has no field to show");
    for (int i = 0; want && i < m->n_fields; ++i)
        if (!strcmp(m->fields[i].name, want))
            goto found;
    if (want) {
        char names[400] = "";
        for (int i = 0, at = 0; i < m->n_fields && at < (int)sizeof names - 1; ++i)
            if (i == 0 || strcmp(m->fields[i].name, m->fields[i - 1].name))
                at += snprintf(names + at, sizeof names - (size_t)at, "%s%s", at ? ", " : "",
                               m->fields[i].name);
        return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1, "no field '%s' (fields: %s)", want, names);
    }
    want = m->fields[0].name;
found:;
    char *copy = strdup(want);
    if (!copy)
        return sc_error_set(err, SC_ERR_NOMEM, o->file, 0, -1, "out of memory");
    free(o->field);
    o->field = copy;
    return SC_OK;
}

static sc_status check_desc(const sc_object_desc *d, sc_error *err)
{
    if (d->n_isovalues < 0 || d->n_isovalues > SC_SCENE_MAX_ISOVALUES)
        return sc_error_set(err, SC_ERR_INVALID, d->file, 0, -1, "%d isovalues (0..%d)", d->n_isovalues,
                            SC_SCENE_MAX_ISOVALUES);
    for (int i = 0; i < d->n_isovalues; ++i)
        if (!isfinite(d->isovalues[i]))
            return sc_error_set(err, SC_ERR_INVALID, d->file, 0, -1, "isovalue %d is not finite", i);
    if (!(d->alpha >= 0 && d->alpha <= 1) || !(d->boundary_alpha >= 0 && d->boundary_alpha <= 1))
        return sc_error_set(err, SC_ERR_INVALID, d->file, 0, -1,
                            "alpha and boundary_alpha must lie in [0, 1]");
    if (d->boundary < SC_BOUNDARY_OFF || d->boundary > SC_BOUNDARY_TRANSPARENT)
        return sc_error_set(err, SC_ERR_INVALID, d->file, 0, -1, "unknown boundary mode %d",
                            (int)d->boundary);
    return SC_OK;
}

static sc_status import(sc_scene_object *o, sc_error *err)
{
    const char *f = o->file;
    sc_status readable = sc_file_check_readable(f, err);
    if (readable != SC_OK)
        return readable;
    if (sc_path_has_ext(f, ".igs") || sc_path_has_ext(f, ".iges") || sc_path_has_ext(f, ".stp") ||
        sc_path_has_ext(f, ".step")) {
        o->kind = SC_OBJECT_MODEL;
        sc_status st = sc_model_load(f, NULL, &o->model, err);
        if (st != SC_OK)
            return st;
        o->file_colors = sc_calloc((size_t)o->model->n_faces + 1, 4 * sizeof(float));
        if (!o->file_colors)
            return sc_error_set(err, SC_ERR_NOMEM, f, 0, -1, "out of memory");
        for (int i = 0; i < o->model->n_faces; ++i) {
            memcpy(o->file_colors + 4 * i, o->model->faces[i].color, 3 * sizeof(float));
            o->file_colors[4 * i + 3] = (float)o->model->faces[i].has_color;
        }
        return SC_OK;
    }
    if (sc_path_has_ext(f, ".stl") || sc_path_has_ext(f, ".obj") || sc_path_has_ext(f, ".ply") ||
        sc_path_has_ext(f, ".gltf") || sc_path_has_ext(f, ".glb")) {
        o->kind = SC_OBJECT_MESH;
        sc_mesh_import im;
        sc_status st = sc_mesh_import_file(f, &im, err);
        if (st == SC_OK)
            st = sc_mesh_import_merge(&im, &o->mesh, err);
        /* The merged mesh draws one material: the first part's texture, relative to the file. */
        if (st == SC_OK && im.count && im.parts[0].base_color_texture[0] && o->mesh.uvs) {
            const char *tex = im.parts[0].base_color_texture, *slash = strrchr(f, '/');
            char path[2048];
            snprintf(path, sizeof path, "%.*s%s", tex[0] == '/' || !slash ? 0 : (int)(slash - f + 1), f, tex);
            st = sc_material_texture_create(path, im.parts[0].base_color, &o->file_material, err);
            if (st != SC_OK)
                sc_error_prefix(err, "%s: ", f);
        }
        sc_mesh_import_free(&im);
        if (st != SC_OK)
            return st;
        const size_t bytes = o->mesh.vertex_count * 3 * sizeof(float);
        if (!(o->file_positions = malloc(bytes ? bytes : 1)))
            return sc_error_set(err, SC_ERR_NOMEM, f, 0, -1, "out of memory");
        memcpy(o->file_positions, o->mesh.positions, bytes);
        return SC_OK;
    }
    if (sc_path_has_ext(f, ".xml") || sc_path_has_ext(f, ".vtu")) {
        o->kind = SC_OBJECT_VOLUME;
        sc_status st = sc_path_has_ext(f, ".vtu") ? sc_vtu_read(f, &o->volume, err)
                                                  : sc_gismo_xml_read(f, &o->volume, err);
        return st == SC_OK ? pick_field(o, o->desc.field, err) : st;
    }
    return sc_error_set(
        err, SC_ERR_UNSUPPORTED, f, 0, -1,
        "unknown file type (models: .igs .iges; meshes: .stl .obj .ply .gltf .glb; volumes: .xml .vtu)");
}

/* Stores d as the object's description: checked transform, owned strings. */
static sc_status set_desc(sc_scene_object *o, const sc_object_desc *d, sc_error *err)
{
    sc_object_desc n = *d;
    sc_status st = check_desc(d, err);
    if (st == SC_OK)
        st = sc_affine_check(d->transform, "object transform", n.transform, err);
    if (st != SC_OK)
        return st;
    n.file = o->file;
    n.field = o->field;
    o->desc = n;
    return SC_OK;
}

sc_status sc_scene_add(sc_scene *s, const sc_object_desc *d, sc_object_id *id, sc_error *err)
{
    if (id)
        *id = 0;
    if (!s || !d || !d->file)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "sc_scene_add: scene and desc->file are required");
    sc_status st = check_desc(d, err);
    if (st != SC_OK)
        return st;
    if (s->n_objects == s->cap_objects) {
        const int cap = s->cap_objects ? 2 * s->cap_objects : 8;
        sc_scene_object *grown = realloc(s->objects, (size_t)cap * sizeof *grown);
        if (!grown)
            return sc_error_set(err, SC_ERR_NOMEM, d->file, 0, -1, "out of memory");
        s->objects = grown, s->cap_objects = cap;
    }
    sc_scene_object o = {.id = ++s->next_id, .dirty = 1, .revision = 1, .desc = *d};
    sc_affine_identity(o.applied);
    progress(s, "import", 0, 1);
    if (!(o.file = strdup(d->file)))
        st = sc_error_set(err, SC_ERR_NOMEM, d->file, 0, -1, "out of memory");
    if (st == SC_OK)
        st = import(&o, err);
    if (st == SC_OK)
        st = check_faces(s, &o, d, err);
    if (st == SC_OK)
        st = set_desc(&o, d, err);
    if (st != SC_OK) {
        free_object(&o);
        return st;
    }
    progress(s, "import", 1, 1);
    s->objects[s->n_objects++] = o;
    if (id)
        *id = o.id;
    return SC_OK;
}

sc_status sc_scene_remove(sc_scene *s, sc_object_id id, sc_error *err)
{
    sc_scene_object *o;
    sc_status st = find(s, id, &o, err);
    if (st != SC_OK)
        return st;
    free_object(o);
    const int i = (int)(o - s->objects);
    memmove(o, o + 1, (size_t)(s->n_objects - i - 1) * sizeof *o);
    s->n_objects--;
    return SC_OK;
}

/* Colours of a model's faces: the material's albedo, or the file's where there is none. */
static void apply_material(const sc_scene *s, sc_scene_object *o)
{
    if (o->kind != SC_OBJECT_MODEL)
        return;
    const sc_material_desc *m = sc_scene_material(s, o->desc.material);
    if (m && m->program && !m->color[0] && !m->color[1] && !m->color[2])
        m = NULL; /* the programmable material starts from the file's colours */
    for (int i = 0; i < o->model->n_faces; ++i) {
        sc_face *f = &o->model->faces[i];
        memcpy(f->color, m ? m->color : o->file_colors + 4 * i, 3 * sizeof(float));
        f->has_color = m ? 1 : (int)o->file_colors[4 * i + 3];
    }
    for (int k = 0; k < o->desc.n_face_materials; ++k) {
        const sc_face_material *fm = &o->desc.face_materials[k];
        const sc_material_desc *fd = sc_scene_material(s, fm->material);
        if (!fd || (!fd->color[0] && !fd->color[1] && !fd->color[2]))
            continue; /* no colour of its own: the file's (or the object material's) stays */
        for (int i = fm->first; i <= fm->last && i < o->model->n_faces; ++i) {
            memcpy(o->model->faces[i].color, fd->color, 3 * sizeof(float));
            o->model->faces[i].has_color = 1;
        }
    }
}

sc_status sc_scene_update(sc_scene *s, sc_object_id id, const sc_object_desc *d, sc_error *err)
{
    sc_scene_object *o;
    sc_status st = find(s, id, &o, err);
    if (st != SC_OK)
        return st;
    if (!d || (d->file && strcmp(d->file, o->file)))
        return sc_error_set(err, SC_ERR_INVALID, o->file, 0, -1,
                            "sc_scene_update: desc is required and cannot change the file (remove and add)");
    const sc_object_desc old = o->desc;
    char *old_field = o->field ? strdup(o->field) : NULL;
    if (o->field && !old_field)
        return sc_error_set(err, SC_ERR_NOMEM, o->file, 0, -1, "out of memory");
    if (o->kind == SC_OBJECT_VOLUME && d->field && strcmp(d->field, o->field))
        st = pick_field(o, d->field, err);
    if (st == SC_OK)
        st = check_faces(s, o, d, err);
    if (st == SC_OK)
        st = set_desc(o, d, err);
    if (st == SC_OK) {
        if (memcmp(old.transform, o->desc.transform, sizeof old.transform) ||
            (old_field && strcmp(old_field, o->field)))
            o->dirty = 1;
        o->revision++;
        apply_material(s, o);
    }
    free(old_field);
    return st;
}

sc_status sc_scene_object_desc(const sc_scene *s, sc_object_id id, sc_object_desc *out, sc_error *err)
{
    sc_scene_object *o;
    sc_status st = find(s, id, &o, err);
    if (st == SC_OK)
        *out = o->desc;
    return st;
}

int sc_scene_objects(const sc_scene *s, sc_object_id *ids, int max)
{
    for (int i = 0; ids && i < s->n_objects && i < max; ++i)
        ids[i] = s->objects[i].id;
    return s->n_objects;
}

/* Moves the geometry from o->applied to o->desc.transform (delta = new * applied^-1): NURBS
 * control points transform exactly; Bézier patches are re-extracted from the moved surfaces. */
static sc_status move_geometry(sc_scene_object *o, sc_error *err)
{
    double inv[16], delta[16], rows[12];
    sc_affine_inverse(o->applied, inv);
    sc_affine_mul(o->desc.transform, inv, delta);
    sc_affine_rows3(delta, rows);
    sc_status st = SC_OK;
    if (o->kind == SC_OBJECT_MODEL) {
        for (int i = 0; i < o->model->n_faces; ++i)
            sc_nurbs_surface_transform(&o->model->faces[i].surface, rows);
        st = sc_model_extract_patches(o->model, err);
    } else if (o->kind == SC_OBJECT_VOLUME) {
        for (int p = 0; p < o->volume->n_patches; ++p) {
            sc_nurbs_volume *g = &o->volume->patches[p].geom;
            sc_affine_apply(rows, g->ctrl, (size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2], 3);
        }
    } else { /* meshes: from the file's float positions, so that nothing accumulates */
        double m[12];
        sc_affine_rows3(o->desc.transform, m);
        for (size_t v = 0; v < o->mesh.vertex_count; ++v) {
            double p[3] = {o->file_positions[3 * v], o->file_positions[3 * v + 1],
                           o->file_positions[3 * v + 2]};
            sc_affine_apply(m, p, 1, 3);
            for (int k = 0; k < 3; ++k)
                o->mesh.positions[3 * v + k] = (float)p[k];
        }
    }
    if (st == SC_OK)
        memcpy(o->applied, o->desc.transform, sizeof o->applied);
    return st;
}

static sc_status prepare_object(sc_scene *s, sc_scene_object *o, sc_error *err)
{
    sc_status st = move_geometry(o, err);
    o->bounds = sc_box3_empty();
    if (st == SC_OK && o->kind == SC_OBJECT_MODEL) {
        apply_material(s, o);
        o->bounds = sc_model_trimmed_bounds(o->model);
    } else if (st == SC_OK && o->kind == SC_OBJECT_MESH) {
        for (size_t v = 0; v < o->mesh.vertex_count; ++v)
            sc_box3_add(&o->bounds, sc_v3(o->mesh.positions[3 * v], o->mesh.positions[3 * v + 1],
                                          o->mesh.positions[3 * v + 2]));
    } else if (st == SC_OK) {
        free_prepared(o);
        st = sc_volume_cells_from_model(o->volume, o->field, SC_VOLUME_REDUCE_MAGNITUDE, &o->cells, err);
        if (st == SC_OK)
            st = sc_volume_faces_build(o->cells, NULL, &o->faces, err);
        if (st == SC_OK)
            st = sc_volume_hulls_build(o->faces, &o->hulls, err);
        if (st == SC_OK)
            o->bounds = o->cells->aabb;
        else
            free_prepared(o);
    }
    if (st != SC_OK) {
        sc_error_prefix(err, "%s: ", o->file);
        return st;
    }
    o->dirty = 0;
    o->prepare_count++;
    o->revision++;
    return SC_OK;
}

sc_status sc_scene_prepare(sc_scene *s, sc_error *err)
{
    if (!s)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_scene_prepare: scene is NULL");
    long long todo = 0, done = 0;
    for (int i = 0; i < s->n_objects; ++i)
        todo += s->objects[i].dirty;
    if (todo)
        progress(s, "preprocess", 0, todo);
    for (int i = 0; i < s->n_objects; ++i)
        if (s->objects[i].dirty) {
            sc_status st = prepare_object(s, &s->objects[i], err);
            if (st != SC_OK)
                return st;
            progress(s, "preprocess", ++done, todo);
        }
    return SC_OK;
}

sc_status sc_scene_object_info(sc_scene *s, sc_object_id id, sc_object_info *out, sc_error *err)
{
    sc_scene_object *o;
    sc_status st = find(s, id, &o, err);
    if (st == SC_OK && o->dirty)
        st = prepare_object(s, o, err);
    if (st != SC_OK)
        return st;
    memset(out, 0, sizeof *out);
    out->kind = o->kind;
    out->bounds = o->bounds;
    out->prepare_count = o->prepare_count;
    out->revision = o->revision;
    if (o->kind == SC_OBJECT_MODEL) {
        sc_model_stats ms;
        sc_model_compute_stats(o->model, &ms);
        out->faces = ms.faces, out->patches = ms.patches;
    } else if (o->kind == SC_OBJECT_MESH) {
        out->faces = (int)o->mesh.triangle_count;
    } else {
        out->faces = o->faces->n_faces, out->patches = o->volume->n_patches, out->cells = o->cells->n_cells;
        out->field_min = o->cells->attr_min, out->field_max = o->cells->attr_max;
    }
    return SC_OK;
}

const sc_model *sc_scene_object_model(const sc_scene *s, sc_object_id id)
{
    sc_scene_object *o;
    return find(s, id, &o, NULL) == SC_OK && o->kind == SC_OBJECT_MODEL ? o->model : NULL;
}

sc_status sc_scene_bounds(sc_scene *s, sc_box3 *out, sc_error *err)
{
    sc_status st = sc_scene_prepare(s, err);
    *out = sc_box3_empty();
    for (int i = 0; st == SC_OK && i < s->n_objects; ++i) {
        const sc_scene_object *o = &s->objects[i];
        if (!o->desc.hidden && o->bounds.min.x <= o->bounds.max.x) {
            sc_box3_add(out, o->bounds.min);
            sc_box3_add(out, o->bounds.max);
        }
    }
    return st;
}

static sc_status check_material(const sc_material_desc *d, sc_error *err)
{
    for (int k = 0; k < 3; ++k)
        if (!(d->color[k] >= 0 && d->color[k] <= 1))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "material color[%d] outside [0, 1]", k);
    if (!(d->alpha >= 0 && d->alpha <= 1) || !(d->roughness >= 0 && d->roughness <= 1) ||
        !(d->metalness >= 0 && d->metalness <= 1))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "material alpha, roughness, metalness must lie in [0, 1]");
    return SC_OK;
}

sc_status sc_scene_add_material(sc_scene *s, const sc_material_desc *d, sc_material_id *id, sc_error *err)
{
    const sc_material_desc zero = {0};
    if (!d)
        d = &zero;
    sc_status st = check_material(d, err);
    if (st != SC_OK)
        return st;
    material *grown = realloc(s->materials, (size_t)(s->n_materials + 1) * sizeof *grown);
    if (!grown)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    s->materials = grown;
    s->materials[s->n_materials++] = (material){.id = ++s->next_id, .desc = *d};
    if (id)
        *id = s->next_id;
    return SC_OK;
}

sc_status sc_scene_update_material(sc_scene *s, sc_material_id id, const sc_material_desc *d, sc_error *err)
{
    sc_status st =
        d ? check_material(d, err) : sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "desc is NULL");
    for (int k = 0; st == SC_OK && d->program && k < s->n_objects; ++k)
        if (uses_face_material(&s->objects[k], id))
            st = sc_error_set(err, SC_ERR_UNSUPPORTED, s->objects[k].file, 0, -1,
                              "material %u is a face material there; programs apply per object", id);
    for (int i = 0; st == SC_OK && i < s->n_materials; ++i)
        if (s->materials[i].id == id) {
            s->materials[i].desc = *d;
            for (int k = 0; k < s->n_objects; ++k)
                if (s->objects[k].desc.material == id || uses_face_material(&s->objects[k], id)) {
                    s->objects[k].revision++;
                    apply_material(s, &s->objects[k]);
                }
            return SC_OK;
        }
    return st == SC_OK ? sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no material %u in the scene", id)
                       : st;
}

sc_status sc_scene_material_desc(const sc_scene *s, sc_material_id id, sc_material_desc *out, sc_error *err)
{
    const sc_material_desc *d = sc_scene_material(s, id);
    if (!d || !out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no material %u in the scene", id);
    *out = *d;
    return SC_OK;
}

/* Which field of a light description is out of range, or NULL. */
static const char *bad_light_field(const sc_light_desc *d)
{
    const sc_vec3 v[2] = {d->direction, d->position};
    for (int i = 0; i < 2; ++i)
        if (!isfinite(v[i].x) || !isfinite(v[i].y) || !isfinite(v[i].z))
            return i ? "position" : "direction";
    if (d->space != SC_LIGHT_CAMERA && d->space != SC_LIGHT_WORLD)
        return "space";
    if (d->type != SC_LIGHT_DIRECTIONAL && d->type != SC_LIGHT_POINT && d->type != SC_LIGHT_SPOT)
        return "type";
    if (!(d->intensity >= 0) || !isfinite(d->intensity))
        return "intensity";
    for (int c = 0; c < 3; ++c)
        if (!(d->color[c] >= 0) || !isfinite(d->color[c]))
            return "color";
    if (!(d->range >= 0) || !isfinite(d->range))
        return "range";
    const float inner = d->inner_deg > 0 ? d->inner_deg : 20, outer = d->outer_deg > 0 ? d->outer_deg : 30;
    if (!(d->inner_deg >= 0 && d->outer_deg >= 0 && inner <= outer && outer < 90))
        return "inner_deg/outer_deg (0 < inner <= outer < 90)";
    return NULL;
}

sc_status sc_scene_add_light(sc_scene *s, const sc_light_desc *d, sc_light_id *id, sc_error *err)
{
    const sc_light_desc zero = {0};
    if (!d)
        d = &zero;
    if (s->n_lights == SC_SCENE_MAX_LIGHTS)
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1, "at most %d lights", SC_SCENE_MAX_LIGHTS);
    const char *bad = bad_light_field(d);
    if (bad)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "light: bad %s", bad);
    if (sc_grow((void **)&s->lights, &s->cap_lights, (size_t)s->n_lights + 1, sizeof(light)))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a light");
    s->lights[s->n_lights++] = (light){.id = ++s->next_id, .desc = *d};
    s->light_revision++;
    if (id)
        *id = s->next_id;
    return SC_OK;
}

sc_status sc_scene_remove_light(sc_scene *s, sc_light_id id, sc_error *err)
{
    for (int i = 0; i < s->n_lights; ++i)
        if (s->lights[i].id == id) {
            memmove(&s->lights[i], &s->lights[i + 1], (size_t)(s->n_lights - i - 1) * sizeof s->lights[0]);
            s->n_lights--;
            s->light_revision++;
            return SC_OK;
        }
    return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no light %u in the scene", id);
}

void sc_scene_set_ambient(sc_scene *s, float ambient)
{
    s->ambient = ambient >= 0 ? ambient : 0;
    s->light_revision++;
}

unsigned long long sc_scene_serial(const sc_scene *s)
{
    return s->serial;
}

unsigned sc_scene_light_revision(const sc_scene *s)
{
    return s->light_revision;
}

/* An eye-space light from a description (defaults applied); view: the camera's view matrix. */
static sc_light eye_light(const sc_light_desc *d, const double view[16])
{
    const bool spot = d->type == SC_LIGHT_SPOT, world = d->space == SC_LIGHT_WORLD;
    sc_vec3 v = sc_v3_len(d->direction) > 0 ? d->direction : sc_v3(0, 0, spot ? -1 : 1);
    sc_vec3 p = d->position;
    if (world) { /* the view matrix takes directions (rotation) and points (and translation) to eye space */
        v = sc_v3(view[0] * v.x + view[1] * v.y + view[2] * v.z,
                  view[4] * v.x + view[5] * v.y + view[6] * v.z,
                  view[8] * v.x + view[9] * v.y + view[10] * v.z);
        p = sc_v3(view[0] * p.x + view[1] * p.y + view[2] * p.z + view[3],
                  view[4] * p.x + view[5] * p.y + view[6] * p.z + view[7],
                  view[8] * p.x + view[9] * p.y + view[10] * p.z + view[11]);
    }
    const double intensity = d->intensity > 0 ? d->intensity : 0.6;
    const bool white = d->color[0] == 0 && d->color[1] == 0 && d->color[2] == 0;
    const double deg = 3.14159265358979323846 / 180.0;
    return (sc_light){
        .type = d->type,
        .position = p,
        .direction = sc_v3_norm(v),
        .radiance = white ? sc_v3(intensity, intensity, intensity)
                          : sc_v3(intensity * d->color[0], intensity * d->color[1], intensity * d->color[2]),
        .range = d->range > 0 ? d->range : 10,
        .cos_inner = cos((d->inner_deg > 0 ? d->inner_deg : 20) * deg),
        .cos_outer = cos((d->outer_deg > 0 ? d->outer_deg : 30) * deg)};
}

sc_status sc_scene_light_rig(sc_scene *s, const sc_camera *cam, sc_light_rig *out, sc_error *err)
{
    *out = sc_light_rig_default();
    out->ambient = s->ambient;
    if (s->n_lights == 0)
        return SC_OK;
    if (sc_grow((void **)&s->eye_lights, &s->cap_eye_lights, (size_t)s->n_lights, sizeof(sc_light)))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %d lights", s->n_lights);
    double view[16];
    sc_camera_view_matrix(cam, view);
    for (int i = 0; i < s->n_lights; ++i)
        s->eye_lights[i] = eye_light(&s->lights[i].desc, view);
    out->lights = s->eye_lights;
    out->count = s->n_lights;
    return SC_OK;
}
