/* Checked access to the parameters of parsed STEP instances (step_file.h): every accessor
 * verifies the parameter's kind and reports a mismatch naming the #id, its line, its type and
 * the parameter's position, so that converters can read an entity in a few lines. */
#include "io/step_file.h"
#include "math/nurbs.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *step_type_name(const step_file *f, int idx)
{
    if (idx < 0 || idx >= f->n_ent)
        return "?";
    return f->names[f->parts[f->ent[idx].part0].type];
}

int step_part_params(const step_file *f, int idx, int name)
{
    if (idx < 0 || name < 0)
        return -1;
    const step_entity *e = &f->ent[idx];
    for (int i = 0; i < e->n_parts; ++i)
        if (f->parts[e->part0 + i].type == name)
            return f->parts[e->part0 + i].params;
    return -1;
}

int step_is(const step_file *f, int idx, int name)
{
    return step_part_params(f, idx, name) >= 0;
}

int step_child(const step_file *f, int list, int i)
{
    if (list < 0 || (f->par[list].kind != STEP_P_LIST && f->par[list].kind != STEP_P_TYPED))
        return -1;
    int c = f->par[list].u.list.first;
    while (c >= 0 && i-- > 0)
        c = f->par[c].next;
    return c;
}

const char *step_str(const step_file *f, int node)
{
    if (node < 0)
        return "";
    int k = f->par[node].kind;
    if (k == STEP_P_STRING || k == STEP_P_ENUM || k == STEP_P_BINARY)
        return f->strings + f->par[node].u.i;
    return "";
}

static void describe(const step_file *f, int idx, char *buf, size_t n)
{
    const step_entity *e = &f->ent[idx];
    if (e->n_parts == 1) {
        snprintf(buf, n, "#%d (%s)", e->id, step_type_name(f, idx));
        return;
    }
    int w = snprintf(buf, n, "#%d (", e->id);
    for (int i = 0; i < e->n_parts && w > 0 && (size_t)w < n; ++i)
        w += snprintf(buf + w, n - (size_t)w, "%s%s", i ? " " : "", f->names[f->parts[e->part0 + i].type]);
    if (w > 0 && (size_t)w < n)
        snprintf(buf + w, n - (size_t)w, ")");
}

sc_status step_fail(step_file *f, int idx, sc_status st, const char *fmt, ...)
{
    char msg[384], who[128];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (idx < 0 || idx >= f->n_ent)
        return sc_error_set(f->err, st, f->path, 0, -1, "%s", msg);
    describe(f, idx, who, sizeof who);
    return sc_error_set(f->err, st, f->path, f->ent[idx].line, f->ent[idx].id, "%s: %s", who, msg);
}

sc_status step_blame(step_file *f, int idx, sc_status st)
{
    if (!f->err || idx < 0 || idx >= f->n_ent)
        return st;
    char who[128];
    describe(f, idx, who, sizeof who);
    /* The innermost entity named wins: a helper's message already blamed on a curve is not
     * re-blamed on the face that uses it. */
    if (f->err->entity < 0 || f->err->line == 0) {
        snprintf(f->err->file, sizeof f->err->file, "%s", f->path);
        f->err->line = f->ent[idx].line;
        f->err->entity = f->ent[idx].id;
        sc_error_prefix(f->err, "%s", who);
    }
    f->err->status = st;
    return st;
}

static const char *kind_name(int k)
{
    static const char *names[] = {
        "$",        "*",           "an integer", "a real",       "a string", "an enumeration",
        "a binary", "a reference", "a list",     "a typed value"};
    return k >= 0 && k <= STEP_P_TYPED ? names[k] : "?";
}

static sc_status arg(step_file *f, int idx, int list, int i, int *node)
{
    *node = step_child(f, list, i);
    if (*node < 0)
        return step_fail(f, idx, SC_ERR_PARSE, "parameter %d missing", i + 1);
    return SC_OK;
}

static sc_status mismatch(step_file *f, int idx, int i, int node, const char *want)
{
    return step_fail(f, idx, SC_ERR_PARSE, "parameter %d is %s, expected %s", i + 1,
                     kind_name(f->par[node].kind), want);
}

sc_status step_node_real(step_file *f, int idx, int node, double *out)
{
    /* A measure wrapper (LENGTH_MEASURE(2.), PARAMETER_VALUE(0.)) holds the number. */
    for (int depth = 0; node >= 0 && f->par[node].kind == STEP_P_TYPED && depth < 4; ++depth)
        node = f->par[node].u.list.first;
    if (node >= 0 && f->par[node].kind == STEP_P_REAL)
        *out = f->par[node].u.real;
    else if (node >= 0 && f->par[node].kind == STEP_P_INT)
        *out = (double)f->par[node].u.i;
    else
        return step_fail(f, idx, SC_ERR_PARSE, "%s where a number is expected",
                         node < 0 ? "nothing" : kind_name(f->par[node].kind));
    /* The IGES reader's bound (SC_COORD_MAX): no coordinate, knot, radius or weight of a real
     * model comes near it, and the model size (and tolerance) derived from the points stays finite. */
    if (!(fabs(*out) <= SC_COORD_MAX))
        return step_fail(f, idx, SC_ERR_INVALID, "number %g is not finite or beyond %g", *out, SC_COORD_MAX);
    return SC_OK;
}

sc_status step_real(step_file *f, int idx, int list, int i, double *out)
{
    int n;
    sc_status st = arg(f, idx, list, i, &n);
    if (st != SC_OK)
        return st;
    int k = f->par[n].kind;
    if (k != STEP_P_REAL && k != STEP_P_INT && k != STEP_P_TYPED)
        return mismatch(f, idx, i, n, "a number");
    return step_node_real(f, idx, n, out);
}

sc_status step_int(step_file *f, int idx, int list, int i, long long *out)
{
    int n;
    sc_status st = arg(f, idx, list, i, &n);
    if (st != SC_OK)
        return st;
    if (f->par[n].kind != STEP_P_INT)
        return mismatch(f, idx, i, n, "an integer");
    *out = f->par[n].u.i;
    return SC_OK;
}

sc_status step_node_ref(step_file *f, int idx, int node, int *out)
{
    if (node < 0 || f->par[node].kind != STEP_P_REF)
        return step_fail(f, idx, SC_ERR_PARSE, "%s where a reference is expected",
                         node < 0 ? "nothing" : kind_name(f->par[node].kind));
    *out = step_find(f, f->par[node].u.i);
    if (*out < 0)
        return step_fail(f, idx, SC_ERR_PARSE, "reference to #%lld, which the file does not define",
                         f->par[node].u.i);
    return SC_OK;
}

sc_status step_ref(step_file *f, int idx, int list, int i, int allow_unset, int *out)
{
    int n;
    sc_status st = arg(f, idx, list, i, &n);
    if (st != SC_OK)
        return st;
    if (allow_unset && (f->par[n].kind == STEP_P_UNSET || f->par[n].kind == STEP_P_DERIVED)) {
        *out = -1;
        return SC_OK;
    }
    if (f->par[n].kind != STEP_P_REF)
        return mismatch(f, idx, i, n, "a reference");
    return step_node_ref(f, idx, n, out);
}

sc_status step_list(step_file *f, int idx, int list, int i, int *node, int *count)
{
    sc_status st = arg(f, idx, list, i, node);
    if (st != SC_OK)
        return st;
    if (f->par[*node].kind != STEP_P_LIST)
        return mismatch(f, idx, i, *node, "a list");
    *count = f->par[*node].u.list.count;
    return SC_OK;
}

/* A text parameter of the given kind (enumeration or string); $ and * read as "". */
static sc_status text_param(step_file *f, int idx, int list, int i, int kind, const char *want,
                            const char **out)
{
    int n;
    sc_status st = arg(f, idx, list, i, &n);
    if (st != SC_OK)
        return st;
    int k = f->par[n].kind;
    if (k == STEP_P_UNSET || k == STEP_P_DERIVED) {
        *out = "";
        return SC_OK;
    }
    if (k != kind)
        return mismatch(f, idx, i, n, want);
    *out = step_str(f, n);
    return SC_OK;
}

sc_status step_enum(step_file *f, int idx, int list, int i, const char **out)
{
    return text_param(f, idx, list, i, STEP_P_ENUM, "an enumeration", out);
}

sc_status step_string(step_file *f, int idx, int list, int i, const char **out)
{
    return text_param(f, idx, list, i, STEP_P_STRING, "a string", out);
}

sc_status step_reals(step_file *f, int idx, int list, int i, double *out, int min_n, int max_n, int *n)
{
    int node = 0, count = 0;
    sc_status st = step_list(f, idx, list, i, &node, &count);
    if (st != SC_OK)
        return st;
    if (count < min_n || count > max_n)
        return step_fail(f, idx, SC_ERR_PARSE, "parameter %d has %d values, expected %d..%d", i + 1, count,
                         min_n, max_n);
    int c = f->par[node].u.list.first;
    for (int k = 0; k < count; ++k, c = f->par[c].next)
        if ((st = step_node_real(f, idx, c, &out[k])) != SC_OK)
            return st;
    if (n)
        *n = count;
    return SC_OK;
}
