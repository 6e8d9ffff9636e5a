/* splinecast volume info FILE [--json]
 * splinecast volume add-field IN OUT --name NAME --expr EXPR [--binary]
 * Volume models in G+Smo XML (.xml) or VTK Bézier hexahedra (.vtu), chosen by extension. */
#include "apps_cmd.h"

#include "io/gismo_xml.h"
#include "io/vtu.h"
#include "model/volume.h"
#include "volume/expr.h"
#include "volume/field_fit.h"

#include <cjson/cJSON.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast volume info FILE [--json]\n"
               "       splinecast volume add-field IN OUT --name NAME --expr EXPR [--binary]\n"
               "FILE, IN, OUT: .xml (G+Smo) or .vtu (VTK Bezier hexahedra).\n"
               "EXPR: over x y z (position) and u v w (patch parameters), e.g. \"sqrt(x^2+y^2)*exp(-z)\";\n"
               "      + - * / ^ ( ) sin cos tan exp log sqrt abs min max pow atan2 pi.\n"
               "add-field interpolates EXPR at the Greville points of every patch's basis;\n"
               "--binary writes a .vtu with base64 data arrays.\n");
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), k = strlen(ext);
    return n >= k && !strcasecmp(path + n - k, ext);
}

static int report(const sc_error *err)
{
    char buf[1024];
    sc_error_format(err, buf, sizeof buf);
    fprintf(stderr, "splinecast volume: %s\n", buf);
    return 1;
}

static sc_status load(const char *path, sc_volume_model **m, sc_error *err)
{
    if (has_ext(path, ".vtu"))
        return sc_vtu_read(path, m, err);
    if (has_ext(path, ".xml"))
        return sc_gismo_xml_read(path, m, err);
    *m = NULL;
    snprintf(err->file, sizeof err->file, "%s", path);
    snprintf(err->message, sizeof err->message, "unknown extension (expected .xml or .vtu)");
    err->entity = -1, err->line = 0;
    return err->status = SC_ERR_UNSUPPORTED;
}

typedef struct range {
    int dim, patches;
    double lo, hi;   /* control-value bounds: contain every value (convex hull, thesis §4.4) */
    double slo, shi; /* sampled on a 5^3 grid per Bézier cell: values actually taken */
} range;

/* Range of a scalar field, or of the magnitude of a vector field. */
static void field_range(const sc_volume_model *m, const char *name, range *r)
{
    *r = (range){.lo = INFINITY, .hi = -INFINITY, .slo = INFINITY, .shi = -INFINITY};
    for (int i = 0; i < m->n_fields; ++i) {
        const sc_volume_field *f = &m->fields[i];
        if (strcmp(f->name, name))
            continue;
        ++r->patches, r->dim = f->f.dim;
        sc_nurbs_volume s;
        if (sc_volume_field_reduce(&f->f, f->f.dim == 1 ? 0 : SC_VOLUME_REDUCE_MAGNITUDE, &s, NULL) ==
            SC_OK) {
            for (int k = 0; k < s.n[0] * s.n[1] * s.n[2]; ++k)
                r->lo = fmin(r->lo, s.ctrl[k]), r->hi = fmax(r->hi, s.ctrl[k]);
            sc_nurbs_volume_free(&s);
        }
        /* Samples at 5 points per knot span and direction, spans included at both ends. */
        const sc_nurbs_volume *v = &f->f;
        int idx[3];
        for (idx[2] = v->degree[2]; idx[2] < v->n[2]; ++idx[2])
            for (idx[1] = v->degree[1]; idx[1] < v->n[1]; ++idx[1])
                for (idx[0] = v->degree[0]; idx[0] < v->n[0]; ++idx[0]) {
                    int empty = 0;
                    for (int d = 0; d < 3; ++d)
                        empty |= !(v->knots[d][idx[d] + 1] > v->knots[d][idx[d]]);
                    if (empty)
                        continue;
                    for (int c = 0; c < 125; ++c) {
                        double uvw[3], val[SC_MAX_DIM], mag = 0;
                        int t[3] = {c % 5, c / 5 % 5, c / 25};
                        for (int d = 0; d < 3; ++d) {
                            double a = v->knots[d][idx[d]], b = v->knots[d][idx[d] + 1];
                            uvw[d] = a + (b - a) * t[d] / 4.0;
                        }
                        sc_nurbs_volume_eval(v, uvw, val);
                        for (int q = 0; q < v->dim; ++q)
                            mag += val[q] * val[q];
                        mag = v->dim == 1 ? val[0] : sqrt(mag);
                        r->slo = fmin(r->slo, mag), r->shi = fmax(r->shi, mag);
                    }
                }
    }
}

static long patch_cells(const sc_nurbs_volume *g)
{
    return (long)sc_volume_span_count(g, 0) * sc_volume_span_count(g, 1) * sc_volume_span_count(g, 2);
}

static int info_json(const char *path, const sc_volume_model *m)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "file", path);
    cJSON_AddNumberToObject(root, "patches", m->n_patches);
    cJSON_AddNumberToObject(root, "cells", (double)sc_volume_model_cell_count(m));
    cJSON_AddNumberToObject(root, "interfaces", m->n_interfaces);
    cJSON_AddNumberToObject(root, "boundary_sides", m->n_boundary);
    cJSON *arr = cJSON_AddArrayToObject(root, "patch_list");
    for (int p = 0; p < m->n_patches; ++p) {
        const sc_nurbs_volume *g = &m->patches[p].geom;
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "id", m->patches[p].id);
        cJSON_AddItemToObject(o, "degrees", cJSON_CreateIntArray(g->degree, 3));
        cJSON_AddItemToObject(o, "control_points", cJSON_CreateIntArray(g->n, 3));
        cJSON_AddNumberToObject(o, "cells", (double)patch_cells(g));
        cJSON_AddBoolToObject(o, "rational", m->patches[p].rational);
        cJSON_AddItemToArray(arr, o);
    }
    cJSON *fields = cJSON_AddArrayToObject(root, "fields");
    const char *names[256];
    int nn = sc_volume_model_field_names(m, names, 256);
    for (int i = 0; i < nn && i < 256; ++i) {
        range r;
        field_range(m, names[i], &r);
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", names[i]);
        cJSON_AddNumberToObject(o, "components", r.dim);
        cJSON_AddNumberToObject(o, "patches", r.patches);
        cJSON_AddStringToObject(o, "range_of", r.dim == 1 ? "value" : "magnitude");
        cJSON_AddNumberToObject(o, "min", r.slo);
        cJSON_AddNumberToObject(o, "max", r.shi);
        cJSON_AddNumberToObject(o, "bound_min", r.lo);
        cJSON_AddNumberToObject(o, "bound_max", r.hi);
        cJSON_AddItemToArray(fields, o);
    }
    cJSON *notes = cJSON_AddArrayToObject(root, "notes");
    for (int i = 0; i < m->n_notes; ++i)
        cJSON_AddItemToArray(notes, cJSON_CreateString(m->notes[i]));
    char *s = cJSON_Print(root);
    int ok = s && puts(s) >= 0;
    cJSON_free(s);
    cJSON_Delete(root);
    return ok ? 0 : 1;
}

static int info_text(const char *path, const sc_volume_model *m)
{
    printf("%s: %d patches, %ld Bezier cells, %d interfaces, %d boundary sides\n", path, m->n_patches,
           sc_volume_model_cell_count(m), m->n_interfaces, m->n_boundary);
    printf("%6s %6s %10s %14s %6s %s\n", "patch", "id", "degrees", "ctrl points", "cells", "rational");
    for (int p = 0; p < m->n_patches; ++p) {
        const sc_nurbs_volume *g = &m->patches[p].geom;
        char deg[32], n[48];
        snprintf(deg, sizeof deg, "%dx%dx%d", g->degree[0], g->degree[1], g->degree[2]);
        snprintf(n, sizeof n, "%dx%dx%d", g->n[0], g->n[1], g->n[2]);
        printf("%6d %6d %10s %14s %6ld %s\n", p, m->patches[p].id, deg, n, patch_cells(g),
               m->patches[p].rational ? "yes" : "no");
    }
    const char *names[256];
    int nn = sc_volume_model_field_names(m, names, 256);
    for (int i = 0; i < nn && i < 256; ++i) {
        range r;
        field_range(m, names[i], &r);
        printf(
            "field '%s': %d component%s on %d patch%s, %s min %.9g max %.9g (sampled), bounds [%.9g, %.9g]\n",
            names[i], r.dim, r.dim == 1 ? "" : "s", r.patches, r.patches == 1 ? "" : "es",
            r.dim == 1 ? "value" : "magnitude", r.slo, r.shi, r.lo, r.hi);
    }
    for (int i = 0; i < m->n_notes; ++i)
        printf("note: %s\n", m->notes[i]);
    return 0;
}

static int cmd_info(int argc, char **argv)
{
    const char *path = NULL;
    int json = 0;
    for (int i = 2; i < argc; ++i) {
        if (!strcmp(argv[i], "--json"))
            json = 1;
        else if (!path && argv[i][0] != '-')
            path = argv[i];
        else
            return usage(stderr), 2;
    }
    if (!path)
        return usage(stderr), 2;
    sc_error err = {0};
    sc_volume_model *m;
    if (load(path, &m, &err) != SC_OK)
        return report(&err);
    int rc = json ? info_json(path, m) : info_text(path, m);
    sc_volume_model_destroy(m);
    return rc;
}

static int cmd_add_field(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *name = NULL, *expr = NULL;
    int binary = 0;
    for (int i = 2; i < argc; ++i) {
        if (!strcmp(argv[i], "--name") && i + 1 < argc)
            name = argv[++i];
        else if (!strcmp(argv[i], "--expr") && i + 1 < argc)
            expr = argv[++i];
        else if (!strcmp(argv[i], "--binary"))
            binary = 1;
        else if (argv[i][0] != '-' && !in)
            in = argv[i];
        else if (argv[i][0] != '-' && !out)
            out = argv[i];
        else
            return usage(stderr), 2;
    }
    if (!in || !out || !name || !expr)
        return usage(stderr), 2;
    sc_error err = {0};
    sc_expr *e;
    if (sc_expr_parse(expr, &e, &err) != SC_OK) {
        fprintf(stderr, "splinecast volume: --expr: %s\n  %s\n  %*s^\n", err.message, expr, err.entity - 1,
                "");
        return 1;
    }
    sc_volume_model *m;
    if (load(in, &m, &err) != SC_OK) {
        sc_expr_destroy(e);
        return report(&err);
    }
    int rc = 0;
    for (int p = 0; p < m->n_patches && !rc; ++p) {
        sc_nurbs_volume f;
        if (sc_field_fit_expr(&m->patches[p].geom, e, &f, &err) != SC_OK ||
            sc_volume_model_add_field(m, name, p, &f, &err) != SC_OK) {
            char msg[sizeof err.message];
            snprintf(msg, sizeof msg, "patch %d (id %d): %s", p, m->patches[p].id, err.message);
            memcpy(err.message, msg, sizeof msg);
            snprintf(err.file, sizeof err.file, "%s", in);
            err.entity = p;
            rc = report(&err);
        }
        sc_nurbs_volume_free(&f);
    }
    sc_expr_destroy(e);
    if (!rc) {
        sc_status st;
        if (has_ext(out, ".vtu"))
            st = sc_vtu_write(out, m, &(sc_vtu_desc){.binary = binary}, &err);
        else if (has_ext(out, ".xml"))
            st = sc_gismo_xml_write(out, m, &err);
        else
            st = SC_ERR_UNSUPPORTED,
            snprintf(err.message, sizeof err.message, "%s: unknown extension (expected .xml or .vtu)", out);
        rc = st == SC_OK ? 0 : report(&err);
    }
    sc_volume_model_destroy(m);
    return rc;
}

int sc_cmd_volume(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")))
        return usage(stdout), 0;
    if (argc >= 2 && !strcmp(argv[1], "info"))
        return cmd_info(argc, argv);
    if (argc >= 2 && !strcmp(argv[1], "add-field"))
        return cmd_add_field(argc, argv);
    usage(stderr);
    return 2;
}
