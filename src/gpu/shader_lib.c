/* Shader composer: #include resolution (once per stage), @placeholder@ splicing (thesis
 * §5.5.1.2, Fig. 5.5) and a source map, then compile/link with driver messages mapped back to the
 * original files.
 *
 * Why a source map and no `#line LINE FILE-ID`: Mesa 22.3 attributes some messages (e.g. an
 * undeclared identifier) to the wrong source-string number after `#line`, and vendors differ in
 * how they print it. The composed text therefore carries no #line at all; every driver reports
 * the composed line, which this file's table maps to (file, original line). */
#include "gpu/shader_lib.h"

#include "core/alloc.h"
#include "core/error.h"

#include <ctype.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_INCLUDE_DEPTH = 32 };

typedef struct composer {
    const sc_shader_compose_desc *desc;
    const sc_embedded_shader *files;
    char *text;
    size_t length, capacity;
    char **names;
    size_t name_count, name_capacity;
    int *line_file, *line_number; /* origin of each composed line */
    size_t line_count, line_file_capacity, line_number_capacity;
    sc_error *err;
} composer;

static sc_status nomem(composer *c)
{
    return sc_error_set(c->err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory composing a shader");
}

static sc_status append(composer *c, const char *s, size_t n)
{
    if (sc_grow((void **)&c->text, &c->capacity, c->length + n + 1, 1))
        return nomem(c);
    memcpy(c->text + c->length, s, n);
    c->length += n;
    c->text[c->length] = '\0';
    return SC_OK;
}

/* Ends the current composed line, which came from line `line` of file `id`. */
static sc_status newline(composer *c, int id, int line)
{
    if (sc_grow((void **)&c->line_file, &c->line_file_capacity, c->line_count + 1, sizeof(int)) ||
        sc_grow((void **)&c->line_number, &c->line_number_capacity, c->line_count + 1, sizeof(int)))
        return nomem(c);
    c->line_file[c->line_count] = id;
    c->line_number[c->line_count++] = line;
    return append(c, "\n", 1);
}

static int find_name(const composer *c, const char *name, size_t n)
{
    for (size_t i = 0; i < c->name_count; ++i)
        if (strlen(c->names[i]) == n && !strncmp(c->names[i], name, n))
            return (int)i;
    return -1;
}

/* Adds name (n bytes) to the file table; returns its id or -1 when out of memory. */
static int add_name(composer *c, const char *name, size_t n)
{
    if (sc_grow((void **)&c->names, &c->name_capacity, c->name_count + 1, sizeof(char *)))
        return -1;
    char *copy = malloc(n + 1);
    if (!copy)
        return -1;
    memcpy(copy, name, n);
    copy[n] = '\0';
    c->names[c->name_count] = copy;
    return (int)c->name_count++;
}

static const char *lookup_file(const composer *c, const char *path, size_t n)
{
    for (const sc_embedded_shader *f = c->files; f->path; ++f)
        if (strlen(f->path) == n && !strncmp(f->path, path, n))
            return f->source;
    return NULL;
}

static const sc_shader_define *lookup_placeholder(const composer *c, const char *name, size_t n)
{
    for (int i = 0; i < c->desc->placeholder_count; ++i) {
        const sc_shader_define *p = &c->desc->placeholders[i];
        if (p->name && strlen(p->name) == n && !strncmp(p->name, name, n))
            return p;
    }
    return NULL;
}

static sc_status process(composer *c, int id, const char *source, int depth);

/* `#include "path"` on line [s, e) of file `id` at `line`. */
static sc_status do_include(composer *c, int id, int line, const char *s, const char *e, int depth)
{
    const char *file = c->names[id];
    const char *q0 = memchr(s, '"', (size_t)(e - s));
    const char *q1 = q0 ? memchr(q0 + 1, '"', (size_t)(e - q0 - 1)) : NULL;
    if (!q1)
        return sc_error_set(c->err, SC_ERR_PARSE, file, line, -1, "malformed #include (want \"path\")");
    const char *path = q0 + 1;
    size_t n = (size_t)(q1 - path);
    if (find_name(c, path, n) >= 0)
        return SC_OK; /* once only, which also makes include cycles harmless */
    const char *source = lookup_file(c, path, n);
    if (!source)
        return sc_error_set(c->err, SC_ERR_PARSE, file, line, -1, "#include \"%.*s\": no such shader file",
                            (int)n, path);
    if (depth + 1 >= MAX_INCLUDE_DEPTH)
        return sc_error_set(c->err, SC_ERR_PARSE, file, line, -1, "includes nested deeper than %d",
                            MAX_INCLUDE_DEPTH);
    int child = add_name(c, path, n);
    if (child < 0)
        return nomem(c);
    return process(c, child, source, depth + 1);
}

/* Splices a multi-line value on lines of its own, attributed to the pseudo-file "@name@" (or,
 * line by line, to map->file) so that errors inside spliced material code point into the value. */
static sc_status splice_block(composer *c, const char *at, size_t n, const char *v,
                              const sc_shader_line_map *map)
{
    int pid = find_name(c, at, n + 2);
    if (pid < 0 && (pid = add_name(c, at, n + 2)) < 0)
        return nomem(c);
    int fid = -1;
    if (map && map->file && (fid = find_name(c, map->file, strlen(map->file))) < 0 &&
        (fid = add_name(c, map->file, strlen(map->file))) < 0)
        return nomem(c);
    sc_status st = SC_OK;
    for (int k = 1; st == SC_OK && *v; ++k) {
        const char *e = strchr(v, '\n');
        size_t len = e ? (size_t)(e - v) : strlen(v);
        st = append(c, v, len);
        if (st == SC_OK) {
            const int orig = fid >= 0 && k <= map->line_count ? map->lines[k - 1] : 0;
            st = orig > 0 ? newline(c, fid, orig) : newline(c, pid, k);
        }
        v += len + (e ? 1 : 0);
    }
    return st;
}

/* Copies line [s, e) of file id with its @name@ placeholders replaced, ending it. Text after
 * a // comment is copied verbatim, so comments may mention placeholders. */
static sc_status splice_line(composer *c, int id, int line, const char *s, const char *e)
{
    sc_status st = SC_OK;
    const char *code_end = s;
    while (code_end < e && !(code_end[0] == '/' && code_end + 1 < e && code_end[1] == '/'))
        ++code_end;
    while (st == SC_OK) {
        const char *a = memchr(s, '@', (size_t)(code_end - s));
        const char *b = a ? memchr(a + 1, '@', (size_t)(code_end - a - 1)) : NULL;
        if (!b)
            break;
        for (const char *p = a + 1; p < b; ++p)
            if (!isalnum((unsigned char)*p) && *p != '_')
                return sc_error_set(c->err, SC_ERR_PARSE, c->names[id], line, -1,
                                    "stray '@' (placeholders are @name@)");
        size_t n = (size_t)(b - a - 1);
        const sc_shader_define *ph = lookup_placeholder(c, a + 1, n);
        if (!ph)
            return sc_error_set(c->err, SC_ERR_PARSE, c->names[id], line, -1,
                                "no value for placeholder @%.*s@", (int)n, a + 1);
        const char *v = ph->value ? ph->value : "";
        st = append(c, s, (size_t)(a - s));
        if (st == SC_OK && !strchr(v, '\n'))
            st = append(c, v, strlen(v));
        else if (st == SC_OK && (st = newline(c, id, line)) == SC_OK)
            st = splice_block(
                c, a, n, v,
                c->desc->placeholder_maps ? &c->desc->placeholder_maps[ph - c->desc->placeholders] : NULL);
        s = b + 1;
    }
    if (st == SC_OK)
        st = append(c, s, (size_t)(e - s));
    return st == SC_OK ? newline(c, id, line) : st;
}

/* The defines go right after #version and are attributed to it. */
static sc_status emit_defines(composer *c)
{
    sc_status st = SC_OK;
    for (int i = 0; st == SC_OK && i < c->desc->define_count; ++i) {
        const sc_shader_define *d = &c->desc->defines[i];
        const char *v = d->value ? d->value : "";
        st = append(c, "#define ", 8);
        if (st == SC_OK)
            st = append(c, d->name, strlen(d->name));
        if (st == SC_OK)
            st = append(c, " ", 1);
        if (st == SC_OK)
            st = append(c, v, strlen(v));
        if (st == SC_OK)
            st = newline(c, 0, 1);
    }
    return st;
}

static sc_status process(composer *c, int id, const char *source, int depth)
{
    int line = 1;
    sc_status st = SC_OK;
    for (const char *s = source; st == SC_OK && *s; ++line) {
        const char *e = strchr(s, '\n');
        if (!e)
            e = s + strlen(s);
        const char *t = s;
        while (t < e && (*t == ' ' || *t == '\t'))
            ++t;
        bool directive = *t == '#';
        const char *d = t + 1;
        while (directive && d < e && (*d == ' ' || *d == '\t'))
            ++d;
        if (depth == 0 && line == 1) {
            if (!directive || strncmp(d, "version", 7))
                return sc_error_set(c->err, SC_ERR_PARSE, c->names[id], 1, -1,
                                    "the first line of a shader stage must be #version");
            st = append(c, s, (size_t)(e - s));
            if (st == SC_OK)
                st = newline(c, id, 1);
            if (st == SC_OK)
                st = emit_defines(c);
        } else if (directive && (size_t)(e - d) >= 7 && !strncmp(d, "include", 7)) {
            st = do_include(c, id, line, d + 7, e, depth);
        } else {
            st = splice_line(c, id, line, s, e);
        }
        s = *e ? e + 1 : e;
    }
    return st;
}

void sc_shader_source_free(sc_shader_source *src)
{
    if (!src)
        return;
    for (int i = 0; i < src->file_count; ++i)
        free(src->files[i]);
    free(src->files);
    free(src->line_file);
    free(src->line_number);
    free(src->text);
    memset(src, 0, sizeof *src);
}

sc_status sc_shader_compose(const char *path, const sc_shader_compose_desc *desc, sc_shader_source *out,
                            sc_error *err)
{
    static const sc_shader_compose_desc defaults = {0};
    memset(out, 0, sizeof *out);
    if (!path)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no shader path");
    composer c = {.desc = desc ? desc : &defaults, .err = err};
    c.files = c.desc->files ? c.desc->files : sc_embedded_shaders;
    const char *source = lookup_file(&c, path, strlen(path));
    if (!source)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "no such shader file (not embedded)");
    sc_status st = add_name(&c, path, strlen(path)) < 0 ? nomem(&c) : process(&c, 0, source, 0);
    out->text = c.text;
    out->length = c.length;
    out->files = c.names;
    out->file_count = (int)c.name_count;
    out->line_file = c.line_file;
    out->line_number = c.line_number;
    out->line_count = (int)c.line_count;
    if (st != SC_OK)
        sc_shader_source_free(out);
    return st;
}

/* Parses a location at the start of s: "ID:LINE(COL)", "ID:LINE" or "ID(LINE)". Returns the
 * length consumed including the separator (": " / " : "), 0 if s does not start with one. */
static size_t parse_location(const char *s, int *id, int *line)
{
    const char *p = s;
    if (!strncmp(p, "ERROR: ", 7) || !strncmp(p, "WARNING: ", 9))
        p = strchr(p, ' ') + 1;
    if (!isdigit((unsigned char)*p))
        return 0;
    char *q;
    long a = strtol(p, &q, 10), b;
    if (*q == ':' && isdigit((unsigned char)q[1])) {
        b = strtol(q + 1, &q, 10);
        if (*q == '(') {
            while (*q && *q != ')')
                ++q;
            if (*q)
                ++q;
        }
    } else if (*q == '(' && isdigit((unsigned char)q[1])) {
        b = strtol(q + 1, &q, 10);
        if (*q++ != ')')
            return 0;
    } else {
        return 0;
    }
    while (*q == ' ' || *q == ':')
        ++q;
    *id = (int)a, *line = (int)b;
    return (size_t)(q - s);
}

int sc_shader_map_log(const sc_shader_source *src, const char *log, char *buf, size_t size, char *file,
                      size_t file_size, int *line)
{
    size_t used = 0;
    int mapped = 0;
    if (size)
        buf[0] = '\0';
    if (file_size)
        file[0] = '\0';
    *line = 0;
    for (const char *s = log; s && *s;) {
        const char *e = strchr(s, '\n');
        size_t n = e ? (size_t)(e - s) : strlen(s);
        int id = -1, ln = 0;
        size_t skip = parse_location(s, &id, &ln);
        char head[300] = "";
        (void)id; /* the source-string number is always 0: one string per stage */
        if (skip && ln >= 1 && ln <= src->line_count) {
            const char *name = src->files[src->line_file[ln - 1]];
            int orig = src->line_number[ln - 1];
            snprintf(head, sizeof head, "%s:%d: ", name, orig);
            if (mapped++ == 0) {
                snprintf(file, file_size, "%s", name);
                *line = orig;
            }
        } else {
            skip = 0;
        }
        if (used < size)
            used += (size_t)snprintf(buf + used, size - used, "%s%.*s\n", head, (int)(n - skip), s + skip);
        s = e ? e + 1 : NULL;
    }
    return mapped;
}

static const char *stage_name(GLenum stage)
{
    switch (stage) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_TESS_CONTROL_SHADER: return "tessellation control";
    case GL_TESS_EVALUATION_SHADER: return "tessellation evaluation";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_FRAGMENT_SHADER: return "fragment";
    default: return "compute";
    }
}

static char *info_log(GLuint object, bool program)
{
    GLint n = 0;
    if (program)
        glGetProgramiv(object, GL_INFO_LOG_LENGTH, &n);
    else
        glGetShaderiv(object, GL_INFO_LOG_LENGTH, &n);
    char *log = sc_calloc((size_t)n + 1, 1);
    if (log && n > 0) {
        if (program)
            glGetProgramInfoLog(object, n, NULL, log);
        else
            glGetShaderInfoLog(object, n, NULL, log);
    }
    return log;
}

static sc_status compile_stage(GLenum stage, const char *path, const sc_shader_compose_desc *compose,
                               GLuint *shader, sc_error *err)
{
    sc_shader_source src;
    sc_status st = sc_shader_compose(path, compose, &src, err);
    if (st != SC_OK)
        return st;
    *shader = glCreateShader(stage);
    const GLchar *text = src.text;
    const GLint length = (GLint)src.length;
    glShaderSource(*shader, 1, &text, &length);
    glCompileShader(*shader);
    GLint ok = 0;
    glGetShaderiv(*shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char *log = info_log(*shader, false);
        char mapped[1024], file[256];
        int line = 0;
        sc_shader_map_log(&src, log ? log : "", mapped, sizeof mapped, file, sizeof file, &line);
        st = sc_error_set(err, SC_ERR_GPU, file[0] ? file : path, line, -1, "%s shader: %s",
                          stage_name(stage), mapped);
        free(log);
        glDeleteShader(*shader);
        *shader = 0;
    }
    sc_shader_source_free(&src);
    return st;
}

sc_status sc_shader_program_create(const sc_program_desc *desc, GLuint *program, sc_error *err)
{
    *program = 0;
    const struct {
        GLenum stage;
        const char *path;
    } stages[] = {{GL_VERTEX_SHADER, desc->vertex},
                  {GL_TESS_CONTROL_SHADER, desc->tess_control},
                  {GL_TESS_EVALUATION_SHADER, desc->tess_eval},
                  {GL_GEOMETRY_SHADER, desc->geometry},
                  {GL_FRAGMENT_SHADER, desc->fragment},
                  {GL_COMPUTE_SHADER, desc->compute}};
    if (!desc->compute == !desc->vertex)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "a program is either compute only or has a vertex stage");
    GLuint prog = glCreateProgram();
    GLuint shaders[6] = {0};
    sc_status st = SC_OK;
    const char *first = NULL;
    for (int i = 0; i < 6 && st == SC_OK; ++i) {
        if (!stages[i].path)
            continue;
        first = first ? first : stages[i].path;
        st = compile_stage(stages[i].stage, stages[i].path, &desc->compose, &shaders[i], err);
        if (st == SC_OK)
            glAttachShader(prog, shaders[i]);
    }
    if (st == SC_OK) {
        glLinkProgram(prog);
        GLint ok = 0;
        glGetProgramiv(prog, GL_LINK_STATUS, &ok);
        if (!ok) {
            char *log = info_log(prog, true);
            st = sc_error_set(err, SC_ERR_GPU, first, 0, -1, "link: %s", log ? log : "(no log)");
            free(log);
        }
    }
    for (int i = 0; i < 6; ++i)
        if (shaders[i]) {
            glDetachShader(prog, shaders[i]);
            glDeleteShader(shaders[i]);
        }
    if (st != SC_OK) {
        glDeleteProgram(prog);
        return st;
    }
    *program = prog;
    return SC_OK;
}
