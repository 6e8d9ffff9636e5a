/* Grid-based ray caster after Üffinger et al. [141]: parallelepipeds, regular grid, 3D DDA with
 * mailboxing, ray–parallelepiped slabs (thesis §4.6, §4.8, Fig. 4.14). */
#include "volume/grid_caster.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/nurbs.h"
#include "volume/ray_intervals.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_GRID_CELLS = 1 << 26, HEURISTIC_STEPS = 12 };

static double vget(sc_vec3 v, int k)
{
    return k == 0 ? v.x : k == 1 ? v.y : v.z;
}

static sc_vec3 net_point(const sc_bezier_surface *s, int i, int j)
{
    const double *p = s->pw + 4 * ((size_t)j * (size_t)(s->degree_u + 1) + (size_t)i);
    return sc_v3(p[0] / p[3], p[1] / p[3], p[2] / p[3]);
}

static void to_plane(const sc_grid_face *gf, sc_vec3 p, double out[2])
{
    const sc_vec3 d = sc_v3_sub(p, gf->plane_origin);
    out[0] = sc_v3_dot(d, gf->plane_u), out[1] = sc_v3_dot(d, gf->plane_v);
}

/* Parallelepiped and guess plane of one face; 0 for a bad degree or a non-finite control point. */
static int fit_face(const sc_bezier_surface *s, sc_grid_face *gf)
{
    if (!s->pw || s->degree_u < 1 || s->degree_v < 1 || s->degree_u > SC_MAX_DEGREE ||
        s->degree_v > SC_MAX_DEGREE)
        return 0;
    const int nu = s->degree_u + 1, nv = s->degree_v + 1, n = nu * nv;
    sc_vec3 pts[(SC_MAX_DEGREE + 1) * (SC_MAX_DEGREE + 1)];
    sc_box3 aabb = sc_box3_empty();
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const sc_vec3 p = net_point(s, i, j);
            if (!isfinite(p.x) || !isfinite(p.y) || !isfinite(p.z))
                return 0;
            pts[j * nu + i] = p;
            sc_box3_add(&aabb, p);
        }
    const double diag = sc_box3_diag(aabb);
    gf->box = sc_obb_fit(pts, n);
    int thin = 0;
    for (int k = 0; k < 3; ++k) {
        gf->box.half[k] = fmax(gf->box.half[k] + 1e-9 * diag, 1e-6 * diag);
        thin = gf->box.half[k] < gf->box.half[thin] ? k : thin;
    }
    const sc_vec3 c00 = pts[0], c10 = pts[nu - 1], c01 = pts[(nv - 1) * nu], c11 = pts[n - 1];
    sc_vec3 normal = sc_v3_cross(sc_v3_sub(c11, c00), sc_v3_sub(c01, c10));
    if (!(sc_v3_len(normal) > 1e-12 * diag * diag))
        normal = gf->box.axis[thin]; /* corners collapsed to a line: the box's thin axis */
    normal = sc_v3_norm(normal);
    sc_vec3 eu = sc_v3_add(sc_v3_sub(c10, c00), sc_v3_sub(c11, c01));
    eu = sc_v3_sub(eu, sc_v3_scale(normal, sc_v3_dot(eu, normal)));
    if (!(sc_v3_len(eu) > 1e-12 * diag))
        eu = gf->box.axis[(thin + 1) % 3];
    gf->plane_u = sc_v3_norm(eu);
    gf->plane_v = sc_v3_norm(sc_v3_cross(normal, gf->plane_u));
    gf->plane_origin = c00;
    const sc_vec3 corners[4] = {c00, c10, c01, c11};
    for (int k = 0; k < 4; ++k)
        to_plane(gf, corners[k], gf->corner[k]);
    return 1;
}

/* Inverse of the bilinear map of the projected corners at point p (see the header). */
static void guess_uv(const sc_grid_face *gf, sc_vec3 p, double uv[2])
{
    const double(*q)[2] = gf->corner;
    double x[2];
    to_plane(gf, p, x);
    double u = 0.5, v = 0.5;
    for (int it = 0; it < 8; ++it) {
        double F[2], Fu[2], Fv[2];
        for (int k = 0; k < 2; ++k) {
            F[k] = (1 - u) * (1 - v) * q[0][k] + u * (1 - v) * q[1][k] + (1 - u) * v * q[2][k] +
                   u * v * q[3][k] - x[k];
            Fu[k] = (1 - v) * (q[1][k] - q[0][k]) + v * (q[3][k] - q[2][k]);
            Fv[k] = (1 - u) * (q[2][k] - q[0][k]) + u * (q[3][k] - q[1][k]);
        }
        const double det = Fu[0] * Fv[1] - Fu[1] * Fv[0];
        if (!(fabs(det) > 0))
            break; /* degenerate quadrilateral: keep what we have */
        u = fmin(fmax(u - (F[0] * Fv[1] - F[1] * Fv[0]) / det, -0.5), 1.5);
        v = fmin(fmax(v - (Fu[0] * F[1] - Fu[1] * F[0]) / det, -0.5), 1.5);
    }
    uv[0] = fmin(fmax(u, 0), 1), uv[1] = fmin(fmax(v, 0), 1);
}

sc_box3 sc_grid_caster_cell_box(const sc_grid_caster *g, int x, int y, int z)
{
    const sc_vec3 m = g->bounds.min;
    const double *h = g->cell;
    return (sc_box3){{m.x + x * h[0], m.y + y * h[1], m.z + z * h[2]},
                     {m.x + (x + 1) * h[0], m.y + (y + 1) * h[1], m.z + (z + 1) * h[2]}};
}

/* Separating-axis test of a parallelepiped and an axis-aligned box (centre c, half extents e):
 * 3 + 3 face normals and the 9 edge cross products. Near-parallel cross products are skipped,
 * which can only report more overlaps. */
static int box_overlap(const sc_obb *b, sc_vec3 c, const double e[3])
{
    const sc_vec3 ex[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const sc_vec3 t = sc_v3_sub(b->center, c);
    sc_vec3 axes[15];
    int n = 0;
    for (int i = 0; i < 3; ++i)
        axes[n++] = ex[i], axes[n++] = b->axis[i];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const sc_vec3 l = sc_v3_cross(ex[i], b->axis[j]);
            if (sc_v3_len(l) > 1e-9)
                axes[n++] = l;
        }
    for (int a = 0; a < n; ++a) {
        const sc_vec3 l = axes[a];
        const double ra = e[0] * fabs(l.x) + e[1] * fabs(l.y) + e[2] * fabs(l.z);
        double rb = 0;
        for (int m = 0; m < 3; ++m)
            rb += b->half[m] * fabs(sc_v3_dot(l, b->axis[m]));
        if (fabs(sc_v3_dot(t, l)) > ra + rb)
            return 0;
    }
    return 1;
}

/* Axis-aligned extent of a parallelepiped. */
static sc_box3 obb_aabb(const sc_obb *b)
{
    sc_vec3 corners[8];
    sc_obb_corners(b, corners);
    sc_box3 r = sc_box3_empty();
    for (int i = 0; i < 8; ++i)
        sc_box3_add(&r, corners[i]);
    return r;
}

/* One pass over every (face, overlapped grid cell) pair at the grid's current resolution:
 * counts[cell] += 1 when list is NULL, else list[cursor[cell]++] = face. Returns the pairs. */
static size_t overlap_pass(const sc_grid_caster *g, int *counts, int *list, int *cursor)
{
    const double eps = 1e-9 * sc_box3_diag(g->bounds);
    const double e[3] = {0.5 * g->cell[0] + eps, 0.5 * g->cell[1] + eps, 0.5 * g->cell[2] + eps};
    size_t pairs = 0;
    for (int f = 0; f < g->n_faces; ++f) {
        const sc_box3 bb = obb_aabb(&g->faces[f].box);
        int lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            const double m = vget(g->bounds.min, k);
            lo[k] = (int)floor((vget(bb.min, k) - eps - m) / g->cell[k]);
            hi[k] = (int)floor((vget(bb.max, k) + eps - m) / g->cell[k]);
            lo[k] = lo[k] < 0 ? 0 : lo[k], hi[k] = hi[k] >= g->res[k] ? g->res[k] - 1 : hi[k];
        }
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) {
                    const sc_box3 cb = sc_grid_caster_cell_box(g, x, y, z);
                    const sc_vec3 c = sc_v3_scale(sc_v3_add(cb.min, cb.max), 0.5);
                    if (!box_overlap(&g->faces[f].box, c, e))
                        continue;
                    const int idx = (z * g->res[1] + y) * g->res[0] + x;
                    if (list)
                        list[cursor[idx]++] = f;
                    else
                        ++counts[idx];
                    ++pairs;
                }
    }
    return pairs;
}

static void set_resolution(sc_grid_caster *g, const int res[3])
{
    for (int k = 0; k < 3; ++k) {
        g->res[k] = res[k];
        g->cell[k] = (vget(g->bounds.max, k) - vget(g->bounds.min, k)) / res[k];
    }
}

/* Cubic cells of edge h (rounded up to whole cells per axis); the product in *cells. */
static void resolution_for(const sc_grid_caster *g, double h, int res[3], double *cells)
{
    *cells = 1;
    for (int k = 0; k < 3; ++k) {
        const double r = ceil((vget(g->bounds.max, k) - vget(g->bounds.min, k)) / h - 1e-9);
        res[k] = r < 1 ? 1 : r > (1 << 20) ? (1 << 20) : (int)r;
        *cells *= res[k];
    }
}

/* Mean faces per non-empty grid cell at resolution res; -1 without memory. */
static double mean_per_cell(sc_grid_caster *g, const int res[3])
{
    set_resolution(g, res);
    const int n = sc_grid_caster_n_cells(g);
    int *counts = sc_calloc((size_t)n, sizeof *counts);
    if (!counts)
        return -1;
    const size_t pairs = overlap_pass(g, counts, NULL, NULL);
    int nonempty = 0;
    for (int i = 0; i < n; ++i)
        nonempty += counts[i] > 0;
    free(counts);
    return nonempty ? (double)pairs / nonempty : 0;
}

/* The resolution heuristic of the header. */
static sc_status choose_resolution(sc_grid_caster *g, const sc_grid_caster_desc *desc, int res[3],
                                   sc_error *err)
{
    const double target = desc->faces_per_cell > 0 ? desc->faces_per_cell : 4;
    const double cap = desc->max_grid_cells > 0 ? desc->max_grid_cells : 1 << 20;
    double ext = 0, vol = 1, cells;
    for (int k = 0; k < 3; ++k) {
        const double e = vget(g->bounds.max, k) - vget(g->bounds.min, k);
        ext = fmax(ext, e), vol *= e;
    }
    double h_fine = cbrt(vol / cap);
    for (resolution_for(g, h_fine, res, &cells); cells > cap; resolution_for(g, h_fine, res, &cells))
        h_fine *= 1.01;
    double lo = log(h_fine), hi = log(ext);
    const double fine = mean_per_cell(g, res);
    if (fine < 0)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a %d-cell grid", (int)cells);
    if (fine > target || hi <= lo)
        return SC_OK; /* even the finest allowed grid misses the target: take it */
    resolution_for(g, ext, res, &cells);
    if (mean_per_cell(g, res) <= target)
        return SC_OK;
    for (int it = 0; it < HEURISTIC_STEPS; ++it) {
        const double mid = 0.5 * (lo + hi);
        resolution_for(g, exp(mid), res, &cells);
        const double m = mean_per_cell(g, res);
        if (m < 0)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a %d-cell grid", (int)cells);
        if (m <= target)
            lo = mid;
        else
            hi = mid;
    }
    resolution_for(g, exp(lo), res, &cells);
    return SC_OK;
}

static sc_status fill_lists(sc_grid_caster *g, sc_error *err)
{
    const int n = sc_grid_caster_n_cells(g);
    int *counts = sc_calloc((size_t)n, sizeof *counts);
    g->start = sc_calloc((size_t)n + 1, sizeof *g->start);
    if (!counts || !g->start) {
        free(counts);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a %d-cell grid", n);
    }
    const size_t pairs = overlap_pass(g, counts, NULL, NULL);
    if (pairs > INT_MAX) {
        free(counts);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "%zu grid entries exceed the index range", pairs);
    }
    for (int i = 0; i < n; ++i) {
        g->start[i + 1] = g->start[i] + counts[i];
        g->n_nonempty += counts[i] > 0;
        g->max_per_cell = counts[i] > g->max_per_cell ? counts[i] : g->max_per_cell;
        counts[i] = g->start[i]; /* now the write cursor */
    }
    g->list = sc_calloc(pairs + 1, sizeof *g->list);
    if (!g->list) {
        free(counts);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %zu grid entries", pairs);
    }
    overlap_pass(g, NULL, g->list, counts);
    free(counts);
    g->n_entries = (long)pairs;
    g->bytes =
        sizeof *g->faces * (size_t)g->n_faces + sizeof *g->start * ((size_t)n + 1) + sizeof *g->list * pairs;
    return SC_OK;
}

sc_status sc_grid_caster_build(const sc_volume_faces *faces, const sc_grid_caster_desc *desc,
                               sc_grid_caster **out, sc_error *err)
{
    *out = NULL;
    const sc_grid_caster_desc def = {0};
    desc = desc ? desc : &def;
    if (!faces || faces->n_faces <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "grid caster: no faces");
    const int *r = desc->resolution;
    const int given = r[0] != 0 || r[1] != 0 || r[2] != 0;
    if (given && (r[0] <= 0 || r[1] <= 0 || r[2] <= 0 || (double)r[0] * r[1] * r[2] > MAX_GRID_CELLS))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "grid caster: resolution %d x %d x %d is not 1 .. %d cells", r[0], r[1], r[2],
                            MAX_GRID_CELLS);
    if (desc->faces_per_cell < 0 || !isfinite(desc->faces_per_cell) || desc->max_grid_cells < 0 ||
        desc->max_grid_cells > MAX_GRID_CELLS)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "grid caster: bad heuristic parameters");
    sc_grid_caster *g = sc_calloc(1, sizeof *g);
    if (g)
        g->faces = sc_calloc((size_t)faces->n_faces, sizeof *g->faces);
    if (!g || !g->faces) {
        sc_grid_caster_destroy(g);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %d parallelepipeds",
                            faces->n_faces);
    }
    g->n_faces = faces->n_faces;
    g->bounds = sc_box3_empty();
    for (int f = 0; f < faces->n_faces; ++f) {
        if (!fit_face(&faces->faces[f].surf, &g->faces[f])) {
            sc_grid_caster_destroy(g);
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, f,
                                "grid caster: face %d has a bad degree or a non-finite control point", f);
        }
        const sc_box3 bb = obb_aabb(&g->faces[f].box);
        sc_box3_add(&g->bounds, bb.min), sc_box3_add(&g->bounds, bb.max);
    }
    int res[3] = {r[0], r[1], r[2]};
    sc_status st = given ? SC_OK : choose_resolution(g, desc, res, err);
    if (st == SC_OK) {
        set_resolution(g, res);
        st = fill_lists(g, err);
    }
    if (st != SC_OK) {
        sc_grid_caster_destroy(g);
        return st;
    }
    *out = g;
    return SC_OK;
}

void sc_grid_caster_destroy(sc_grid_caster *g)
{
    if (!g)
        return;
    free(g->faces), free(g->start), free(g->list);
    free(g);
}

/* Slab intersection of o + t d with the box [lo, hi] (per axis, in some frame). */
static int slabs(const double o[3], const double d[3], const double lo[3], const double hi[3], double *t0,
                 double *t1)
{
    double a = -INFINITY, b = INFINITY;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k])
                return 0;
            continue;
        }
        double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
        if (ta > tb) {
            const double s = ta;
            ta = tb, tb = s;
        }
        a = fmax(a, ta), b = fmin(b, tb);
    }
    *t0 = a, *t1 = b;
    return a <= b;
}

int sc_grid_dda_begin(const sc_grid_caster *g, const sc_ray_frame *fr, double t_min, sc_grid_dda *it)
{
    memset(it, 0, sizeof *it);
    it->g = g, it->done = 1;
    memcpy(it->o, fr->o, sizeof it->o), memcpy(it->d, fr->d, sizeof it->d);
    const double lo[3] = {g->bounds.min.x, g->bounds.min.y, g->bounds.min.z};
    const double hi[3] = {g->bounds.max.x, g->bounds.max.y, g->bounds.max.z};
    double t0, t1;
    if (!slabs(fr->o, fr->d, lo, hi, &t0, &t1) || t1 < t_min)
        return 0;
    t0 = fmax(t0, t_min);
    for (int k = 0; k < 3; ++k) {
        /* Clamped as a double: a far origin makes the entry point inexact, and converting an
         * out-of-range double to int is undefined. */
        const double c = floor((fr->o[k] + t0 * fr->d[k] - lo[k]) / g->cell[k]);
        it->cell[k] = !(c >= 0) ? 0 : c >= g->res[k] ? g->res[k] - 1 : (int)c;
        it->step[k] = fr->d[k] > 0 ? 1 : fr->d[k] < 0 ? -1 : 0;
    }
    it->t_end = t1, it->done = 0;
    return 1;
}

int sc_grid_dda_next(sc_grid_dda *it, int *cell_index)
{
    if (it->done)
        return 0;
    const sc_grid_caster *g = it->g;
    *cell_index = (it->cell[2] * g->res[1] + it->cell[1]) * g->res[0] + it->cell[0];
    /* The next grid plane crossed; recomputed from the cell index (not accumulated), so the walk
     * agrees with sc_grid_caster_cell_box to rounding. */
    int axis = -1;
    double best = INFINITY;
    for (int k = 0; k < 3; ++k) {
        if (!it->step[k])
            continue;
        const double plane = vget(g->bounds.min, k) + (it->cell[k] + (it->step[k] > 0)) * g->cell[k];
        const double t = (plane - it->o[k]) / it->d[k];
        if (t < best)
            best = t, axis = k;
    }
    if (axis < 0 || best > it->t_end) {
        it->done = 1;
        return 1;
    }
    it->cell[axis] += it->step[axis];
    if (it->cell[axis] < 0 || it->cell[axis] >= g->res[axis])
        it->done = 1;
    return 1;
}

sc_status sc_grid_mailbox_init(sc_grid_mailbox *mb, const sc_grid_caster *g, sc_error *err)
{
    memset(mb, 0, sizeof *mb);
    mb->stamp = sc_calloc((size_t)g->n_faces, sizeof *mb->stamp);
    if (!mb->stamp)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a %d-face mailbox", g->n_faces);
    mb->n_faces = g->n_faces;
    return SC_OK;
}

void sc_grid_mailbox_free(sc_grid_mailbox *mb)
{
    free(mb->stamp);
    memset(mb, 0, sizeof *mb);
}

int sc_grid_caster_face_ray(const sc_grid_caster *g, int f, const sc_ray_frame *fr, sc_face_interval *iv)
{
    const sc_grid_face *gf = &g->faces[f];
    const sc_vec3 o = sc_v3(fr->o[0], fr->o[1], fr->o[2]), d = sc_v3(fr->d[0], fr->d[1], fr->d[2]);
    const sc_vec3 rel = sc_v3_sub(o, gf->box.center);
    double lo[3], hi[3], ol[3], dl[3];
    for (int k = 0; k < 3; ++k) {
        ol[k] = sc_v3_dot(rel, gf->box.axis[k]), dl[k] = sc_v3_dot(d, gf->box.axis[k]);
        lo[k] = -gf->box.half[k], hi[k] = gf->box.half[k];
    }
    double t0, t1;
    if (!slabs(ol, dl, lo, hi, &t0, &t1))
        return 0;
    iv->face = f, iv->t0 = t0, iv->t1 = t1;
    guess_uv(gf, sc_v3_add(o, sc_v3_scale(d, t0)), iv->uv0);
    guess_uv(gf, sc_v3_add(o, sc_v3_scale(d, t1)), iv->uv1);
    return 1;
}

int sc_grid_caster_ray(const sc_grid_caster *g, sc_grid_mailbox *mb, const sc_volume_cells *cells,
                       const sc_volume_faces *faces, const sc_ray_frame *fr, const double *iso, int n_iso,
                       sc_face_interval *out, int max_out, int *total, sc_grid_ray_stats *stats)
{
    if (mb->n_faces != g->n_faces) {
        if (total)
            *total = 0;
        return 0; /* a mailbox of another grid */
    }
    if (++mb->ray == 0) { /* stamps wrapped around: forget them all */
        memset(mb->stamp, 0, sizeof *mb->stamp * (size_t)mb->n_faces);
        mb->ray = 1;
    }
    int n = 0, all = 0;
    sc_grid_dda it;
    sc_grid_dda_begin(g, fr, 0, &it);
    for (int c; sc_grid_dda_next(&it, &c);) {
        if (stats)
            ++stats->grid_cells;
        for (int e = g->start[c]; e < g->start[c + 1]; ++e) {
            const int f = g->list[e];
            if (mb->stamp[f] == mb->ray)
                continue;
            mb->stamp[f] = mb->ray;
            if (!sc_volume_face_visible_any(faces, cells, f, iso, n_iso))
                continue;
            if (stats)
                ++stats->box_tests;
            sc_face_interval iv;
            if (!sc_grid_caster_face_ray(g, f, fr, &iv) || iv.t1 < 0)
                continue;
            ++all;
            n = sc_face_interval_insert(out, n, max_out, &iv);
        }
    }
    if (total)
        *total = all;
    return n;
}
