#include "render/material/material_cache.h"

#include "core/alloc.h"
#include "core/error.h"

#include <stdlib.h>
#include <string.h>

typedef struct entry {
    char *key; /* the composed stages, each after its stage name */
    GLuint program;
    int refs;
    unsigned long long last_use;
} entry;

struct sc_program_cache {
    entry *entries;
    size_t count, capacity;
    unsigned long long clock;
    int compiles;
    int holds; /* the owner's, plus one per program reference handed out */
};

sc_status sc_program_cache_create(sc_program_cache **out, sc_error *err)
{
    *out = sc_calloc(1, sizeof **out);
    if (*out)
        (*out)->holds = 1;
    return *out ? SC_OK : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the program cache");
}

static void drop_hold(sc_program_cache *c)
{
    if (--c->holds > 0)
        return;
    for (size_t i = 0; i < c->count; ++i) {
        glDeleteProgram(c->entries[i].program);
        free(c->entries[i].key);
    }
    free(c->entries);
    free(c);
}

void sc_program_cache_destroy(sc_program_cache *c)
{
    if (c)
        drop_hold(c);
}

/* The key: every stage's path and composed text. */
static sc_status make_key(const sc_program_desc *d, char **key, sc_error *err)
{
    const char *paths[] = {d->vertex, d->tess_control, d->tess_eval, d->geometry, d->fragment, d->compute};
    size_t length = 0, capacity = 0;
    char *k = NULL;
    for (size_t i = 0; i < sizeof paths / sizeof paths[0]; ++i) {
        const char *path = paths[i] ? paths[i] : "-";
        sc_shader_source src = {0};
        if (paths[i]) {
            sc_status st = sc_shader_compose(paths[i], &d->compose, &src, err);
            if (st != SC_OK) {
                free(k);
                return st;
            }
        }
        const size_t n = strlen(path) + 1 + src.length + 1;
        if (sc_grow((void **)&k, &capacity, length + n + 1, 1)) {
            sc_shader_source_free(&src);
            free(k);
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a program key");
        }
        memcpy(k + length, path, strlen(path) + 1);
        length += strlen(path) + 1;
        if (src.length)
            memcpy(k + length, src.text, src.length);
        length += src.length;
        k[length++] = '\0';
        k[length] = '\0';
        sc_shader_source_free(&src);
    }
    *key = k;
    return SC_OK;
}

static size_t key_length(const char *k)
{
    size_t n = 0;
    for (int stage = 0; stage < 6; ++stage) {
        n += strlen(k + n) + 1; /* path */
        n += strlen(k + n) + 1; /* text */
    }
    return n;
}

/* Deletes the least recently used unused programs beyond the limit. */
static void evict(sc_program_cache *c)
{
    for (;;) {
        size_t unused = 0, oldest = c->count;
        for (size_t i = 0; i < c->count; ++i)
            if (c->entries[i].refs == 0) {
                ++unused;
                if (oldest == c->count || c->entries[i].last_use < c->entries[oldest].last_use)
                    oldest = i;
            }
        if (unused <= SC_PROGRAM_CACHE_UNUSED)
            return;
        glDeleteProgram(c->entries[oldest].program);
        free(c->entries[oldest].key);
        c->entries[oldest] = c->entries[--c->count];
    }
}

sc_status sc_program_cache_get(sc_program_cache *c, const sc_program_desc *desc, GLuint *program,
                               sc_error *err)
{
    *program = 0;
    char *key = NULL;
    sc_status st = make_key(desc, &key, err);
    if (st != SC_OK)
        return st;
    const size_t n = key_length(key);
    for (size_t i = 0; i < c->count; ++i)
        if (key_length(c->entries[i].key) == n && !memcmp(c->entries[i].key, key, n)) {
            free(key);
            c->entries[i].refs++;
            c->holds++;
            c->entries[i].last_use = ++c->clock;
            *program = c->entries[i].program;
            return SC_OK;
        }
    GLuint p = 0;
    st = sc_shader_program_create(desc, &p, err);
    if (st == SC_OK && sc_grow((void **)&c->entries, &c->capacity, c->count + 1, sizeof(entry))) {
        glDeleteProgram(p);
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the program cache");
    }
    if (st != SC_OK) {
        free(key);
        return st;
    }
    c->compiles++;
    c->holds++;
    c->entries[c->count++] = (entry){.key = key, .program = p, .refs = 1, .last_use = ++c->clock};
    *program = p;
    return SC_OK;
}

void sc_program_cache_release(sc_program_cache *c, GLuint program)
{
    for (size_t i = 0; program && i < c->count; ++i)
        if (c->entries[i].program == program && c->entries[i].refs > 0) {
            c->entries[i].refs--;
            evict(c);
            drop_hold(c);
            return;
        }
}

int sc_program_cache_compiles(const sc_program_cache *c)
{
    return c->compiles;
}
