/* Binary STL is 80 header bytes, a uint32 facet count and 50 bytes per facet; ASCII starts with
 * "solid" — but so do many binary files, so a file whose size is exactly 84 + 50 n is binary. */
#include "io/stl.h"

#include "core/alloc.h"
#include "core/error.h"

#include <ctype.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint32_t read_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float read_f32(const unsigned char *p)
{
    uint32_t u = read_u32(p);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static sc_status parse_binary(const unsigned char *data, size_t n, sc_mesh *mesh, sc_error *err)
{
    sc_status st = sc_mesh_init(mesh, 3 * (size_t)n, n, err);
    if (st != SC_OK)
        return st;
    for (size_t t = 0; t < n; ++t) {
        const unsigned char *f = data + 84 + 50 * t + 12; /* skip the facet normal */
        for (int k = 0; k < 9; ++k)
            mesh->positions[9 * t + (size_t)k] = read_f32(f + 4 * k);
        for (int k = 0; k < 3; ++k)
            mesh->indices[3 * t + (size_t)k] = (uint32_t)(3 * t + (size_t)k);
    }
    return SC_OK;
}

typedef struct ascii_cursor {
    const char *p, *end;
    int line;
} ascii_cursor;

/* Next whitespace-separated token (length in *len), counting lines; NULL at the end. */
static const char *next_token(ascii_cursor *c, size_t *len)
{
    while (c->p < c->end && isspace((unsigned char)*c->p))
        c->line += *c->p++ == '\n';
    if (c->p >= c->end)
        return NULL;
    const char *s = c->p;
    while (c->p < c->end && !isspace((unsigned char)*c->p))
        ++c->p;
    *len = (size_t)(c->p - s);
    return s;
}

static bool token_is(const char *tok, size_t len, const char *word)
{
    return tok && len == strlen(word) && !strncmp(tok, word, len);
}

static sc_status parse_ascii(const char *data, size_t size, const char *name, sc_mesh *mesh, sc_error *err)
{
    /* Pass 1 counts facets so that the mesh is allocated once. */
    size_t facets = 0;
    ascii_cursor c = {data, data + size, 1};
    size_t len;
    for (const char *t; (t = next_token(&c, &len));)
        facets += token_is(t, len, "facet");
    sc_status st = sc_mesh_init(mesh, 3 * facets, facets, err);
    if (st != SC_OK)
        return st;
    c = (ascii_cursor){data, data + size, 1};
    size_t v = 0;
    const char *t = next_token(&c, &len); /* "solid" */
    while ((t = next_token(&c, &len)) && !token_is(t, len, "facet"))
        ; /* the solid's name may be several words */
    while (t && token_is(t, len, "facet")) {
        /* facet normal nx ny nz outer loop (vertex x y z){3} endloop endfacet */
        for (int k = 0; k < 6; ++k)
            t = next_token(&c, &len);
        if (!token_is(t, len, "loop"))
            goto bad;
        for (int k = 0; k < 3; ++k) {
            t = next_token(&c, &len);
            if (!token_is(t, len, "vertex"))
                goto bad;
            for (int d = 0; d < 3; ++d) {
                t = next_token(&c, &len);
                char num[64];
                if (!t || len >= sizeof num)
                    goto bad;
                memcpy(num, t, len);
                num[len] = '\0';
                char *e;
                float x = strtof(num, &e);
                if (*e || e == num)
                    goto bad;
                mesh->positions[3 * v + (size_t)d] = x;
            }
            mesh->indices[v] = (uint32_t)v;
            ++v;
        }
        t = next_token(&c, &len);
        if (!token_is(t, len, "endloop"))
            goto bad;
        t = next_token(&c, &len);
        if (!token_is(t, len, "endfacet"))
            goto bad;
        t = next_token(&c, &len);
    }
    if (!t || !token_is(t, len, "endsolid") || v != 3 * facets)
        goto bad;
    return SC_OK;
bad:
    sc_mesh_free(mesh);
    if (!t)
        return sc_error_set(err, SC_ERR_PARSE, name, c.line, -1, "ASCII STL ends early (missing endsolid?)");
    return sc_error_set(err, SC_ERR_PARSE, name, c.line, -1, "unexpected '%.*s' in ASCII STL",
                        (int)(len > 40 ? 40 : len), t);
}

sc_status sc_stl_parse(const char *data, size_t size, const char *name, sc_mesh *mesh, sc_error *err)
{
    memset(mesh, 0, sizeof *mesh);
    if (!name)
        name = "";
    sc_status st;
    const unsigned char *u = (const unsigned char *)data;
    if (size >= 84 && 84 + 50 * (uint64_t)read_u32(u + 80) == size) {
        st = parse_binary(u, read_u32(u + 80), mesh, err);
    } else if (size >= 5 && !strncmp(data, "solid", 5)) {
        st = parse_ascii(data, size, name, mesh, err);
    } else if (size >= 84) {
        return sc_error_set(err, SC_ERR_PARSE, name, 0, -1,
                            "binary STL declares %u facets (%llu bytes) but the file has %zu bytes",
                            read_u32(u + 80), 84 + 50 * (unsigned long long)read_u32(u + 80), size);
    } else {
        return sc_error_set(err, SC_ERR_PARSE, name, 0, -1, "not an STL file (%zu bytes)", size);
    }
    if (st != SC_OK)
        return st;
    snprintf(mesh->source, sizeof mesh->source, "%s", name);
    st = sc_mesh_validate(mesh, err);
    if (st != SC_OK)
        sc_mesh_free(mesh);
    return st;
}

sc_status sc_stl_read(const char *path, sc_mesh *mesh, sc_error *err)
{
    memset(mesh, 0, sizeof *mesh);
    FILE *f = fopen(path, "rb");
    if (!f)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open");
    char *data = NULL;
    long size = -1;
    if (fseek(f, 0, SEEK_END) == 0 && (size = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0)
        data = sc_calloc((size_t)size + 1, 1);
    sc_status st;
    if (size < 0)
        st = sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot determine the file size");
    else if (!data)
        st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "file of %ld bytes is too large", size);
    else if (fread(data, 1, (size_t)size, f) != (size_t)size)
        st = sc_error_set(err, SC_ERR_IO, path, 0, -1, "read error");
    else
        st = sc_stl_parse(data, (size_t)size, path, mesh, err);
    free(data);
    fclose(f);
    return st;
}
