/* sc_iges_read: the order of an IGES import. Entities owned by a face, shell or subfigure are
 * marked first, so that what is left are the independent faces: 186 solids, 514 shells, 510
 * faces, 144/143 trimmed and bounded surfaces, 408 subfigure instances and surfaces no face
 * references (untrimmed faces). Curves, points and annotations add no faces. */
#include "io/iges.h"

#include "io/iges_file.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Model size before the import, for the default tolerance: the box of the control points and
 * end points of the B-spline, line and point entities, with their transforms. Entities that
 * fail to parse are skipped here; the import reports them. */
static double estimate_size(iges_file *f, double centre[3])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    sc_error *keep = f->err;
    f->err = NULL;
    for (int i = 0; i < f->n_ent; ++i) {
        int t = f->ent[i].type;
        if (t != 110 && t != 116 && t != 126 && t != 128)
            continue;
        int first = 1, n = 0;
        if (t == 110)
            n = 2;
        else if (t == 116)
            n = 1;
        else if (t == 126) {
            int k, m;
            if (iges_int(f, i, 1, &k) || iges_int(f, i, 2, &m) || k < 1 || m < 1 || m > SC_MAX_DEGREE ||
                k > iges_n_params(f, i))
                continue;
            first = 7 + (k + m + 2) + (k + 1), n = k + 1;
        } else {
            int k1, k2, m1, m2;
            if (iges_int(f, i, 1, &k1) || iges_int(f, i, 2, &k2) || iges_int(f, i, 3, &m1) ||
                iges_int(f, i, 4, &m2))
                continue;
            int np = iges_n_params(f, i);
            if (k1 < 1 || k2 < 1 || m1 < 1 || m2 < 1 || k1 > np || k2 > np || m1 > SC_MAX_DEGREE ||
                m2 > SC_MAX_DEGREE)
                continue;
            long long cnt = (long long)(k1 + 1) * (k2 + 1);
            if (cnt > np)
                continue;
            first = 10 + (k1 + m1 + 2) + (k2 + m2 + 2) + (int)cnt, n = (int)cnt;
        }
        double m[12];
        if (n < 1 || iges_entity_matrix(f, i, m) != SC_OK)
            continue;
        for (int j = 0; j < n; ++j) {
            double p[3];
            if (iges_reals(f, i, first + 3 * j, 3, p) != SC_OK)
                break;
            double q[3];
            for (int k = 0; k < 3; ++k)
                q[k] = m[4 * k] * p[0] + m[4 * k + 1] * p[1] + m[4 * k + 2] * p[2] + m[4 * k + 3];
            /* Absurd points are the entity's error later; here they would make the size (and
             * with it every tolerance) infinite. */
            if (!(fabs(q[0]) <= SC_COORD_MAX && fabs(q[1]) <= SC_COORD_MAX && fabs(q[2]) <= SC_COORD_MAX))
                continue;
            for (int k = 0; k < 3; ++k)
                lo[k] = fmin(lo[k], q[k]), hi[k] = fmax(hi[k], q[k]);
        }
    }
    f->err = keep;
    double d = 0;
    for (int k = 0; k < 3; ++k) {
        centre[k] = hi[k] >= lo[k] ? 0.5 * (lo[k] + hi[k]) : 0;
        if (hi[k] >= lo[k])
            d += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    }
    return sqrt(d);
}

static int independent_face(int type)
{
    return type == 186 || type == 514 || type == 510 || type == 144 || type == 143 || type == 408 ||
           iges_is_surface(type);
}

/* Entity types that describe faces or solids in IGES 5.3 but are not imported: surfaces and
 * B-reps beyond iges_is_surface, CSG primitives and trees (150-184), solid instances (430). A
 * file using them loads without them and says so. */
static int unsupported_geometry(int type)
{
    return (type >= 150 && type <= 184) || type == 430 ||
           (type >= 190 && type <= 199 && !iges_is_surface(type));
}

/* Faces the entity would have given when it is skipped as a whole (shells: unknown, 0). */
static int faces_of(int type)
{
    return type == 510 || type == 144 || type == 143 || iges_is_surface(type);
}

/* Imports independent entity i (not used by another) with its faces; a failure becomes a skip
 * record unless strict. Entities that add no faces are passed over. */
static sc_status import_entity(iges_file *f, int i, sc_model *out)
{
    int t = f->ent[i].type;
    sc_status st;
    if (unsupported_geometry(t))
        st = iges_fail(f, i, SC_ERR_UNSUPPORTED, "entity type %d is not supported", t);
    else if (!independent_face(t))
        return SC_OK;
    else if (t == 186 || t == 514)
        st = iges_shell_build(f, i, out);
    else if (t == 408)
        st = iges_subfigure_build(f, i, out);
    else
        st = iges_face_build(f, i, 0, out);
    return iges_skip(f, i, st, faces_of(t), out);
}

/* The name of group idx: that of a 406 form 15 (name property) among its property pointers
 * (after the N members: NV back pointers, then NP property pointers, §2.2.4.5.2), else its
 * directory label. Best effort: a group whose extra pointers do not parse keeps its label. */
static void group_name(iges_file *f, int idx, int n, char *name, size_t cap)
{
    snprintf(name, cap, "%s", f->ent[idx].label);
    sc_error *keep = f->err;
    f->err = NULL;
    int nv, np, np_at = n + 3, total = iges_n_params(f, idx);
    if (n + 2 <= total && iges_int(f, idx, n + 2, &nv) == SC_OK && nv >= 0 && nv <= total &&
        (np_at += nv) <= total && iges_int(f, idx, np_at, &np) == SC_OK && np >= 0 && np <= total)
        for (int k = 0; k < np && np_at + 1 + k <= total; ++k) {
            int p;
            if (iges_ptr(f, idx, np_at + 1 + k, &p) == SC_OK && p >= 0 && f->ent[p].type == 406 &&
                f->ent[p].form == 15 && iges_params(f, p) == SC_OK &&
                iges_string(f, p, 2, name, cap) == SC_OK)
                break;
        }
    f->err = keep;
}

/* 402 groups (§4.110, forms 1, 7, 14, 15: N, then the member pointers) become named instances
 * of the model (sc_model_instance with the identity placement): their independent members are
 * imported first, in member order, so that a group's faces are one range of the model. A
 * member of two groups belongs to the first; members owned by a shell or subfigure are
 * imported with their owner. */
static sc_status import_groups(iges_file *f, sc_model *out)
{
    for (int g = 0; g < f->n_ent; ++g) {
        int form = f->ent[g].form, n;
        if (f->ent[g].type != 402 || (form != 1 && form != 7 && form != 14 && form != 15))
            continue;
        sc_status st = iges_params(f, g);
        if (st == SC_OK && (st = iges_int(f, g, 1, &n)) == SC_OK && (n < 0 || n > iges_n_params(f, g) - 1))
            st = iges_fail(f, g, SC_ERR_PARSE, "group with %d members but %d parameters", n,
                           iges_n_params(f, g));
        if (st != SC_OK) {
            if ((st = iges_skip(f, g, st, 0, out)) != SC_OK)
                return st;
            continue;
        }
        int first = out->n_faces;
        for (int j = 0; j < n; ++j) {
            int e;
            if ((st = iges_ptr(f, g, 2 + j, &e)) != SC_OK) {
                if ((st = iges_skip(f, g, st, 0, out)) != SC_OK)
                    return st;
                break;
            }
            if (e < 0 || f->ent[e].used)
                continue;
            f->ent[e].used = 1; /* imported here, not again on its own */
            if ((st = import_entity(f, e, out)) != SC_OK)
                return st;
        }
        if (out->n_faces > first) {
            sc_model_instance inst = {.first_face = first, .n_faces = out->n_faces - first, .parent = -1};
            iges_matrix_identity(inst.transform);
            group_name(f, g, n, inst.name, sizeof inst.name);
            if (sc_model_add_instance(out, &inst) < 0)
                return iges_fail(f, g, SC_ERR_NOMEM, "out of memory");
        }
    }
    return SC_OK;
}

sc_status sc_iges_read(const char *path, const sc_iges_options *opt, sc_model *out, sc_error *err)
{
    sc_model_init(out);
    if (!path)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_iges_read: no path");
    snprintf(out->source, sizeof out->source, "%s", path);
    /* Retried fits leave messages behind; a successful import leaves err as it was. Skips
     * need the reason of each failure, so there is always an error record. */
    sc_error saved = err ? *err : (sc_error){0}, local = {0};
    if (!err)
        err = &local;
    iges_file f;
    sc_status st = iges_file_open(&f, path, err);
    if (st != SC_OK)
        return st;
    f.strict = opt && opt->strict;
    sc_iges_stats stats = {.entities = f.n_ent, .max_deviation_entity = -1};
    f.stats = opt && opt->stats ? &stats : NULL;
    double size = estimate_size(&f, f.centre);
    f.size = size > 0 ? size : 1.0;
    if (opt && opt->trim_tolerance != 0 &&
        !(opt->trim_tolerance > 0 && opt->trim_tolerance <= SC_COORD_MAX)) {
        iges_file_close(&f);
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1,
                            "trim tolerance %g is not a positive finite length", opt->trim_tolerance);
    }
    f.tol = opt && opt->trim_tolerance > 0 ? opt->trim_tolerance : 1e-6 * (size > 0 ? size : 1.0);
    stats.tolerance = f.tol;
    out->unit_mm = f.unit_mm;
    for (int i = 0; i < f.n_ent; ++i)
        iges_mark_used(&f, i, 0);
    st = import_groups(&f, out);
    for (int i = 0; st == SC_OK && i < f.n_ent; ++i)
        if (!f.ent[i].used)
            st = import_entity(&f, i, out);
    stats.faces = out->n_faces;
    stats.bridged_gaps = f.n_bridged;
    if (opt && opt->stats)
        *opt->stats = stats;
    iges_file_close(&f);
    if (st == SC_OK)
        *err = saved;
    return st;
}
