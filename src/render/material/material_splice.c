#include "render/material/material_splice.h"

#include "core/alloc.h"
#include "core/error.h"
#include "render/material/material.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PH_UNIFORMS, PH_METHODS, PH_INVOKE, PH_DISPLACEMENT, PH_INVOKE_DISPLACEMENT };

/* Walks GLSL identifiers outside comments. *comment carries an open block comment across calls
 * (material stages are handed over line by line). Returns the next identifier's start (length
 * in *n) or NULL at the end of s; *p advances past it. */
static const char *next_identifier(const char **p, bool *comment, size_t *n)
{
    const char *s = *p;
    while (*s) {
        if (*comment) {
            const char *e = strstr(s, "*/");
            s = e ? e + 2 : s + strlen(s);
            *comment = !e;
        } else if (s[0] == '/' && s[1] == '/') {
            const char *e = strchr(s, '\n');
            s = e ? e : s + strlen(s);
        } else if (s[0] == '/' && s[1] == '*') {
            *comment = true;
            s += 2;
        } else if (isalpha((unsigned char)*s) || *s == '_') {
            const char *a = s;
            while (isalnum((unsigned char)*s) || *s == '_')
                ++s;
            *n = (size_t)(s - a);
            *p = s;
            return a;
        } else if (isdigit((unsigned char)*s)) { /* 1e5, 2u: no identifiers inside numbers */
            while (isalnum((unsigned char)*s) || *s == '.')
                ++s;
        } else {
            ++s;
        }
    }
    *p = s;
    return NULL;
}

static bool is_ident(const char *a, size_t n, const char *word)
{
    return n == strlen(word) && !strncmp(a, word, n);
}

static bool has_identifier(const char *glsl, const char *word)
{
    bool comment = false;
    size_t n = 0;
    for (const char *p = glsl ? glsl : "", *a; (a = next_identifier(&p, &comment, &n));)
        if (is_ident(a, n, word))
            return true;
    return false;
}

bool sc_material_source_writes_alpha(const char *glsl)
{
    bool comment = false;
    size_t n = 0;
    for (const char *p = glsl ? glsl : "", *a; (a = next_identifier(&p, &comment, &n));) {
        if (!is_ident(a, n, "sc_alpha"))
            continue;
        const char *after = a + n, *before = a;
        while (*after == ' ' || *after == '\t')
            ++after;
        while (before > glsl && (before[-1] == ' ' || before[-1] == '\t'))
            --before;
        const bool assign = (after[0] == '=' && after[1] != '=') ||
                            (strchr("+-*/", after[0]) && after[0] && after[1] == '=') ||
                            (after[0] == '+' && after[1] == '+') || (after[0] == '-' && after[1] == '-');
        const bool pre = before - glsl >= 2 && ((before[-1] == '+' && before[-2] == '+') ||
                                                (before[-1] == '-' && before[-2] == '-'));
        if (assign || pre)
            return true;
    }
    return false;
}

/* Growing text with one origin line per text line. */
typedef struct block {
    char *text;
    size_t length, capacity;
    int *lines;
    size_t n_lines, cap_lines;
    bool failed;
} block;

/* Appends a line (no '\n' inside) that came from `line` (0 = generated). */
static void emit_n(block *b, const char *s, size_t n, int line)
{
    if (b->failed || sc_grow((void **)&b->text, &b->capacity, b->length + n + 2, 1) ||
        sc_grow((void **)&b->lines, &b->cap_lines, b->n_lines + 1, sizeof(int))) {
        b->failed = true;
        return;
    }
    if (b->n_lines)
        b->text[b->length++] = '\n';
    memcpy(b->text + b->length, s, n);
    b->length += n;
    b->text[b->length] = '\0';
    b->lines[b->n_lines++] = line;
}

/* Appends generated text, line by line. */
static void emit(block *b, const char *s)
{
    for (;;) {
        const char *e = strchr(s, '\n');
        emit_n(b, s, e ? (size_t)(e - s) : strlen(s), 0);
        if (!e)
            return;
        s = e + 1;
    }
}

/* A stage's body, line by line with its file lines; `discard` rewritten where asked. */
static void emit_body(block *b, const sc_material_source *src, bool rewrite_discard)
{
    static const char k_discard[] = "{ sc_material_discarded = true; return; }";
    bool comment = false;
    const char *s = src->text;
    for (int k = 0; s && k < src->line_count; ++k) {
        const char *e = strchr(s, '\n');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        char *line = malloc(len * (sizeof k_discard) + 1); /* worst case: every character a discard */
        if (!line) {
            b->failed = true;
            return;
        }
        size_t out = 0, n = 0;
        char *copy = malloc(len + 1);
        if (!copy) {
            free(line);
            b->failed = true;
            return;
        }
        memcpy(copy, s, len);
        copy[len] = '\0';
        const char *p = copy, *done = copy;
        for (const char *a; (a = next_identifier(&p, &comment, &n));) {
            if (!rewrite_discard || !is_ident(a, n, "discard"))
                continue;
            memcpy(line + out, done, (size_t)(a - done));
            out += (size_t)(a - done);
            memcpy(line + out, k_discard, sizeof k_discard - 1);
            out += sizeof k_discard - 1;
            done = a + n;
        }
        size_t rest = strlen(done);
        memcpy(line + out, done, rest + 1);
        out += rest;
        emit_n(b, line, out, src->lines[k]);
        free(copy);
        free(line);
        s = e ? e + 1 : NULL;
    }
}

static const char *glsl_type(sc_uniform_type t)
{
    static const char *const names[] = {"float", "vec2", "vec3", "vec4", "int", "bool", "sampler2D"};
    return names[t];
}

void sc_material_splice_free(sc_material_splice *s)
{
    for (int i = 0; i < SC_MATERIAL_PLACEHOLDER_COUNT; ++i) {
        free(s->text[i]);
        free(s->lines[i]);
    }
    memset(s, 0, sizeof *s);
}

sc_status sc_material_splice_build(const sc_material_splice_desc *d, sc_material_splice *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    const sc_material *m = d->program;
    block b[SC_MATERIAL_PLACEHOLDER_COUNT] = {{0}};
    char line[160];

    emit(&b[PH_UNIFORMS], "uniform vec2 sc_material_viewport; // pixels\n"
                          "uniform int sc_material_orthographic;\n"
                          "uniform mat4 sc_material_eye_to_world;");
    if (d->constant)
        emit(&b[PH_UNIFORMS], sc_constant_material_uniforms);
    for (int i = 0; m && i < m->n_uniforms; ++i) {
        snprintf(line, sizeof line, "uniform %s %s;", glsl_type(m->uniforms[i].type), m->uniforms[i].name);
        emit_n(&b[PH_UNIFORMS], line, strlen(line), m->uniforms[i].line);
    }

    /* The direction towards the eye: camera-space z for an orthographic camera. */
    emit(&b[PH_METHODS],
         "vec3 sc_view_dir()\n"
         "{\n"
         "    return sc_material_orthographic != 0 ? vec3(0.0, 0.0, 1.0) : -normalize(sc_position);\n"
         "}\n"
         "vec3 sc_world_position()\n"
         "{\n"
         "    return (sc_material_eye_to_world * vec4(sc_position, 1.0)).xyz;\n"
         "}");
    if (d->constant)
        emit(&b[PH_METHODS], sc_constant_material_method);
    emit(&b[PH_METHODS], "void sc_material_visibility()\n{");
    if (m)
        emit_body(&b[PH_METHODS], &m->stage[SC_STAGE_VISIBILITY], true);
    emit(&b[PH_METHODS], "}");
    emit(&b[PH_INVOKE],
         d->constant ? "sc_material_constant(); sc_material_visibility();" : "sc_material_visibility();");

    emit(&b[PH_DISPLACEMENT], "void sc_material_displacement()\n{");
    if (m)
        emit_body(&b[PH_DISPLACEMENT], &m->stage[SC_STAGE_DISPLACEMENT], false);
    emit(&b[PH_DISPLACEMENT], "}");
    emit(&b[PH_INVOKE_DISPLACEMENT], "sc_material_displacement();");

    static const char *const names[SC_MATERIAL_PLACEHOLDER_COUNT] = {
        "material_uniforms", "material_methods", "invoke_material", "material_displacement",
        "invoke_displacement"};
    bool failed = false;
    for (int i = 0; i < SC_MATERIAL_PLACEHOLDER_COUNT; ++i) {
        failed |= b[i].failed;
        out->text[i] = b[i].text;
        out->lines[i] = b[i].lines;
        out->placeholders[i] = (sc_shader_define){.name = names[i], .value = b[i].text};
        out->maps[i] = (sc_shader_line_map){
            .file = m ? m->file : NULL, .lines = b[i].lines, .line_count = (int)b[i].n_lines};
    }
    if (failed) {
        sc_material_splice_free(out);
        return sc_error_set(err, SC_ERR_NOMEM, m ? m->file : NULL, 0, -1,
                            "out of memory splicing a material");
    }
    out->transparent = d->renderer_transparent || d->renderer_edges ||
                       (d->constant && sc_constant_material_transparent(d->constant)) ||
                       (m && m->writes_alpha);
    const bool displaced = m && m->stage[SC_STAGE_DISPLACEMENT].line_count > 0;
    out->defines[0] =
        (sc_shader_define){.name = "SC_MATERIAL_TRANSPARENT", .value = out->transparent ? "1" : "0"};
    out->defines[1] = (sc_shader_define){.name = "SC_MATERIAL_DISPLACEMENT", .value = displaced ? "1" : "0"};
    const bool discards = m && has_identifier(m->stage[SC_STAGE_VISIBILITY].text, "discard");
    out->defines[2] = (sc_shader_define){.name = "SC_MATERIAL_DISCARDS", .value = discards ? "1" : "0"};
    out->defines[3] = (sc_shader_define){.name = "SC_MATERIAL_SPECULATIVE", .value = "0"};
    /* Worth a speculative twin only where alpha < 1 is a run-time outcome: not for a constant
     * alpha below 1 or a renderer's own transparency, which would make every frame miss. Edge
     * coverage is one: a view without visible edges (a close-up, edges hidden) has none. */
    out->speculative = out->transparent && !d->renderer_transparent &&
                       !(d->constant && sc_constant_material_transparent(d->constant));
    return SC_OK;
}

void sc_material_splice_speculate(sc_material_splice *s)
{
    s->defines[3].value = "1";
}

void sc_material_splice_compose(const sc_material_splice *s, sc_shader_compose_desc *compose)
{
    compose->placeholders = s->placeholders;
    compose->placeholder_count = SC_MATERIAL_PLACEHOLDER_COUNT;
    compose->placeholder_maps = s->maps;
}
