/* Subcell boxes that can hold an isosurface (see iso_boxes.h). */
#include "volume/iso_boxes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A subcell's net: per control point x w, y w, z w, w (the geometry's homogeneous point) and the
 * field's a w', w' (the same weights by cells.h, kept apart so that rounding cannot matter). */
#define NC        6
#define MAX_DEPTH 40

typedef struct ctx {
    int deg[3];
    size_t n_pts;
    const sc_iso_boxes_desc *desc;
    int max_depth;
    sc_iso_box_fn fn;
    void *user;
    double *scratch; /* 2 nets per depth */
    long n;
    int bad;
} ctx;

static size_t stride_of(const ctx *c, int d)
{
    return d == 0   ? NC
           : d == 1 ? (size_t)(c->deg[0] + 1) * NC
                    : (size_t)(c->deg[0] + 1) * (c->deg[1] + 1) * NC;
}

/* Length of the longest control polygon along direction d. */
static double extent_along(const ctx *c, const double *net, int d)
{
    const size_t s = stride_of(c, d);
    double best = 0;
    for (size_t p = 0; p < c->n_pts; ++p) {
        const double *a = net + p * NC;
        /* Lines along d start where the index along d is 0. */
        const size_t idx = p * NC / s % (size_t)(c->deg[d] + 1);
        if (idx != 0)
            continue;
        double len = 0;
        for (int i = 0; i < c->deg[d]; ++i) {
            const double *q0 = a + (size_t)i * s, *q1 = q0 + s;
            double dd = 0;
            for (int k = 0; k < 3; ++k) {
                const double e = q1[k] / q1[3] - q0[k] / q0[3];
                dd += e * e;
            }
            len += sqrt(dd);
        }
        best = fmax(best, len);
    }
    return best;
}

/* De Casteljau at 1/2 along d: left and right halves of net. */
static void split(const ctx *c, const double *net, int d, double *left, double *right)
{
    const size_t s = stride_of(c, d);
    const int n = c->deg[d];
    double tmp[(SC_MAX_DEGREE + 1) * NC];
    for (size_t p = 0; p < c->n_pts; ++p) {
        if (p * NC / s % (size_t)(n + 1) != 0)
            continue;
        for (int i = 0; i <= n; ++i)
            memcpy(tmp + i * NC, net + p * NC + (size_t)i * s, NC * sizeof(double));
        for (int r = 0; r <= n; ++r) {
            memcpy(left + p * NC + (size_t)r * s, tmp, NC * sizeof(double));
            memcpy(right + p * NC + (size_t)(n - r) * s, tmp + (n - r) * NC, NC * sizeof(double));
            for (int i = 0; i < n - r; ++i)
                for (int k = 0; k < NC; ++k)
                    tmp[i * NC + k] = 0.5 * (tmp[i * NC + k] + tmp[(i + 1) * NC + k]);
        }
    }
}

static void visit(ctx *c, const double *net, int depth)
{
    sc_box3 box = sc_box3_empty();
    double lo = INFINITY, hi = -INFINITY;
    for (size_t p = 0; p < c->n_pts; ++p) {
        const double *q = net + p * NC;
        if (!(q[3] > 0) || !(q[5] > 0)) {
            c->bad = 1;
            return;
        }
        sc_box3_add(&box, sc_v3(q[0] / q[3], q[1] / q[3], q[2] / q[3]));
        lo = fmin(lo, q[4] / q[5]), hi = fmax(hi, q[4] / q[5]);
    }
    int holds = 0;
    for (int l = 0; l < c->desc->n_iso && !holds; ++l)
        holds = c->desc->iso[l] >= lo && c->desc->iso[l] <= hi;
    if (!holds)
        return;
    if (depth >= c->max_depth || sc_box3_diag(box) <= c->desc->min_size) {
        c->fn(c->user, &box);
        ++c->n;
        return;
    }
    int d = 0;
    double best = -1;
    for (int k = 0; k < 3; ++k) {
        const double e = c->deg[k] > 0 ? extent_along(c, net, k) : -1;
        if (e > best)
            best = e, d = k;
    }
    double *left = c->scratch + (size_t)(2 * depth) * c->n_pts * NC, *right = left + c->n_pts * NC;
    split(c, net, d, left, right);
    visit(c, left, depth + 1);
    if (!c->bad)
        visit(c, right, depth + 1);
}

long sc_volume_iso_boxes(const sc_volume_cell *cell, const sc_iso_boxes_desc *desc, sc_iso_box_fn fn,
                         void *user)
{
    const sc_bezier_volume *g = &cell->geom, *a = &cell->attr;
    if (desc->n_iso < 1 || !(cell->attr_max >= cell->attr_min))
        return 0;
    int holds = 0;
    for (int l = 0; l < desc->n_iso && !holds; ++l)
        holds = desc->iso[l] >= cell->attr_min && desc->iso[l] <= cell->attr_max;
    if (!holds)
        return 0;
    ctx c = {.deg = {g->degree[0], g->degree[1], g->degree[2]},
             .desc = desc,
             .max_depth = desc->max_depth > 0 && desc->max_depth < MAX_DEPTH ? desc->max_depth : 18,
             .fn = fn,
             .user = user};
    c.n_pts = (size_t)(c.deg[0] + 1) * (c.deg[1] + 1) * (c.deg[2] + 1);
    /* One net for the cell and two per level below it. */
    double *net = malloc(sizeof(double) * NC * c.n_pts * (size_t)(2 * c.max_depth + 1));
    if (!net)
        return -1;
    c.scratch = net + NC * c.n_pts;
    for (size_t p = 0; p < c.n_pts; ++p) {
        memcpy(net + p * NC, g->pw + p * 4, 4 * sizeof(double));
        memcpy(net + p * NC + 4, a->pw + p * 2, 2 * sizeof(double));
    }
    visit(&c, net, 0);
    free(net);
    return c.bad ? -1 : c.n;
}
