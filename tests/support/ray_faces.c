#include "ray_faces.h"

#include "trim/reference.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct patch_grid {
    int face;
    const sc_bezier_surface *patch;
    sc_box3 box;   /* control points: contains the patch */
    sc_box3 *cell; /* grid x grid boxes of the sampled corners, padded */
} patch_grid;

struct sc_test_ray_faces {
    const sc_model *model;
    int grid;
    int n_patches;
    patch_grid *patches;
    sc_trim_reference *refs; /* per face; n_pieces 0 for untrimmed faces */
    double size;
};

static void pad(sc_box3 *b, double e)
{
    b->min = sc_v3_sub(b->min, sc_v3(e, e, e));
    b->max = sc_v3_add(b->max, sc_v3(e, e, e));
}

/* Slab test; the interval must reach beyond t > 0. */
static int ray_box(sc_box3 b, sc_vec3 o, sc_vec3 d)
{
    double t0 = 0, t1 = DBL_MAX;
    const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
    const double lo[3] = {b.min.x, b.min.y, b.min.z}, hi[3] = {b.max.x, b.max.y, b.max.z};
    for (int k = 0; k < 3; ++k) {
        if (fabs(dd[k]) < 1e-300) {
            if (oo[k] < lo[k] || oo[k] > hi[k])
                return 0;
            continue;
        }
        double a = (lo[k] - oo[k]) / dd[k], c = (hi[k] - oo[k]) / dd[k];
        if (a > c) {
            double s = a;
            a = c, c = s;
        }
        t0 = a > t0 ? a : t0;
        t1 = c < t1 ? c : t1;
        if (t0 > t1)
            return 0;
    }
    return 1;
}

static sc_vec3 eval(const sc_bezier_surface *p, double u, double v, sc_vec3 *du, sc_vec3 *dv)
{
    double x[3], a[3], b[3];
    sc_bezier_surface_eval(p, u, v, x, a, b);
    if (du)
        *du = sc_v3(a[0], a[1], a[2]), *dv = sc_v3(b[0], b[1], b[2]);
    return sc_v3(x[0], x[1], x[2]);
}

sc_test_ray_faces *sc_test_ray_faces_create(const sc_model *model, int grid)
{
    sc_test_ray_faces *rf = calloc(1, sizeof *rf);
    rf->model = model;
    rf->grid = grid;
    rf->size = sc_model_size(model);
    rf->refs = calloc((size_t)model->n_faces + 1, sizeof *rf->refs);
    int total = 0;
    for (int f = 0; f < model->n_faces; ++f)
        total += model->faces[f].n_patches;
    rf->patches = calloc((size_t)total + 1, sizeof *rf->patches);
    for (int f = 0; f < model->n_faces; ++f) {
        const sc_face *face = &model->faces[f];
        sc_error err = {0};
        if (face->n_loops > 0 && sc_trim_reference_build(face, &rf->refs[f], &err) != SC_OK)
            memset(&rf->refs[f], 0, sizeof rf->refs[f]);
        for (int i = 0; i < face->n_patches; ++i) {
            const sc_bezier_surface *p = &face->patches[i];
            patch_grid *g = &rf->patches[rf->n_patches++];
            g->face = f;
            g->patch = p;
            g->box = sc_box3_empty();
            int n = (p->degree_u + 1) * (p->degree_v + 1);
            for (int k = 0; k < n; ++k) {
                const double *q = p->pw + 4 * k;
                sc_box3_add(&g->box, sc_v3(q[0] / q[3], q[1] / q[3], q[2] / q[3]));
            }
            pad(&g->box, 1e-9 * rf->size);
            /* Cell boxes of the sampled corners, padded by a quarter of the cell's diagonal: the
             * exact surface bulges out of the flat cell by its sagitta, far less than that for
             * the grid sizes used; the pad only widens the candidate set. */
            sc_vec3 *pts = malloc(sizeof *pts * (size_t)(grid + 1) * (size_t)(grid + 1));
            for (int j = 0; j <= grid; ++j)
                for (int k = 0; k <= grid; ++k)
                    pts[j * (grid + 1) + k] = eval(p, (double)k / grid, (double)j / grid, NULL, NULL);
            g->cell = malloc(sizeof *g->cell * (size_t)grid * (size_t)grid);
            for (int j = 0; j < grid; ++j)
                for (int k = 0; k < grid; ++k) {
                    sc_box3 b = sc_box3_empty();
                    for (int c = 0; c < 4; ++c)
                        sc_box3_add(&b, pts[(j + (c >> 1)) * (grid + 1) + k + (c & 1)]);
                    pad(&b, 0.25 * sc_box3_diag(b) + 1e-9 * rf->size);
                    g->cell[j * grid + k] = b;
                }
            free(pts);
        }
    }
    return rf;
}

void sc_test_ray_faces_destroy(sc_test_ray_faces *rf)
{
    if (!rf)
        return;
    for (int i = 0; i < rf->n_patches; ++i)
        free(rf->patches[i].cell);
    for (int f = 0; f < rf->model->n_faces; ++f)
        sc_trim_reference_free(&rf->refs[f]);
    free(rf->patches);
    free(rf->refs);
    free(rf);
}

int sc_test_ray_faces_inside(const sc_test_ray_faces *rf, int face, double u, double v)
{
    if (rf->model->faces[face].n_loops == 0)
        return 1;
    return sc_trim_reference_classify(&rf->refs[face], sc_v2(u, v));
}

double sc_test_ray_faces_trim_distance(const sc_test_ray_faces *rf, int face, double u, double v)
{
    if (rf->model->faces[face].n_loops == 0)
        return DBL_MAX;
    return sc_trim_reference_distance(&rf->refs[face], sc_v2(u, v));
}

/* Newton on S(u,v) - (o + t d) = 0 from (u,v) with t from the projection on the ray; returns 1
 * when it converged to a point of the closed patch domain. */
static int newton(const sc_bezier_surface *p, sc_vec3 o, sc_vec3 d, double tol, double *pu, double *pv,
                  double *pt, double *cos_view)
{
    double u = *pu, v = *pv, t = sc_v3_dot(sc_v3_sub(eval(p, u, v, NULL, NULL), o), d);
    for (int it = 0; it < 30; ++it) {
        sc_vec3 su, sv;
        sc_vec3 f = sc_v3_sub(eval(p, u, v, &su, &sv), sc_v3_add(o, sc_v3_scale(d, t)));
        if (sc_v3_len(f) < tol) {
            sc_vec3 n = sc_v3_cross(su, sv);
            double ln = sc_v3_len(n);
            if (u < -1e-9 || u > 1 + 1e-9 || v < -1e-9 || v > 1 + 1e-9 || t <= 0 || !(ln > 0))
                return 0;
            *pu = fmin(fmax(u, 0), 1), *pv = fmin(fmax(v, 0), 1), *pt = t;
            *cos_view = fabs(sc_v3_dot(n, d)) / ln;
            return 1;
        }
        /* [su sv -d] (du dv dt)^T = -f by Cramer's rule. */
        sc_vec3 nd = sc_v3_scale(d, -1.0);
        double det = sc_v3_dot(su, sc_v3_cross(sv, nd));
        if (!(fabs(det) > 1e-300))
            return 0;
        sc_vec3 r = sc_v3_scale(f, -1.0);
        double du = sc_v3_dot(r, sc_v3_cross(sv, nd)) / det;
        double dv = sc_v3_dot(su, sc_v3_cross(r, nd)) / det;
        double dt = sc_v3_dot(su, sc_v3_cross(sv, r)) / det;
        /* Damped: stay near the patch so that a start point does not jump to a far branch. */
        double s = fmax(fabs(du), fabs(dv));
        if (s > 0.25)
            du *= 0.25 / s, dv *= 0.25 / s, dt *= 0.25 / s;
        u += du, v += dv, t += dt;
        if (u < -0.5 || u > 1.5 || v < -0.5 || v > 1.5)
            return 0;
    }
    return 0;
}

typedef struct candidate {
    int face;
    double t, u, v, cos_view;
} candidate;

static int by_t(const void *a, const void *b)
{
    double x = ((const candidate *)a)->t, y = ((const candidate *)b)->t;
    return (x > y) - (x < y);
}

sc_test_ray_hit sc_test_ray_faces_cast(const sc_test_ray_faces *rf, sc_vec3 o, sc_vec3 d)
{
    enum { MAX_CAND = 256 };
    candidate cand[MAX_CAND];
    int n = 0;
    const int g = rf->grid;
    const double tol = 1e-10 * rf->size;
    for (int i = 0; i < rf->n_patches; ++i) {
        const patch_grid *pg = &rf->patches[i];
        if (!ray_box(pg->box, o, d))
            continue;
        for (int c = 0; c < g * g; ++c) {
            if (!ray_box(pg->cell[c], o, d))
                continue;
            double u = ((c % g) + 0.5) / g, v = ((c / g) + 0.5) / g, t, cv;
            if (!newton(pg->patch, o, d, tol, &u, &v, &t, &cv))
                continue;
            /* Neighbouring cells converge to the same point: keep one of each. */
            int dup = 0;
            for (int k = 0; k < n && !dup; ++k)
                dup = cand[k].face == pg->face && fabs(cand[k].t - t) < 1e-7 * rf->size;
            if (dup || n == MAX_CAND)
                continue;
            const sc_bezier_surface *p = pg->patch;
            cand[n++] =
                (candidate){pg->face, t, p->u0 + u * (p->u1 - p->u0), p->v0 + v * (p->v1 - p->v0), cv};
        }
    }
    qsort(cand, (size_t)n, sizeof *cand, by_t);
    for (int k = 0; k < n; ++k)
        if (sc_test_ray_faces_inside(rf, cand[k].face, cand[k].u, cand[k].v))
            return (sc_test_ray_hit){cand[k].face, cand[k].t, cand[k].u, cand[k].v, cand[k].cos_view};
    return (sc_test_ray_hit){.face = -1};
}
