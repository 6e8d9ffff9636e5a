/* STEP topology (ISO 10303-42 §5) to faces with trim loops: ADVANCED_FACE / FACE_SURFACE with
 * FACE_(OUTER_)BOUNDs of EDGE_LOOPs of ORIENTED_EDGEs of EDGE_CURVEs between VERTEX_POINTs.
 *
 * Each loop is first built in model space: every edge's curve is cut at its vertices (in the
 * edge's sense, then the oriented edge's and the bound's), which is exact for every curve
 * type. Those pieces also bound the unbounded analytic surfaces (cylinders, cones,
 * extrusions). Parameter-space trim curves then come from the pieces: exactly on planes,
 * fitted by projection elsewhere (model/loop_build.h), which handles seams (a SEAM_CURVE's two
 * uses), periodic surfaces and poles (a loop bridged along a degenerate edge). VERTEX_LOOPs
 * (a bound that is a single point, e.g. a cone's apex) add no curve. */
#include "io/step_import.h"

#include "core/alloc.h"
#include "model/loop_build.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One use of an edge in a loop, in loop order: its geometry and vertices (for a parameter
 * curve of the file) and its model-space pieces all[first .. first + count). */
typedef struct edge_use {
    int curve; /* edge geometry entity */
    double p0[3], p1[3];
    int same;      /* EDGE_CURVE same_sense */
    int backwards; /* the loop runs the edge from p1 to p0 */
    int first, count;
} edge_use;

typedef struct edge_uses {
    edge_use *e;
    int n, cap;
} edge_uses;

static int bool_param(step_reader *r, int idx, int list, int i, int *out)
{
    const char *e;
    if (step_enum(r->f, idx, list, i, &e) != SC_OK)
        return 0;
    *out = strcmp(e, "F") != 0;
    return 1;
}

static sc_status vertex(step_reader *r, int from, int idx, double p[3])
{
    if (idx < 0 || !step_has(r, idx, STEP_T_VERTEX_POINT))
        return step_fail(r->f, from, SC_ERR_PARSE, "edge vertex #%d is not a VERTEX_POINT",
                         idx < 0 ? 0 : r->f->ent[idx].id);
    int pi;
    sc_status st = step_ref(r->f, idx, step_params_of(r, idx, STEP_T_VERTEX_POINT), 1, 0, &pi);
    return st ? st : step_point(r, pi, p);
}

/* Model-space extent of a piece (its control points' box diagonal): a piece shorter than the
 * tolerance is a degenerate edge (a pole), which the loop builder bridges instead. */
static double piece_size(const sc_nurbs_curve *c)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, s = 0;
    for (int i = 0; i < c->n_ctrl; ++i)
        for (int k = 0; k < 3; ++k)
            lo[k] = fmin(lo[k], c->ctrl[3 * i + k]), hi[k] = fmax(hi[k], c->ctrl[3 * i + k]);
    for (int k = 0; k < 3; ++k)
        s += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return sqrt(s);
}

/* ORIENTED_EDGE(name, *, *, edge_element, orientation) -> pieces in the loop's direction. */
static sc_status oriented_edge(step_reader *r, int idx, step_curves *out, edge_uses *uses)
{
    step_file *f = r->f;
    if (!step_has(r, idx, STEP_T_ORIENTED_EDGE))
        return step_fail(f, idx, SC_ERR_PARSE, "expected an ORIENTED_EDGE in the edge loop");
    int l = step_params_of(r, idx, STEP_T_ORIENTED_EDGE), ei, orient = 1;
    sc_status st = step_ref(f, idx, l, 3, 0, &ei);
    if (st != SC_OK)
        return st;
    if (!bool_param(r, idx, l, 4, &orient))
        return step_fail(f, idx, SC_ERR_PARSE, "orientation is not .T. or .F.");
    if (!step_has(r, ei, STEP_T_EDGE_CURVE))
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "edge element #%d is %s, not an EDGE_CURVE",
                         f->ent[ei].id, step_type_name(f, ei));
    int el = step_params_of(r, ei, STEP_T_EDGE_CURVE), v0, v1, ci, same = 1;
    double p0[3], p1[3];
    if ((st = step_ref(f, ei, el, 1, 0, &v0)) || (st = step_ref(f, ei, el, 2, 0, &v1)) ||
        (st = step_ref(f, ei, el, 3, 0, &ci)) || (st = vertex(r, ei, v0, p0)) || (st = vertex(r, ei, v1, p1)))
        return st;
    if (!bool_param(r, ei, el, 4, &same))
        return step_fail(f, ei, SC_ERR_PARSE, "same_sense is not .T. or .F.");
    size_t cap = (size_t)uses->cap;
    if (sc_grow((void **)&uses->e, &cap, (size_t)uses->n + 1, sizeof *uses->e))
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    uses->cap = (int)cap;
    edge_use *u = &uses->e[uses->n++];
    *u = (edge_use){.curve = ci, .same = same, .backwards = !orient, .first = out->n};
    memcpy(u->p0, p0, sizeof p0), memcpy(u->p1, p1, sizeof p1);
    step_curves pieces = {0};
    st = step_curve(r, ci, 1, p0, p1, same, &pieces);
    if (st != SC_OK && f->err && f->err->entity != f->ent[ci].id)
        st = step_blame(f, ei, st);
    for (int i = 0; st == SC_OK && i < pieces.n; ++i) {
        int k = orient ? i : pieces.n - 1 - i;
        if (!orient)
            sc_nurbs_curve_reverse(&pieces.c[k]);
        if (piece_size(&pieces.c[k]) <= r->tol)
            continue;
        if (sc_curve_list_push(out, &pieces.c[k]) != SC_OK)
            st = step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    }
    sc_curve_list_free(&pieces);
    uses->e[uses->n - 1].count = out->n - uses->e[uses->n - 1].first;
    return st;
}

/* Appends the segment a-b (a POLY_LOOP's side). */
static sc_status push_segment(step_reader *r, int idx, const double a[3], const double b[3], step_curves *out)
{
    sc_nurbs_curve s;
    if (sc_nurbs_curve_init(&s, 1, 2, 3) != SC_OK)
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    memcpy(s.ctrl, a, 3 * sizeof *a), memcpy(s.ctrl + 3, b, 3 * sizeof *b);
    s.knots[0] = s.knots[1] = 0, s.knots[2] = s.knots[3] = 1;
    if (sc_curve_list_push(out, &s) != SC_OK)
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

/* FACE_BOUND(name, bound, orientation) -> the loop's model-space pieces in order. */
static sc_status bound_pieces(step_reader *r, int idx, step_curves *out, edge_uses *uses, int *outer)
{
    step_file *f = r->f;
    int fo = step_has(r, idx, STEP_T_FACE_OUTER_BOUND);
    int l = step_params_of(r, idx, fo ? STEP_T_FACE_OUTER_BOUND : STEP_T_FACE_BOUND), li, orient = 1;
    if (l < 0)
        return step_fail(f, idx, SC_ERR_PARSE, "expected a FACE_BOUND");
    sc_status st = step_ref(f, idx, l, 1, 0, &li);
    if (st != SC_OK)
        return st;
    if (!bool_param(r, idx, l, 2, &orient))
        return step_fail(f, idx, SC_ERR_PARSE, "orientation is not .T. or .F.");
    *outer = fo;
    if (step_has(r, li, STEP_T_VERTEX_LOOP))
        return SC_OK;
    int first = out->n, first_use = uses->n;
    if (step_has(r, li, STEP_T_POLY_LOOP)) {
        int pn, n;
        if ((st = step_list(f, li, step_params_of(r, li, STEP_T_POLY_LOOP), 1, &pn, &n)))
            return st;
        double p0[3], a[3], b[3];
        int k = 0;
        for (int c = f->par[pn].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next, ++k) {
            int pi;
            if ((st = step_node_ref(f, li, c, &pi)) || (st = step_point(r, pi, b)))
                break;
            if (k == 0)
                memcpy(p0, b, sizeof p0);
            else if ((st = push_segment(r, li, a, b, out)))
                return st;
            memcpy(a, b, sizeof a);
        }
        if (st == SC_OK && k > 2 && (st = push_segment(r, li, a, p0, out)))
            return st;
    } else if (step_has(r, li, STEP_T_EDGE_LOOP)) {
        int en, n;
        if ((st = step_list(f, li, step_params_of(r, li, STEP_T_EDGE_LOOP), 1, &en, &n)))
            return st;
        for (int c = f->par[en].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next) {
            int oe;
            if ((st = step_node_ref(f, li, c, &oe)) == SC_OK)
                st = oriented_edge(r, oe, out, uses);
        }
    } else
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "bound #%d is %s, not an EDGE_LOOP", f->ent[li].id,
                         step_type_name(f, li));
    if (st == SC_OK && !orient) {
        for (int i = first, j = out->n - 1; i < j; ++i, --j) {
            sc_nurbs_curve t = out->c[i];
            out->c[i] = out->c[j], out->c[j] = t;
        }
        for (int i = first; i < out->n; ++i)
            sc_nurbs_curve_reverse(&out->c[i]);
        /* The uses in the reversed order, their pieces where the reversal put them. */
        for (int i = first_use, j = uses->n - 1; i < j; ++i, --j) {
            edge_use t = uses->e[i];
            uses->e[i] = uses->e[j], uses->e[j] = t;
        }
        for (int i = first_use; i < uses->n; ++i) {
            edge_use *u = &uses->e[i];
            u->backwards = !u->backwards;
            u->first = first + (out->n - (u->first + u->count));
        }
    }
    return st;
}

/* The 2D curve of the file's PCURVE of edge geometry `curve` on surface entity si: the only
 * one on si among a SURFACE_CURVE's associated geometry (a SEAM_CURVE has two, one per side,
 * and is left to projection). -1 when there is none. */
static int file_pcurve(step_reader *r, int curve, int si)
{
    step_file *f = r->f;
    int l = step_params_of(r, curve, STEP_T_SURFACE_CURVE), an, n, found = -1, count = 0;
    if (l < 0)
        return -1;
    sc_error *keep = f->err;
    f->err = NULL;
    if (step_list(f, curve, l, 2, &an, &n) == SC_OK)
        for (int c = f->par[an].u.list.first; c >= 0; c = f->par[c].next) {
            int pc, basis, dr, items, ni, c2;
            if (step_node_ref(f, curve, c, &pc) != SC_OK || !step_has(r, pc, STEP_T_PCURVE))
                continue;
            int pl = step_params_of(r, pc, STEP_T_PCURVE);
            if (step_ref(f, pc, pl, 1, 0, &basis) != SC_OK || basis != si ||
                step_ref(f, pc, pl, 2, 0, &dr) != SC_OK)
                continue;
            int dl = step_params_of(r, dr, STEP_T_DEFINITIONAL_REPRESENTATION);
            if (dl < 0 || step_list(f, dr, dl, 1, &items, &ni) != SC_OK || ni < 1 ||
                step_node_ref(f, dr, f->par[items].u.list.first, &c2) != SC_OK)
                continue;
            found = c2, count++;
        }
    f->err = keep;
    return count == 1 ? found : -1;
}

static int is_bspline_surface(const step_reader *r, int si)
{
    return step_has(r, si, STEP_T_B_SPLINE_SURFACE) || step_has(r, si, STEP_T_B_SPLINE_SURFACE_WITH_KNOTS) ||
           step_has(r, si, STEP_T_BEZIER_SURFACE) || step_has(r, si, STEP_T_UNIFORM_SURFACE) ||
           step_has(r, si, STEP_T_QUASI_UNIFORM_SURFACE);
}

/* Parameter-space pieces of one edge use: the file's parameter curve where the surface's
 * parametrisation is the file's (B-splines) and the curve meets its vertices, else the
 * projection of the model-space pieces. */
static sc_status use_pcurves(step_reader *r, sc_loop_builder *lb, int si, const edge_use *u,
                             const step_curves *all, step_curves *uv)
{
    step_file *f = r->f;
    int pc = !lb->plane && is_bspline_surface(r, si) ? file_pcurve(r, u->curve, si) : -1;
    if (pc >= 0) {
        int first = uv->n;
        sc_error *keep = f->err;
        f->err = NULL;
        sc_status st = step_pcurve(r, pc, &lb->s, u->p0, u->p1, u->same, uv);
        f->err = keep;
        if (st == SC_OK) {
            if (u->backwards) {
                for (int i = first, j = uv->n - 1; i < j; ++i, --j) {
                    sc_nurbs_curve t = uv->c[i];
                    uv->c[i] = uv->c[j], uv->c[j] = t;
                }
                for (int i = first; i < uv->n; ++i)
                    sc_nurbs_curve_reverse(&uv->c[i]);
            }
            return SC_OK;
        }
        while (uv->n > first)
            sc_nurbs_curve_free(&uv->c[--uv->n]);
    }
    for (int j = 0; j < u->count; ++j) {
        sc_nurbs_curve c = {0};
        sc_status st = sc_loop_pcurve(lb, &all->c[u->first + j], &c, f->err);
        if (st != SC_OK)
            return st;
        if (sc_curve_list_push(uv, &c) != SC_OK)
            return sc_error_set(f->err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    }
    return SC_OK;
}

/* ADVANCED_FACE / FACE_SURFACE(name, bounds, face_geometry, same_sense). */
sc_status step_face_build(step_reader *r, int idx, int reversed, sc_face *face)
{
    step_file *f = r->f;
    int adv = step_has(r, idx, STEP_T_ADVANCED_FACE);
    int l = step_params_of(r, idx, adv ? STEP_T_ADVANCED_FACE : STEP_T_FACE_SURFACE);
    if (l < 0)
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "%s is not a face with a surface",
                         step_type_name(f, idx));
    int bn, nb, si, same = 1;
    sc_status st;
    if ((st = step_list(f, idx, l, 1, &bn, &nb)) || (st = step_ref(f, idx, l, 2, 0, &si)))
        return st;
    if (!bool_param(r, idx, l, 3, &same))
        return step_fail(f, idx, SC_ERR_PARSE, "same_sense is not .T. or .F.");
    memset(face, 0, sizeof *face);
    face->entity = f->ent[idx].id;
    face->reversed = reversed ^ !same;
    /* Model-space pieces of every loop (all of them bound the surface). */
    step_curves all = {0};
    edge_uses uses = {0};
    int *loop_end = calloc((size_t)nb + 1, sizeof *loop_end),
        *loop_outer = calloc((size_t)nb + 1, sizeof *loop_outer);
    int *use_end = calloc((size_t)nb + 1, sizeof *use_end);
    if (!loop_end || !loop_outer || !use_end) {
        free(loop_end), free(loop_outer), free(use_end);
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    }
    int k = 0;
    for (int c = f->par[bn].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next, ++k) {
        int b;
        if ((st = step_node_ref(f, idx, c, &b)) == SC_OK)
            st = bound_pieces(r, b, &all, &uses, &loop_outer[k]);
        loop_end[k] = all.n;
        use_end[k] = uses.n;
    }
    step_surface surf = {0};
    sc_loop_builder lb;
    memset(&lb, 0, sizeof lb);
    if (st == SC_OK && (st = step_surface_build(r, si, 1, &all, &surf)) != SC_OK)
        st = step_blame(f, idx, st);
    if (st == SC_OK) {
        if (surf.plane)
            st = sc_loop_builder_init_plane(&lb, surf.origin, surf.ex, surf.ey, r->tol) == SC_OK
                     ? SC_OK
                     : step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
        else
            sc_loop_builder_init(&lb, &surf.s, r->tol);
    }
    for (int i = 0, start = 0, ustart = 0; st == SC_OK && i < k;
         start = loop_end[i], ustart = use_end[i], ++i) {
        if (loop_end[i] == start && use_end[i] == ustart)
            continue;
        step_curves uv = {0};
        if (use_end[i] > ustart) {
            for (int j = ustart; st == SC_OK && j < use_end[i]; ++j)
                if ((st = use_pcurves(r, &lb, si, &uses.e[j], &all, &uv)) != SC_OK)
                    st = step_blame(f, idx, st);
        } else
            /* A POLY_LOOP: its segments only. */
            for (int j = start; st == SC_OK && j < loop_end[i]; ++j) {
                sc_nurbs_curve c = {0};
                if ((st = sc_loop_pcurve(&lb, &all.c[j], &c, f->err)) != SC_OK)
                    st = step_blame(f, idx, st);
                else if (sc_curve_list_push(&uv, &c) != SC_OK)
                    st = step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
            }
        if (st == SC_OK && uv.n > 0) {
            /* No FACE_OUTER_BOUND at all: the first bound is the outer one. */
            int outer = loop_outer[i] || (i == 0 && !loop_outer[0]);
            st = sc_loop_finish(&lb, uv.c, uv.n, outer, face, f->err);
            if (st != SC_OK)
                st = step_blame(f, idx, st);
        }
        sc_curve_list_free(&uv);
    }
    if (st == SC_OK && (st = sc_loop_builder_take_surface(&lb, face, &face->surface, f->err)) != SC_OK)
        st = step_blame(f, idx, st);
    r->n_bridged += lb.n_bridged;
    r->loosened_fits += lb.loosened_fits;
    sc_loop_builder_free(&lb);
    step_surface_free(&surf);
    sc_curve_list_free(&all);
    free(uses.e);
    free(loop_end), free(loop_outer), free(use_end);
    if (st != SC_OK)
        sc_face_free(face);
    return st;
}
