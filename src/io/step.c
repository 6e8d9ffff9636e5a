/* sc_step_read: the order of a STEP import. The file is parsed into the entity table, units and
 * colours are read, then the product structure is walked (step_assembly.c): each placement of
 * a shape representation imports the faces of its B-rep items (MANIFOLD_SOLID_BREP,
 * BREP_WITH_VOIDS, FACETED_BREP, SHELL_BASED_SURFACE_MODEL, shells, faces) — converted once per
 * representation in its own coordinates and copied with each placement's transform — and
 * records an sc_model_instance with the product name. A file without representations gets
 * the faces of all its solids and shell models, untransformed. */
#include "io/step.h"

#include "core/alloc.h"
#include "io/step_import.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct group_cache {
    int key; /* first member representation */
    sc_model faces;
} group_cache;

typedef struct import {
    step_reader *r;
    const sc_step_options *opt;
    sc_step_stats *stats;
    sc_model *out;
    float (*rgb)[4];
    group_cache *cache;
    int n_cache, cap_cache;
    int *done; /* per entity: the group that imported the shell (a shell is imported once per group) */
    int group; /* the group being converted, from 1 */
} import;

/* Model size before the import, for the default tolerance: the box of all cartesian points. */
static double estimate_size(step_reader *r)
{
    step_file *f = r->f;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, d = 0;
    sc_error *keep = f->err;
    f->err = NULL;
    for (int i = 0; i < f->n_ent; ++i) {
        double p[3];
        if (!step_has(r, i, STEP_T_CARTESIAN_POINT) || step_point(r, i, p) != SC_OK)
            continue;
        for (int k = 0; k < 3; ++k)
            lo[k] = fmin(lo[k], p[k]), hi[k] = fmax(hi[k], p[k]);
    }
    f->err = keep;
    for (int k = 0; k < 3; ++k)
        if (hi[k] >= lo[k])
            d += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return sqrt(d);
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median distance between the two vertices of an EDGE_CURVE (0 when there is none above
 * rounding level of size). A tolerance of 1e-6 of the model size is meant to lie far below the
 * features; where the box is dominated by far construction geometry (trj5_k1-ct-203.stp: a
 * 2e6 mm plane beside a part of 2.54 mm edges, a tolerance of 2.8 mm that took those edges for
 * degenerate ones) 1e-3 of the median edge caps it. The median, not the shortest: exports carry
 * sliver edges far below their tolerance. */
static double median_edge(step_reader *r, double size)
{
    step_file *f = r->f;
    sc_error *keep = f->err;
    f->err = NULL;
    double *len = NULL, med = 0;
    size_t n = 0, cap = 0;
    for (int i = 0; i < f->n_ent; ++i) {
        int l, v0, v1, p0, p1;
        double a[3], b[3];
        if (!step_has(r, i, STEP_T_EDGE_CURVE) || (l = step_params_of(r, i, STEP_T_EDGE_CURVE)) < 0 ||
            step_ref(f, i, l, 1, 0, &v0) || step_ref(f, i, l, 2, 0, &v1) ||
            !step_has(r, v0, STEP_T_VERTEX_POINT) || !step_has(r, v1, STEP_T_VERTEX_POINT) ||
            step_ref(f, v0, step_params_of(r, v0, STEP_T_VERTEX_POINT), 1, 0, &p0) ||
            step_ref(f, v1, step_params_of(r, v1, STEP_T_VERTEX_POINT), 1, 0, &p1) || step_point(r, p0, a) ||
            step_point(r, p1, b))
            continue;
        double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2]));
        if (!(d > 1e-9 * size))
            continue;
        if (sc_grow((void **)&len, &cap, n + 1, sizeof *len))
            break; /* out of memory: no cap */
        len[n++] = d;
    }
    f->err = keep;
    if (n > 0) {
        qsort(len, n, sizeof *len, by_value);
        med = len[n / 2];
    }
    free(len);
    return med;
}

static void apply_colour(import *im, int idx, sc_face *face)
{
    if (!face->has_color && im->rgb && idx >= 0 && im->rgb[idx][3] > 0) {
        face->has_color = 1;
        memcpy(face->color, im->rgb[idx], 3 * sizeof(float));
    }
}

/* Partial import: face idx (its #id) is left out, with the reader's reason (f->err), in the
 * stats and in the model's skip list (what `info` reports). */
static sc_status skip_face(import *im, int idx)
{
    step_file *f = im->r->f;
    if (im->stats && im->stats->skipped_faces++ == 0 && f->err)
        im->stats->first_skip = *f->err;
    sc_model_skip s = {.entity = idx >= 0 ? f->ent[idx].id : (f->err ? f->err->entity : -1), .faces = 1};
    if (f->err)
        s.why = *f->err, s.line = f->err->line;
    if (sc_model_add_skip(im->out, &s) != SC_OK)
        return step_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

static sc_status face(import *im, int idx, int reversed, int shell, int solid, sc_model *m)
{
    step_reader *r = im->r;
    sc_face fc;
    sc_status st = step_face_build(r, idx, reversed, &fc);
    if (st != SC_OK) {
        if (im->opt && im->opt->strict)
            return st;
        return skip_face(im, idx);
    }
    apply_colour(im, idx, &fc);
    apply_colour(im, shell, &fc);
    apply_colour(im, solid, &fc);
    if (sc_model_add_face(m, &fc) != SC_OK) {
        sc_face_free(&fc);
        return step_fail(r->f, idx, SC_ERR_NOMEM, "out of memory");
    }
    return SC_OK;
}

/* CLOSED_SHELL / OPEN_SHELL(name, faces) or ORIENTED_*_SHELL(name, *, element, orientation). */
static sc_status shell(import *im, int idx, int reversed, int solid, int depth, sc_model *m)
{
    step_reader *r = im->r;
    step_file *f = r->f;
    if (depth > 4)
        return step_fail(f, idx, SC_ERR_PARSE, "oriented shells nested too deep");
    int ol = step_params_of(r, idx, STEP_T_ORIENTED_CLOSED_SHELL);
    if (ol < 0)
        ol = step_params_of(r, idx, STEP_T_ORIENTED_OPEN_SHELL);
    if (ol >= 0) {
        int el;
        const char *o;
        sc_status st;
        if ((st = step_ref(f, idx, ol, 2, 0, &el)) || (st = step_enum(f, idx, ol, 3, &o)))
            return st;
        return shell(im, el, reversed ^ (strcmp(o, "F") == 0), solid, depth + 1, m);
    }
    int l = step_params_of(r, idx, STEP_T_CLOSED_SHELL);
    if (l < 0)
        l = step_params_of(r, idx, STEP_T_OPEN_SHELL);
    if (l < 0)
        return step_fail(f, idx, SC_ERR_UNSUPPORTED, "%s is not a shell", step_type_name(f, idx));
    if (im->done[idx] == im->group)
        return SC_OK;
    im->done[idx] = im->group;
    int fn, n;
    sc_status st = step_list(f, idx, l, 1, &fn, &n);
    for (int c = st == SC_OK ? f->par[fn].u.list.first : -1; st == SC_OK && c >= 0; c = f->par[c].next) {
        int fi;
        if ((st = step_node_ref(f, idx, c, &fi))) {
            /* A face the file does not define (an unreadable instance): skipped like one that
             * cannot be converted. */
            if ((im->opt && im->opt->strict) || st == SC_ERR_NOMEM)
                break;
            st = skip_face(im, -1);
            continue;
        }
        int rev = reversed;
        int of = step_params_of(r, fi, STEP_T_ORIENTED_FACE);
        if (of >= 0) {
            const char *o;
            int el;
            if ((st = step_ref(f, fi, of, 2, 0, &el)) || (st = step_enum(f, fi, of, 3, &o)))
                break;
            rev ^= strcmp(o, "F") == 0;
            fi = el;
        }
        st = face(im, fi, rev, idx, solid, m);
    }
    return st;
}

/* A representation item that carries faces; other items (placements, curves) add none. */
static sc_status item(import *im, int idx, int depth, sc_model *m)
{
    step_reader *r = im->r;
    step_file *f = r->f;
    int l;
    sc_status st = SC_OK;
    /* BREP_WITH_VOIDS is a MANIFOLD_SOLID_BREP subtype: as a simple instance it carries the
     * supertype's (name, outer) before its voids; in a complex instance its own part holds
     * only the voids. */
    int vl = step_params_of(r, idx, STEP_T_BREP_WITH_VOIDS),
        simple_voids = vl >= 0 && f->ent[idx].n_parts == 1;
    if ((l = step_params_of(r, idx, STEP_T_MANIFOLD_SOLID_BREP)) >= 0 ||
        (l = step_params_of(r, idx, STEP_T_FACETED_BREP)) >= 0 || (simple_voids && (l = vl) >= 0)) {
        int sh, vn, nv;
        if ((st = step_ref(f, idx, l, 1, 0, &sh)) == SC_OK)
            st = shell(im, sh, 0, idx, 0, m);
        if (st == SC_OK && vl >= 0 && (st = step_list(f, idx, vl, simple_voids ? 2 : 0, &vn, &nv)) == SC_OK)
            for (int c = f->par[vn].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next) {
                int v;
                if ((st = step_node_ref(f, idx, c, &v)) == SC_OK)
                    st = shell(im, v, 0, idx, 0, m);
            }
    } else if ((l = step_params_of(r, idx, STEP_T_SHELL_BASED_SURFACE_MODEL)) >= 0) {
        int sn, n;
        if ((st = step_list(f, idx, l, 1, &sn, &n)) == SC_OK)
            for (int c = f->par[sn].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next) {
                int s;
                if ((st = step_node_ref(f, idx, c, &s)) == SC_OK)
                    st = shell(im, s, 0, idx, 0, m);
            }
    } else if (step_has(r, idx, STEP_T_CLOSED_SHELL) || step_has(r, idx, STEP_T_OPEN_SHELL) ||
               step_has(r, idx, STEP_T_ORIENTED_CLOSED_SHELL) ||
               step_has(r, idx, STEP_T_ORIENTED_OPEN_SHELL)) {
        st = shell(im, idx, 0, -1, 0, m);
    } else if (step_has(r, idx, STEP_T_ADVANCED_FACE) || step_has(r, idx, STEP_T_FACE_SURFACE)) {
        st = face(im, idx, 0, -1, -1, m);
    } else if (step_has(r, idx, STEP_T_CURVE_BOUNDED_SURFACE)) {
        /* Surface models list a bounded surface both as an item and in a GEOMETRIC_SET: once. */
        if (im->done[idx] != im->group) {
            im->done[idx] = im->group;
            st = face(im, idx, 0, -1, -1, m);
        }
    } else if ((l = step_params_of(r, idx, STEP_T_GEOMETRIC_SET)) >= 0 ||
               (l = step_params_of(r, idx, STEP_T_GEOMETRIC_CURVE_SET)) >= 0) {
        /* GEOMETRIC_SET(name, elements): its surfaces (points and curves add no face). */
        int en, n;
        if (depth > 4)
            return step_fail(f, idx, SC_ERR_PARSE, "geometric sets nested too deep");
        if ((st = step_list(f, idx, l, 1, &en, &n)) == SC_OK)
            for (int c = f->par[en].u.list.first; st == SC_OK && c >= 0; c = f->par[c].next) {
                int e;
                if (f->par[c].kind != STEP_P_REF || (e = step_find(f, f->par[c].u.i)) < 0)
                    continue;
                /* A bare B-spline surface in a set is a face over its domain (as OCCT reads it). */
                if (step_is_bspline_surface(r, e) && im->done[e] != im->group) {
                    im->done[e] = im->group;
                    st = face(im, e, 0, -1, -1, m);
                } else
                    st = item(im, e, depth + 1, m);
            }
    }
    return st;
}

/* The faces of a representation group in its own coordinates, converted on first use. */
static sc_status group_faces(import *im, const int *reps, int n_reps, const sc_model **out)
{
    step_file *f = im->r->f;
    for (int i = 0; i < im->n_cache; ++i)
        if (im->cache[i].key == reps[0]) {
            *out = &im->cache[i].faces;
            return SC_OK;
        }
    size_t cap = (size_t)im->cap_cache;
    if (sc_grow((void **)&im->cache, &cap, (size_t)im->n_cache + 1, sizeof *im->cache))
        return sc_error_set(f->err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory");
    im->cap_cache = (int)cap;
    group_cache *g = &im->cache[im->n_cache++];
    im->group++;
    g->key = reps[0];
    sc_model_init(&g->faces);
    sc_status st = SC_OK;
    for (int i = 0; st == SC_OK && i < n_reps; ++i) {
        int n, node = step_rep_items(im->r, reps[i], &n);
        for (int c = node >= 0 ? f->par[node].u.list.first : -1; st == SC_OK && c >= 0; c = f->par[c].next) {
            if (f->par[c].kind != STEP_P_REF)
                continue;
            int it = step_find(f, f->par[c].u.i);
            if (it >= 0)
                st = item(im, it, 0, &g->faces);
        }
    }
    *out = &g->faces;
    return st;
}

static sc_status visit(void *ctx, const int *reps, int n_reps, const double m[12], const char *name,
                       int parent, int *self)
{
    import *im = ctx;
    const sc_model *local = NULL;
    *self = -1;
    sc_status st = group_faces(im, reps, n_reps, &local);
    if (st != SC_OK)
        return st;
    sc_model_instance inst = {.first_face = im->out->n_faces, .n_faces = local->n_faces, .parent = parent};
    snprintf(inst.name, sizeof inst.name, "%s", name);
    memcpy(inst.transform, m, sizeof inst.transform);
    int identity = 1;
    for (int i = 0; i < 12; ++i)
        identity &= m[i] == (i % 5 == 0 ? 1.0 : 0.0);
    for (int i = 0; i < local->n_faces; ++i) {
        sc_face copy;
        if (sc_face_copy(&copy, &local->faces[i]) != SC_OK)
            return sc_error_set(im->r->f->err, SC_ERR_NOMEM, im->r->f->path, 0, -1, "out of memory");
        if (!identity)
            sc_nurbs_surface_transform(&copy.surface, m);
        if (sc_model_add_face(im->out, &copy) != SC_OK) {
            sc_face_free(&copy);
            return sc_error_set(im->r->f->err, SC_ERR_NOMEM, im->r->f->path, 0, -1, "out of memory");
        }
    }
    *self = sc_model_add_instance(im->out, &inst);
    if (*self < 0)
        return sc_error_set(im->r->f->err, SC_ERR_NOMEM, im->r->f->path, 0, -1, "out of memory");
    if (im->stats)
        im->stats->instances++;
    return SC_OK;
}

sc_status sc_step_read(const char *path, const sc_step_options *opt, sc_model *out, sc_error *err)
{
    sc_model_init(out);
    if (!path)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_step_read: no path");
    snprintf(out->source, sizeof out->source, "%s", path);
    sc_error saved = err ? *err : (sc_error){0};
    step_file f;
    sc_status st = step_file_open(&f, path, err);
    if (st != SC_OK) {
        step_file_close(&f);
        return st;
    }
    step_reader r = {.f = &f};
#define STEP_TYPE_NAME(name) r.t[STEP_T_##name] = step_name_index(&f, #name);
    STEP_TYPES(STEP_TYPE_NAME)
#undef STEP_TYPE_NAME
    sc_step_stats stats = {.entities = f.n_ent,
                           .duplicate_ids = f.n_duplicates,
                           .skipped_instances = f.n_bad,
                           .first_bad_instance = f.first_bad};
    if (f.n_bad > 0 && opt && opt->strict) {
        /* Strict: an unreadable instance fails the import. */
        sc_status bad = f.first_bad.status ? f.first_bad.status : SC_ERR_PARSE;
        if (err)
            *err = f.first_bad;
        step_file_close(&f);
        return bad;
    }
    step_units(&r, &out->unit_mm);
    double size = estimate_size(&r);
    r.tol = opt && opt->trim_tolerance > 0 ? opt->trim_tolerance : 1e-6 * (size > 0 ? size : 1.0);
    if (!(opt && opt->trim_tolerance > 0)) {
        double e = median_edge(&r, size);
        if (e > 0 && 1e-3 * e < r.tol)
            r.tol = 1e-3 * e;
    }
    stats.tolerance = r.tol;
import im = {.r = & r, .opt = opt, .stats = & stats, .out = out };
    im.done = sc_calloc((size_t)(f.n_ent ? f.n_ent : 1), sizeof *im.done);
    if (!im.done)
        st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory");
    if (st == SC_OK)
        st = step_colours(&r, &im.rgb);
    int roots = 0;
    if (st == SC_OK)
        st = step_assembly_walk(&r, visit, &im, &roots);
    if (st == SC_OK && out->n_faces == 0 && stats.skipped_faces == 0) {
        /* No representation holds faces: the solids and shell models themselves. */
        im.group++;
        for (int i = 0; st == SC_OK && i < f.n_ent; ++i)
            if (step_has(&r, i, STEP_T_MANIFOLD_SOLID_BREP) || step_has(&r, i, STEP_T_BREP_WITH_VOIDS) ||
                step_has(&r, i, STEP_T_SHELL_BASED_SURFACE_MODEL) || step_has(&r, i, STEP_T_FACETED_BREP))
                st = item(&im, i, 0, out);
    }
    for (int i = 0; i < im.n_cache; ++i)
        sc_model_free(&im.cache[i].faces);
    free(im.cache);
    free(im.rgb);
    free(im.done);
    /* Nothing imported and instances unreadable: the file failed to parse, for the first. */
    if (st == SC_OK && out->n_faces == 0 && stats.skipped_faces == 0 && stats.skipped_instances > 0) {
        st = f.first_bad.status ? f.first_bad.status : SC_ERR_PARSE;
        if (err)
            *err = f.first_bad;
    }
    /* Nothing imported although faces were there: the import failed, for the first reason. */
    if (st == SC_OK && out->n_faces == 0 && stats.skipped_faces > 0) {
        st = stats.first_skip.status;
        if (err)
            *err = stats.first_skip;
    }
    stats.faces = out->n_faces;
    stats.bridged_gaps = r.n_bridged;
    stats.loosened_fits = r.loosened_fits;
    stats.file_pcurves = r.file_pcurves;
    stats.projected_pcurves = r.projected_pcurves;
    if (opt && opt->stats)
        *opt->stats = stats;
    step_file_close(&f);
    if (st == SC_OK && err)
        *err = saved;
    return st;
}
