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
#include "math/nurbs_restrict.h"
#include "model/fit.h"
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

/* FACE_BOUND(name, bound, orientation) -> the loop's model-space pieces in order. A
 * VERTEX_LOOP adds no piece; its point goes to `points` (it bounds the surface: a cone's apex). */
static sc_status bound_pieces(step_reader *r, int idx, step_curves *out, edge_uses *uses, int *outer,
                              step_curves *points)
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
    if (step_has(r, li, STEP_T_VERTEX_LOOP)) {
        int vi;
        double p[3];
        if ((st = step_ref(f, li, step_params_of(r, li, STEP_T_VERTEX_LOOP), 1, 0, &vi)) ||
            (st = vertex(r, li, vi, p)))
            return st;
        return push_segment(r, li, p, p, points);
    }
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

/* The 2D curve of the file's PCURVE of edge geometry `curve` on surface entity si, from a
 * SURFACE_CURVE's or SEAM_CURVE's associated geometry; -1 when there is none. A SEAM_CURVE has
 * two on si, one per side of the seam: the first is taken, and the loop builder moves it by a
 * period where the loop runs along the other side. */
static int file_pcurve(step_reader *r, int curve, int si)
{
    step_file *f = r->f;
    int l = step_params_of(r, curve, STEP_T_SURFACE_CURVE), an, n;
    if (l < 0)
        l = step_params_of(r, curve, STEP_T_SEAM_CURVE);
    if (l < 0)
        return -1;
    sc_error *keep = f->err;
    f->err = NULL;
    int found = -1;
    /* (name, curve_3d, associated_geometry, master); a complex instance's part lacks the name. */
    if (step_list(f, curve, l, f->ent[curve].n_parts == 1 ? 2 : 1, &an, &n) == SC_OK)
        for (int c = f->par[an].u.list.first; found < 0 && c >= 0; c = f->par[c].next) {
            int pc, basis, dr, items, ni, c2;
            if (step_node_ref(f, curve, c, &pc) != SC_OK || !step_has(r, pc, STEP_T_PCURVE))
                continue;
            int pl = step_params_of(r, pc, STEP_T_PCURVE);
            if (step_ref(f, pc, pl, 1, 0, &basis) != SC_OK || basis != si ||
                step_ref(f, pc, pl, 2, 0, &dr) != SC_OK)
                continue;
            /* Its items: in a complex instance they are the REPRESENTATION part's. */
            if (!step_has(r, dr, STEP_T_DEFINITIONAL_REPRESENTATION) ||
                (items = step_rep_items(r, dr, &ni)) < 0 || ni < 1 ||
                step_node_ref(f, dr, f->par[items].u.list.first, &c2) != SC_OK)
                continue;
            found = c2;
        }
    f->err = keep;
    return found;
}

/* Parameters of c's interior points at the surface's poles (within 10 x tol), increasing:
 * at most one per pole (a meridian passes both of a sphere's). Returns their number. */
static int pole_crossings(const step_reader *r, const sc_surface_topology *topo, const sc_nurbs_curve *c,
                          double t[4])
{
    double t0, t1;
    int n = 0;
    sc_nurbs_curve_domain(c, &t0, &t1);
    for (int e = 0; e < 4; ++e) {
        if (!topo->degenerate[e])
            continue;
        double d, x = step_closest_param(c, topo->pole[e], &d);
        if (!(d <= 10 * r->tol) || !(x - t0 > 1e-6 * (t1 - t0)) || !(t1 - x > 1e-6 * (t1 - t0)))
            continue;
        int i = n++;
        for (; i > 0 && t[i - 1] > x; --i)
            t[i] = t[i - 1];
        t[i] = x;
    }
    return n;
}

/* Projects model-space piece c3 (model/loop_build.h) and appends its parameter curves. Across a
 * pole the parameter curve jumps (the free parameter changes side: a meridian over a sphere's
 * pole), which no fit can follow: the piece is cut there, and the loop builder bridges the jump
 * along the pole. */
static sc_status project_piece(step_reader *r, sc_loop_builder *lb, const sc_surface_topology *topo,
                               const sc_nurbs_curve *c3, step_curves *uv)
{
    step_file *f = r->f;
    double cut[6], t0, t1;
    sc_nurbs_curve_domain(c3, &t0, &t1);
    int n = pole_crossings(r, topo, c3, cut + 1) + 1;
    cut[0] = t0, cut[n] = t1;
    sc_status st = SC_OK;
    for (int i = 0; st == SC_OK && i < n; ++i) {
        sc_nurbs_curve part, c = {0};
        if (sc_nurbs_curve_copy(&part, c3) != SC_OK)
            return sc_error_set(f->err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
        if (n > 1 && sc_nurbs_curve_restrict(&part, cut[i], cut[i + 1]) != SC_OK)
            st = sc_error_set(f->err, SC_ERR_INVALID, NULL, 0, -1, "cannot cut an edge at a pole");
        if (st == SC_OK && (st = sc_loop_pcurve(lb, &part, &c, f->err)) == SC_OK &&
            sc_curve_list_push(uv, &c) != SC_OK)
            st = sc_error_set(f->err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
        sc_nurbs_curve_free(&part);
    }
    return st;
}

/* Whether the mapped file pcurves uv->c[first..] are finite and run from p0 to p1 on the surface
 * (within 100 x tol; a periodic direction is wrapped into the domain first): a guard against
 * files whose parameter curves do not follow the standard's parametrisation of their surface. */
static int pcurves_meet(const step_reader *r, const sc_loop_builder *lb, const step_uv_map *map,
                        const step_curves *uv, int first, const double p0[3], const double p1[3])
{
    if (uv->n <= first)
        return 0;
    for (int i = first; i < uv->n; ++i)
        for (int j = 0; j < 2 * uv->c[i].n_ctrl; ++j)
            if (!isfinite(uv->c[i].ctrl[j]))
                return 0;
    double lo[2], hi[2];
    sc_nurbs_surface_domain(&lb->s, &lo[0], &hi[0], &lo[1], &hi[1]);
    for (int e = 0; e < 2; ++e) {
        const sc_nurbs_curve *c = &uv->c[e ? uv->n - 1 : first];
        double t0, t1, w[2], q[3];
        sc_nurbs_curve_domain(c, &t0, &t1);
        sc_nurbs_curve_eval(c, e ? t1 : t0, w);
        for (int k = 0; k < 2; ++k)
            if (map->period[k] > 0)
                w[k] -= (hi[k] - lo[k]) * floor((w[k] - lo[k]) / (hi[k] - lo[k]));
        sc_nurbs_surface_eval(&lb->s, w[0], w[1], q);
        const double *p = e ? p1 : p0;
        if (!(hypot(hypot(q[0] - p[0], q[1] - p[1]), q[2] - p[2]) <= 100 * r->tol))
            return 0;
    }
    return 1;
}

/* Parameter-space pieces of one edge use: the file's parameter curve where the surface's
 * parameters are known (surf->file_uv) and the curve meets its vertices, else the projection
 * of the model-space pieces (model/loop_build.h), which costs point inversions. */
static sc_status use_pcurves(step_reader *r, sc_loop_builder *lb, const sc_surface_topology *topo, int si,
                             const step_surface *surf, const edge_use *u, const step_curves *all,
                             step_curves *uv)
{
    step_file *f = r->f;
    if (u->count == 0)
        return SC_OK; /* a degenerate edge (a pole): the loop builder bridges it */
    int pc = !lb->plane && surf->file_uv ? file_pcurve(r, u->curve, si) : -1;
    if (pc >= 0) {
        int first = uv->n;
        sc_error *keep = f->err;
        f->err = NULL;
        sc_status st = step_pcurve(r, pc, &lb->s, &surf->map, lb->tol_uv, u->p0, u->p1, u->same, uv);
        f->err = keep;
        if (st == SC_OK && pcurves_meet(r, lb, &surf->map, uv, first, u->p0, u->p1)) {
            if (u->backwards) {
                for (int i = first, j = uv->n - 1; i < j; ++i, --j) {
                    sc_nurbs_curve t = uv->c[i];
                    uv->c[i] = uv->c[j], uv->c[j] = t;
                }
                for (int i = first; i < uv->n; ++i)
                    sc_nurbs_curve_reverse(&uv->c[i]);
            }
            r->file_pcurves++;
            return SC_OK;
        }
        while (uv->n > first)
            sc_nurbs_curve_free(&uv->c[--uv->n]);
    }
    r->projected_pcurves++;
    for (int j = 0; j < u->count; ++j) {
        sc_status st = project_piece(r, lb, topo, &all->c[u->first + j], uv);
        if (st != SC_OK)
            return st;
    }
    return SC_OK;
}

/* The surface of face idx (entity si, bounded by `bound`'s model-space curves where it is
 * unbounded) with its loop builder and, for a NURBS, its seams and poles. */
static sc_status face_surface(step_reader *r, int idx, int si, const step_curves *bound, step_surface *surf,
                              sc_loop_builder *lb, sc_surface_topology *topo)
{
    sc_status st = step_surface_build(r, si, 1, bound, surf);
    if (st != SC_OK)
        return step_blame(r->f, idx, st);
    if (surf->plane)
        return sc_loop_builder_init_plane(lb, surf->origin, surf->ex, surf->ey, r->tol) == SC_OK
                   ? SC_OK
                   : step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    sc_loop_builder_init(lb, &surf->s, r->tol);
    sc_surface_detect_topology(&lb->s, topo);
    return SC_OK;
}

/* The end of a face's conversion: the builder's surface (a plane's patch) into face, its
 * counters into r, everything freed; on failure the face too. */
static sc_status face_finish(step_reader *r, int idx, sc_status st, sc_loop_builder *lb, step_surface *surf,
                             sc_face *face)
{
    if (st == SC_OK && (st = sc_loop_builder_take_surface(lb, face, &face->surface, r->f->err)) != SC_OK)
        st = step_blame(r->f, idx, st);
    r->n_bridged += lb->n_bridged;
    r->loosened_fits += lb->loosened_fits;
    sc_loop_builder_free(lb);
    step_surface_free(surf);
    if (st != SC_OK)
        sc_face_free(face);
    return st;
}

/* One segment of a boundary: the 2D curve of its parent on the surface (a PCURVE's, or a
 * SURFACE_CURVE's PCURVE on si), else -1 and the parent's 3D curve is projected. */
typedef struct segment {
    int c2d, parent, same;
} segment;

typedef struct segments {
    segment *s;
    int n, cap;
} segments;

/* A segment's parent: its 2D curve on si where it has one; its 3D curve (if any) goes to
 * `model`, to bound the surface. */
static sc_status add_segment(step_reader *r, int seg, int parent, int same, int si, segments *out,
                             step_curves *model)
{
    step_file *f = r->f;
    int c2d = -1;
    sc_status st = SC_OK;
    if (step_has(r, parent, STEP_T_PCURVE)) {
        int pl = step_params_of(r, parent, STEP_T_PCURVE), basis, dr, items, ni;
        if ((st = step_ref(f, parent, pl, 1, 0, &basis)) || (st = step_ref(f, parent, pl, 2, 0, &dr)))
            return st;
        if (basis != si || !step_has(r, dr, STEP_T_DEFINITIONAL_REPRESENTATION) ||
            (items = step_rep_items(r, dr, &ni)) < 0 || ni < 1)
            return step_fail(f, parent, SC_ERR_UNSUPPORTED,
                             "parameter curve not on the bounded surface's basis");
        if ((st = step_node_ref(f, dr, f->par[items].u.list.first, &c2d)))
            return st;
    } else {
        c2d = file_pcurve(r, parent, si);
        if ((st = step_curve(r, parent, 1, NULL, NULL, 1, model)))
            return step_blame(f, seg, st);
    }
    size_t cap = (size_t)out->cap;
    if (sc_grow((void **)&out->s, &cap, (size_t)out->n + 1, sizeof *out->s))
        return step_fail(f, seg, SC_ERR_NOMEM, "out of memory");
    out->cap = (int)cap;
    out->s[out->n++] = (segment){c2d, parent, same};
    return SC_OK;
}

/* The segments of a BOUNDARY_CURVE / OUTER_BOUNDARY_CURVE (name, segments, self_intersect), a
 * composite curve on surface si, in order. */
static sc_status boundary_segments(step_reader *r, int bc, int si, segments *out, step_curves *model)
{
    step_file *f = r->f;
    int l = step_params_of(r, bc, STEP_T_OUTER_BOUNDARY_CURVE), segs, n;
    if (l < 0)
        l = step_params_of(r, bc, STEP_T_BOUNDARY_CURVE);
    if (l < 0)
        l = step_params_of(r, bc, STEP_T_COMPOSITE_CURVE_ON_SURFACE);
    if (l < 0)
        return step_fail(f, bc, SC_ERR_UNSUPPORTED, "%s is not a boundary curve", step_type_name(f, bc));
    sc_status st = step_list(f, bc, l, 1, &segs, &n);
    for (int c = st == SC_OK ? f->par[segs].u.list.first : -1; st == SC_OK && c >= 0; c = f->par[c].next) {
        int seg, parent;
        const char *same;
        if ((st = step_node_ref(f, bc, c, &seg)))
            break;
        int sl = step_params_of(r, seg, STEP_T_COMPOSITE_CURVE_SEGMENT);
        if (sl < 0)
            return step_fail(f, seg, SC_ERR_PARSE, "expected a COMPOSITE_CURVE_SEGMENT");
        if ((st = step_enum(f, seg, sl, 1, &same)) || (st = step_ref(f, seg, sl, 2, 0, &parent)))
            break;
        st = add_segment(r, seg, parent, strcmp(same, "F") != 0, si, out, model);
    }
    return st;
}

/* The 2D pieces (dim 3, z = 0) as dim-2 curves: the same knots and weights, x and y kept. */
static sc_status drop_z(step_reader *r, int idx, step_curves *l, int first)
{
    for (int i = first; i < l->n; ++i) {
        sc_nurbs_curve *c = &l->c[i], d;
        if (sc_nurbs_curve_init(&d, c->degree, c->n_ctrl, 2) != SC_OK)
            return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
        memcpy(d.knots, c->knots, sizeof(double) * (size_t)(c->n_ctrl + c->degree + 1));
        memcpy(d.weights, c->weights, sizeof(double) * (size_t)c->n_ctrl);
        for (int j = 0; j < c->n_ctrl; ++j)
            d.ctrl[2 * j] = c->ctrl[3 * j], d.ctrl[2 * j + 1] = c->ctrl[3 * j + 1];
        sc_nurbs_curve_free(c);
        *c = d;
    }
    return SC_OK;
}

/* Whether a segment's file parameter curve uv->c[first..] runs between the ends of its 3D curve
 * on the surface (pcurves_meet). bm2_pe_t4-B.stp gives a sphere's latitudes as 270..360 degrees,
 * outside the standard's -90..90: mapped, those curves miss the sphere, and the 3D curve is
 * projected instead. A segment that is a bare PCURVE has no 3D curve to check against. */
static int segment_meets(step_reader *r, const sc_loop_builder *lb, const step_uv_map *map, const segment *sg,
                         const step_curves *uv, int first)
{
    if (step_has(r, sg->parent, STEP_T_PCURVE))
        return 1;
    step_curves c3 = {0};
    sc_error *keep = r->f->err;
    r->f->err = NULL;
    int meets = 0;
    if (step_curve(r, sg->parent, 1, NULL, NULL, sg->same, &c3) == SC_OK && c3.n > 0) {
        double t0, t1, p0[3], p1[3];
        sc_nurbs_curve_domain(&c3.c[0], &t0, &t1);
        sc_nurbs_curve_eval(&c3.c[0], t0, p0);
        sc_nurbs_curve_domain(&c3.c[c3.n - 1], &t0, &t1);
        sc_nurbs_curve_eval(&c3.c[c3.n - 1], t1, p1);
        meets = pcurves_meet(r, lb, map, uv, first, p0, p1);
    }
    r->f->err = keep;
    sc_curve_list_free(&c3);
    return meets;
}

/* The domain's boundary as an outer loop (a CURVE_BOUNDED_SURFACE with implicit_outer). */
static sc_status domain_loop(step_reader *r, int idx, const sc_nurbs_surface *s, step_curves *uv)
{
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    const double c[5][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}, {u0, v0}};
    for (int i = 0; i < 4; ++i) {
        sc_nurbs_curve e;
        if (sc_nurbs_curve_init(&e, 1, 2, 2) != SC_OK)
            return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
        memcpy(e.ctrl, c[i], sizeof c[i]), memcpy(e.ctrl + 2, c[i + 1], sizeof c[i + 1]);
        e.knots[0] = e.knots[1] = 0, e.knots[2] = e.knots[3] = 1;
        if (sc_curve_list_push(uv, &e) != SC_OK)
            return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    }
    return SC_OK;
}

/* CURVE_BOUNDED_SURFACE(name, basis_surface, boundaries, implicit_outer) (ISO 10303-42
 * §4.4.?: a surface trimmed by composite curves on it, the geometric sets of AP203 cc2 /
 * AP214 surface models): the boundaries' parameter curves are the trim loops directly; an
 * OUTER_BOUNDARY_CURVE (else the first boundary, unless implicit_outer makes the domain's
 * boundary the outer one) is the outer loop. */
static sc_status curve_bounded_face(step_reader *r, int idx, int reversed, sc_face *face)
{
    step_file *f = r->f;
    int l = step_params_of(r, idx, STEP_T_CURVE_BOUNDED_SURFACE), si, bn, nb, implicit = 0;
    sc_status st;
    if ((st = step_ref(f, idx, l, 1, 0, &si)) || (st = step_list(f, idx, l, 2, &bn, &nb)))
        return st;
    if (!bool_param(r, idx, l, 3, &implicit))
        return step_fail(f, idx, SC_ERR_PARSE, "implicit_outer is not .T. or .F.");
    memset(face, 0, sizeof *face);
    face->entity = f->ent[idx].id;
    face->reversed = reversed;
    /* All boundaries' segments first: their 3D curves bound an unbounded basis. */
    segments segs = {0};
    step_curves model = {0};
    int *end = calloc((size_t)nb + 1, sizeof *end), *outer = calloc((size_t)nb + 1, sizeof *outer), k = 0;
    if (!end || !outer)
        st = step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    for (int c = st == SC_OK ? f->par[bn].u.list.first : -1; st == SC_OK && c >= 0; c = f->par[c].next, ++k) {
        int b;
        if ((st = step_node_ref(f, idx, c, &b)) == SC_OK)
            st = boundary_segments(r, b, si, &segs, &model);
        end[k] = segs.n;
        outer[k] = step_has(r, b, STEP_T_OUTER_BOUNDARY_CURVE);
    }
    step_surface surf = {0};
    sc_surface_topology topo = {0};
    sc_loop_builder lb;
    memset(&lb, 0, sizeof lb);
    if (st == SC_OK)
        st = face_surface(r, idx, si, &model, &surf, &lb, &topo);
    int any_outer = 0;
    for (int i = 0; i < k; ++i)
        any_outer |= outer[i];
    if (st == SC_OK && implicit && !surf.plane) {
        step_curves dl = {0};
        if ((st = domain_loop(r, idx, &lb.s, &dl)) == SC_OK &&
            (st = sc_loop_finish(&lb, dl.c, dl.n, 1, face, f->err)) != SC_OK)
            st = step_blame(f, idx, st);
        sc_curve_list_free(&dl);
        any_outer = 1;
    }
    for (int i = 0, start = 0; st == SC_OK && i < k; start = end[i], ++i) {
        step_curves uv = {0};
        for (int j = start; st == SC_OK && j < end[i]; ++j) {
            const segment *sg = &segs.s[j];
            int first = uv.n;
            /* The file's parameter curve where the surface's parameters are known (a plane's
             * are its frame's) and it runs between its 3D curve's ends, else the projection of
             * the 3D curve. */
            int project = !(sg->c2d >= 0 && (surf.plane || surf.file_uv));
            if (!project) {
                if ((st = step_curve(r, sg->c2d, 1, NULL, NULL, sg->same, &uv)) == SC_OK &&
                    (st = drop_z(r, idx, &uv, first)) == SC_OK && !surf.plane)
                    st = step_map_pieces(r, idx, &surf.map, lb.tol_uv, &uv, first);
                if (st == SC_OK && !surf.plane && !segment_meets(r, &lb, &surf.map, sg, &uv, first)) {
                    while (uv.n > first)
                        sc_nurbs_curve_free(&uv.c[--uv.n]);
                    project = 1;
                }
            }
            if (project) {
                step_curves c3 = {0};
                st = step_curve(r, sg->parent, 1, NULL, NULL, sg->same, &c3);
                for (int m = 0; st == SC_OK && m < c3.n; ++m)
                    st = project_piece(r, &lb, &topo, &c3.c[m], &uv);
                sc_curve_list_free(&c3);
            }
        }
        if (st != SC_OK)
            st = step_blame(f, idx, st);
        else if (uv.n > 0 && (st = sc_loop_finish(&lb, uv.c, uv.n, outer[i] || (!any_outer && i == 0), face,
                                                  f->err)) != SC_OK)
            st = step_blame(f, idx, st);
        sc_curve_list_free(&uv);
    }
    st = face_finish(r, idx, st, &lb, &surf, face);
    sc_curve_list_free(&model);
    free(segs.s), free(end), free(outer);
    return st;
}

/* A bounded surface by itself (an element of a GEOMETRIC_SET): its whole domain is the face. */
static sc_status natural_face(step_reader *r, int idx, int reversed, sc_face *face)
{
    step_file *f = r->f;
    memset(face, 0, sizeof *face);
    face->entity = f->ent[idx].id;
    face->reversed = reversed;
    step_surface surf = {0};
    sc_loop_builder lb;
    memset(&lb, 0, sizeof lb);
    sc_status st = step_surface_build(r, idx, 1, NULL, &surf);
    if (st == SC_OK && surf.plane)
        st = step_fail(f, idx, SC_ERR_UNSUPPORTED, "an unbounded plane is not a face");
    step_curves dl = {0};
    if (st == SC_OK) {
        sc_loop_builder_init(&lb, &surf.s, r->tol);
        if ((st = domain_loop(r, idx, &lb.s, &dl)) == SC_OK)
            st = sc_loop_finish(&lb, dl.c, dl.n, 1, face, f->err);
    }
    sc_curve_list_free(&dl);
    return face_finish(r, idx, st, &lb, &surf, face);
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* How far the vertices of the edge uses [from, to) lie off the ends of their pieces in `all`
 * (model space): a file whose vertices are that far off their curves (bug25013_25013face.stp:
 * a sphere face's vertex 0.09 off both meridian circles it joins, radius 0.5) states a vertex
 * tolerance, and the gap it leaves between the curve ends is bridged (loop_build.h). At most
 * 1/10 of the loop's extent, so that a vertex placed anywhere does not close any loop. */
static double vertex_slack(const edge_uses *uses, int from, int to, const step_curves *all)
{
    double worst = 0, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY},
           ext = 0;
    for (int j = from; j < to; ++j) {
        const edge_use *u = &uses->e[j];
        if (u->count == 0)
            continue;
        const sc_nurbs_curve *c0 = &all->c[u->first], *c1 = &all->c[u->first + u->count - 1];
        double t0, t1, a[3], b[3];
        sc_nurbs_curve_domain(c0, &t0, &t1);
        sc_nurbs_curve_eval(c0, t0, a);
        sc_nurbs_curve_domain(c1, &t0, &t1);
        sc_nurbs_curve_eval(c1, t1, b);
        /* The pieces run in the loop's direction: from p0 or from p1, whichever fits. */
        double keep = fmax(dist3(a, u->p0), dist3(b, u->p1)), flip = fmax(dist3(a, u->p1), dist3(b, u->p0));
        worst = fmax(worst, fmin(keep, flip));
        for (int i = u->first; i < u->first + u->count; ++i)
            for (int q = 0; q < all->c[i].n_ctrl; ++q)
                for (int k = 0; k < 3; ++k)
                    lo[k] = fmin(lo[k], all->c[i].ctrl[3 * q + k]),
                    hi[k] = fmax(hi[k], all->c[i].ctrl[3 * q + k]);
    }
    for (int k = 0; k < 3; ++k)
        ext += hi[k] > lo[k] ? (hi[k] - lo[k]) * (hi[k] - lo[k]) : 0;
    return isfinite(worst) ? fmin(worst, 0.1 * sqrt(ext)) : 0;
}

/* Shortest distance between the two vertices of an edge use that has two distinct ones
 * (infinite when none has). */
static double face_width(const edge_uses *uses)
{
    double w = INFINITY;
    for (int j = 0; j < uses->n; ++j) {
        double d = dist3(uses->e[j].p0, uses->e[j].p1);
        if (d > 0)
            w = fmin(w, d);
    }
    return w;
}

/* ADVANCED_FACE / FACE_SURFACE(name, bounds, face_geometry, same_sense). */
sc_status step_face_build(step_reader *r, int idx, int reversed, sc_face *face)
{
    step_file *f = r->f;
    if (step_has(r, idx, STEP_T_CURVE_BOUNDED_SURFACE))
        return curve_bounded_face(r, idx, reversed, face);
    if (step_is_bspline_surface(r, idx))
        return natural_face(r, idx, reversed, face);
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
    step_curves points = {0};
    /* A face narrower than the tolerance (bug27453's 0.001 mm slivers, tolerance 5e-3) would lose
     * its short sides as degenerate and collapse onto its long ones: such a face is built at a
     * tenth of the shortest distance between two of its vertices (at most 100 x tighter). */
    const double tol = r->tol;
    for (int pass = 0; pass < 2; ++pass) {
        k = 0;
        for (int c = f->par[bn].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next, ++k) {
            int b;
            if ((st = step_node_ref(f, idx, c, &b)) == SC_OK)
                st = bound_pieces(r, b, &all, &uses, &loop_outer[k], &points);
            loop_end[k] = all.n;
            use_end[k] = uses.n;
        }
        double narrow = face_width(&uses);
        if (st != SC_OK || pass > 0 || !(0.1 * narrow < r->tol))
            break;
        r->tol = fmax(0.1 * narrow, 1e-2 * tol);
        sc_curve_list_free(&all), sc_curve_list_free(&points);
        uses.n = 0;
    }
    /* Vertex loops' points bound the surface too; they follow every loop's pieces in `all`. */
    const int n_vertex_loops = points.n;
    for (int i = 0; st == SC_OK && i < points.n; ++i)
        if (sc_curve_list_push(&all, &points.c[i]) != SC_OK)
            st = step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    sc_curve_list_free(&points);
    step_surface surf = {0};
    sc_surface_topology topo = {0};
    sc_loop_builder lb;
    memset(&lb, 0, sizeof lb);
    if (st == SC_OK)
        st = face_surface(r, idx, si, &all, &surf, &lb, &topo);
    int any_outer = 0; /* an edge or poly loop taken as the outer one */
    for (int i = 0, start = 0, ustart = 0; st == SC_OK && i < k;
         start = loop_end[i], ustart = use_end[i], ++i) {
        if (loop_end[i] == start && use_end[i] == ustart)
            continue;
        step_curves uv = {0};
        if (use_end[i] > ustart) {
            for (int j = ustart; st == SC_OK && j < use_end[i]; ++j)
                if ((st = use_pcurves(r, &lb, &topo, si, &surf, &uses.e[j], &all, &uv)) != SC_OK)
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
            any_outer |= outer;
            lb.vertex_slack = vertex_slack(&uses, ustart, use_end[i], &all);
            /* The face lies to the left of its bounds seen against its normal (ISO 10303-42
             * face_bound), the surface's when same_sense: an outer bound runs counterclockwise
             * in (u,v) then. Only a declared outer bound, or a face's only one, is known to be
             * outer. */
            lb.orientation = loop_outer[i] || nb == 1 ? (same ? 1 : -1) : 0;
            st = sc_loop_finish(&lb, uv.c, uv.n, outer, face, f->err);
            if (st != SC_OK)
                st = step_blame(f, idx, st);
        }
        sc_curve_list_free(&uv);
    }
    /* Bounds that are points and holes, no outer edge loop, on a closed surface
     * (bug32596_abc_0_13.step #179: a surface of revolution closed at both poles, its two
     * VERTEX_LOOPs the poles, three circles the holes): the face is the whole surface but the
     * holes, and the domain's boundary is its outer loop. */
    if (st == SC_OK && !any_outer && n_vertex_loops > 0 && !surf.plane &&
        (topo.closed[0] || topo.closed[1])) {
        step_curves dl = {0};
        lb.orientation = 0;
        if ((st = domain_loop(r, idx, &lb.s, &dl)) == SC_OK &&
            (st = sc_loop_finish(&lb, dl.c, dl.n, 1, face, f->err)) != SC_OK)
            st = step_blame(f, idx, st);
        sc_curve_list_free(&dl);
    }
    st = face_finish(r, idx, st, &lb, &surf, face);
    r->tol = tol;
    sc_curve_list_free(&all);
    free(uses.e);
    free(loop_end), free(loop_outer), free(use_end);
    return st;
}
