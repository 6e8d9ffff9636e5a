#include "model/volume.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static size_t n_points(const sc_nurbs_volume *v)
{
    return (size_t)v->n[0] * (size_t)v->n[1] * (size_t)v->n[2];
}

sc_status sc_volume_nurbs_copy(sc_nurbs_volume *dst, const sc_nurbs_volume *src)
{
    sc_status st = sc_nurbs_volume_init(dst, src->degree, src->n, src->dim);
    if (st != SC_OK)
        return st;
    for (int d = 0; d < 3; ++d)
        memcpy(dst->knots[d], src->knots[d], sizeof(double) * (size_t)(src->n[d] + src->degree[d] + 1));
    memcpy(dst->ctrl, src->ctrl, sizeof(double) * n_points(src) * (size_t)src->dim);
    memcpy(dst->weights, src->weights, sizeof(double) * n_points(src));
    return SC_OK;
}

sc_status sc_volume_model_create(sc_volume_model **out, sc_error *err)
{
    *out = sc_calloc(1, sizeof **out);
    if (!*out)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory creating a volume model");
    (*out)->topology_id = -1;
    return SC_OK;
}

void sc_volume_model_destroy(sc_volume_model *m)
{
    if (!m)
        return;
    for (int i = 0; i < m->n_patches; ++i)
        sc_nurbs_volume_free(&m->patches[i].geom);
    for (int i = 0; i < m->n_fields; ++i) {
        free(m->fields[i].name);
        sc_nurbs_volume_free(&m->fields[i].f);
    }
    for (int i = 0; i < m->n_notes; ++i)
        free(m->notes[i]);
    free(m->patches), free(m->fields), free(m->interfaces), free(m->boundary), free(m->notes);
    free(m);
}

static sc_status nomem(sc_error *err, const char *what)
{
    return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory adding %s", what);
}

sc_status sc_volume_model_add_patch(sc_volume_model *m, const sc_nurbs_volume *geom, int id, int rational,
                                    int *index, sc_error *err)
{
    if (geom->dim != 3)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, m->n_patches, "patch geometry has dim %d, not 3",
                            geom->dim);
    if (sc_grow((void **)&m->patches, &m->cap_patches, (size_t)m->n_patches + 1, sizeof *m->patches))
        return nomem(err, "a patch");
    sc_volume_patch *p = &m->patches[m->n_patches];
    memset(p, 0, sizeof *p);
    if (sc_volume_nurbs_copy(&p->geom, geom) != SC_OK)
        return nomem(err, "a patch");
    p->id = id < 0 ? m->n_patches : id;
    p->rational = rational;
    if (index)
        *index = m->n_patches;
    m->n_patches++;
    return SC_OK;
}

static int same_doubles(const double *a, const double *b, size_t n, size_t *bad)
{
    for (size_t i = 0; i < n; ++i)
        if (a[i] != b[i]) {
            *bad = i;
            return 0;
        }
    return 1;
}

sc_status sc_volume_basis_match(const sc_nurbs_volume *geom, const sc_nurbs_volume *f, sc_error *err)
{
    static const char dir[3] = {'u', 'v', 'w'};
    for (int d = 0; d < 3; ++d) {
        if (f->degree[d] != geom->degree[d])
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "degree in %c is %d, patch has %d", dir[d],
                                f->degree[d], geom->degree[d]);
        if (f->n[d] != geom->n[d])
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "%d control points in %c, patch has %d",
                                f->n[d], dir[d], geom->n[d]);
    }
    size_t bad;
    for (int d = 0; d < 3; ++d)
        if (!same_doubles(f->knots[d], geom->knots[d], (size_t)(f->n[d] + f->degree[d] + 1), &bad))
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "%c knot %zu is %.17g, patch has %.17g",
                                dir[d], bad, f->knots[d][bad], geom->knots[d][bad]);
    if (!same_doubles(f->weights, geom->weights, n_points(f), &bad))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "weight of control point %zu is %.17g, patch has %.17g (a field on rational "
                            "geometry carries the geometry's weights)",
                            bad, f->weights[bad], geom->weights[bad]);
    return SC_OK;
}

int sc_volume_model_find_field(const sc_volume_model *m, const char *name, int patch)
{
    for (int i = 0; i < m->n_fields; ++i)
        if (m->fields[i].patch == patch && !strcmp(m->fields[i].name, name))
            return i;
    return -1;
}

sc_status sc_volume_model_add_field(sc_volume_model *m, const char *name, int patch, const sc_nurbs_volume *f,
                                    sc_error *err)
{
    if (!name || !*name)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, patch, "field has an empty name");
    if (patch < 0 || patch >= m->n_patches)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, patch, "field '%s' refers to patch %d of %d", name,
                            patch, m->n_patches);
    if (f->dim < 1 || f->dim > SC_MAX_DIM)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, patch, "field '%s' has dimension %d", name, f->dim);
    if (sc_volume_basis_match(&m->patches[patch].geom, f, err) != SC_OK) {
        sc_error_prefix(err, "patch %d (id %d), field '%s'", patch, m->patches[patch].id, name);
        if (err)
            err->entity = patch;
        return SC_ERR_INVALID;
    }
    sc_nurbs_volume copy;
    if (sc_volume_nurbs_copy(&copy, f) != SC_OK)
        return nomem(err, "a field");
    int at = sc_volume_model_find_field(m, name, patch);
    if (at >= 0) {
        sc_nurbs_volume_free(&m->fields[at].f);
        m->fields[at].f = copy;
        return SC_OK;
    }
    char *dup = strdup(name);
    if (!dup || sc_grow((void **)&m->fields, &m->cap_fields, (size_t)m->n_fields + 1, sizeof *m->fields)) {
        free(dup);
        sc_nurbs_volume_free(&copy);
        return nomem(err, "a field");
    }
    m->fields[m->n_fields++] = (sc_volume_field){.name = dup, .patch = patch, .f = copy};
    return SC_OK;
}

static sc_status check_side(const sc_volume_model *m, int patch, int side, const char *what, sc_error *err)
{
    if (patch < 0 || patch >= m->n_patches)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, patch, "%s refers to patch index %d of %d", what,
                            patch, m->n_patches);
    if (side < 1 || side > 6)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, patch, "%s has side %d (sides are 1..6)", what,
                            side);
    return SC_OK;
}

sc_status sc_volume_model_add_interface(sc_volume_model *m, const sc_volume_interface *iface, sc_error *err)
{
    for (int s = 0; s < 2; ++s) {
        sc_status st = check_side(m, iface->patch[s], iface->side[s], "interface", err);
        if (st != SC_OK)
            return st;
    }
    if (iface->n_extra < 0 || iface->n_extra > SC_VOLUME_IFACE_EXTRA)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, iface->patch[0],
                            "interface has %d orientation values", iface->n_extra);
    if (sc_grow((void **)&m->interfaces, &m->cap_interfaces, (size_t)m->n_interfaces + 1,
                sizeof *m->interfaces))
        return nomem(err, "an interface");
    m->interfaces[m->n_interfaces++] = *iface;
    return SC_OK;
}

sc_status sc_volume_model_add_boundary(sc_volume_model *m, int patch, int side, sc_error *err)
{
    sc_status st = check_side(m, patch, side, "boundary side", err);
    if (st != SC_OK)
        return st;
    if (sc_grow((void **)&m->boundary, &m->cap_boundary, (size_t)m->n_boundary + 1, sizeof *m->boundary))
        return nomem(err, "a boundary side");
    m->boundary[m->n_boundary++] = (sc_volume_side){patch, side};
    return SC_OK;
}

sc_status sc_volume_model_add_note(sc_volume_model *m, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char *dup = strdup(buf);
    if (!dup || sc_grow((void **)&m->notes, &m->cap_notes, (size_t)m->n_notes + 1, sizeof *m->notes)) {
        free(dup);
        return SC_ERR_NOMEM;
    }
    m->notes[m->n_notes++] = dup;
    return SC_OK;
}

int sc_volume_model_field_names(const sc_volume_model *m, const char **names, int max)
{
    int count = 0;
    for (int i = 0; i < m->n_fields; ++i) {
        int seen = 0;
        for (int j = 0; j < i && !seen; ++j)
            seen = !strcmp(m->fields[j].name, m->fields[i].name);
        if (seen)
            continue;
        if (count < max)
            names[count] = m->fields[i].name;
        ++count;
    }
    return count;
}

int sc_volume_span_count(const sc_nurbs_volume *v, int dir)
{
    int spans = 0;
    for (int i = v->degree[dir]; i < v->n[dir]; ++i)
        spans += v->knots[dir][i + 1] > v->knots[dir][i];
    return spans;
}

long sc_volume_model_cell_count(const sc_volume_model *m)
{
    long cells = 0;
    for (int p = 0; p < m->n_patches; ++p) {
        const sc_nurbs_volume *g = &m->patches[p].geom;
        cells += (long)sc_volume_span_count(g, 0) * sc_volume_span_count(g, 1) * sc_volume_span_count(g, 2);
    }
    return cells;
}

sc_status sc_volume_model_validate(const sc_volume_model *m, sc_error *err)
{
    for (int p = 0; p < m->n_patches; ++p) {
        const sc_volume_patch *pt = &m->patches[p];
        if (pt->geom.dim != 3)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, p,
                                "patch %d (id %d): geometry has dim %d, not 3", p, pt->id, pt->geom.dim);
        if (sc_nurbs_volume_validate(&pt->geom, err) != SC_OK) {
            sc_error_prefix(err, "patch %d (id %d)", p, pt->id);
            if (err)
                err->entity = p;
            return SC_ERR_INVALID;
        }
    }
    for (int i = 0; i < m->n_fields; ++i) {
        const sc_volume_field *f = &m->fields[i];
        if (f->patch < 0 || f->patch >= m->n_patches)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, f->patch, "field '%s' refers to patch %d of %d",
                                f->name, f->patch, m->n_patches);
        const sc_volume_patch *pt = &m->patches[f->patch];
        sc_status st = sc_volume_basis_match(&pt->geom, &f->f, err);
        if (st == SC_OK)
            st = sc_nurbs_volume_validate(&f->f, err);
        if (st != SC_OK) {
            sc_error_prefix(err, "patch %d (id %d), field '%s'", f->patch, pt->id, f->name);
            if (err)
                err->entity = f->patch;
            return SC_ERR_INVALID;
        }
        for (int j = 0; j < i; ++j)
            if (m->fields[j].patch == f->patch && !strcmp(m->fields[j].name, f->name))
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, f->patch,
                                    "patch %d (id %d): field '%s' defined twice", f->patch, pt->id, f->name);
    }
    for (int i = 0; i < m->n_interfaces; ++i)
        for (int s = 0; s < 2; ++s) {
            sc_status st =
                check_side(m, m->interfaces[i].patch[s], m->interfaces[i].side[s], "interface", err);
            if (st != SC_OK)
                return st;
        }
    for (int i = 0; i < m->n_boundary; ++i) {
        sc_status st = check_side(m, m->boundary[i].patch, m->boundary[i].side, "boundary side", err);
        if (st != SC_OK)
            return st;
    }
    return SC_OK;
}

sc_status sc_volume_field_reduce(const sc_nurbs_volume *f, int reduce, sc_nurbs_volume *out, sc_error *err)
{
    if (reduce < SC_VOLUME_REDUCE_MAGNITUDE || reduce >= f->dim)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "component %d of a %d-component field", reduce,
                            f->dim);
    if (sc_nurbs_volume_init(out, f->degree, f->n, 1) != SC_OK)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reducing a field");
    for (int d = 0; d < 3; ++d)
        memcpy(out->knots[d], f->knots[d], sizeof(double) * (size_t)(f->n[d] + f->degree[d] + 1));
    size_t n = n_points(f);
    memcpy(out->weights, f->weights, sizeof(double) * n);
    for (size_t i = 0; i < n; ++i) {
        const double *a = f->ctrl + i * (size_t)f->dim;
        if (reduce >= 0) {
            out->ctrl[i] = a[reduce];
            continue;
        }
        double s = 0;
        for (int c = 0; c < f->dim; ++c)
            s += a[c] * a[c];
        out->ctrl[i] = sqrt(s);
    }
    return SC_OK;
}
