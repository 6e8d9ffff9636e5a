/* sc_scene_load_json (sc_scene.h): the scene file of docs/scene.md. Every key is known or an
 * error naming it and where it is, so that a typo never silently renders something else. */
#include "api/scene_object.h"

#include "core/error.h"
#include "io/text_file.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct ctx {
    const char *path; /* the scene file, for errors */
    char dir[1024];   /* its folder with a trailing '/', "" for the working directory */
    sc_error *err;
} ctx;

static sc_status bad(const ctx *c, const char *where, const char *what)
{
    return sc_error_set(c->err, SC_ERR_PARSE, c->path, 0, -1, "%s: %s", where, what);
}

static sc_status unknown_keys(const ctx *c, const cJSON *o, const char *where, const char *const *known)
{
    for (const cJSON *e = o->child; e; e = e->next) {
        int ok = 0;
        for (int k = 0; known[k] && !ok; ++k)
            ok = !strcmp(e->string, known[k]);
        if (!ok) {
            char list[256] = "";
            for (int k = 0, at = 0; known[k]; ++k)
                at += snprintf(list + at, sizeof list - (size_t)at, "%s%s", k ? ", " : "", known[k]);
            return sc_error_set(c->err, SC_ERR_PARSE, c->path, 0, -1, "%s: unknown key '%s' (%s)", where,
                                e->string, list);
        }
    }
    return SC_OK;
}

static sc_status numbers(const ctx *c, const cJSON *a, const char *where, double *out, int min, int max,
                         int *n)
{
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) < min || cJSON_GetArraySize(a) > max)
        return bad(c, where,
                   min == max ? "expected an array of that many numbers" : "expected an array of numbers");
    int i = 0;
    for (const cJSON *e = a->child; e; e = e->next, ++i) {
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return bad(c, where, "expected finite numbers");
        out[i] = e->valuedouble;
    }
    if (n)
        *n = i;
    return SC_OK;
}

static sc_status number(const ctx *c, const cJSON *e, const char *where, double *out)
{
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
        return bad(c, where, "expected a finite number");
    *out = e->valuedouble;
    return SC_OK;
}

typedef struct named_material {
    const char *name;
    sc_material_id id;
} named_material;

/* A material entry's "file" (a material JSON file, relative to the scene's folder) and its
 * "uniforms" overrides {name: number | [numbers] | "texture.png"}; the scene owns the result. */
static sc_status load_program(const ctx *c, sc_scene *s, const cJSON *e, const char *where, sc_material **out)
{
    const cJSON *file = cJSON_GetObjectItemCaseSensitive(e, "file");
    const cJSON *uniforms = cJSON_GetObjectItemCaseSensitive(e, "uniforms");
    if (!file)
        return uniforms ? bad(c, where, "'uniforms' needs a material 'file'") : SC_OK;
    if (!cJSON_IsString(file))
        return bad(c, where, "'file' must be a path to a material JSON file");
    char path[2048];
    snprintf(path, sizeof path, "%s%s", file->valuestring[0] == '/' ? "" : c->dir, file->valuestring);
    sc_material *m = NULL;
    sc_status st = sc_material_load(path, &m, c->err);
    if (st != SC_OK) {
        sc_error_prefix(c->err, "%s: ", where);
        return st;
    }
    if ((st = sc_scene_own_material(s, m, c->err)) != SC_OK)
        return st;
    if (uniforms && !cJSON_IsObject(uniforms))
        return bad(c, where, "'uniforms' must be an object {name: value}");
    for (const cJSON *u = uniforms ? uniforms->child : NULL; st == SC_OK && u; u = u->next) {
        float v[4] = {0};
        int n = 0;
        if (cJSON_IsString(u)) {
            snprintf(path, sizeof path, "%s%s", u->valuestring[0] == '/' ? "" : c->dir, u->valuestring);
            st = sc_material_set_texture(m, u->string, path, c->err);
        } else if (cJSON_IsBool(u)) {
            v[0] = cJSON_IsTrue(u) ? 1.0f : 0.0f;
            st = sc_material_set(m, u->string, v, 1, c->err);
        } else {
            double d[4] = {0};
            st = cJSON_IsNumber(u) ? number(c, u, where, d) : numbers(c, u, where, d, 2, 4, &n);
            n = n ? n : 1;
            for (int i = 0; i < n; ++i)
                v[i] = (float)d[i];
            if (st == SC_OK)
                st = sc_material_set(m, u->string, v, n, c->err);
        }
        if (st != SC_OK)
            sc_error_prefix(c->err, "%s.uniforms.%s: ", where, u->string);
    }
    *out = m;
    return st;
}

static sc_status load_materials(const ctx *c, sc_scene *s, const cJSON *m, named_material *out, int *n)
{
    static const char *const keys[] = {"color", "alpha", "roughness", "metalness", "file", "uniforms", NULL};
    *n = 0;
    if (!cJSON_IsObject(m))
        return bad(c, "materials", "expected an object of named materials");
    for (const cJSON *e = m->child; e; e = e->next) {
        char where[128];
        snprintf(where, sizeof where, "materials.%s", e->string);
        if (!cJSON_IsObject(e))
            return bad(c, where, "expected an object");
        sc_status st = unknown_keys(c, e, where, keys);
        sc_material_desc d = {0};
        double v[3] = {0}, x = 0;
        const cJSON *k;
        if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(e, "color")) &&
            (st = numbers(c, k, where, v, 3, 3, NULL)) == SC_OK)
            d.color[0] = (float)v[0], d.color[1] = (float)v[1], d.color[2] = (float)v[2];
        if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(e, "alpha")) &&
            (st = number(c, k, where, &x)) == SC_OK)
            d.alpha = (float)x;
        if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(e, "roughness")) &&
            (st = number(c, k, where, &x)) == SC_OK)
            d.roughness = (float)x, d.roughness_set = true;
        if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(e, "metalness")) &&
            (st = number(c, k, where, &x)) == SC_OK)
            d.metalness = (float)x;
        if (st == SC_OK)
            st = load_program(c, s, e, where, &d.program);
        if (st == SC_OK && *n == 64)
            st = bad(c, "materials", "more than 64 materials");
        if (st == SC_OK)
            st = sc_scene_add_material(s, &d, &out[*n].id, c->err);
        if (st != SC_OK)
            return st;
        out[(*n)++].name = e->string;
    }
    return SC_OK;
}

static sc_material_id material_named(const cJSON *k, const named_material *mats, int n_mats)
{
    for (int i = 0; cJSON_IsString(k) && i < n_mats; ++i)
        if (!strcmp(mats[i].name, k->valuestring))
            return mats[i].id;
    return 0;
}

/* "faces": [{"first": F, "last": L, "material": NAME}, ...] — per-face materials of a model
 * ("last" defaults to "first"). */
static sc_status load_faces(const ctx *c, const cJSON *a, const char *where, const named_material *mats,
                            int n_mats, sc_object_desc *d)
{
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) > SC_SCENE_MAX_FACE_MATERIALS)
        return bad(c, where, "'faces' must be an array of at most 16 {first, last, material}");
    static const char *const keys[] = {"first", "last", "material", NULL};
    const cJSON *e;
    cJSON_ArrayForEach(e, a)
    {
        sc_face_material *f = &d->face_materials[d->n_face_materials];
        sc_status st = cJSON_IsObject(e) ? unknown_keys(c, e, where, keys)
                                         : bad(c, where, "each of 'faces' must be an object");
        const cJSON *first = cJSON_GetObjectItemCaseSensitive(e, "first"),
                    *last = cJSON_GetObjectItemCaseSensitive(e, "last");
        if (st == SC_OK && (!cJSON_IsNumber(first) || (last && !cJSON_IsNumber(last))))
            st = bad(c, where, "'faces' entries need a face number 'first' (and optional 'last')");
        if (st != SC_OK)
            return st;
        f->first = first->valueint;
        f->last = last ? last->valueint : f->first;
        if (!(f->material = material_named(cJSON_GetObjectItemCaseSensitive(e, "material"), mats, n_mats)))
            return bad(c, where, "a 'faces' entry's 'material' names no entry of \"materials\"");
        d->n_face_materials++;
    }
    return SC_OK;
}

static sc_status load_object(const ctx *c, sc_scene *s, const cJSON *o, int index, const named_material *mats,
                             int n_mats)
{
    static const char *const keys[] = {"file",     "transform",      "visible",   "material",
                                       "faces",    "field",          "isovalues", "alpha",
                                       "boundary", "boundary_alpha", NULL};
    char where[64];
    snprintf(where, sizeof where, "objects[%d]", index);
    if (!cJSON_IsObject(o))
        return bad(c, where, "expected an object");
    sc_status st = unknown_keys(c, o, where, keys);
    if (st != SC_OK)
        return st;
    sc_object_desc d = {0};
    const cJSON *k = cJSON_GetObjectItemCaseSensitive(o, "file");
    if (!cJSON_IsString(k) || !k->valuestring[0])
        return bad(c, where, "'file' (a path) is required");
    char file[2048];
    snprintf(file, sizeof file, "%s%s", k->valuestring[0] == '/' ? "" : c->dir, k->valuestring);
    d.file = file;
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "transform")) &&
        (st = numbers(c, k, where, d.transform, 16, 16, NULL)))
        return st;
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "visible"))) {
        if (!cJSON_IsBool(k))
            return bad(c, where, "'visible' must be true or false");
        d.hidden = cJSON_IsFalse(k);
    }
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "material"))) {
        d.material = material_named(k, mats, n_mats);
        if (!d.material)
            return bad(c, where, "'material' names no entry of \"materials\"");
    }
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "faces")) &&
        (st = load_faces(c, k, where, mats, n_mats, &d)))
        return st;
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "field"))) {
        if (!cJSON_IsString(k))
            return bad(c, where, "'field' must be a string");
        d.field = k->valuestring;
    }
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "isovalues")) &&
        (st = numbers(c, k, where, d.isovalues, 0, SC_SCENE_MAX_ISOVALUES, &d.n_isovalues)))
        return st;
    double x = 0;
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "alpha"))) {
        if ((st = number(c, k, where, &x)))
            return st;
        d.alpha = (float)x;
    }
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "boundary_alpha"))) {
        if ((st = number(c, k, where, &x)))
            return st;
        d.boundary_alpha = (float)x;
    }
    if ((k = cJSON_GetObjectItemCaseSensitive(o, "boundary"))) {
        static const char *const modes[] = {"off", "opaque", "transparent"};
        int m = -1;
        for (int i = 0; i < 3 && cJSON_IsString(k); ++i)
            if (!strcmp(k->valuestring, modes[i]))
                m = i;
        if (m < 0)
            return bad(c, where, "'boundary' must be \"off\", \"opaque\" or \"transparent\"");
        d.boundary = (sc_volume_boundary)m;
    }
    st = sc_scene_add(s, &d, NULL, c->err);
    if (st != SC_OK)
        sc_error_prefix(c->err, "%s: %s: ", c->path, where);
    return st;
}

static sc_status load_light(const ctx *c, sc_scene *s, const cJSON *l, int index)
{
    static const char *const keys[] = {"type",  "space", "direction", "position",  "intensity",
                                       "color", "range", "inner_deg", "outer_deg", NULL};
    char where[64];
    snprintf(where, sizeof where, "lights[%d]", index);
    if (!cJSON_IsObject(l))
        return bad(c, where, "expected an object");
    sc_status st = unknown_keys(c, l, where, keys);
    sc_light_desc d = {0};
    const cJSON *k;
    double v[3], x = 0;
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(l, "type"))) {
        static const char *const types[] = {"directional", "point", "spot"};
        int t = -1;
        for (int i = 0; i < 3 && cJSON_IsString(k); ++i)
            if (!strcmp(k->valuestring, types[i]))
                t = i;
        if (t < 0)
            return bad(c, where, "'type' must be \"directional\", \"point\" or \"spot\"");
        d.type = (sc_light_type)t;
    }
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(l, "space"))) {
        if (!cJSON_IsString(k) || (strcmp(k->valuestring, "camera") && strcmp(k->valuestring, "world")))
            return bad(c, where, "'space' must be \"camera\" or \"world\"");
        d.space = k->valuestring[0] == 'w' ? SC_LIGHT_WORLD : SC_LIGHT_CAMERA;
    }
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(l, "direction")) &&
        (st = numbers(c, k, where, v, 3, 3, NULL)) == SC_OK)
        d.direction = (sc_vec3){v[0], v[1], v[2]};
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(l, "position")) &&
        (st = numbers(c, k, where, v, 3, 3, NULL)) == SC_OK)
        d.position = (sc_vec3){v[0], v[1], v[2]};
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(l, "color")) &&
        (st = numbers(c, k, where, v, 3, 3, NULL)) == SC_OK)
        for (int i = 0; i < 3; ++i)
            d.color[i] = (float)v[i];
    static const char *const scalars[] = {"intensity", "range", "inner_deg", "outer_deg"};
    float *const fields[] = {&d.intensity, &d.range, &d.inner_deg, &d.outer_deg};
    for (int i = 0; i < 4 && st == SC_OK; ++i)
        if ((k = cJSON_GetObjectItemCaseSensitive(l, scalars[i])) && (st = number(c, k, where, &x)) == SC_OK)
            *fields[i] = (float)x;
    if (st == SC_OK && (st = sc_scene_add_light(s, &d, NULL, c->err)) != SC_OK)
        sc_error_prefix(c->err, "%s: %s: ", c->path, where);
    return st;
}

sc_status sc_scene_load_json(sc_scene *s, const char *path, sc_camera *camera, bool *has_camera,
                             sc_error *err)
{
    if (has_camera)
        *has_camera = false;
    ctx c = {.path = path, .err = err};
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(c.dir, sizeof c.dir, "%.*s/", (int)(slash - path), path);
    char *text = NULL;
    sc_status st = sc_text_file_read(path, 1 << 24, &text, err);
    if (st != SC_OK)
        return st;
    cJSON *root = cJSON_Parse(text);
    free(text);
    if (!cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "a scene file is a JSON object (docs/scene.md)");
    }
    static const char *const keys[] = {"objects", "materials", "lights", "ambient", "camera", NULL};
    named_material mats[64];
    int n_mats = 0;
    st = unknown_keys(&c, root, "scene", keys);
    const cJSON *k;
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(root, "materials")))
        st = load_materials(&c, s, k, mats, &n_mats);
    const cJSON *objects = cJSON_GetObjectItemCaseSensitive(root, "objects");
    if (st == SC_OK && (!cJSON_IsArray(objects) || cJSON_GetArraySize(objects) == 0))
        st = bad(&c, "objects", "a non-empty array of objects is required");
    int i = 0;
    for (const cJSON *o = objects ? objects->child : NULL; st == SC_OK && o; o = o->next, ++i)
        st = load_object(&c, s, o, i, mats, n_mats);
    i = 0;
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(root, "lights"))) {
        if (!cJSON_IsArray(k))
            st = bad(&c, "lights", "expected an array");
        for (const cJSON *l = k->child; st == SC_OK && l; l = l->next, ++i)
            st = load_light(&c, s, l, i);
    }
    double x = 0;
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(root, "ambient")) &&
        (st = number(&c, k, "ambient", &x)) == SC_OK)
        sc_scene_set_ambient(s, (float)x);
    if (st == SC_OK && (k = cJSON_GetObjectItemCaseSensitive(root, "camera")) && camera) {
        char *cam = cJSON_PrintUnformatted(k);
        st = cam ? sc_camera_from_json(cam, path, camera, err)
                 : sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory");
        free(cam);
        if (st == SC_OK && has_camera)
            *has_camera = true;
    }
    cJSON_Delete(root);
    return st;
}
