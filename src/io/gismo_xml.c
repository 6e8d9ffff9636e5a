#include "io/gismo_xml.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/xml_error.h"
#include "io/xml_escape.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct reader {
    const char *file;
    sc_volume_model *m;
    sc_error *err;
} reader;

/* Puts file/line/entity on an error some lower layer (model, nurbs) already filled in. */
static sc_status locate(reader *r, int line, int entity)
{
    snprintf(r->err->file, sizeof r->err->file, "%s", r->file);
    r->err->line = line;
    r->err->entity = entity;
    return r->err->status;
}

static int is_elem(const xmlNode *n, const char *name)
{
    return n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name);
}

static xmlNode *first_child(const xmlNode *n, const char *name)
{
    for (xmlNode *c = n->children; c; c = c->next)
        if (is_elem(c, name))
            return c;
    return NULL;
}

/* Attribute as a malloc'ed string (caller frees with xmlFree), NULL if absent. */
static char *attr(const xmlNode *n, const char *name)
{
    return (char *)xmlGetProp(n, (const xmlChar *)name);
}

static int line_of(const xmlNode *n)
{
    return (int)xmlGetLineNo(n);
}

/* Integer attribute; returns 0 if absent (then *v untouched), 1 if read, -1 if not an integer. */
static int int_attr(const xmlNode *n, const char *name, int *v)
{
    char *s = attr(n, name);
    if (!s)
        return 0;
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    while (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r')
        ++end;
    int ok = end != s && !*end && errno == 0 && x >= -1000000000L && x <= 1000000000L;
    xmlFree(s);
    if (!ok)
        return -1;
    *v = (int)x;
    return 1;
}

/* Parses the whitespace-separated numbers of an element's text. Non-numbers and non-finite values
 * are errors at their own line (the node's line plus the newlines before the token). `what`
 * names the element and the patch in the message. */
static sc_status read_numbers(reader *r, const xmlNode *node, int entity, const char *what, int tuple,
                              double **out, size_t *count)
{
    *out = NULL, *count = 0;
    char *text = (char *)xmlNodeGetContent(node);
    if (!text)
        return sc_error_set(r->err, SC_ERR_NOMEM, r->file, line_of(node), entity, "%s: out of memory", what);
    size_t cap = 0;
    int line = line_of(node);
    sc_status st = SC_OK;
    for (char *p = text; *p;) {
        if (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
            line += *p == '\n';
            ++p;
            continue;
        }
        char *end;
        double v = strtod(p, &end);
        if (end == p || (*end && !strchr(" \t\r\n", *end))) {
            char tok[32];
            size_t k = 0;
            while (p[k] && !strchr(" \t\r\n", p[k]) && k + 1 < sizeof tok)
                tok[k] = p[k], ++k;
            tok[k] = '\0';
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, entity,
                              "%s: value %zu '%s' is not a number", what, *count, tok);
            break;
        }
        if (!isfinite(v)) {
            char elem[64] = "";
            if (tuple > 0)
                snprintf(elem, sizeof elem, " (control point %zu, component %d)", *count / (size_t)tuple,
                         (int)(*count % (size_t)tuple));
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, entity,
                              "%s: value %zu%s is not finite (%g)", what, *count, elem, v);
            break;
        }
        if (sc_grow((void **)out, &cap, *count + 1, sizeof **out)) {
            st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, entity, "%s: out of memory", what);
            break;
        }
        (*out)[(*count)++] = v;
        p = end;
    }
    xmlFree(text);
    if (st != SC_OK) {
        free(*out);
        *out = NULL, *count = 0;
    }
    return st;
}

/* Integers of an element's text, same rules (used for patches, interfaces, boundary). */
static sc_status read_ints(reader *r, const xmlNode *node, const char *what, int **out, size_t *count)
{
    double *v;
    sc_status st = read_numbers(r, node, -1, what, 0, &v, count);
    if (st != SC_OK)
        return st;
    *out = sc_calloc(*count ? *count : 1, sizeof **out);
    if (!*out) {
        free(v);
        return sc_error_set(r->err, SC_ERR_NOMEM, r->file, line_of(node), -1, "%s: out of memory", what);
    }
    for (size_t i = 0; i < *count; ++i) {
        if (v[i] != floor(v[i]) || fabs(v[i]) > 1e9) {
            /* The message needs the value: read it before the array is freed. */
            const double bad = v[i];
            free(v), free(*out);
            *out = NULL, *count = 0;
            return sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(node), -1,
                                "%s: value %zu (%g) is not an integer", what, i, bad);
        }
        (*out)[i] = (int)v[i];
    }
    free(v);
    return SC_OK;
}

/* Reads <Basis type="TensorBSplineBasis3"> into the degrees/knots of vol (allocating it with the
 * given dim). */
static sc_status read_tensor_basis(reader *r, const xmlNode *basis, int entity, const char *who, int dim,
                                   sc_nurbs_volume *vol)
{
    double *knots[3] = {NULL, NULL, NULL};
    size_t nk[3] = {0, 0, 0};
    int degree[3] = {0, 0, 0}, n[3], seen = 0;
    sc_status st = SC_OK;
    const xmlNode *kv_node[3] = {NULL, NULL, NULL};
    for (xmlNode *c = basis->children; c && st == SC_OK; c = c->next) {
        if (!is_elem(c, "Basis"))
            continue;
        char *type = attr(c, "type");
        int is_bs = type && !strcmp(type, "BSplineBasis");
        if (type)
            xmlFree(type);
        if (!is_bs) {
            st = sc_error_set(r->err, SC_ERR_UNSUPPORTED, r->file, line_of(c), entity,
                              "%s: component basis is not a BSplineBasis", who);
            break;
        }
        int index = seen;
        if (int_attr(c, "index", &index) < 0 || index < 0 || index > 2 || kv_node[index]) {
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(c), entity,
                              "%s: bad or repeated BSplineBasis index", who);
            break;
        }
        xmlNode *kv = first_child(c, "KnotVector");
        if (!kv) {
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(c), entity,
                              "%s: BSplineBasis %d has no "
                              "KnotVector",
                              who, index);
            break;
        }
        int deg = -1;
        if (int_attr(kv, "degree", &deg) != 1 || deg < 1 || deg > SC_MAX_DEGREE) {
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(kv), entity,
                              "%s: KnotVector %d needs a degree in 1..%d", who, index, SC_MAX_DEGREE);
            break;
        }
        char what[96];
        snprintf(what, sizeof what, "%s: KnotVector %d", who, index);
        st = read_numbers(r, kv, entity, what, 0, &knots[index], &nk[index]);
        degree[index] = deg, kv_node[index] = kv;
        ++seen;
    }
    if (st == SC_OK && seen != 3)
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(basis), entity,
                          "%s: TensorBSplineBasis3 has %d BSplineBasis children, needs 3", who, seen);
    for (int d = 0; d < 3 && st == SC_OK; ++d) {
        n[d] = (int)nk[d] - degree[d] - 1;
        if (n[d] <= degree[d])
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(kv_node[d]), entity,
                              "%s: KnotVector %d has %zu knots, too few for degree %d", who, d, nk[d],
                              degree[d]);
    }
    if (st == SC_OK && sc_nurbs_volume_init(vol, degree, n, dim) != SC_OK)
        st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line_of(basis), entity, "%s: cannot allocate volume",
                          who);
    for (int d = 0; d < 3 && st == SC_OK; ++d)
        memcpy(vol->knots[d], knots[d], sizeof(double) * nk[d]);
    for (int d = 0; d < 3; ++d)
        free(knots[d]);
    return st;
}

/* One <Geometry> of type TensorBSpline3 or TensorNurbs3 into vol (dim from geoDim). */
static sc_status read_geometry(reader *r, const xmlNode *g, int rational, int entity, const char *who,
                               sc_nurbs_volume *vol)
{
    memset(vol, 0, sizeof *vol);
    const xmlNode *basis = first_child(g, "Basis");
    const xmlNode *wnode = NULL;
    if (basis && rational) {
        wnode = first_child(basis, "weights");
        basis = first_child(basis, "Basis");
    }
    if (!basis)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), entity, "%s: no %s", who,
                            rational ? "TensorNurbsBasis3 with an inner TensorBSplineBasis3" : "Basis");
    if (rational && !wnode)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), entity,
                            "%s: TensorNurbs3 without <weights>", who);
    xmlNode *coefs = first_child(g, "coefs");
    if (!coefs)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), entity, "%s: no <coefs>", who);
    int dim = 0;
    if (int_attr(coefs, "geoDim", &dim) != 1 || dim < 1 || dim > SC_MAX_DIM)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(coefs), entity,
                            "%s: <coefs> needs geoDim in 1..%d", who, SC_MAX_DIM);
    sc_status st = read_tensor_basis(r, basis, entity, who, dim, vol);
    if (st != SC_OK)
        return st;
    size_t npts = (size_t)vol->n[0] * (size_t)vol->n[1] * (size_t)vol->n[2], count;
    double *v = NULL;
    char what[96];
    snprintf(what, sizeof what, "%s: coefs", who);
    st = read_numbers(r, coefs, entity, what, dim, &v, &count);
    if (st == SC_OK && count != npts * (size_t)dim)
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(coefs), entity,
                          "%s: coefs has %zu values, the basis needs %d x %d x %d control points x %d = %zu",
                          who, count, vol->n[0], vol->n[1], vol->n[2], dim, npts * (size_t)dim);
    if (st == SC_OK)
        memcpy(vol->ctrl, v, sizeof(double) * count);
    free(v), v = NULL;
    if (st == SC_OK && wnode) {
        snprintf(what, sizeof what, "%s: weights", who);
        st = read_numbers(r, wnode, entity, what, 0, &v, &count);
        if (st == SC_OK && count != npts)
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(wnode), entity,
                              "%s: %zu weights for %zu control points", who, count, npts);
        for (size_t i = 0; st == SC_OK && i < npts; ++i)
            if (!(v[i] > 0))
                st = sc_error_set(r->err, SC_ERR_INVALID, r->file, line_of(wnode), entity,
                                  "%s: weight of control point %zu is %g (must be > 0)", who, i, v[i]);
        if (st == SC_OK)
            memcpy(vol->weights, v, sizeof(double) * npts);
        free(v);
    }
    if (st == SC_OK && sc_nurbs_volume_validate(vol, r->err) != SC_OK) {
        sc_error_prefix(r->err, "%s", who);
        st = locate(r, line_of(g), entity);
    }
    if (st != SC_OK)
        sc_nurbs_volume_free(vol);
    return st;
}

static int volume_type(const char *type, int *rational)
{
    if (type && !strcmp(type, "TensorBSpline3"))
        return *rational = 0, 1;
    if (type && !strcmp(type, "TensorNurbs3"))
        return *rational = 1, 1;
    return 0;
}

static int patch_index_of_id(const sc_volume_model *m, int id)
{
    for (int i = 0; i < m->n_patches; ++i)
        if (m->patches[i].id == id)
            return i;
    return -1;
}

/* Pass 1 (patches) or pass 2 (fields) over one <Geometry>. */
static sc_status read_geometry_node(reader *r, const xmlNode *g, int pass)
{
    char *type = attr(g, "type"), *field = attr(g, "field");
    int rational = 0, id = -1, fpatch = -1;
    sc_status st = SC_OK;
    if (!volume_type(type, &rational)) {
        if (pass == 1 && sc_volume_model_add_note(r->m,
                                                  "%s:%d: skipped <Geometry type=\"%s\">: not a trivariate "
                                                  "volume",
                                                  r->file, line_of(g), type ? type : "?") != SC_OK)
            st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line_of(g), -1, "out of memory");
        goto done;
    }
    if ((pass == 1) != (field == NULL))
        goto done;
    if (int_attr(g, "id", &id) < 0) {
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), -1, "<Geometry> id is not an integer");
        goto done;
    }
    if (pass == 1) {
        char who[64];
        snprintf(who, sizeof who, "patch id %d", id < 0 ? r->m->n_patches : id);
        if (id >= 0 && patch_index_of_id(r->m, id) >= 0) {
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), r->m->n_patches,
                              "%s is defined twice", who);
            goto done;
        }
        sc_nurbs_volume vol;
        st = read_geometry(r, g, rational, r->m->n_patches, who, &vol);
        if (st == SC_OK && vol.dim != 3)
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), r->m->n_patches,
                              "%s: geoDim %d is not a 3D volume (a field needs field=\"NAME\" patch=\"ID\")",
                              who, vol.dim);
        if (st == SC_OK && sc_volume_model_add_patch(r->m, &vol, id, rational, NULL, r->err) != SC_OK) {
            sc_error_prefix(r->err, "%s", who);
            st = locate(r, line_of(g), r->m->n_patches);
        }
        if (vol.ctrl)
            sc_nurbs_volume_free(&vol);
        goto done;
    }
    if (int_attr(g, "patch", &fpatch) != 1) {
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), -1,
                          "field '%s': needs an integer patch=\"ID\" attribute", field);
        goto done;
    }
    int p = patch_index_of_id(r->m, fpatch);
    if (p < 0) {
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), -1, "field '%s': no patch with id %d",
                          field, fpatch);
        goto done;
    }
    if (sc_volume_model_find_field(r->m, field, p) >= 0) {
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), p,
                          "patch id %d: field '%s' defined twice", fpatch, field);
        goto done;
    }
    char who[160];
    snprintf(who, sizeof who, "patch id %d, field '%s'", fpatch, field);
    sc_nurbs_volume vol;
    st = read_geometry(r, g, rational, p, who, &vol);
    if (st == SC_OK && !rational && r->m->patches[p].rational)
        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(g), p,
                          "%s: the patch is rational, so the field must be TensorNurbs3 with its weights",
                          who);
    if (st == SC_OK && sc_volume_model_add_field(r->m, field, p, &vol, r->err) != SC_OK)
        st = locate(r, line_of(g), p);
    if (vol.ctrl)
        sc_nurbs_volume_free(&vol);
done:
    if (type)
        xmlFree(type);
    if (field)
        xmlFree(field);
    return st;
}

static sc_status read_multipatch(reader *r, const xmlNode *mp)
{
    int par_dim = 3;
    if (int_attr(mp, "parDim", &par_dim) < 0 || par_dim != 3) {
        if (sc_volume_model_add_note(r->m, "%s:%d: skipped <MultiPatch parDim=%d>: not a volume topology",
                                     r->file, line_of(mp), par_dim) != SC_OK)
            return sc_error_set(r->err, SC_ERR_NOMEM, r->file, line_of(mp), -1, "out of memory");
        return SC_OK;
    }
    r->m->has_topology = 1;
    int tid = -1;
    if (int_attr(mp, "id", &tid) == 1)
        r->m->topology_id = tid;
    sc_status st = SC_OK;
    for (xmlNode *c = mp->children; c && st == SC_OK; c = c->next) {
        int *v = NULL;
        size_t n = 0;
        if (is_elem(c, "patches")) {
            st = read_ints(r, c, "MultiPatch patches", &v, &n);
            char *type = st == SC_OK ? attr(c, "type") : NULL;
            int range = type && !strcmp(type, "id_range");
            if (type)
                xmlFree(type);
            if (st == SC_OK && range && n != 2)
                st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(c), -1,
                                  "MultiPatch patches id_range needs two ids, has %zu", n);
            long lo = st == SC_OK && range ? v[0] : 0, hi = st == SC_OK && range ? v[1] : (long)n - 1;
            if (st == SC_OK && hi - lo + 1 > r->m->n_patches)
                st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(c), -1,
                                  "MultiPatch lists %ld patch ids, the file has %d volumes", hi - lo + 1,
                                  r->m->n_patches);
            for (long i = lo; st == SC_OK && i <= hi; ++i) {
                int id = range ? (int)i : v[i];
                if (patch_index_of_id(r->m, id) < 0)
                    st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line_of(c), -1,
                                      "MultiPatch lists patch id %d, which is not a volume in this file", id);
            }
        } else if (is_elem(c, "interfaces") || is_elem(c, "boundary")) {
            int iface = is_elem(c, "interfaces");
            char *text = (char *)xmlNodeGetContent(c);
            if (!text)
                return sc_error_set(r->err, SC_ERR_NOMEM, r->file, line_of(c), -1, "out of memory");
            /* Interfaces are one record per line (p1 s1 p2 s2 orientation...), the record length
             * varying between G+Smo versions; boundary entries are (patch, side) pairs. */
            int line = line_of(c);
            int pair[2], npair = 0; /* a boundary pair may be split across lines */
            for (char *s = text; st == SC_OK && s;) {
                char *nl = strchr(s, '\n');
                if (nl)
                    *nl = '\0';
                int vals[4 + SC_VOLUME_IFACE_EXTRA + 1], k = 0;
                char *p = s, *end;
                for (;;) {
                    while (*p == ' ' || *p == '\t' || *p == '\r')
                        ++p;
                    if (!*p)
                        break;
                    long x = strtol(p, &end, 10);
                    if (end == p || (*end && !strchr(" \t\r", *end))) {
                        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                          "%s: '%.20s' is not an integer", iface ? "interfaces" : "boundary",
                                          p);
                        break;
                    }
                    if (iface && k == (int)(sizeof vals / sizeof vals[0])) {
                        st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                          "interfaces: more than %d values in one record",
                                          (int)(sizeof vals / sizeof vals[0]) - 1);
                        break;
                    }
                    int xi = (x > 1000000000L || x < -1000000000L) ? -1 : (int)x;
                    if (!iface) {
                        pair[npair++] = xi;
                        if (npair == 2) {
                            int pi = patch_index_of_id(r->m, pair[0]);
                            if (pi < 0)
                                st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                                  "boundary: no patch with id %d", pair[0]);
                            else if (sc_volume_model_add_boundary(r->m, pi, pair[1], r->err) != SC_OK) {
                                sc_error_prefix(r->err, "boundary: patch id %d", pair[0]);
                                st = locate(r, line, pi);
                            }
                            npair = 0;
                        }
                        if (st != SC_OK)
                            break;
                    } else {
                        vals[k++] = xi;
                    }
                    p = end;
                }
                if (st == SC_OK && iface && k > 0) {
                    sc_volume_interface rec = {.n_extra = k - 4};
                    for (int e = 0; e < 2 && k >= 4; ++e) {
                        rec.patch[e] = patch_index_of_id(r->m, vals[2 * e]);
                        rec.side[e] = vals[2 * e + 1];
                        if (rec.patch[e] < 0)
                            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                              "interfaces: no patch with id %d", vals[2 * e]);
                    }
                    if (k < 4)
                        st = sc_error_set(
                            r->err, SC_ERR_PARSE, r->file, line, -1,
                            "interfaces: record has %d values, needs patch side patch side [...]", k);
                    for (int e = 4; e < k && st == SC_OK; ++e)
                        rec.extra[e - 4] = vals[e];
                    if (st == SC_OK && sc_volume_model_add_interface(r->m, &rec, r->err) != SC_OK) {
                        sc_error_prefix(r->err, "interfaces");
                        st = locate(r, line, rec.patch[0]);
                    }
                }
                if (st == SC_OK && !iface && npair == 1 && !nl)
                    st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                      "boundary: odd number of values (patch side pairs expected)");
                if (!nl)
                    break;
                *nl = '\n';
                s = nl + 1;
                ++line;
            }
            xmlFree(text);
        }
        free(v);
    }
    return st;
}

static sc_status read_doc(xmlDoc *doc, const char *name, sc_volume_model **out, sc_error *err)
{
    /* The reader decorates errors of lower layers in place, so it always needs a record. */
    sc_error local = {0};
    if (!err)
        err = &local;
    sc_status st = sc_volume_model_create(out, err);
    if (st != SC_OK)
        return st;
    reader r = {.file = name, .m = *out, .err = err};
    xmlNode *root = xmlDocGetRootElement(doc);
    for (int pass = 1; pass <= 3 && st == SC_OK; ++pass)
        for (xmlNode *c = root ? root->children : NULL; c && st == SC_OK; c = c->next) {
            if (pass < 3 && is_elem(c, "Geometry"))
                st = read_geometry_node(&r, c, pass);
            else if (pass == 3 && is_elem(c, "MultiPatch"))
                st = read_multipatch(&r, c);
        }
    if (st == SC_OK && r.m->n_patches == 0)
        st = sc_error_set(
            err, SC_ERR_UNSUPPORTED, name, root ? line_of(root) : 0, -1,
            "no trivariate geometry (TensorBSpline3 or TensorNurbs3) in this file: not a volume%s%s",
            r.m->n_notes ? "; " : "", r.m->n_notes ? strchr(r.m->notes[0], ' ') + 1 : "");
    if (st != SC_OK) {
        sc_volume_model_destroy(*out);
        *out = NULL;
    }
    return st;
}

static sc_status parse_with(xmlParserCtxt *ctx, xmlDoc *doc, const char *name, sc_volume_model **out,
                            sc_error *err)
{
    *out = NULL;
    if (!doc) {
        sc_status st = sc_xml_parse_error(ctx, name, err);
        xmlFreeParserCtxt(ctx);
        return st;
    }
    sc_status st = read_doc(doc, name, out, err);
    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctx);
    return st;
}

static const int parse_options =
    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_BIG_LINES;

/* Several G+Smo data files start with a comment and only then the XML declaration, which XML
 * forbids but G+Smo's own (lenient) parser accepts. To read them like G+Smo does, a declaration
 * that follows only comments and blanks is overwritten with blanks; line numbers are unchanged.
 * Returns 1 when it did so. */
static int blank_late_declaration(char *buf, size_t n)
{
    size_t i = 0;
    int comments = 0;
    for (;;) {
        while (i < n && strchr(" \t\r\n", buf[i]) && buf[i])
            ++i;
        if (i + 4 <= n && !memcmp(buf + i, "<!--", 4)) {
            char *end = NULL;
            for (size_t k = i + 4; k + 3 <= n && !end; ++k)
                if (!memcmp(buf + k, "-->", 3))
                    end = buf + k + 3;
            if (!end)
                return 0;
            i = (size_t)(end - buf), ++comments;
            continue;
        }
        break;
    }
    if (!comments || i + 6 > n || memcmp(buf + i, "<?xml", 5) || !strchr(" \t\r\n", buf[i + 5]))
        return 0;
    for (size_t k = i; k + 2 <= n; ++k)
        if (buf[k] == '?' && buf[k + 1] == '>') {
            for (size_t j = i; j < k + 2; ++j)
                if (buf[j] != '\n')
                    buf[j] = ' ';
            return 1;
        }
    return 0;
}

sc_status sc_gismo_xml_read_memory(const char *data, size_t size, const char *name, sc_volume_model **out,
                                   sc_error *err)
{
    *out = NULL;
    if (size > (size_t)0x7fffffff)
        return sc_error_set(err, SC_ERR_NOMEM, name, 0, -1, "file too large (%zu bytes)", size);
    char *copy = sc_calloc(size + 1, 1);
    xmlParserCtxt *ctx = copy ? xmlNewParserCtxt() : NULL;
    if (!ctx) {
        free(copy);
        return sc_error_set(err, SC_ERR_NOMEM, name, 0, -1, "cannot create an XML parser");
    }
    memcpy(copy, data, size);
    int blanked = blank_late_declaration(copy, size);
    sc_status st =
        parse_with(ctx, xmlCtxtReadMemory(ctx, copy, (int)size, name, NULL, parse_options), name, out, err);
    free(copy);
    if (st == SC_OK && blanked &&
        sc_volume_model_add_note(
            *out, "%s: XML declaration after a leading comment tolerated (as G+Smo does)", name) != SC_OK) {
        sc_volume_model_destroy(*out);
        *out = NULL;
        return sc_error_set(err, SC_ERR_NOMEM, name, 0, -1, "out of memory");
    }
    return st;
}

sc_status sc_gismo_xml_read(const char *path, sc_volume_model **out, sc_error *err)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open: %s", strerror(errno));
    char *buf = NULL;
    size_t n = 0, cap = 0;
    sc_status st = SC_OK;
    for (;;) {
        if (sc_grow((void **)&buf, &cap, n + 65536, 1)) {
            st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "file too large to read");
            break;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f))
                st = sc_error_set(err, SC_ERR_IO, path, 0, -1, "read failed: %s", strerror(errno));
            break;
        }
    }
    fclose(f);
    if (st == SC_OK)
        st = sc_gismo_xml_read_memory(buf, n, path, out, err);
    free(buf);
    return st;
}

/* --- writer ------------------------------------------------------------------------------- */

static void write_numbers(FILE *f, const double *v, size_t n, int per_line)
{
    for (size_t i = 0; i < n; ++i)
        fprintf(f, "%.17g%s", v[i], (i + 1) % (size_t)per_line == 0 ? "\n" : " ");
}

static void write_geometry(FILE *f, const sc_nurbs_volume *v, int rational, int id, const char *field,
                           int patch_id)
{
    fprintf(f, " <Geometry type=\"%s\" id=\"%d\"", rational ? "TensorNurbs3" : "TensorBSpline3", id);
    if (field) {
        fputs(" field=\"", f);
        sc_xml_fputs_escaped(f, field);
        fprintf(f, "\" patch=\"%d\"", patch_id);
    }
    fputs(">\n", f);
    const char *ind = rational ? "   " : "  ";
    if (rational)
        fputs("  <Basis type=\"TensorNurbsBasis3\">\n", f);
    fprintf(f, "%s<Basis type=\"TensorBSplineBasis3\">\n", ind);
    for (int d = 0; d < 3; ++d) {
        fprintf(f, "%s <Basis type=\"BSplineBasis\" index=\"%d\">\n%s  <KnotVector degree=\"%d\">", ind, d,
                ind, v->degree[d]);
        write_numbers(f, v->knots[d], (size_t)(v->n[d] + v->degree[d] + 1), v->n[d] + v->degree[d] + 1);
        fprintf(f, "</KnotVector>\n%s </Basis>\n", ind);
    }
    fprintf(f, "%s</Basis>\n", ind);
    size_t n = (size_t)v->n[0] * (size_t)v->n[1] * (size_t)v->n[2];
    if (rational) {
        fputs("   <weights>\n", f);
        write_numbers(f, v->weights, n, 1);
        fputs("</weights>\n  </Basis>\n", f);
    }
    fprintf(f, "  <coefs geoDim=\"%d\">\n", v->dim);
    write_numbers(f, v->ctrl, n * (size_t)v->dim, v->dim);
    fputs("</coefs>\n </Geometry>\n", f);
}

sc_status sc_gismo_xml_write(const char *path, const sc_volume_model *m, sc_error *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot create: %s", strerror(errno));
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<xml>\n", f);
    int max_id = -1, contiguous = 1;
    for (int p = 0; p < m->n_patches; ++p) {
        write_geometry(f, &m->patches[p].geom, m->patches[p].rational, m->patches[p].id, NULL, 0);
        max_id = m->patches[p].id > max_id ? m->patches[p].id : max_id;
        contiguous &= p == 0 || m->patches[p].id == m->patches[p - 1].id + 1;
    }
    /* Fields get ids above every patch id: G+Smo requires unique Geometry ids. */
    for (int i = 0; i < m->n_fields; ++i) {
        const sc_volume_field *fl = &m->fields[i];
        write_geometry(f, &fl->f, m->patches[fl->patch].rational, max_id + 1 + i, fl->name,
                       m->patches[fl->patch].id);
    }
    /* With fields present the MultiPatch is always written, so that G+Smo takes only the patches
     * as the geometry and not the field geometries beside them. */
    if (m->has_topology || m->n_fields > 0) {
        if (m->topology_id >= 0)
            fprintf(f, " <MultiPatch parDim=\"3\" id=\"%d\">\n", m->topology_id);
        else
            fputs(" <MultiPatch parDim=\"3\">\n", f);
        if (contiguous && m->n_patches > 0) {
            fprintf(f, "  <patches type=\"id_range\">%d %d</patches>\n", m->patches[0].id,
                    m->patches[m->n_patches - 1].id);
        } else {
            fputs("  <patches type=\"id_index\">", f);
            for (int p = 0; p < m->n_patches; ++p)
                fprintf(f, "%d ", m->patches[p].id);
            fputs("</patches>\n", f);
        }
        if (m->n_interfaces) {
            fputs("  <interfaces>\n", f);
            for (int i = 0; i < m->n_interfaces; ++i) {
                const sc_volume_interface *it = &m->interfaces[i];
                fprintf(f, "%d %d %d %d", m->patches[it->patch[0]].id, it->side[0],
                        m->patches[it->patch[1]].id, it->side[1]);
                for (int e = 0; e < it->n_extra; ++e)
                    fprintf(f, " %d", it->extra[e]);
                fputc('\n', f);
            }
            fputs("  </interfaces>\n", f);
        }
        if (m->n_boundary) {
            fputs("  <boundary>\n", f);
            for (int i = 0; i < m->n_boundary; ++i)
                fprintf(f, "%d %d\n", m->patches[m->boundary[i].patch].id, m->boundary[i].side);
            fputs("  </boundary>\n", f);
        }
        fputs(" </MultiPatch>\n", f);
    }
    fputs("</xml>\n", f);
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    if (bad)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "write failed: %s", strerror(errno));
    return SC_OK;
}
