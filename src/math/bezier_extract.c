/* Complete Bézier extraction of NURBS curves, surfaces and volumes by knot insertion (thesis
 * §2.1.4: every NURBS is converted to rational Bézier form before it reaches the GPU).
 *
 * Each non-empty knot span is extracted on its own: the p+1 control points acting on the span
 * and its 2p+2 surrounding knots form a local B-spline whose domain is exactly that span; both
 * span ends are raised to multiplicity p by Boehm insertion, dropping after each insertion the
 * one control point that left the span. The p+1 points that remain are the Bézier points, since
 * on a span bounded by p-fold knots the basis is the Bernstein basis. This gives what
 * Piegl & Tiller A5.6 gives, in O(p^2) per span, and needs no special case for unclamped knot
 * vectors: the domain ends are span ends like any other.
 *
 * Tensor products are extracted one direction at a time on the homogeneous grid (insertion is
 * linear, so a whole slice of the grid is one "control point" of a curve along that direction). */
#include "math/bezier.h"

#include "core/alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* a*b*c*d as size_t, saturating at SIZE_MAX on overflow so that sc_calloc refuses it. */
static size_t mul4(size_t a, size_t b, size_t c, size_t d)
{
    size_t f[4] = {a, b, c, d}, r = 1;
    for (int i = 0; i < 4; ++i) {
        if (f[i] != 0 && r > SIZE_MAX / f[i])
            return SIZE_MAX;
        r *= f[i];
    }
    return r;
}

static int count_spans(const double *U, int n, int p)
{
    int count = 0;
    for (int k = p; k < n; ++k)
        count += U[k] < U[k + 1];
    return count;
}

/* Raises the ends of the single span of the local B-spline (L: p+1 points of B doubles, K: 2p+2
 * knots, domain [K[p], K[p+1]]) to multiplicity p. L needs room for p+2 points, K for 2p+3. */
static void raise_span_ends(double *L, double *K, int p, size_t B)
{
    const double a = K[p], b = K[p + 1];
    while (K[1] != a) {
        /* The new knot a lands at index p+1; the span moves to index p+1 and point 0 is no
         * longer in its support. */
        sc_knot_insert_once(L, B, K, p + 1, p, p, a);
        memmove(L, L + B, sizeof(double) * (size_t)(p + 1) * B);
        memmove(K, K + 1, sizeof(double) * (size_t)(2 * p + 2));
    }
    while (K[2 * p] != b) {
        /* The span stays at index p; the last point (a copy of the old last) drops out. */
        sc_knot_insert_once(L, B, K, p + 1, p, p, b);
    }
}

/* Extraction along one direction of a homogeneous grid laid out [outer][n][B] (B doubles per
 * point of the curve along this direction). *out becomes [outer][nseg][p+1][B]; *bounds the
 * 2*nseg span ends. */
static sc_status extract_dir(const double *in, size_t n_outer, int n, size_t B, const double *U, int p,
                             double **out, int *nseg, double **bounds)
{
    const int ns = count_spans(U, n, p);
    *out = NULL, *bounds = NULL, *nseg = ns;
    double *res = sc_calloc(mul4(n_outer, (size_t)ns, (size_t)p + 1, B), sizeof(double));
    double *bd = sc_calloc((size_t)ns * 2, sizeof(double));
    double *L = sc_calloc(mul4((size_t)p + 2, B, 1, 1), sizeof(double));
    double K[2 * SC_MAX_DEGREE + 3];
    if (!res || !bd || !L) {
        free(res), free(bd), free(L);
        return SC_ERR_NOMEM;
    }
    const size_t seg_size = ((size_t)p + 1) * B;
    for (size_t o = 0; o < n_outer; ++o) {
        int s = 0;
        for (int k = p; k < n; ++k) {
            if (!(U[k] < U[k + 1]))
                continue;
            memcpy(L, in + (o * (size_t)n + (size_t)(k - p)) * B, sizeof(double) * seg_size);
            memcpy(K, U + (k - p), sizeof(double) * (size_t)(2 * p + 2));
            raise_span_ends(L, K, p, B);
            memcpy(res + (o * (size_t)ns + (size_t)s) * seg_size, L, sizeof(double) * seg_size);
            bd[2 * s] = U[k], bd[2 * s + 1] = U[k + 1];
            ++s;
        }
    }
    free(L);
    *out = res, *bounds = bd;
    return SC_OK;
}

/* Extracts a homogeneous tensor grid (n[0] fastest, nc doubles per point) along the first
 * naxes directions. On success *grid is the refined grid with (p_d+1)*nseg[d] points along each
 * extracted direction, segment-major within each direction, and bounds[d] holds the span ends. */
static sc_status extract_grid(double *pw, const int n[3], const int deg[3], double *const knots[3], int naxes,
                              int nc, double **grid, int nseg[3], double *bounds[3])
{
    int cur[3] = {n[0], n[1], n[2]};
    double *g = pw;
    for (int d = 0; d < 3; ++d)
        bounds[d] = NULL;
    for (int d = 0; d < naxes; ++d) {
        size_t B = (size_t)nc, outer = 1;
        for (int e = 0; e < d; ++e)
            B *= (size_t)cur[e];
        for (int e = d + 1; e < 3; ++e)
            outer *= (size_t)cur[e];
        double *next;
        sc_status st = extract_dir(g, outer, n[d], B, knots[d], deg[d], &next, &nseg[d], &bounds[d]);
        if (g != pw)
            free(g);
        if (st != SC_OK) {
            for (int e = 0; e < d; ++e)
                free(bounds[e]), bounds[e] = NULL;
            return st;
        }
        g = next;
        cur[d] = nseg[d] * (deg[d] + 1);
    }
    *grid = g;
    return SC_OK;
}

/* Homogeneous copy [w*x, .., w] of n Euclidean points. */
static double *to_homogeneous(const double *ctrl, const double *w, size_t n, int dim)
{
    const size_t nc = (size_t)dim + 1;
    double *pw = sc_calloc(mul4(n, nc, 1, 1), sizeof(double));
    if (!pw)
        return NULL;
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < dim; ++c)
            pw[i * nc + (size_t)c] = w[i] * ctrl[i * (size_t)dim + (size_t)c];
        pw[i * nc + (size_t)dim] = w[i];
    }
    return pw;
}

static int degree_ok(int p, int n)
{
    return p >= 1 && p <= SC_MAX_DEGREE && n > p;
}

/* Shared driver: validates nothing, extracts along naxes directions and copies each cell's
 * (p0+1)(p1+1)(p2+1) points into its own array. cell_pw[i] receives cell i's points (cells in
 * order of the slowest direction first, u fastest). */
static sc_status extract_cells(const double *ctrl, const double *weights, const int n[3], const int deg[3],
                               double *const knots[3], int naxes, int dim, double ***cell_pw, int nseg[3],
                               double *bounds[3])
{
    const int nc = dim + 1;
    *cell_pw = NULL;
    double *pw = to_homogeneous(ctrl, weights, mul4((size_t)n[0], (size_t)n[1], (size_t)n[2], 1), dim);
    if (!pw)
        return SC_ERR_NOMEM;
    double *grid;
    nseg[1] = nseg[2] = 1;
    sc_status st = extract_grid(pw, n, deg, knots, naxes, nc, &grid, nseg, bounds);
    free(pw);
    if (st != SC_OK)
        return st;
    const size_t count = mul4((size_t)nseg[0], (size_t)nseg[1], (size_t)nseg[2], 1);
    const int q[3] = {deg[0] + 1, naxes > 1 ? deg[1] + 1 : 1, naxes > 2 ? deg[2] + 1 : 1};
    const size_t cell_pts = (size_t)q[0] * (size_t)q[1] * (size_t)q[2];
    const size_t N0 = (size_t)nseg[0] * (size_t)q[0], N1 = (size_t)nseg[1] * (size_t)q[1];
    double **cells = sc_calloc(count, sizeof(double *));
    st = cells ? SC_OK : SC_ERR_NOMEM;
    for (size_t ci = 0; ci < count && st == SC_OK; ++ci) {
        cells[ci] = sc_calloc(cell_pts, (size_t)nc * sizeof(double));
        if (!cells[ci]) {
            st = SC_ERR_NOMEM;
            break;
        }
        const size_t s0 = ci % (size_t)nseg[0], s1 = (ci / (size_t)nseg[0]) % (size_t)nseg[1],
                     s2 = ci / ((size_t)nseg[0] * (size_t)nseg[1]);
        for (int k = 0; k < q[2]; ++k)
            for (int j = 0; j < q[1]; ++j) {
                const size_t src =
                    ((s2 * (size_t)q[2] + (size_t)k) * N1 + s1 * (size_t)q[1] + (size_t)j) * N0 +
                    s0 * (size_t)q[0];
                const size_t dstp = ((size_t)k * (size_t)q[1] + (size_t)j) * (size_t)q[0];
                memcpy(cells[ci] + dstp * (size_t)nc, grid + src * (size_t)nc,
                       sizeof(double) * (size_t)q[0] * (size_t)nc);
            }
    }
    free(grid);
    if (st != SC_OK) {
        for (size_t ci = 0; cells && ci < count; ++ci)
            free(cells[ci]);
        free(cells);
        for (int d = 0; d < naxes; ++d)
            free(bounds[d]), bounds[d] = NULL;
        return st;
    }
    *cell_pw = cells;
    return SC_OK;
}

sc_status sc_nurbs_curve_to_bezier(const sc_nurbs_curve *c, sc_bezier_curve **out, int *count)
{
    if (!out || !count)
        return SC_ERR_INVALID;
    *out = NULL, *count = 0;
    if (!c || !degree_ok(c->degree, c->n_ctrl) || c->dim < 1 || c->dim > SC_MAX_DIM || !c->knots ||
        !c->ctrl || !c->weights || sc_nurbs_curve_validate(c, NULL) != SC_OK)
        return SC_ERR_INVALID;
    const int n[3] = {c->n_ctrl, 1, 1}, deg[3] = {c->degree, 0, 0};
    double *const knots[3] = {c->knots, NULL, NULL};
    double **cells, *bounds[3];
    int nseg[3];
    sc_status st = extract_cells(c->ctrl, c->weights, n, deg, knots, 1, c->dim, &cells, nseg, bounds);
    if (st != SC_OK)
        return st;
    sc_bezier_curve *res = sc_calloc((size_t)nseg[0], sizeof *res);
    if (!res) {
        for (int i = 0; i < nseg[0]; ++i)
            free(cells[i]);
        free(cells), free(bounds[0]);
        return SC_ERR_NOMEM;
    }
    for (int i = 0; i < nseg[0]; ++i)
        res[i] = (sc_bezier_curve){.degree = c->degree,
                                   .dim = c->dim,
                                   .pw = cells[i],
                                   .t0 = bounds[0][2 * i],
                                   .t1 = bounds[0][2 * i + 1]};
    free(cells), free(bounds[0]);
    *out = res, *count = nseg[0];
    return SC_OK;
}

sc_status sc_nurbs_surface_to_bezier(const sc_nurbs_surface *s, sc_bezier_surface **out, int *count)
{
    if (!out || !count)
        return SC_ERR_INVALID;
    *out = NULL, *count = 0;
    if (!s || !degree_ok(s->degree_u, s->n_u) || !degree_ok(s->degree_v, s->n_v) || s->dim != 3 ||
        !s->knots_u || !s->knots_v || !s->ctrl || !s->weights || sc_nurbs_surface_validate(s, NULL) != SC_OK)
        return SC_ERR_INVALID;
    const int n[3] = {s->n_u, s->n_v, 1}, deg[3] = {s->degree_u, s->degree_v, 0};
    double *const knots[3] = {s->knots_u, s->knots_v, NULL};
    double **cells, *bounds[3];
    int nseg[3];
    sc_status st = extract_cells(s->ctrl, s->weights, n, deg, knots, 2, 3, &cells, nseg, bounds);
    if (st != SC_OK)
        return st;
    const int total = nseg[0] * nseg[1];
    sc_bezier_surface *res = sc_calloc((size_t)total, sizeof *res);
    if (!res) {
        for (int i = 0; i < total; ++i)
            free(cells[i]);
    } else {
        for (int i = 0; i < total; ++i) {
            const int iu = i % nseg[0], iv = i / nseg[0];
            res[i] = (sc_bezier_surface){.degree_u = s->degree_u,
                                         .degree_v = s->degree_v,
                                         .pw = cells[i],
                                         .u0 = bounds[0][2 * iu],
                                         .u1 = bounds[0][2 * iu + 1],
                                         .v0 = bounds[1][2 * iv],
                                         .v1 = bounds[1][2 * iv + 1]};
        }
    }
    free(cells), free(bounds[0]), free(bounds[1]);
    if (!res)
        return SC_ERR_NOMEM;
    *out = res, *count = total;
    return SC_OK;
}

sc_status sc_nurbs_volume_to_bezier(const sc_nurbs_volume *v, sc_bezier_volume **out, int *count)
{
    if (!out || !count)
        return SC_ERR_INVALID;
    *out = NULL, *count = 0;
    if (!v || v->dim < 1 || v->dim > SC_MAX_DIM || !v->ctrl || !v->weights)
        return SC_ERR_INVALID;
    for (int d = 0; d < 3; ++d)
        if (!degree_ok(v->degree[d], v->n[d]) || !v->knots[d])
            return SC_ERR_INVALID;
    if (sc_nurbs_volume_validate(v, NULL) != SC_OK)
        return SC_ERR_INVALID;
    double *const knots[3] = {v->knots[0], v->knots[1], v->knots[2]};
    double **cells, *bounds[3];
    int nseg[3];
    sc_status st =
        extract_cells(v->ctrl, v->weights, v->n, v->degree, knots, 3, v->dim, &cells, nseg, bounds);
    if (st != SC_OK)
        return st;
    const size_t total = mul4((size_t)nseg[0], (size_t)nseg[1], (size_t)nseg[2], 1);
    sc_bezier_volume *res = total <= INT32_MAX ? sc_calloc(total, sizeof *res) : NULL;
    if (!res) {
        for (size_t i = 0; i < total; ++i)
            free(cells[i]);
    } else {
        for (size_t i = 0; i < total; ++i) {
            const size_t idx[3] = {i % (size_t)nseg[0], (i / (size_t)nseg[0]) % (size_t)nseg[1],
                                   i / ((size_t)nseg[0] * (size_t)nseg[1])};
            sc_bezier_volume *cell = &res[i];
            cell->dim = v->dim, cell->pw = cells[i];
            for (int d = 0; d < 3; ++d) {
                cell->degree[d] = v->degree[d];
                cell->lo[d] = bounds[d][2 * idx[d]], cell->hi[d] = bounds[d][2 * idx[d] + 1];
            }
        }
    }
    free(cells);
    for (int d = 0; d < 3; ++d)
        free(bounds[d]);
    if (!res)
        return SC_ERR_NOMEM;
    *out = res, *count = (int)total;
    return SC_OK;
}

void sc_bezier_curve_free(sc_bezier_curve *c)
{
    if (!c)
        return;
    free(c->pw);
    memset(c, 0, sizeof *c);
}

void sc_bezier_surface_free(sc_bezier_surface *s)
{
    if (!s)
        return;
    free(s->pw);
    memset(s, 0, sizeof *s);
}

void sc_bezier_volume_free(sc_bezier_volume *v)
{
    if (!v)
        return;
    free(v->pw);
    memset(v, 0, sizeof *v);
}

void sc_bezier_curves_free(sc_bezier_curve *arr, int count)
{
    for (int i = 0; arr && i < count; ++i)
        sc_bezier_curve_free(&arr[i]);
    free(arr);
}

void sc_bezier_surfaces_free(sc_bezier_surface *arr, int count)
{
    for (int i = 0; arr && i < count; ++i)
        sc_bezier_surface_free(&arr[i]);
    free(arr);
}

void sc_bezier_volumes_free(sc_bezier_volume *arr, int count)
{
    for (int i = 0; arr && i < count; ++i)
        sc_bezier_volume_free(&arr[i]);
    free(arr);
}
