/* The product structure of a STEP file (ISO 10303-44 / AP214 assemblies) as a walk over placed
 * shape representations.
 *
 * Shape representations (SHAPE_REPRESENTATION, ADVANCED_BREP_SHAPE_REPRESENTATION, ...) hold
 * geometry items. SHAPE_REPRESENTATION_RELATIONSHIP without a transformation says two of them
 * share a frame (a part's SR and its B-rep): such groups are one node here (union-find).
 * CONTEXT_DEPENDENT_SHAPE_REPRESENTATION (a REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION
 * whose operator is an ITEM_DEFINED_TRANSFORMATION, for a NEXT_ASSEMBLY_USAGE_OCCURRENCE) and
 * MAPPED_ITEM (REPRESENTATION_MAP origin -> mapping target) place a child node in a parent.
 * The child of a CDSR is the representation of the NAUO's related product (rep_1 by the AP214
 * convention when that cannot be told). Nodes no placement points to are the roots; the walk
 * visits each placement, so a part used twice is visited twice with two transforms. */
#include "io/step_import.h"

#include "core/alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct link {
    int parent, child; /* node (representation group root) indices */
    double m[12];
    int nauo; /* entity of the occurrence (for the product name), -1 for a MAPPED_ITEM */
} link;

typedef struct graph {
    step_reader *r;
    int *rep_of; /* entity -> union-find parent (entity index), -1 if not a shape representation */
    link *links;
    int n_links, cap_links;
    int *is_child; /* per entity (group root) */
    int *members;  /* representations sorted by group */
    int *first;    /* per group root: its members are members[first[root] .. first[root] + count[root]) */
    int *count;
} graph;

static int is_shape_rep(const step_reader *r, int idx)
{
    const step_file *f = r->f;
    const step_entity *e = &f->ent[idx];
    for (int p = 0; p < e->n_parts; ++p) {
        const char *n = f->names[f->parts[e->part0 + p].type];
        size_t len = strlen(n);
        if (len >= 20 && strcmp(n + len - 20, "SHAPE_REPRESENTATION") == 0 &&
            strcmp(n, "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION") != 0)
            return 1;
    }
    return 0;
}

/* The (name, items, context) parameters of a representation, simple or complex. */
static int rep_params(const step_reader *r, int idx)
{
    const step_file *f = r->f;
    const step_entity *e = &f->ent[idx];
    for (int p = 0; p < e->n_parts; ++p) {
        int l = f->parts[e->part0 + p].params;
        if (f->par[l].u.list.count >= 3)
            return l;
    }
    return -1;
}

static int find_root(graph *g, int i)
{
    while (g->rep_of[i] != i) {
        g->rep_of[i] = g->rep_of[g->rep_of[i]];
        i = g->rep_of[i];
    }
    return i;
}

static void unite(graph *g, int a, int b)
{
    a = find_root(g, a), b = find_root(g, b);
    if (a != b)
        g->rep_of[b] = a;
}

static void frame_matrix(const double o[3], const double x[3], const double y[3], const double z[3],
                         double m[12])
{
    for (int k = 0; k < 3; ++k)
        m[4 * k] = x[k], m[4 * k + 1] = y[k], m[4 * k + 2] = z[k], m[4 * k + 3] = o[k];
}

static void mat_mul(const double a[12], const double b[12], double out[12])
{
    double t[12];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j)
            t[4 * i + j] = a[4 * i] * b[j] + a[4 * i + 1] * b[4 + j] + a[4 * i + 2] * b[8 + j] +
                           (j == 3 ? a[4 * i + 3] : 0);
    memcpy(out, t, sizeof t);
}

/* Inverse of a rigid frame matrix (orthonormal rotation): transpose and -R^T o. */
static void rigid_inverse(const double m[12], double out[12])
{
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            out[4 * i + j] = m[4 * j + i];
        out[4 * i + 3] = -(m[i] * m[3] + m[4 + i] * m[7] + m[8 + i] * m[11]);
    }
}

/* The transform taking frame a1 onto frame a2 (both AXIS2_PLACEMENT_3D): M(a2) M(a1)^-1. */
static sc_status frame_to_frame(step_reader *r, int a1, int a2, double m[12])
{
    double o[3], x[3], y[3], z[3], m1[12], m2[12], inv[12];
    sc_status st;
    if ((st = step_placement(r, a1, o, x, y, z)))
        return st;
    frame_matrix(o, x, y, z, m1);
    if ((st = step_placement(r, a2, o, x, y, z)))
        return st;
    frame_matrix(o, x, y, z, m2);
    rigid_inverse(m1, inv);
    mat_mul(m2, inv, m);
    return SC_OK;
}

static sc_status add_link(graph *g, int parent, int child, const double m[12], int nauo)
{
    size_t cap = (size_t)g->cap_links;
    if (sc_grow((void **)&g->links, &cap, (size_t)g->n_links + 1, sizeof *g->links))
        return step_fail(g->r->f, parent, SC_ERR_NOMEM, "out of memory");
    g->cap_links = (int)cap;
    link *l = &g->links[g->n_links++];
    l->parent = parent, l->child = child, l->nauo = nauo;
    memcpy(l->m, m, sizeof l->m);
    return SC_OK;
}

/* The shape representation of a product definition: SHAPE_DEFINITION_REPRESENTATION whose
 * PRODUCT_DEFINITION_SHAPE defines pd. -1 if none. Linear scan (used once per occurrence). */
static int rep_of_pd(step_reader *r, int pd)
{
    step_file *f = r->f;
    for (int i = 0; i < f->n_ent; ++i) {
        int l = step_params_of(r, i, STEP_T_SHAPE_DEFINITION_REPRESENTATION), pds, def, rep;
        if (l < 0 || step_ref(f, i, l, 0, 0, &pds) != SC_OK || step_ref(f, i, l, 1, 0, &rep) != SC_OK)
            continue;
        int pl = step_params_of(r, pds, STEP_T_PRODUCT_DEFINITION_SHAPE);
        if (pl >= 0 && step_ref(f, pds, pl, 2, 0, &def) == SC_OK && def == pd)
            return rep;
    }
    return -1;
}

/* CDSR(representation_relation, represented_product_relation). */
static sc_status cdsr_link(graph *g, int idx)
{
    step_reader *r = g->r;
    step_file *f = r->f;
    int l = step_params_of(r, idx, STEP_T_CONTEXT_DEPENDENT_SHAPE_REPRESENTATION), rr, pds, rep1, rep2, op;
    if (step_ref(f, idx, l, 0, 0, &rr) != SC_OK || step_ref(f, idx, l, 1, 1, &pds) != SC_OK)
        return SC_OK;
    int rl = step_params_of(r, rr, STEP_T_REPRESENTATION_RELATIONSHIP);
    if (rl < 0)
        rl = step_params_of(r, rr, STEP_T_SHAPE_REPRESENTATION_RELATIONSHIP);
    int tl = step_params_of(r, rr, STEP_T_REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION);
    int off = f->ent[rr].n_parts == 1 ? 0 : 0;
    if (rl < 0 || step_ref(f, rr, rl, off + 2, 0, &rep1) != SC_OK ||
        step_ref(f, rr, rl, off + 3, 0, &rep2) != SC_OK)
        return SC_OK;
    if (tl < 0 || step_ref(f, rr, tl, f->ent[rr].n_parts == 1 ? 4 : 0, 0, &op) != SC_OK)
        return SC_OK;
    if (g->rep_of[rep1] < 0 || g->rep_of[rep2] < 0)
        return SC_OK;
    double m[12];
    int il = step_params_of(r, op, STEP_T_ITEM_DEFINED_TRANSFORMATION), a1, a2;
    if (il < 0)
        return step_fail(f, op, SC_ERR_UNSUPPORTED,
                         "transformation operator is not an ITEM_DEFINED_TRANSFORMATION");
    sc_status st;
    if ((st = step_ref(f, op, il, 2, 0, &a1)) || (st = step_ref(f, op, il, 3, 0, &a2)) ||
        (st = frame_to_frame(r, a1, a2, m)))
        return st;
    /* Which side is the component: the representation of the NAUO's related product. */
    int nauo = -1, child = rep1, parent = rep2;
    if (pds >= 0) {
        int pl = step_params_of(r, pds, STEP_T_PRODUCT_DEFINITION_SHAPE);
        if (pl >= 0 && step_ref(f, pds, pl, 2, 0, &nauo) == SC_OK &&
            step_has(r, nauo, STEP_T_NEXT_ASSEMBLY_USAGE_OCCURRENCE)) {
            int nl = step_params_of(r, nauo, STEP_T_NEXT_ASSEMBLY_USAGE_OCCURRENCE), relating;
            if (step_ref(f, nauo, nl, 3, 0, &relating) == SC_OK) {
                int prep = rep_of_pd(r, relating);
                if (prep >= 0 && g->rep_of[prep] >= 0 && find_root(g, prep) == find_root(g, rep1)) {
                    child = rep2, parent = rep1;
                    /* item_1 belongs to rep_1: swap the direction of the map too. */
                    if ((st = frame_to_frame(r, a2, a1, m)))
                        return st;
                }
            }
        } else
            nauo = -1;
    }
    return add_link(g, parent, child, m, nauo);
}

/* MAPPED_ITEM(name, mapping_source REPRESENTATION_MAP(origin, mapped_rep), mapping_target). */
static sc_status mapped_item_link(graph *g, int rep, int item)
{
    step_reader *r = g->r;
    step_file *f = r->f;
    int l = step_params_of(r, item, STEP_T_MAPPED_ITEM), src, tgt, origin, mapped;
    sc_status st;
    if ((st = step_ref(f, item, l, 1, 0, &src)) || (st = step_ref(f, item, l, 2, 0, &tgt)))
        return st;
    int ml = step_params_of(r, src, STEP_T_REPRESENTATION_MAP);
    if (ml < 0)
        return step_fail(f, item, SC_ERR_PARSE, "mapping source is not a REPRESENTATION_MAP");
    if ((st = step_ref(f, src, ml, 0, 0, &origin)) || (st = step_ref(f, src, ml, 1, 0, &mapped)))
        return st;
    if (g->rep_of[mapped] < 0)
        return SC_OK;
    double m[12];
    if ((st = frame_to_frame(r, origin, tgt, m)))
        return st;
    return add_link(g, rep, mapped, m, -1);
}

/* Name of the product an occurrence (NAUO) places: related PRODUCT_DEFINITION -> formation ->
 * PRODUCT(id, name, ...). */
/* PRODUCT_DEFINITION pd -> formation -> PRODUCT's name ("" when it cannot be told). */
static void product_name(step_reader *r, int pd, char *out, size_t n)
{
    step_file *f = r->f;
    out[0] = '\0';
    int pl = step_params_of(r, pd, STEP_T_PRODUCT_DEFINITION), pdf, prod;
    if (pl < 0 || step_ref(f, pd, pl, 2, 0, &pdf) != SC_OK)
        return;
    int fl = f->parts[f->ent[pdf].part0].params;
    if (step_ref(f, pdf, fl, 2, 0, &prod) != SC_OK)
        return;
    int rl = step_params_of(r, prod, STEP_T_PRODUCT);
    const char *name;
    if (rl >= 0 && step_string(f, prod, rl, 1, &name) == SC_OK)
        snprintf(out, n, "%s", name);
}

static void occurrence_name(step_reader *r, int nauo, char *out, size_t n)
{
    out[0] = '\0';
    int l = step_params_of(r, nauo, STEP_T_NEXT_ASSEMBLY_USAGE_OCCURRENCE), pd;
    if (l >= 0 && step_ref(r->f, nauo, l, 4, 0, &pd) == SC_OK)
        product_name(r, pd, out, n);
}

static sc_status walk(graph *g, int node, const double m[12], const char *name, int parent, int depth,
                      step_visit_fn fn, void *ctx)
{
    step_reader *r = g->r;
    if (depth > STEP_MAX_DEPTH)
        return step_fail(r->f, node, SC_ERR_PARSE, "assembly nested deeper than %d (a cycle?)",
                         STEP_MAX_DEPTH);
    int self;
    sc_status st = fn(ctx, g->members + g->first[node], g->count[node], m, name, parent, &self);
    for (int i = 0; st == SC_OK && i < g->n_links; ++i) {
        if (g->links[i].parent != node)
            continue;
        double mm[12];
        char cname[128];
        mat_mul(m, g->links[i].m, mm);
        if (g->links[i].nauo >= 0)
            occurrence_name(r, g->links[i].nauo, cname, sizeof cname);
        else
            cname[0] = '\0';
        st = walk(g, g->links[i].child, mm, cname, self, depth + 1, fn, ctx);
    }
    return st;
}

int step_rep_items(step_reader *r, int rep, int *count)
{
    int l = rep_params(r, rep), node, n;
    *count = 0;
    if (l < 0 || step_list(r->f, rep, l, 1, &node, &n) != SC_OK)
        return -1;
    *count = n;
    return node;
}

static int pair_cmp(const void *a, const void *b)
{
    const int *x = a, *y = b;
    return x[0] != y[0] ? (x[0] > y[0]) - (x[0] < y[0]) : (x[1] > y[1]) - (x[1] < y[1]);
}

sc_status step_assembly_walk(step_reader *r, step_visit_fn fn, void *ctx, int *n_roots)
{
    step_file *f = r->f;
    graph g = {.r = r};
    *n_roots = 0;
    g.rep_of = malloc(sizeof *g.rep_of * (size_t)(f->n_ent ? f->n_ent : 1));
    g.is_child = sc_calloc((size_t)(f->n_ent ? f->n_ent : 1), sizeof *g.is_child);
    if (!g.rep_of || !g.is_child) {
        free(g.rep_of), free(g.is_child);
        return sc_error_set(f->err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory");
    }
    for (int i = 0; i < f->n_ent; ++i)
        g.rep_of[i] = is_shape_rep(r, i) ? i : -1;
    /* Same-frame groups. */
    for (int i = 0; i < f->n_ent; ++i) {
        int l = step_params_of(r, i, STEP_T_SHAPE_REPRESENTATION_RELATIONSHIP), a, b;
        if (l < 0 || step_has(r, i, STEP_T_REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION))
            continue;
        sc_error *keep = f->err;
        f->err = NULL;
        int ok = step_ref(f, i, l, 2, 0, &a) == SC_OK && step_ref(f, i, l, 3, 0, &b) == SC_OK;
        f->err = keep;
        if (ok && g.rep_of[a] >= 0 && g.rep_of[b] >= 0)
            unite(&g, a, b);
    }
    sc_status st = SC_OK;
    for (int i = 0; st == SC_OK && i < f->n_ent; ++i) {
        if (step_has(r, i, STEP_T_CONTEXT_DEPENDENT_SHAPE_REPRESENTATION))
            st = cdsr_link(&g, i);
        else if (g.rep_of[i] >= 0) {
            int n, node = step_rep_items(r, i, &n);
            for (int c = node >= 0 ? f->par[node].u.list.first : -1; st == SC_OK && c >= 0;
                 c = f->par[c].next) {
                int item = step_find(f, f->par[c].u.i);
                if (f->par[c].kind == STEP_P_REF && item >= 0 && step_has(r, item, STEP_T_MAPPED_ITEM))
                    st = mapped_item_link(&g, i, item);
            }
        }
    }
    for (int i = 0; i < g.n_links; ++i) {
        g.links[i].parent = find_root(&g, g.links[i].parent);
        g.links[i].child = find_root(&g, g.links[i].child);
        g.is_child[g.links[i].child] = 1;
    }
    /* Members of each group, by a counting sort on the group root. */
    g.members = malloc(sizeof *g.members * (size_t)(f->n_ent ? f->n_ent : 1));
    g.first = sc_calloc((size_t)(f->n_ent ? f->n_ent : 1), sizeof *g.first);
    g.count = sc_calloc((size_t)(f->n_ent ? f->n_ent : 1), sizeof *g.count);
    if (st == SC_OK && (!g.members || !g.first || !g.count))
        st = sc_error_set(f->err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory");
    if (st == SC_OK) {
        for (int i = 0; i < f->n_ent; ++i)
            if (g.rep_of[i] >= 0)
                g.count[find_root(&g, i)]++;
        for (int i = 0, at = 0; i < f->n_ent; ++i)
            g.first[i] = at, at += g.count[i];
        int *fill = sc_calloc((size_t)(f->n_ent ? f->n_ent : 1), sizeof *fill);
        if (!fill)
            st = sc_error_set(f->err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory");
        for (int i = 0; fill && i < f->n_ent; ++i)
            if (g.rep_of[i] >= 0) {
                int root = find_root(&g, i);
                g.members[g.first[root] + fill[root]++] = i;
            }
        free(fill);
    }
    /* The roots are the product shapes (as OCCT's reader transfers them): groups with a
     * representation that a SHAPE_DEFINITION_REPRESENTATION gives to a PRODUCT_DEFINITION_SHAPE,
     * placed once per product definition (two products of one shape, a part and its analysis
     * version in trj9_ap209-td.stp, are two objects, each with its product's name; the same
     * definition stated twice is one). Others (validation properties' copies of a part's B-rep,
     * drawings) are not placed; a file without product shapes places every group. */
    int(*product)[2] = malloc(sizeof *product * (size_t)(f->n_ent ? f->n_ent : 1)), n_product = 0;
    if (st == SC_OK && !product)
        st = sc_error_set(f->err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory");
    for (int i = 0; st == SC_OK && i < f->n_ent; ++i) {
        int l = step_params_of(r, i, STEP_T_SHAPE_DEFINITION_REPRESENTATION), pds, rep;
        sc_error *keep = f->err;
        f->err = NULL;
        int ok = l >= 0 && step_ref(f, i, l, 0, 0, &pds) == SC_OK && step_ref(f, i, l, 1, 0, &rep) == SC_OK;
        f->err = keep;
        /* A product's shape: a PDS of a PRODUCT_DEFINITION, not of an occurrence (a NAUO's is
         * placed through its assembly) or of a shape aspect (a feature's geometry repeats the
         * part's). */
        int pl = ok ? step_params_of(r, pds, STEP_T_PRODUCT_DEFINITION_SHAPE) : -1, def;
        f->err = NULL;
        ok = ok && pl >= 0 && step_ref(f, pds, pl, 2, 0, &def) == SC_OK &&
             (step_has(r, def, STEP_T_PRODUCT_DEFINITION) ||
              step_has(r, def, STEP_T_PRODUCT_DEFINITION_WITH_ASSOCIATED_DOCUMENTS));
        f->err = keep;
        if (ok && g.rep_of[rep] >= 0)
            product[n_product][0] = find_root(&g, rep), product[n_product++][1] = def;
    }
    if (st == SC_OK)
        qsort(product, (size_t)n_product, sizeof *product, pair_cmp);
    double id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    char name[128];
    for (int i = 0; st == SC_OK && i < n_product; ++i) {
        int root = product[i][0];
        if ((i > 0 && root == product[i - 1][0] && product[i][1] == product[i - 1][1]) || g.is_child[root])
            continue;
        ++*n_roots;
        product_name(r, product[i][1], name, sizeof name);
        st = walk(&g, root, id, name, -1, 0, fn, ctx);
    }
    for (int i = 0; st == SC_OK && n_product == 0 && i < f->n_ent; ++i)
        if (g.rep_of[i] == i && !g.is_child[i]) {
            ++*n_roots;
            st = walk(&g, i, id, "", -1, 0, fn, ctx);
        }
    free(product);
    free(g.rep_of), free(g.is_child), free(g.links), free(g.members), free(g.first), free(g.count);
    return st;
}
