/* IGES faces: trimmed surfaces (144 with 142 curves on surface), bounded surfaces (143 with
 * 141 boundaries), B-rep faces (510 with 508 loops of 504 edges, in 514 shells and 186
 * solids) and untrimmed surfaces, turned into sc_face with trim loops in the NURBS surface's
 * parameter domain (thesis §2.1.3, model/model.h invariants).
 *
 * Trim curves come either as parameter-space curves (142 BPTR, 141/508 pcurves), which are in
 * the IGES surface's parameters and are mapped into the NURBS's, or only as model-space
 * curves. What is not IGES-specific — pcurves of model-space curves (exact on planes, fitted
 * elsewhere), orienting, unwrapping, snapping and bridging loops — is the format-independent
 * loop builder the STEP reader uses too (model/loop_build.h). */
#include "io/iges_file.h"

#include "core/alloc.h"
#include "math/nurbs_restrict.h"
#include "model/fit.h"
#include "model/loop_build.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Control points a fitted trim curve may use (a trim curve needing more is not a trim curve). */
#define IGES_MAX_FIT_CTRL 4096

typedef struct face_ctx {
    iges_file *f;
    int idx;            /* face entity, for messages */
    iges_surface *surf; /* its parameter maps (the NURBS itself is lb.s) */
    sc_loop_builder lb;
    int model_space; /* build 142 loops from their model-space curves */
    int rebuildable; /* the 142 loop being built used a parameter curve beside a model curve */
} face_ctx;

/* --- parameter-space curves -------------------------------------------------------------- */

/* Drops z: parameter-space curves are written as 3D curves in the plane z = 0 (or z = c). */
static sc_status to_2d(sc_nurbs_curve *c)
{
    sc_nurbs_curve d;
    if (sc_nurbs_curve_init(&d, c->degree, c->n_ctrl, 2) != SC_OK)
        return SC_ERR_NOMEM;
    memcpy(d.knots, c->knots, sizeof(double) * (size_t)(c->n_ctrl + c->degree + 1));
    memcpy(d.weights, c->weights, sizeof(double) * (size_t)c->n_ctrl);
    for (int i = 0; i < c->n_ctrl; ++i)
        d.ctrl[2 * i] = c->ctrl[3 * i], d.ctrl[2 * i + 1] = c->ctrl[3 * i + 1];
    sc_nurbs_curve_free(c);
    *c = d;
    return SC_OK;
}

/* Whether mapping the control points coordinate-wise gives exactly the mapped curve's image:
 * true where each mapped coordinate is constant along the curve, or the curve is a polyline
 * whose segments move in one coordinate only (both maps are monotone, so such a segment maps
 * onto the segment between the mapped end points). */
static int map_is_exact(const sc_nurbs_curve *c, const iges_param_map *mu, const iges_param_map *mv)
{
    const iges_param_map *maps[2] = {mu, mv};
    for (int k = 0; k < 2; ++k) {
        if (maps[k]->kind == IGES_MAP_IDENTITY)
            continue;
        int constant = 1;
        for (int i = 1; i < c->n_ctrl; ++i)
            constant &= c->ctrl[2 * i + k] == c->ctrl[k];
        if (constant)
            continue;
        if (c->degree != 1)
            return 0;
        for (int i = 1; i < c->n_ctrl; ++i)
            if (c->ctrl[2 * i + 1 - k] != c->ctrl[2 * (i - 1) + 1 - k] &&
                c->ctrl[2 * i + k] != c->ctrl[2 * (i - 1) + k])
                return 0;
    }
    return 1;
}

typedef struct mapped_curve {
    const sc_nurbs_curve *c;
    const iges_param_map *mu, *mv;
} mapped_curve;

static void mapped_eval(void *ctx, double t, double *out)
{
    const mapped_curve *m = ctx;
    double p[2];
    sc_nurbs_curve_eval(m->c, t, p);
    out[0] = iges_map_apply(m->mu, p[0]);
    out[1] = iges_map_apply(m->mv, p[1]);
}

/* Moves a parameter-space curve from the IGES surface parameters to the NURBS ones: exactly
 * where map_is_exact allows, else by a fit within the parameter-space tolerance. */
static sc_status map_pcurve(face_ctx *fc, int curve_idx, sc_nurbs_curve *c)
{
    const iges_param_map *mu = &fc->surf->map_u, *mv = &fc->surf->map_v;
    if (mu->kind == IGES_MAP_IDENTITY && mv->kind == IGES_MAP_IDENTITY)
        return SC_OK;
    if (map_is_exact(c, mu, mv)) {
        for (int i = 0; i < c->n_ctrl; ++i) {
            c->ctrl[2 * i] = iges_map_apply(mu, c->ctrl[2 * i]);
            c->ctrl[2 * i + 1] = iges_map_apply(mv, c->ctrl[2 * i + 1]);
        }
        return SC_OK;
    }
    mapped_curve m = {c, mu, mv};
    double t0, t1, max_err;
    sc_nurbs_curve_domain(c, &t0, &t1);
    sc_nurbs_curve fit;
    if (sc_fit_curve(mapped_eval, &m, 2, t0, t1, 3, fc->lb.tol_uv, IGES_MAX_FIT_CTRL, &fit, &max_err,
                     fc->f->err) != SC_OK)
        return iges_blame(fc->f, curve_idx, SC_ERR_INVALID);
    sc_nurbs_curve_free(c);
    *c = fit;
    return SC_OK;
}

/* Appends the pieces of parameter-space curve entity idx, mapped into the NURBS domain. */
static sc_status add_pcurve(face_ctx *fc, int idx, int reverse, sc_curve_list *loop)
{
    sc_curve_list l = {0};
    sc_status st = iges_curve_build(fc->f, idx, 1, &l, NULL);
    for (int i = 0; st == SC_OK && i < l.n; ++i) {
        if (to_2d(&l.c[i]) != SC_OK)
            st = iges_fail(fc->f, idx, SC_ERR_NOMEM, "out of memory");
        else
            st = map_pcurve(fc, idx, &l.c[i]);
    }
    for (int i = 0; st == SC_OK && i < l.n; ++i) {
        int k = reverse ? l.n - 1 - i : i;
        if (reverse)
            sc_nurbs_curve_reverse(&l.c[k]);
        st = sc_curve_list_push(loop, &l.c[k]);
        if (st != SC_OK)
            st = iges_fail(fc->f, idx, st, "out of memory");
    }
    sc_curve_list_free(&l);
    return st;
}

/* Parameter-space curve of model-space curve c3 on the face's surface (loop_build.h: exact
 * on planes, fitted with a bounded loosening of the tolerance elsewhere). */
static sc_status pcurve_from_3d(face_ctx *fc, int curve_idx, const sc_nurbs_curve *c3, sc_nurbs_curve *out)
{
    sc_status st = sc_loop_pcurve(&fc->lb, c3, out, fc->f->err);
    return st == SC_OK ? st : iges_blame(fc->f, curve_idx, st);
}

/* Appends model-space curve entity idx as parameter-space pieces. */
static sc_status add_3d_curve(face_ctx *fc, int idx, int reverse, sc_curve_list *loop)
{
    sc_curve_list l = {0};
    sc_status st = iges_curve_build(fc->f, idx, 1, &l, NULL);
    for (int i = 0; st == SC_OK && i < l.n; ++i) {
        int k = reverse ? l.n - 1 - i : i;
        sc_nurbs_curve p = {0};
        st = pcurve_from_3d(fc, idx, &l.c[k], &p);
        if (st == SC_OK && reverse)
            sc_nurbs_curve_reverse(&p);
        if (st == SC_OK && (st = sc_curve_list_push(loop, &p)) != SC_OK)
            st = iges_fail(fc->f, idx, st, "out of memory");
    }
    sc_curve_list_free(&l);
    return st;
}

/* --- checking parameter against model-space curves ----------------------------------------- */

/* Distance from p to the curve pieces: the nearest of dense samples, refined by golden-section
 * search on the neighbouring sample interval (the distance is unimodal there for sane
 * sampling), so the result is the true distance, not the chordal one. */
static double distance_to_curves(const sc_curve_list *l, const double p[3])
{
    enum { SAMPLES = 128 };
    double best = INFINITY;
    for (int i = 0; i < l->n; ++i) {
        const sc_nurbs_curve *c = &l->c[i];
        double t0, t1, q[3];
        sc_nurbs_curve_domain(c, &t0, &t1);
        int kb = 0;
        double db = INFINITY;
        for (int k = 0; k <= SAMPLES; ++k) {
            sc_nurbs_curve_eval(c, t0 + (t1 - t0) * k / SAMPLES, q);
            double d = hypot(hypot(q[0] - p[0], q[1] - p[1]), q[2] - p[2]);
            if (d < db)
                db = d, kb = k;
        }
        double a = t0 + (t1 - t0) * (kb > 0 ? kb - 1 : 0) / SAMPLES;
        double b = t0 + (t1 - t0) * (kb < SAMPLES ? kb + 1 : SAMPLES) / SAMPLES;
        const double g = 0.5 * (sqrt(5.0) - 1);
        for (int it = 0; it < 60; ++it) {
            double x1 = b - g * (b - a), x2 = a + g * (b - a), q1[3], q2[3];
            sc_nurbs_curve_eval(c, x1, q1);
            sc_nurbs_curve_eval(c, x2, q2);
            double d1 = hypot(hypot(q1[0] - p[0], q1[1] - p[1]), q1[2] - p[2]);
            double d2 = hypot(hypot(q2[0] - p[0], q2[1] - p[1]), q2[2] - p[2]);
            db = fmin(db, fmin(d1, d2));
            if (d1 < d2)
                b = x2;
            else
                a = x1;
        }
        best = fmin(best, db);
    }
    return best;
}

/* With statistics requested: the worst distance of S(pcurve(t)) from the model-space curve c3
 * for the parameter-space pieces loop->c[first..]. */
static void check_deviation(face_ctx *fc, const sc_curve_list *loop, int first, int c3)
{
    iges_file *f = fc->f;
    if (!f->stats || c3 < 0)
        return;
    sc_curve_list l3 = {0};
    sc_error *keep = f->err;
    f->err = NULL;
    sc_status st = iges_curve_build(f, c3, 1, &l3, NULL);
    f->err = keep;
    for (int i = first; st == SC_OK && i < loop->n; ++i) {
        double t0, t1, uv[2], p[3], worst = 0;
        sc_nurbs_curve_domain(&loop->c[i], &t0, &t1);
        for (int k = 0; k <= 32; ++k) {
            sc_nurbs_curve_eval(&loop->c[i], t0 + (t1 - t0) * k / 32, uv);
            sc_nurbs_surface_eval(&fc->lb.s, uv[0], uv[1], p);
            worst = fmax(worst, distance_to_curves(&l3, p));
        }
        f->stats->checked_curves++;
        if (worst > f->stats->max_deviation || f->stats->max_deviation_entity < 0) {
            f->stats->max_deviation = fmax(worst, f->stats->max_deviation);
            f->stats->max_deviation_entity = 2 * fc->idx + 1;
        }
    }
    sc_curve_list_free(&l3);
}

/* 142 (§4.20 CURVE ON A PARAMETRIC SURFACE): CRTN, SPTR, BPTR, CPTR, PREF. The parameter
 * curve is used when present (exact in the surface's parameters), the model curve otherwise
 * or when fc->model_space asks for it (the parameter curves did not form a loop). */
static sc_status curve_on_surface(face_ctx *fc, int idx, sc_curve_list *loop)
{
    iges_file *f = fc->f;
    if (f->ent[idx].type != 142)
        return iges_fail(f, fc->idx, SC_ERR_PARSE, "boundary entity %d has type %d, expected 142",
                         2 * idx + 1, f->ent[idx].type);
    int bptr, cptr;
    sc_status st;
    if ((st = iges_ptr(f, idx, 3, &bptr)) || (st = iges_ptr(f, idx, 4, &cptr)))
        return st;
    if (bptr >= 0 && !(fc->model_space && cptr >= 0)) {
        fc->rebuildable = cptr >= 0;
        int first = loop->n;
        st = add_pcurve(fc, bptr, 0, loop);
        if (st == SC_OK)
            check_deviation(fc, loop, first, cptr);
        return st;
    }
    if (cptr >= 0)
        return add_3d_curve(fc, cptr, 0, loop);
    return iges_fail(f, idx, SC_ERR_PARSE, "curve on surface has neither a parameter nor a model curve");
}

/* 141 (§4.19 BOUNDARY): TYPE, PREF, SPTR, N, then per curve CRVPT, SENSE, K, PSCPT(K). */
static sc_status boundary(face_ctx *fc, int idx, sc_curve_list *loop)
{
    iges_file *f = fc->f;
    if (f->ent[idx].type != 141)
        return iges_fail(f, fc->idx, SC_ERR_PARSE, "boundary entity %d has type %d, expected 141",
                         2 * idx + 1, f->ent[idx].type);
    int type, n;
    sc_status st;
    if ((st = iges_int(f, idx, 1, &type)) || (st = iges_int(f, idx, 4, &n)))
        return st;
    if (n < 0 || n > iges_n_params(f, idx))
        return iges_fail(f, idx, SC_ERR_PARSE, "boundary with %d curves", n);
    int p = 5;
    for (int i = 0; i < n; ++i) {
        int crv, sense, k;
        if ((st = iges_ptr(f, idx, p, &crv)) || (st = iges_int(f, idx, p + 1, &sense)) ||
            (st = iges_int(f, idx, p + 2, &k)))
            return st;
        if (k < 0 || k > iges_n_params(f, idx))
            return iges_fail(f, idx, SC_ERR_PARSE, "curve %d has %d parameter curves", i + 1, k);
        if (type == 1 && k > 0) {
            int first = loop->n;
            for (int j = 0; j < k; ++j) {
                int pc;
                if ((st = iges_ptr(f, idx, p + 3 + j, &pc)))
                    return st;
                if (pc >= 0 && (st = add_pcurve(fc, pc, sense == 2, loop)))
                    return st;
            }
            check_deviation(fc, loop, first, crv);
        } else if (crv >= 0 && (st = add_3d_curve(fc, crv, sense == 2, loop)))
            return st;
        p += 3 + k;
    }
    return SC_OK;
}

/* Checks vertex index ndx of a 502 vertex list (§4.145: N, then N points) that entity `from`
 * references at parameter `at`: a loop's vertex edge (TYPE 1) or an edge's start or end. The
 * loops are built from the edges' curves; the vertices are where those meet, so a reference
 * outside the list is a corrupt B-rep. */
static sc_status check_vertex(iges_file *f, int from, int vlist, int ndx, const char *role)
{
    int nv;
    sc_status st;
    if (vlist < 0 || f->ent[vlist].type != 502)
        return iges_fail(f, from, SC_ERR_PARSE, "%s does not point to a vertex list (502)", role);
    if ((st = iges_params(f, vlist)) || (st = iges_int(f, vlist, 1, &nv)))
        return st;
    if (nv < 1 || 1 + 3LL * nv > iges_n_params(f, vlist))
        return iges_fail(f, vlist, SC_ERR_PARSE, "%d vertices do not fit the data (%d values)", nv,
                         iges_n_params(f, vlist));
    if (ndx < 1 || ndx > nv)
        return iges_fail(f, from, SC_ERR_PARSE, "%s: vertex %d outside vertex list entity %d (1..%d)", role,
                         ndx, 2 * vlist + 1, nv);
    return SC_OK;
}

/* 508 (§4.146 LOOP): N, then per edge TYPE, EDGE (504), NDX, OF, K, (ISOP, CURV)*K. */
static sc_status brep_loop(face_ctx *fc, int idx, sc_curve_list *loop)
{
    iges_file *f = fc->f;
    if (f->ent[idx].type != 508)
        return iges_fail(f, fc->idx, SC_ERR_PARSE, "loop entity %d has type %d, expected 508", 2 * idx + 1,
                         f->ent[idx].type);
    int n;
    sc_status st;
    if ((st = iges_int(f, idx, 1, &n)))
        return st;
    if (n < 0 || n > iges_n_params(f, idx))
        return iges_fail(f, idx, SC_ERR_PARSE, "loop with %d edges", n);
    int p = 2;
    for (int i = 0; i < n; ++i) {
        int type, list, ndx, of, k;
        if ((st = iges_int(f, idx, p, &type)) || (st = iges_ptr(f, idx, p + 1, &list)) ||
            (st = iges_int(f, idx, p + 2, &ndx)) || (st = iges_int(f, idx, p + 3, &of)) ||
            (st = iges_int(f, idx, p + 4, &k)))
            return st;
        if (k < 0 || k > iges_n_params(f, idx))
            return iges_fail(f, idx, SC_ERR_PARSE, "edge %d has %d parameter curves", i + 1, k);
        int reverse = of == 0, first = loop->n, crv = -1;
        if (type == 0) {
            if (list < 0 || f->ent[list].type != 504)
                return iges_fail(f, idx, SC_ERR_PARSE, "edge %d does not point to an edge list (504)", i + 1);
            int ne;
            if ((st = iges_int(f, list, 1, &ne)))
                return st;
            if (ndx < 1 || ndx > ne)
                return iges_fail(f, idx, SC_ERR_PARSE,
                                 "edge %d: index %d outside edge list entity %d (1..%d)", i + 1, ndx,
                                 2 * list + 1, ne);
            if ((st = iges_ptr(f, list, 2 + 5 * (ndx - 1), &crv)))
                return st;
            /* 504 (§4.147 EDGE): per edge CURV, SVP, SV, TVP, TV. */
            for (int e = 0; e < 2; ++e) {
                int vl, vi;
                if ((st = iges_ptr(f, list, 3 + 2 * e + 5 * (ndx - 1), &vl)) ||
                    (st = iges_int(f, list, 4 + 2 * e + 5 * (ndx - 1), &vi)) ||
                    (st = check_vertex(f, list, vl, vi, e ? "edge end" : "edge start")))
                    return st;
            }
        } else if (type == 1 && (st = check_vertex(f, idx, list, ndx, "vertex edge")))
            return st;
        for (int j = 0; j < k; ++j) {
            int pc;
            if ((st = iges_ptr(f, idx, p + 6 + 2 * j, &pc)))
                return st;
            if (pc >= 0 && (st = add_pcurve(fc, pc, reverse, loop)))
                return st;
        }
        if (loop->n > first)
            check_deviation(fc, loop, first, crv);
        else if (type == 0) {
            if (crv < 0)
                return iges_fail(f, list, SC_ERR_PARSE, "edge %d has no curve", ndx);
            if ((st = add_3d_curve(fc, crv, reverse, loop)))
                return st;
        }
        p += 5 + 2 * k;
    }
    return SC_OK;
}

/* --- faces -------------------------------------------------------------------------------- */

/* Closes the loop curves l (consumed) and adds it to face. */
static sc_status finish_loop(face_ctx *fc, sc_curve_list *l, int outer, sc_face *face)
{
    sc_status st = sc_loop_finish(&fc->lb, l->c, l->n, outer, face, fc->f->err);
    return st == SC_OK ? st : iges_blame(fc->f, fc->idx, st);
}

/* The rectangle of the whole domain as a loop (a 144 with N1 = 0 and holes needs it: holes
 * alone would be "inside" under the even-odd rule). */
static sc_status domain_loop(face_ctx *fc, sc_face *face)
{
    if (fc->surf->unbounded_v)
        return iges_fail(fc->f, fc->idx, SC_ERR_UNSUPPORTED,
                         "outer boundary is the whole unbounded surface: no extent to draw");
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&fc->lb.s, &u0, &u1, &v0, &v1);
    const double c[5][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}, {u0, v0}};
    sc_curve_list l = {0};
    for (int i = 0; i < 4; ++i) {
        sc_nurbs_curve e;
        if (sc_nurbs_line(c[i], c[i + 1], 2, &e) != SC_OK || sc_curve_list_push(&l, &e) != SC_OK) {
            sc_curve_list_free(&l);
            return iges_fail(fc->f, fc->idx, SC_ERR_NOMEM, "out of memory");
        }
    }
    sc_status st = finish_loop(fc, &l, 1, face);
    sc_curve_list_free(&l);
    return st;
}

typedef sc_status (*loop_fn)(face_ctx *, int, sc_curve_list *);

static sc_status add_loop(face_ctx *fc, loop_fn fn, int loop_idx, int outer, sc_face *face)
{
    sc_curve_list l = {0};
    sc_iges_stats before = fc->f->stats ? *fc->f->stats : (sc_iges_stats){0};
    int loosened = fc->lb.loosened_fits;
    fc->rebuildable = 0;
    sc_status st = fn(fc, loop_idx, &l);
    if (st == SC_OK)
        st = finish_loop(fc, &l, outer, face);
    sc_curve_list_free(&l);
    if (st == SC_ERR_INVALID && fc->f->stats) {
        *fc->f->stats = before; /* the checks of curves that are not used */
        fc->lb.loosened_fits = loosened;
    }
    /* Parameter curves that do not close although the model curves do (seen in exports
     * whose pcurves run along a pole twice): the loop is rebuilt from the model curves. A loop
     * without such a choice would be rebuilt the same way (two fuzzed faces: the same failing
     * fits twice, half of their 1 s imports). */
    if (st == SC_ERR_INVALID && fn == curve_on_surface && !fc->model_space && fc->rebuildable) {
        fc->model_space = 1;
        st = fn(fc, loop_idx, &l);
        if (st == SC_OK)
            st = finish_loop(fc, &l, outer, face);
        sc_curve_list_free(&l);
        fc->model_space = 0;
        if (st == SC_OK && fc->f->stats)
            fc->f->stats->model_space_fallbacks++;
    }
    return st;
}

/* Starts the loop builder of face entity idx on surface s (moved into it; a plane keeps its
 * frame and gets its patch when the loops are known). */
static sc_status face_begin(iges_file *f, int idx, iges_surface *s, face_ctx *fc)
{
    *fc = (face_ctx){.f = f, .idx = idx, .surf = s};
    if (s->kind != IGES_SURF_PLANE) {
        sc_loop_builder_init(&fc->lb, &s->s, f->tol);
        return SC_OK;
    }
    if (sc_loop_builder_init_plane(&fc->lb, s->origin, s->ex, s->ey, f->tol) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

/* A surface unbounded in v (192, 194) is cut to the v range of the face's loops (with a 1 %
 * margin); the parametrisation is kept (math/nurbs_restrict.h), so the loops stay valid. */
static sc_status cut_unbounded(iges_file *f, int idx, sc_face *face)
{
    double lo = INFINITY, hi = -INFINITY, u0, u1, v0, v1;
    for (int i = 0; i < face->n_loops; ++i)
        for (int j = 0; j < face->loops[i].n_curves; ++j) {
            const sc_nurbs_curve *c = &face->loops[i].curves[j];
            for (int k = 0; k < c->n_ctrl; ++k)
                lo = fmin(lo, c->ctrl[2 * k + 1]), hi = fmax(hi, c->ctrl[2 * k + 1]);
        }
    if (!(hi > lo))
        return iges_fail(f, idx, SC_ERR_INVALID, "unbounded surface without a bounded trim region");
    sc_nurbs_surface_domain(&face->surface, &u0, &u1, &v0, &v1);
    double m = 0.01 * (hi - lo);
    lo = fmax(lo - m, v0), hi = fmin(hi + m, v1);
    if (!(hi > lo) || sc_nurbs_surface_restrict(&face->surface, u0, u1, lo, hi) != SC_OK)
        return iges_fail(f, idx, SC_ERR_INVALID, "trim loops outside the surface's range [%g, %g] in v", v0,
                         v1);
    return SC_OK;
}

/* Statistics of the face's loop builder into the file's (also for a face that failed). */
static void face_end(iges_file *f, face_ctx *fc)
{
    f->n_bridged += fc->lb.n_bridged;
    if (f->stats)
        f->stats->loosened_fits += fc->lb.loosened_fits;
    sc_loop_builder_free(&fc->lb);
}

/* Reads the surface pointer at parameter i of face entity idx and converts the surface. */
static sc_status face_surface(iges_file *f, int idx, int i, iges_surface *s, face_ctx *fc)
{
    int si;
    sc_status st = iges_ptr(f, idx, i, &si);
    if (st != SC_OK)
        return st;
    if (si < 0 || !iges_is_surface(f->ent[si].type))
        return iges_fail(f, idx, SC_ERR_PARSE, "surface pointer %d is not a supported surface%s",
                         si < 0 ? 0 : 2 * si + 1, si < 0 ? " (null)" : "");
    if ((st = iges_surface_build(f, si, 1, s)))
        return st;
    return face_begin(f, idx, s, fc);
}

sc_status iges_face_build(iges_file *f, int idx, int reversed, sc_model *m)
{
    sc_status st = iges_params(f, idx);
    if (st != SC_OK)
        return st;
    iges_surface surf = {0};
    face_ctx fc = {0};
    sc_face face = {0};
    face.entity = 2 * idx + 1;
    face.reversed = reversed;
    int type = f->ent[idx].type;
    if (type == 144) {
        int n1, n2, pto;
        if ((st = face_surface(f, idx, 1, &surf, &fc)) || (st = iges_int(f, idx, 2, &n1)) ||
            (st = iges_int(f, idx, 3, &n2)) || (st = iges_ptr(f, idx, 4, &pto)))
            goto done;
        if (n2 < 0 || n2 > iges_n_params(f, idx)) {
            st = iges_fail(f, idx, SC_ERR_PARSE, "%d inner boundaries", n2);
            goto done;
        }
        if (n1 != 0 && pto >= 0)
            st = add_loop(&fc, curve_on_surface, pto, 1, &face);
        else if (n2 > 0)
            st = domain_loop(&fc, &face);
        for (int i = 0; st == SC_OK && i < n2; ++i) {
            int pti;
            if ((st = iges_ptr(f, idx, 5 + i, &pti)) == SC_OK && pti >= 0)
                st = add_loop(&fc, curve_on_surface, pti, 0, &face);
        }
    } else if (type == 143) {
        int n;
        if ((st = face_surface(f, idx, 2, &surf, &fc)) || (st = iges_int(f, idx, 3, &n)))
            goto done;
        if (n < 0 || n > iges_n_params(f, idx)) {
            st = iges_fail(f, idx, SC_ERR_PARSE, "%d boundaries", n);
            goto done;
        }
        for (int i = 0; st == SC_OK && i < n; ++i) {
            int b;
            if ((st = iges_ptr(f, idx, 4 + i, &b)) == SC_OK && b >= 0)
                st = add_loop(&fc, boundary, b, i == 0, &face);
        }
    } else if (type == 510) {
        int n, of;
        if ((st = face_surface(f, idx, 1, &surf, &fc)) || (st = iges_int(f, idx, 2, &n)) ||
            (st = iges_int(f, idx, 3, &of)))
            goto done;
        if (n < 0 || n > iges_n_params(f, idx)) {
            st = iges_fail(f, idx, SC_ERR_PARSE, "%d loops", n);
            goto done;
        }
        for (int i = 0; st == SC_OK && i < n; ++i) {
            int l;
            if ((st = iges_ptr(f, idx, 4 + i, &l)) == SC_OK && l >= 0)
                st = add_loop(&fc, brep_loop, l, i == 0 && of == 1, &face);
        }
    } else if (iges_is_surface(type)) {
        if ((st = iges_surface_build(f, idx, 0, &surf)))
            goto done;
        if ((surf.kind == IGES_SURF_PLANE && surf.boundary.n == 0) || surf.unbounded_v) {
            st = iges_fail(f, idx, SC_ERR_UNSUPPORTED, "unbounded %s (no face trims it): no extent to draw",
                           surf.unbounded_v ? "surface" : "plane");
            goto done;
        }
        if ((st = face_begin(f, idx, &surf, &fc)))
            goto done;
        if (surf.kind == IGES_SURF_PLANE) {
            sc_curve_list l = {0};
            for (int i = 0; st == SC_OK && i < surf.boundary.n; ++i) {
                sc_nurbs_curve p = {0};
                st = pcurve_from_3d(&fc, idx, &surf.boundary.c[i], &p);
                if (st == SC_OK && (st = sc_curve_list_push(&l, &p)) != SC_OK)
                    st = iges_fail(f, idx, st, "out of memory");
            }
            if (st == SC_OK)
                st = finish_loop(&fc, &l, 1, &face);
            sc_curve_list_free(&l);
        }
    } else {
        st = iges_fail(f, idx, SC_ERR_UNSUPPORTED, "entity type %d does not define a face", type);
        goto done;
    }
    if (st == SC_OK && (st = sc_loop_builder_take_surface(&fc.lb, &face, &face.surface, f->err)) != SC_OK)
        st = iges_blame(f, idx, st);
    if (st == SC_OK && surf.unbounded_v)
        st = cut_unbounded(f, idx, &face);
    if (st == SC_OK) {
        /* The face entity's colour, else its surface's (exporters put it on either). */
        int si = -1;
        face.has_color = iges_entity_color(f, idx, face.color);
        if (!face.has_color && (type == 144 || type == 510 || type == 143) &&
            iges_ptr(f, idx, type == 143 ? 2 : 1, &si) == SC_OK && si >= 0)
            face.has_color = iges_entity_color(f, si, face.color);
        if (sc_model_add_face(m, &face) != SC_OK)
            st = iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    }
done:
    face_end(f, &fc);
    sc_face_free(&face);
    iges_surface_free(&surf);
    return st;
}

/* 514 (§4.151 SHELL): N, then per face FACE (510), OF (1 = agrees with the surface normal). */
static sc_status shell(iges_file *f, int idx, int reversed, sc_model *m)
{
    if (f->ent[idx].type != 514)
        return iges_fail(f, idx, SC_ERR_PARSE, "expected a shell (514)");
    int n;
    sc_status st = iges_int(f, idx, 1, &n);
    if (st != SC_OK)
        return st;
    if (n < 0 || n > iges_n_params(f, idx))
        return iges_fail(f, idx, SC_ERR_PARSE, "shell with %d faces", n);
    for (int i = 0; i < n; ++i) {
        int face, of;
        if ((st = iges_ptr(f, idx, 2 + 2 * i, &face)) || (st = iges_int(f, idx, 3 + 2 * i, &of)))
            return st;
        if (face < 0)
            continue;
        /* A face that cannot be read is skipped on its own; its shell keeps the others. */
        if (f->ent[face].type != 510)
            st =
                iges_skip(f, idx,
                          iges_fail(f, idx, SC_ERR_PARSE, "face %d is entity %d of type %d, not a face (510)",
                                    i + 1, 2 * face + 1, f->ent[face].type),
                          1, m);
        else
            st = iges_skip(f, face, iges_face_build(f, face, reversed ^ (of == 0), m), 1, m);
        if (st != SC_OK)
            return st;
    }
    return SC_OK;
}

/* Faces first..m->n_faces-1 without a colour of their own take entity idx's (shell, solid). */
static void inherit_color(iges_file *f, int idx, sc_model *m, int first)
{
    float rgb[3];
    if (!iges_entity_color(f, idx, rgb))
        return;
    for (int i = first; i < m->n_faces; ++i)
        if (!m->faces[i].has_color) {
            m->faces[i].has_color = 1;
            memcpy(m->faces[i].color, rgb, sizeof rgb);
        }
}

/* 186 (§4.149 MANIFOLD SOLID B-REP): SHELL, SOF, N, then VOID shell and orientation pairs. */
static sc_status solid_or_shell(iges_file *f, int idx, sc_model *m)
{
    if (f->ent[idx].type == 514)
        return shell(f, idx, 0, m);
    int sh, sof, n;
    sc_status st;
    if ((st = iges_ptr(f, idx, 1, &sh)) || (st = iges_int(f, idx, 2, &sof)) || (st = iges_int(f, idx, 3, &n)))
        return st;
    if (sh < 0)
        return iges_fail(f, idx, SC_ERR_PARSE, "solid without a shell");
    if (n < 0 || n > iges_n_params(f, idx))
        return iges_fail(f, idx, SC_ERR_PARSE, "%d void shells", n);
    if ((st = shell(f, sh, sof == 0, m)))
        return st;
    for (int i = 0; i < n; ++i) {
        int v, of;
        if ((st = iges_ptr(f, idx, 4 + 2 * i, &v)) || (st = iges_int(f, idx, 5 + 2 * i, &of)))
            return st;
        if (v >= 0 && (st = shell(f, v, of == 0, m)))
            return st;
    }
    return SC_OK;
}

sc_status iges_shell_build(iges_file *f, int idx, sc_model *m)
{
    int first = m->n_faces;
    sc_status st = solid_or_shell(f, idx, m);
    inherit_color(f, idx, m, first); /* also the faces read before a (skipped) failure */
    return st;
}

/* Pointer parameters through which an entity owns other entities that are then not imported
 * on their own (marked used, recursively). */
void iges_mark_used(iges_file *f, int idx, int depth)
{
    if (depth > IGES_MAX_DEPTH || iges_params(f, idx) != SC_OK)
        return;
    int first = 0, count = 0, stride = 1, n;
    switch (f->ent[idx].type) {
    case 144: first = 1, count = 1; break;
    case 143: first = 2, count = 1; break;
    case 510: first = 1, count = 1; break;
    case 140: first = 5, count = 1; break;
    case 186: first = 1, count = 1; break;
    case 514:
        if (iges_int(f, idx, 1, &n) != SC_OK)
            return;
        first = 2, count = n, stride = 2;
        break;
    case 308:
        if (iges_int(f, idx, 3, &n) != SC_OK)
            return;
        first = 4, count = n;
        break;
    default: return;
    }
    int np = iges_n_params(f, idx);
    for (int i = 0; i < count && first + i * stride <= np; ++i) {
        int t;
        sc_error *keep = f->err;
        f->err = NULL; /* marking is best effort; the import reports bad pointers */
        int ok = iges_ptr(f, idx, first + i * stride, &t) == SC_OK;
        f->err = keep;
        if (ok && t >= 0 && !f->ent[t].used) {
            f->ent[t].used = 1;
            iges_mark_used(f, t, depth + 1);
        }
    }
}
