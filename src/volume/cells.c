/* Bézier extraction of geometry and attribute per cell, attribute bounds and AABBs (thesis §4.4). */
#include "volume/cells.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/bbox.h"

#include <math.h>
#include <stdlib.h>

static void cell_bounds(sc_volume_cell *c)
{
    const int n = (c->geom.degree[0] + 1) * (c->geom.degree[1] + 1) * (c->geom.degree[2] + 1);
    c->aabb = sc_aabb_homogeneous(c->geom.pw, n, 3);
    c->size = sc_box3_diag(c->aabb);
    c->attr_min = INFINITY, c->attr_max = -INFINITY;
    for (int i = 0; i < n; ++i) {
        /* Euclidean coefficient: the homogeneous value divided by its weight. */
        double a = c->attr.pw[2 * i] / c->attr.pw[2 * i + 1];
        c->attr_min = fmin(c->attr_min, a), c->attr_max = fmax(c->attr_max, a);
    }
    c->degree_max = c->geom.degree[0];
    for (int d = 1; d < 3; ++d)
        c->degree_max = c->geom.degree[d] > c->degree_max ? c->geom.degree[d] : c->degree_max;
}

static sc_status append_patch(sc_volume_cells *cs, size_t *cap, const sc_nurbs_volume *g,
                              const sc_nurbs_volume *f, int patch, sc_error *err)
{
    if (sc_nurbs_volume_validate(g, err) != SC_OK || sc_nurbs_volume_validate(f, err) != SC_OK ||
        sc_volume_basis_match(g, f, err) != SC_OK) {
        sc_error_prefix(err, "patch %d", patch);
        if (err)
            err->entity = patch;
        return SC_ERR_INVALID;
    }
    if (g->dim != 3 || f->dim != 1)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, patch,
                            "patch %d: geometry dim %d (need 3), field dim %d (need 1, reduce vectors first)",
                            patch, g->dim, f->dim);
    sc_bezier_volume *gb = NULL, *fb = NULL;
    int ng = 0, nf = 0;
    sc_status st = sc_nurbs_volume_to_bezier(g, &gb, &ng);
    if (st == SC_OK)
        st = sc_nurbs_volume_to_bezier(f, &fb, &nf);
    if (st != SC_OK || ng != nf) {
        sc_bezier_volumes_free(gb, ng), sc_bezier_volumes_free(fb, nf);
        return sc_error_set(err, st == SC_OK ? SC_ERR_INVALID : st, NULL, 0, patch,
                            "patch %d: Bezier extraction failed (%s)", patch, sc_status_name(st));
    }
    const int nu = sc_volume_span_count(g, 0), nv = sc_volume_span_count(g, 1);
    if (sc_grow((void **)&cs->cells, cap, (size_t)cs->n_cells + (size_t)ng, sizeof *cs->cells)) {
        sc_bezier_volumes_free(gb, ng), sc_bezier_volumes_free(fb, nf);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, patch, "patch %d: no memory for %d cells", patch, ng);
    }
    for (int i = 0; i < ng; ++i) {
        sc_volume_cell *c = &cs->cells[cs->n_cells++];
        *c = (sc_volume_cell){.geom = gb[i], .attr = fb[i], .patch = patch};
        c->span[0] = i % nu, c->span[1] = (i / nu) % nv, c->span[2] = i / (nu * nv);
        cell_bounds(c);
    }
    /* The cells own the control arrays now; only the containers go. */
    free(gb), free(fb);
    return SC_OK;
}

sc_status sc_volume_cells_build(const sc_nurbs_volume *geom, const sc_nurbs_volume *field, int n_patches,
                                sc_volume_cells **out, sc_error *err)
{
    if (!out || n_patches < 0 || (n_patches > 0 && (!geom || !field)))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_volume_cells_build: bad arguments");
    *out = NULL;
    sc_volume_cells *cs = sc_calloc(1, sizeof *cs);
    if (!cs)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for the cell set");
    size_t cap = 0;
    for (int p = 0; p < n_patches; ++p) {
        sc_status st = append_patch(cs, &cap, &geom[p], &field[p], p, err);
        if (st != SC_OK) {
            sc_volume_cells_destroy(cs);
            return st;
        }
    }
    cs->attr_min = INFINITY, cs->attr_max = -INFINITY, cs->aabb = sc_box3_empty();
    for (int i = 0; i < cs->n_cells; ++i) {
        const sc_volume_cell *c = &cs->cells[i];
        cs->attr_min = fmin(cs->attr_min, c->attr_min), cs->attr_max = fmax(cs->attr_max, c->attr_max);
        sc_box3_add(&cs->aabb, c->aabb.min), sc_box3_add(&cs->aabb, c->aabb.max);
    }
    *out = cs;
    return SC_OK;
}

sc_status sc_volume_cells_from_model(const sc_volume_model *m, const char *name, int reduce,
                                     sc_volume_cells **out, sc_error *err)
{
    if (!m || !name || !out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_volume_cells_from_model: bad arguments");
    *out = NULL;
    const int np = m->n_patches;
    sc_nurbs_volume *geom = sc_calloc((size_t)(np > 0 ? np : 1), sizeof *geom);
    sc_nurbs_volume *scal = sc_calloc((size_t)(np > 0 ? np : 1), sizeof *scal);
    sc_status st = geom && scal ? SC_OK : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory");
    int made = 0;
    for (int p = 0; st == SC_OK && p < np; ++p) {
        int fi = sc_volume_model_find_field(m, name, p);
        if (fi < 0) {
            st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, p, "patch %d (id %d) has no field '%s'", p,
                              m->patches[p].id, name);
            break;
        }
        geom[p] = m->patches[p].geom; /* borrowed */
        const sc_nurbs_volume *f = &m->fields[fi].f;
        if (f->dim == 1)
            st = sc_volume_nurbs_copy(&scal[p], f) == SC_OK
                     ? SC_OK
                     : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, p, "no memory for field '%s'", name);
        else
            st = sc_volume_field_reduce(f, reduce, &scal[p], err);
        if (st == SC_OK)
            made = p + 1;
        else
            sc_error_prefix(err, "patch %d, field '%s'", p, name);
    }
    if (st == SC_OK)
        st = sc_volume_cells_build(geom, scal, np, out, err);
    for (int p = 0; p < made; ++p)
        sc_nurbs_volume_free(&scal[p]);
    free(geom), free(scal);
    return st;
}

void sc_volume_cells_destroy(sc_volume_cells *c)
{
    if (!c)
        return;
    for (int i = 0; i < c->n_cells; ++i)
        sc_bezier_volume_free(&c->cells[i].geom), sc_bezier_volume_free(&c->cells[i].attr);
    free(c->cells);
    free(c);
}
