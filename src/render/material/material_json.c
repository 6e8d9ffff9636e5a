/* sc_material_load / sc_material_parse: the material file of docs/materials.md (thesis Fig. 5.4
 * as valid JSON). cJSON gives the structure but no positions, so a second, tiny scan of the raw
 * text finds the line of each top-level value and of each element of its array: every error —
 * schema here, GLSL in the driver's log later — names the line a user has to fix. */
#include "render/material/material.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/png_read.h"
#include "io/text_file.h"
#include "render/material/material_splice.h"

#include <cjson/cJSON.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_FILE_BYTES = 1 << 20, MAX_SOURCE_LINES = 4096 };

static int line_at(const char *text, const char *p)
{
    int line = 1;
    for (const char *q = text; q < p && *q; ++q)
        line += *q == '\n';
    return line;
}

/* Line of the value of top-level key `key` in lines[0] and, when it is an array, of the start of
 * element i in lines[1 + i]. Returns how many it wrote (0: no such key). The text is valid JSON
 * (cJSON parsed it first), so strings hold no raw newlines and brackets balance. */
static int value_lines(const char *t, const char *key, int *lines, int max)
{
    int line = 1, depth = 0, n = 0, array_depth = -1;
    bool key_pending = false, key_found = false, want_element = false;
    for (const char *p = t; *p; ++p) {
        const char ch = *p;
        if (ch == '\n')
            ++line;
        if (isspace((unsigned char)ch))
            continue;
        if (key_found) { /* the value of the key starts here */
            key_found = false;
            if (n < max)
                lines[n++] = line;
            if (ch != '[')
                return n;
            array_depth = depth + 1;
        } else if (want_element && depth == array_depth && ch != ']') {
            want_element = false;
            if (n < max)
                lines[n++] = line;
        }
        if (ch == '"') {
            const char *s = ++p;
            while (*p && *p != '"')
                p += *p == '\\' && p[1] ? 2 : 1;
            const char *q = p + (*p ? 1 : 0);
            while (isspace((unsigned char)*q))
                ++q;
            key_pending = depth == 1 && array_depth < 0 && *q == ':' && (size_t)(p - s) == strlen(key) &&
                          !strncmp(s, key, strlen(key));
            if (!*p)
                break;
        } else if (ch == ':') {
            key_found = key_pending;
            key_pending = false;
        } else if (ch == '{' || ch == '[') {
            ++depth;
            want_element = ch == '[' && depth == array_depth;
        } else if (ch == '}' || ch == ']') {
            if (--depth < array_depth)
                return n;
        } else if (ch == ',' && depth == array_depth) {
            want_element = true;
        }
    }
    return n;
}

typedef struct ctx {
    const char *text;
    sc_material *m;
    const char *dir;
    sc_error *err;
} ctx;

static sc_status bad(const ctx *c, int line, const char *fmt, const char *arg)
{
    return sc_error_set(c->err, SC_ERR_PARSE, c->m->file, line, -1, fmt, arg);
}

static bool identifier(const char *s)
{
    if (!s || !(isalpha((unsigned char)s[0]) || s[0] == '_'))
        return false;
    for (const char *p = s; *p; ++p)
        if (!isalnum((unsigned char)*p) && *p != '_')
            return false;
    return strlen(s) < SC_MATERIAL_NAME_MAX;
}

static sc_status load_image(const ctx *c, sc_material_uniform *u, const char *file)
{
    char path[1024];
    if (file[0] == '/' || !c->dir || !c->dir[0])
        snprintf(path, sizeof path, "%s", file);
    else
        snprintf(path, sizeof path, "%s/%s", c->dir, file);
    uint8_t *px = NULL;
    sc_status st = sc_png_read(path, &u->width, &u->height, &px, c->err);
    if (st != SC_OK) {
        sc_error_prefix(c->err, "%s:%d: uniform '%s': ", c->m->file, u->line, u->name);
        return st;
    }
    u->pixels = px;
    return SC_OK;
}

static sc_status parse_value(const ctx *c, sc_material_uniform *u, const cJSON *v)
{
    static const int n_of[] = {1, 2, 3, 4, 1, 1, 0};
    const int n = n_of[u->type];
    if (u->type == SC_UNIFORM_SAMPLER2D) {
        if (cJSON_IsString(v))
            return load_image(c, u, v->valuestring);
        if (v && !cJSON_IsNull(v))
            return bad(c, u->line, "uniform '%s': a sampler2D's value is a PNG path (or null)", u->name);
        static const unsigned char white[4] = {255, 255, 255, 255};
        u->pixels = sc_calloc(1, 4);
        if (!u->pixels)
            return sc_error_set(c->err, SC_ERR_NOMEM, c->m->file, u->line, -1, "out of memory");
        memcpy(u->pixels, white, 4);
        u->width = u->height = 1;
        return SC_OK;
    }
    if (!v)
        return SC_OK; /* zero */
    if (u->type == SC_UNIFORM_BOOL) {
        if (!cJSON_IsBool(v))
            return bad(c, u->line, "uniform '%s': expected true or false", u->name);
        u->value[0] = cJSON_IsTrue(v) ? 1.0f : 0.0f;
        return SC_OK;
    }
    if (n == 1 && cJSON_IsNumber(v) && isfinite(v->valuedouble)) {
        if (u->type == SC_UNIFORM_INT && v->valuedouble != floor(v->valuedouble))
            return bad(c, u->line, "uniform '%s': expected an integer", u->name);
        u->value[0] = (float)v->valuedouble;
        return SC_OK;
    }
    if (n > 1 && cJSON_IsArray(v) && cJSON_GetArraySize(v) == n) {
        int i = 0;
        for (const cJSON *e = v->child; e; e = e->next, ++i) {
            if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
                return bad(c, u->line, "uniform '%s': expected finite numbers", u->name);
            u->value[i] = (float)e->valuedouble;
        }
        return SC_OK;
    }
    return n == 1 ? bad(c, u->line, "uniform '%s': expected a finite number", u->name)
                  : bad(c, u->line, "uniform '%s': expected an array of that many numbers", u->name);
}

static sc_status parse_uniforms(const ctx *c, const cJSON *a)
{
    int lines[1 + SC_MATERIAL_MAX_UNIFORMS] = {0};
    value_lines(c->text, "uniforms", lines, 1 + SC_MATERIAL_MAX_UNIFORMS);
    if (!cJSON_IsArray(a))
        return bad(c, lines[0], "%s: expected an array of {name, type, value}", "uniforms");
    if (cJSON_GetArraySize(a) > SC_MATERIAL_MAX_UNIFORMS)
        return bad(c, lines[0], "%s: more than 32 uniforms", "uniforms");
    static const char *const types[] = {"float", "vec2", "vec3", "vec4", "int", "bool", "sampler2D", NULL};
    static const char *const keys[] = {"name", "type", "value", NULL};
    int samplers = 0;
    for (const cJSON *e = a->child; e; e = e->next) {
        sc_material_uniform *u = &c->m->uniforms[c->m->n_uniforms];
        u->line = lines[1 + c->m->n_uniforms];
        if (!cJSON_IsObject(e))
            return bad(c, u->line, "%s: expected an object {name, type, value}", "uniforms");
        for (const cJSON *k = e->child; k; k = k->next) {
            int known = 0;
            for (int i = 0; keys[i] && !known; ++i)
                known = !strcmp(k->string, keys[i]);
            if (!known)
                return bad(c, u->line, "uniform: unknown key '%s' (name, type, value)", k->string);
        }
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(e, "name");
        const cJSON *type = cJSON_GetObjectItemCaseSensitive(e, "type");
        if (!cJSON_IsString(name) || !identifier(name->valuestring))
            return bad(c, u->line, "%s: 'name' must be a GLSL identifier (under 64 characters)", "uniform");
        /* sc_, gl_ and u_ belong to the interface, GLSL and the renderers. */
        if (!strncmp(name->valuestring, "sc_", 3) || !strncmp(name->valuestring, "gl_", 3) ||
            !strncmp(name->valuestring, "u_", 2))
            return bad(c, u->line, "uniform '%s': names starting sc_, gl_ or u_ are reserved",
                       name->valuestring);
        if (sc_material_find_uniform(c->m, name->valuestring))
            return bad(c, u->line, "uniform '%s' declared twice", name->valuestring);
        snprintf(u->name, sizeof u->name, "%s", name->valuestring);
        int t = 0;
        while (types[t] && !(cJSON_IsString(type) && !strcmp(type->valuestring, types[t])))
            ++t;
        if (!types[t])
            return bad(c, u->line,
                       "uniform '%s': 'type' must be float, vec2, vec3, vec4, int, bool or sampler2D",
                       u->name);
        u->type = (sc_uniform_type)t;
        if (u->type == SC_UNIFORM_SAMPLER2D && ++samplers > SC_MATERIAL_MAX_SAMPLERS)
            return bad(c, u->line, "uniform '%s': more than 8 sampler2D uniforms", u->name);
        c->m->n_uniforms++; /* counted before the value so that destroy frees its image */
        sc_status st = parse_value(c, u, cJSON_GetObjectItemCaseSensitive(e, "value"));
        if (st != SC_OK)
            return st;
    }
    return SC_OK;
}

/* Appends text (one or more lines) attributed to `line`. */
static sc_status add_lines(const ctx *c, sc_material_source *s, const char *text, int line, size_t *cap_text,
                           size_t *cap_lines)
{
    const size_t have = s->text ? strlen(s->text) : 0, n = strlen(text);
    if (sc_grow((void **)&s->text, cap_text, have + n + 2, 1))
        return sc_error_set(c->err, SC_ERR_NOMEM, c->m->file, line, -1, "out of memory");
    char *at = s->text + have;
    if (have)
        *at++ = '\n';
    memcpy(at, text, n + 1);
    for (const char *p = text;; ++p) {
        if (*p != '\n' && *p != '\0')
            continue;
        if (s->line_count >= MAX_SOURCE_LINES)
            return bad(c, line, "%s: more than 4096 lines of GLSL", "stage");
        if (sc_grow((void **)&s->lines, cap_lines, (size_t)s->line_count + 1, sizeof(int)))
            return sc_error_set(c->err, SC_ERR_NOMEM, c->m->file, line, -1, "out of memory");
        s->lines[s->line_count++] = line;
        if (!*p)
            break;
    }
    return SC_OK;
}

static sc_status parse_stage(const ctx *c, const char *key, const cJSON *v, sc_material_source *s)
{
    int lines[1 + MAX_SOURCE_LINES] = {0};
    const int n = value_lines(c->text, key, lines, 1 + MAX_SOURCE_LINES);
    size_t cap_text = 0, cap_lines = 0;
    if (cJSON_IsString(v))
        return v->valuestring[0] ? add_lines(c, s, v->valuestring, lines[0], &cap_text, &cap_lines) : SC_OK;
    if (!cJSON_IsArray(v))
        return bad(c, lines[0], "%s: expected GLSL as a string or an array of lines", key);
    int i = 0;
    for (const cJSON *e = v->child; e; e = e->next, ++i) {
        const int line = 1 + i < n ? lines[1 + i] : lines[0];
        if (!cJSON_IsString(e))
            return bad(c, line, "%s: expected an array of strings (lines of GLSL)", key);
        sc_status st = add_lines(c, s, e->valuestring, line, &cap_text, &cap_lines);
        if (st != SC_OK)
            return st;
    }
    return SC_OK;
}

static sc_status parse(ctx *c)
{
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithOpts(c->text, &end, 1);
    if (!root) {
        const char *at = cJSON_GetErrorPtr();
        return sc_error_set(c->err, SC_ERR_PARSE, c->m->file, at ? line_at(c->text, at) : 0, -1,
                            "not valid JSON");
    }
    sc_status st = SC_OK;
    static const char *const keys[] = {"name", "description", "uniforms", "displacement", "visibility", NULL};
    if (!cJSON_IsObject(root))
        st = bad(c, 1, "%s", "a material is a JSON object");
    for (const cJSON *k = root->child; st == SC_OK && k; k = k->next) {
        int known = 0, line = 0;
        for (int i = 0; keys[i] && !known; ++i)
            known = !strcmp(k->string, keys[i]);
        value_lines(c->text, k->string, &line, 1);
        if (!known)
            st = bad(c, line, "unknown key '%s' (name, description, uniforms, displacement, visibility)",
                     k->string);
    }
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(root, "name");
    if (st == SC_OK && name) {
        int line = 0;
        value_lines(c->text, "name", &line, 1);
        if (!cJSON_IsString(name) || !identifier(name->valuestring))
            st = bad(c, line, "%s: expected an identifier (letters, digits, _; under 64 characters)", "name");
        else
            snprintf(c->m->name, sizeof c->m->name, "%s", name->valuestring);
    }
    const cJSON *u = cJSON_GetObjectItemCaseSensitive(root, "uniforms");
    if (st == SC_OK && u)
        st = parse_uniforms(c, u);
    static const char *const stages[SC_STAGE_COUNT] = {"displacement", "visibility"};
    for (int s = 0; st == SC_OK && s < SC_STAGE_COUNT; ++s) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, stages[s]);
        if (v)
            st = parse_stage(c, stages[s], v, &c->m->stage[s]);
    }
    cJSON_Delete(root);
    if (st == SC_OK)
        c->m->writes_alpha = sc_material_source_writes_alpha(c->m->stage[SC_STAGE_VISIBILITY].text);
    return st;
}

sc_status sc_material_parse(const char *json, const char *name, const char *dir, sc_material **out,
                            sc_error *err)
{
    if (!out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_material_parse: out is required");
    *out = NULL;
    if (!json)
        return sc_error_set(err, SC_ERR_INVALID, name, 0, -1, "sc_material_parse: no JSON text");
    sc_material *m = sc_calloc(1, sizeof *m);
    const char *file = name ? name : "(material)";
    if (m)
        m->file = malloc(strlen(file) + 1);
    if (!m || !m->file) {
        free(m);
        return sc_error_set(err, SC_ERR_NOMEM, name, 0, -1, "out of memory for a material");
    }
    strcpy(m->file, file);
    /* Default name: the file's base name without extension. */
    const char *base = strrchr(file, '/') ? strrchr(file, '/') + 1 : file;
    snprintf(m->name, sizeof m->name, "%.*s", (int)strcspn(base, "."), base);
    ctx c = {.text = json, .m = m, .dir = dir, .err = err};
    sc_status st = parse(&c);
    if (st != SC_OK) {
        sc_material_destroy(m);
        return st;
    }
    *out = m;
    return SC_OK;
}

sc_status sc_material_load(const char *path, sc_material **out, sc_error *err)
{
    if (!out || !path)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_material_load: path and out are required");
    *out = NULL;
    char *text = NULL;
    sc_status st = sc_text_file_read(path, MAX_FILE_BYTES, &text, err);
    if (st != SC_OK)
        return st;
    char dir[1024] = "";
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    st = sc_material_parse(text, path, dir, out, err);
    free(text);
    return st;
}
