/* Face extraction, adjacency by control-net matching, degenerate-face removal (thesis §4.4, §4.8). */
#include "volume/faces.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/bbox.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Copies side `side` of cell net c into a new surface (homogeneous, 4 doubles per point). */
static sc_status slice(const sc_bezier_volume *c, int side, sc_bezier_surface *s)
{
    const int dir = SC_FACE_SIDE_DIR(side), a = dir == 0 ? 1 : 0, b = dir == 2 ? 1 : 2;
    const int n[3] = {c->degree[0] + 1, c->degree[1] + 1, c->degree[2] + 1};
    *s = (sc_bezier_surface){.degree_u = c->degree[a], .degree_v = c->degree[b], .u1 = 1, .v1 = 1};
    s->pw = sc_calloc((size_t)n[a] * (size_t)n[b] * 4, sizeof(double));
    if (!s->pw)
        return SC_ERR_NOMEM;
    for (int j = 0; j < n[b]; ++j)
        for (int i = 0; i < n[a]; ++i) {
            int idx[3];
            idx[dir] = SC_FACE_SIDE_VALUE(side) ? n[dir] - 1 : 0, idx[a] = i, idx[b] = j;
            const double *src = c->pw + ((size_t)(idx[2] * n[1] + idx[1]) * n[0] + idx[0]) * 4;
            memcpy(s->pw + ((size_t)j * n[a] + i) * 4, src, 4 * sizeof(double));
        }
    return SC_OK;
}

static void euclid(const sc_bezier_surface *s, int i, int j, double p[3])
{
    const double *q = s->pw + ((size_t)j * (s->degree_u + 1) + i) * 4;
    p[0] = q[0] / q[3], p[1] = q[1] / q[3], p[2] = q[2] / q[3];
}

static int near3(const double a[3], const double b[3], double tol)
{
    return fabs(a[0] - b[0]) <= tol && fabs(a[1] - b[1]) <= tol && fabs(a[2] - b[2]) <= tol;
}

/* Collapsed to an edge or a point: every row along u (or every row along v) is one point, so
 * the surface has no area (§4.8); or all control points on one line (no area either, and no 3D
 * hull). A single collapsed edge keeps the face. */
static int degenerate(const sc_bezier_surface *s, double tol)
{
    const int n = (s->degree_u + 1) * (s->degree_v + 1);
    sc_vec3 pts[(SC_MAX_DEGREE + 1) * (SC_MAX_DEGREE + 1)];
    for (int i = 0; i < n; ++i)
        pts[i] = sc_v3(s->pw[4 * i] / s->pw[4 * i + 3], s->pw[4 * i + 1] / s->pw[4 * i + 3],
                       s->pw[4 * i + 2] / s->pw[4 * i + 3]);
    const sc_obb box = sc_obb_fit(pts, n);
    int thin = 0;
    for (int a = 0; a < 3; ++a)
        thin += box.half[a] <= tol;
    if (thin >= 2)
        return 1;
    for (int dir = 0; dir < 2; ++dir) {
        const int n_along = dir == 0 ? s->degree_u + 1 : s->degree_v + 1;
        const int n_rows = dir == 0 ? s->degree_v + 1 : s->degree_u + 1;
        int collapsed = 1;
        for (int r = 0; r < n_rows && collapsed; ++r) {
            double p0[3], p[3];
            euclid(s, dir == 0 ? 0 : r, dir == 0 ? r : 0, p0);
            for (int k = 1; k < n_along && collapsed; ++k) {
                euclid(s, dir == 0 ? k : r, dir == 0 ? r : k, p);
                collapsed = near3(p0, p, tol);
            }
        }
        if (collapsed)
            return 1;
    }
    return 0;
}

/* Same control net up to one of the 8 grid symmetries (bit 0: transpose, 1: flip i, 2: flip j)?
 * Returns the first symmetry that maps f's point (i,j) onto g's, or -1. */
static int same_net(const sc_bezier_surface *f, const sc_bezier_surface *g, double tol)
{
    const int na = f->degree_u + 1, nb = f->degree_v + 1;
    for (int sym = 0; sym < 8; ++sym) {
        const int tr = sym & 1;
        const int ga = tr ? g->degree_v + 1 : g->degree_u + 1, gb = tr ? g->degree_u + 1 : g->degree_v + 1;
        if (ga != na || gb != nb)
            continue;
        double wf0 = f->pw[3], wg0 = 0;
        int ok = 1;
        for (int j = 0; j < nb && ok; ++j)
            for (int i = 0; i < na && ok; ++i) {
                int ii = (sym & 2) ? na - 1 - i : i, jj = (sym & 4) ? nb - 1 - j : j;
                int gi = tr ? jj : ii, gj = tr ? ii : jj;
                double p[3], q[3];
                euclid(f, i, j, p), euclid(g, gi, gj, q);
                const double wf = f->pw[((size_t)j * na + i) * 4 + 3];
                const double wg = g->pw[((size_t)gj * (g->degree_u + 1) + gi) * 4 + 3];
                if (i == 0 && j == 0)
                    wg0 = wg;
                ok = near3(p, q, tol) && fabs(wf / wf0 - wg / wg0) <= 1e-7 * fabs(wf / wf0);
            }
        if (ok)
            return sym;
    }
    return -1;
}

/* Sweep direction for the candidate search: oblique, so that models aligned with an axis plane
 * (all faces at one x) do not collapse the sweep window onto every face. */
static const double sweep_dir[3] = {0.5377, 0.6229, 0.5682};

typedef struct cand {
    double key[3]; /* centroid of the Euclidean control points: invariant under the symmetries */
    double sweep;  /* key . sweep_dir */
    int cell, side;
    sc_bezier_surface surf;
    int match; /* index into the candidate array, -1 if none */
} cand;

static int by_key(const void *a, const void *b)
{
    const cand *x = a, *y = b;
    return (x->sweep > y->sweep) - (x->sweep < y->sweep);
}

static int by_owner(const void *a, const void *b)
{
    const sc_volume_face *x = a, *y = b;
    return x->cell != y->cell ? (x->cell > y->cell) - (x->cell < y->cell)
                              : (x->side > y->side) - (x->side < y->side);
}

sc_status sc_volume_faces_build(const sc_volume_cells *cells, const sc_volume_faces_desc *desc,
                                sc_volume_faces **out, sc_error *err)
{
    if (!cells || !out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_volume_faces_build: bad arguments");
    *out = NULL;
    const double rel = desc && desc->rel_tolerance > 0 ? desc->rel_tolerance : 1e-7;
    const double diag = cells->n_cells > 0 ? sc_box3_diag(cells->aabb) : 0;
    const double tol = rel * (diag > 0 ? diag : 1);
    const size_t nc = (size_t)cells->n_cells * 6;
    cand *cs = sc_calloc(nc > 0 ? nc : 1, sizeof *cs);
    sc_volume_faces *res = sc_calloc(1, sizeof *res);
    if (!cs || !res) {
        free(cs), free(res);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %zu faces", nc);
    }
    res->tolerance = tol;
    size_t n = 0;
    for (int c = 0; c < cells->n_cells; ++c)
        for (int side = 0; side < 6; ++side) {
            cand *k = &cs[n];
            *k = (cand){.cell = c, .side = side, .match = -1};
            if (slice(&cells->cells[c].geom, side, &k->surf) != SC_OK) {
                for (size_t i = 0; i < n; ++i)
                    sc_bezier_surface_free(&cs[i].surf);
                free(cs), free(res);
                return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, c, "no memory for the faces of cell %d", c);
            }
            if (degenerate(&k->surf, tol)) {
                sc_bezier_surface_free(&k->surf);
                ++res->n_degenerate;
                continue;
            }
            const int np = (k->surf.degree_u + 1) * (k->surf.degree_v + 1);
            for (int i = 0; i < np; ++i)
                for (int d = 0; d < 3; ++d)
                    k->key[d] += k->surf.pw[4 * i + d] / k->surf.pw[4 * i + 3] / np;
            k->sweep = k->key[0] * sweep_dir[0] + k->key[1] * sweep_dir[1] + k->key[2] * sweep_dir[2];
            ++n;
        }
    /* Matching nets have centroids within tol in every coordinate, so their sweep keys differ by
     * at most tol x the 1-norm of sweep_dir (< 2). */
    qsort(cs, n, sizeof *cs, by_key);
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n && cs[j].sweep - cs[i].sweep <= 2 * tol && cs[i].match < 0; ++j) {
            if (cs[j].match >= 0 || (cs[j].cell == cs[i].cell && cs[j].side == cs[i].side) ||
                !near3(cs[i].key, cs[j].key, tol) || same_net(&cs[i].surf, &cs[j].surf, tol) < 0)
                continue;
            cs[i].match = (int)j, cs[j].match = (int)i;
        }
    }
    res->faces = sc_calloc(n > 0 ? n : 1, sizeof *res->faces);
    if (!res->faces) {
        for (size_t i = 0; i < n; ++i)
            sc_bezier_surface_free(&cs[i].surf);
        free(cs), free(res);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %zu faces", n);
    }
    for (size_t i = 0; i < n; ++i) {
        const cand *k = &cs[i];
        if (k->match < 0) {
            res->faces[res->n_faces++] = (sc_volume_face){k->cell, k->side, -1, -1, -1, k->surf};
            ++res->n_outer;
            continue;
        }
        const cand *o = &cs[k->match];
        /* The owner is the lower (cell, side); the other copy of the net is not kept. */
        if (k->cell < o->cell || (k->cell == o->cell && k->side < o->side)) {
            const int sym = same_net(&k->surf, &o->surf, tol);
            res->faces[res->n_faces++] = (sc_volume_face){k->cell, k->side, o->cell, o->side, sym, k->surf};
            ++res->n_transition;
        }
    }
    /* The other copies of transition nets go only now: same_net above needs both. */
    for (size_t i = 0; i < n; ++i) {
        const cand *k = &cs[i], *o = k->match >= 0 ? &cs[k->match] : NULL;
        if (o && !(k->cell < o->cell || (k->cell == o->cell && k->side < o->side)))
            sc_bezier_surface_free(&cs[i].surf);
    }
    free(cs);
    qsort(res->faces, (size_t)res->n_faces, sizeof *res->faces, by_owner);
    *out = res;
    return SC_OK;
}

void sc_volume_faces_destroy(sc_volume_faces *f)
{
    if (!f)
        return;
    for (int i = 0; i < f->n_faces; ++i)
        sc_bezier_surface_free(&f->faces[i].surf);
    free(f->faces);
    free(f);
}

int sc_volume_face_visible(const sc_volume_faces *faces, const sc_volume_cells *cells, int face, double iso)
{
    const sc_volume_face *f = &faces->faces[face];
    if (f->neighbor < 0)
        return 1;
    const sc_volume_cell *a = &cells->cells[f->cell], *b = &cells->cells[f->neighbor];
    return (a->attr_min <= iso && iso <= a->attr_max) || (b->attr_min <= iso && iso <= b->attr_max);
}

void sc_volume_face_neighbor_uvw(const sc_volume_face *f, const double owner_uvw[3], double out[3])
{
    double uv[2], nb[2];
    sc_volume_cell_to_face(f->side, owner_uvw, uv);
    const int sym = f->neighbor_sym < 0 ? 0 : f->neighbor_sym;
    const double s = (sym & 2) ? 1 - uv[0] : uv[0], t = (sym & 4) ? 1 - uv[1] : uv[1];
    nb[0] = (sym & 1) ? t : s, nb[1] = (sym & 1) ? s : t;
    sc_volume_face_to_cell(f->neighbor_side < 0 ? f->side : f->neighbor_side, nb, out);
}
