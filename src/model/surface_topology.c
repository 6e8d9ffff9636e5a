/* Seams and poles of a NURBS surface (sc_surface_detect_topology). With a clamped knot vector
 * the boundary curves are exactly the boundary rows of the control net, so comparing rows
 * (points, and weights up to a common factor) is exact and cheap; an unclamped direction falls
 * back to comparing sampled boundary curves. */
#include "model/fit.h"

#include <string.h>

/* Samples per boundary curve in the unclamped fallback. */
#define EDGE_SAMPLES 33

static int is_clamped(const double *k, int degree, int n)
{
    for (int i = 1; i <= degree; ++i)
        if (k[i] != k[0] || k[n + i] != k[n])
            return 0;
    return 1;
}

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* Control point j of the boundary row/column `edge` (0: i=0, 1: i=n_u-1, 2: j=0, 3: j=n_v-1). */
static size_t row_index(const sc_nurbs_surface *s, int edge, int j)
{
    switch (edge) {
    case 0: return (size_t)j * (size_t)s->n_u;
    case 1: return (size_t)j * (size_t)s->n_u + (size_t)(s->n_u - 1);
    case 2: return (size_t)j;
    default: return (size_t)(s->n_v - 1) * (size_t)s->n_u + (size_t)j;
    }
}

/* Point k of EDGE_SAMPLES on the boundary curve of `edge`. */
static void edge_sample(const sc_nurbs_surface *s, int edge, int k, double *out)
{
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    double f = (double)k / (EDGE_SAMPLES - 1);
    if (edge < 2)
        sc_nurbs_surface_eval(s, edge == 0 ? u0 : u1, v0 + (v1 - v0) * f, out);
    else
        sc_nurbs_surface_eval(s, u0 + (u1 - u0) * f, edge == 2 ? v0 : v1, out);
}

/* Whether the boundary curves of edges a and b (a pair facing each other) coincide. */
static int edges_equal(const sc_nurbs_surface *s, int a, int b, int clamped, double eps)
{
    if (clamped) {
        int n = a < 2 ? s->n_v : s->n_u;
        size_t ia0 = row_index(s, a, 0), ib0 = row_index(s, b, 0);
        for (int j = 0; j < n; ++j) {
            size_t ia = row_index(s, a, j), ib = row_index(s, b, j);
            if (dist3(s->ctrl + 3 * ia, s->ctrl + 3 * ib) > eps)
                return 0;
            /* Proportional weights give the same rational curve. */
            double wa = s->weights[ia] * s->weights[ib0], wb = s->weights[ib] * s->weights[ia0];
            if (fabs(wa - wb) > 1e-12 * (wa + wb))
                return 0;
        }
        return 1;
    }
    for (int k = 0; k < EDGE_SAMPLES; ++k) {
        double pa[3], pb[3];
        edge_sample(s, a, k, pa), edge_sample(s, b, k, pb);
        if (dist3(pa, pb) > eps)
            return 0;
    }
    return 1;
}

/* Whether the boundary curve of `edge` is one point; writes that point. */
static int edge_collapsed(const sc_nurbs_surface *s, int edge, int clamped, double eps, double *pole)
{
    double p[3];
    if (clamped) {
        int n = edge < 2 ? s->n_v : s->n_u;
        memcpy(pole, s->ctrl + 3 * row_index(s, edge, 0), sizeof p);
        for (int j = 1; j < n; ++j)
            if (dist3(pole, s->ctrl + 3 * row_index(s, edge, j)) > eps)
                return 0;
        return 1;
    }
    edge_sample(s, edge, 0, pole);
    for (int k = 1; k < EDGE_SAMPLES; ++k) {
        edge_sample(s, edge, k, p);
        if (dist3(pole, p) > eps)
            return 0;
    }
    return 1;
}

void sc_surface_detect_topology(const sc_nurbs_surface *s, sc_surface_topology *out)
{
    memset(out, 0, sizeof *out);
    sc_box3 box = sc_box3_empty();
    size_t n = (size_t)s->n_u * (size_t)s->n_v;
    for (size_t i = 0; i < n; ++i)
        sc_box3_add(&box, sc_v3(s->ctrl[3 * i], s->ctrl[3 * i + 1], s->ctrl[3 * i + 2]));
    /* Exported seams match to the file's precision (often 1e-9 relative or worse); 1e-9 of the
     * net's size separates them from genuinely open surfaces. */
    out->eps = 1e-9 * sc_box3_diag(box) + 1e-300;
    int clamped_u = is_clamped(s->knots_u, s->degree_u, s->n_u);
    int clamped_v = is_clamped(s->knots_v, s->degree_v, s->n_v);
    /* Edges 0/1 (u = const) are rows of the v-direction net: their representation is clamped when
     * u is clamped (the row is then the boundary curve's control polygon in v). */
    for (int e = 0; e < 4; ++e)
        out->degenerate[e] = edge_collapsed(s, e, e < 2 ? clamped_u : clamped_v, out->eps, out->pole[e]);
    out->closed[0] = edges_equal(s, 0, 1, clamped_u, out->eps) && !(out->degenerate[0] && out->degenerate[1]);
    out->closed[1] = edges_equal(s, 2, 3, clamped_v, out->eps) && !(out->degenerate[2] && out->degenerate[3]);
}
