/* The public sc_material object (sc_material.h) apart from reading it (material_json.c):
 * uniform values and images, which take effect at the next draw without recompiling. */
#include "render/material/material.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/png_read.h"

#include <stdlib.h>
#include <string.h>

void sc_material_destroy(sc_material *m)
{
    if (!m)
        return;
    for (int i = 0; i < m->n_uniforms; ++i)
        free(m->uniforms[i].pixels);
    for (int s = 0; s < SC_STAGE_COUNT; ++s) {
        free(m->stage[s].text);
        free(m->stage[s].lines);
    }
    free(m->file);
    free(m);
}

const char *sc_material_name(const sc_material *m)
{
    return m ? m->name : NULL;
}

bool sc_material_writes_alpha(const sc_material *m)
{
    return m && m->writes_alpha;
}

sc_material_uniform *sc_material_find_uniform(const sc_material *m, const char *name)
{
    for (int i = 0; name && i < m->n_uniforms; ++i)
        if (!strcmp(m->uniforms[i].name, name))
            return (sc_material_uniform *)&m->uniforms[i];
    return NULL;
}

static int components(sc_uniform_type t)
{
    return t == SC_UNIFORM_VEC2 ? 2 : t == SC_UNIFORM_VEC3 ? 3 : t == SC_UNIFORM_VEC4 ? 4 : 1;
}

static sc_status find(const sc_material *m, const char *name, bool sampler, sc_material_uniform **u,
                      sc_error *err)
{
    if (!m)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no material");
    *u = sc_material_find_uniform(m, name);
    if (!*u)
        return sc_error_set(err, SC_ERR_INVALID, m->file, 0, -1, "material '%s' has no uniform '%s'", m->name,
                            name ? name : "(null)");
    if (((*u)->type == SC_UNIFORM_SAMPLER2D) != sampler)
        return sc_error_set(err, SC_ERR_INVALID, m->file, (*u)->line, -1, "uniform '%s' is %s a sampler2D",
                            name, sampler ? "not" : "");
    return SC_OK;
}

sc_status sc_material_set(sc_material *m, const char *name, const float *value, int n, sc_error *err)
{
    sc_material_uniform *u = NULL;
    sc_status st = find(m, name, false, &u, err);
    if (st != SC_OK)
        return st;
    if (!value || n != components(u->type))
        return sc_error_set(err, SC_ERR_INVALID, m->file, u->line, -1,
                            "uniform '%s' takes %d value(s), got %d", name, components(u->type),
                            value ? n : 0);
    memcpy(u->value, value, (size_t)n * sizeof(float));
    return SC_OK;
}

sc_status sc_material_set_pixels(sc_material *m, const char *name, int width, int height,
                                 const unsigned char *rgba, sc_error *err)
{
    sc_material_uniform *u = NULL;
    sc_status st = find(m, name, true, &u, err);
    if (st != SC_OK)
        return st;
    if (!rgba || width < 1 || height < 1 || width > 8192 || height > 8192)
        return sc_error_set(err, SC_ERR_INVALID, m->file, u->line, -1, "texture of %d x %d pixels (1..8192)",
                            width, height);
    unsigned char *copy = sc_calloc((size_t)width * (size_t)height, 4);
    if (!copy)
        return sc_error_set(err, SC_ERR_NOMEM, m->file, u->line, -1, "out of memory for a texture");
    memcpy(copy, rgba, (size_t)width * (size_t)height * 4);
    free(u->pixels);
    u->pixels = copy, u->width = width, u->height = height;
    u->revision++;
    return SC_OK;
}

sc_status sc_material_set_texture(sc_material *m, const char *name, const char *png_path, sc_error *err)
{
    sc_material_uniform *u = NULL;
    sc_status st = find(m, name, true, &u, err);
    if (st != SC_OK)
        return st;
    int w = 0, h = 0;
    uint8_t *px = NULL;
    st = sc_png_read(png_path, &w, &h, &px, err);
    if (st != SC_OK)
        return st;
    free(u->pixels);
    u->pixels = px, u->width = w, u->height = h;
    u->revision++;
    return SC_OK;
}
