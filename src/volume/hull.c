/* Face hulls with libqhull_r and the ray–hull interval that stands in for rasterisation. */
#include "volume/hull.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/bbox.h"

#include <libqhull_r/qhull_ra.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* qhull needs a FILE for its messages; a memory stream turns them into the sc_error text. */
typedef struct qh_msgs {
    FILE *f;
    char *buf;
    size_t len;
} qh_msgs;

static sc_status run_qhull(const double *pts, const double *uvs, int n, sc_volume_hull *out, sc_error *err)
{
    qh_msgs m = {0};
    m.f = open_memstream(&m.buf, &m.len);
    if (!m.f)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for qhull messages");
    coordT *coords = sc_calloc((size_t)n * 3, sizeof *coords);
    if (!coords) {
        fclose(m.f), free(m.buf);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %d hull points", n);
    }
    memcpy(coords, pts, sizeof(double) * 3 * (size_t)n);
    /* Diagonal of the points' box: the scale of "a point lies on a facet's plane". */
    double lo[3] = {pts[0], pts[1], pts[2]}, hi[3] = {pts[0], pts[1], pts[2]}, extent = 0;
    for (int i = 1; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            lo[c] = fmin(lo[c], pts[3 * i + c]), hi[c] = fmax(hi[c], pts[3 * i + c]);
    for (int c = 0; c < 3; ++c)
        extent += (hi[c] - lo[c]) * (hi[c] - lo[c]);
    extent = sqrt(extent);
    qhT qh_storage, *qh = &qh_storage;
    qh_zero(qh, m.f);
    /* QJ joggles the input instead of merging near-coplanar facets: every facet is a triangle,
     * and a control net with many nearly coplanar points (terrificPart01) no longer spends
     * minutes in qh_mergesimplex as it did with Qt. The joggle (~1e-11 relative) is far below
     * the hull's role as a conservative proxy. */
    char cmd[] = "qhull QJ";
    int code = qh_new_qhull(qh, 3, n, coords, False, cmd, NULL, m.f);
    sc_status st = SC_OK;
    if (code != 0) {
        fflush(m.f);
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "qhull failed (code %d): %.300s", code,
                          m.buf ? m.buf : "");
    } else {
        int *map = sc_calloc((size_t)n, sizeof *map);
        out->tris = sc_calloc((size_t)qh->num_facets * 3 + 1, sizeof *out->tris);
        out->pos = sc_calloc((size_t)n * 3, sizeof *out->pos);
        out->uv = sc_calloc((size_t)n * 2, sizeof *out->uv);
        out->planes = sc_calloc((size_t)qh->num_facets * 4 + 1, sizeof *out->planes);
        if (!map || !out->tris || !out->pos || !out->uv || !out->planes) {
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a hull");
        } else {
            for (int i = 0; i < n; ++i)
                map[i] = -1;
            facetT *facet;
            vertexT *vertex, **vertexp;
            FORALLfacets
            {
                int id[3], k = 0;
                FOREACHvertex_(facet->vertices)
                {
                    if (k < 3)
                        id[k] = qh_pointid(qh, vertex->point);
                    ++k;
                }
                if (k != 3)
                    continue; /* "QJ" output is simplicial: every facet is a triangle */
                const double *a = pts + 3 * id[0], *b = pts + 3 * id[1], *c = pts + 3 * id[2];
                sc_vec3 nrm = sc_v3_cross(sc_v3(b[0] - a[0], b[1] - a[1], b[2] - a[2]),
                                          sc_v3(c[0] - a[0], c[1] - a[1], c[2] - a[2]));
                /* The clipping plane of the facet (sc_volume_hull_ray): the plane of its three
                 * original control points where that plane supports the net (every control point
                 * on its inner side, to 1e-9 of the extent), else qhull's unit normal of the
                 * joggled hull moved out to the farthest control point. A sliver of nearly
                 * collinear points (straight net rows: terrificPart01, chairStand) tilts its own
                 * plane by joggle / width; clipped by it the hull lost up to 4 % of the model
                 * size, so rays missed their cell exits. Supporting planes keep the polyhedron
                 * around every control point, hence the face. (qhull's normals everywhere would
                 * do that too, but move t0/t1 of healthy facets off the triangles' planes, which
                 * cost pole_u2p grazing hits whose guesses sit at an interval's end.) */
                const sc_vec3 fn = sc_v3(facet->normal[0], facet->normal[1], facet->normal[2]);
                const double sgn = sc_v3_dot(nrm, fn) < 0 ? -1.0 : 1.0;
                const double len = sc_v3_len(nrm);
                sc_vec3 pn = fn;
                double offset = -INFINITY, own = -INFINITY;
                if (len > 0) {
                    const sc_vec3 on = sc_v3_scale(nrm, sgn / len);
                    const double oc = sc_v3_dot(on, sc_v3(a[0], a[1], a[2]));
                    for (int q = 0; q < n; ++q)
                        own =
                            fmax(own, sc_v3_dot(on, sc_v3(pts[3 * q], pts[3 * q + 1], pts[3 * q + 2])) - oc);
                    if (own <= 1e-9 * extent)
                        pn = on, offset = oc;
                }
                if (offset == -INFINITY)
                    for (int q = 0; q < n; ++q)
                        offset =
                            fmax(offset, sc_v3_dot(fn, sc_v3(pts[3 * q], pts[3 * q + 1], pts[3 * q + 2])));
                for (int c = 0; c < 3; ++c) {
                    if (map[id[c]] < 0) {
                        map[id[c]] = out->n_verts;
                        memcpy(out->pos + 3 * out->n_verts, pts + 3 * id[c], 3 * sizeof(double));
                        memcpy(out->uv + 2 * out->n_verts, uvs + 2 * id[c], 2 * sizeof(double));
                        ++out->n_verts;
                    }
                }
                int flip = sgn < 0;
                double *pl = out->planes + 4 * out->n_tris;
                pl[0] = pn.x, pl[1] = pn.y, pl[2] = pn.z, pl[3] = offset;
                int *t = out->tris + 3 * out->n_tris++;
                t[0] = map[id[0]], t[1] = map[id[flip ? 2 : 1]], t[2] = map[id[flip ? 1 : 2]];
            }
        }
        free(map);
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong, totlong;
    qh_memfreeshort(qh, &curlong, &totlong);
    fclose(m.f), free(m.buf);
    free(coords);
    if (st != SC_OK)
        sc_volume_hull_free(out);
    return st;
}

sc_status sc_volume_hull_build(const sc_bezier_surface *s, double min_half_thickness, sc_volume_hull *out,
                               sc_error *err)
{
    if (!s || !s->pw || !out || s->degree_u < 1 || s->degree_v < 1 || s->degree_u > SC_MAX_DEGREE ||
        s->degree_v > SC_MAX_DEGREE)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_volume_hull_build: bad arguments");
    memset(out, 0, sizeof *out);
    const int nu = s->degree_u + 1, nv = s->degree_v + 1, n = nu * nv;
    /* Room for the prism: every point twice. */
    double *pts = sc_calloc((size_t)n * 6, sizeof *pts), *uvs = sc_calloc((size_t)n * 4, sizeof *uvs);
    sc_vec3 *v3 = sc_calloc((size_t)n, sizeof *v3);
    if (!pts || !uvs || !v3) {
        free(pts), free(uvs), free(v3);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a hull");
    }
    sc_status st = SC_OK;
    for (int j = 0; j < nv && st == SC_OK; ++j)
        for (int i = 0; i < nu; ++i) {
            const double *q = s->pw + 4 * (j * nu + i);
            double *p = pts + 3 * (j * nu + i);
            p[0] = q[0] / q[3], p[1] = q[1] / q[3], p[2] = q[2] / q[3];
            if (!(q[3] > 0) || !isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
                st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                  "control point (%d,%d) not finite or weight <= 0", i, j);
                break;
            }
            v3[j * nu + i] = sc_v3(p[0], p[1], p[2]);
            uvs[2 * (j * nu + i)] = (double)i / s->degree_u,
                              uvs[2 * (j * nu + i) + 1] = (double)j / s->degree_v;
        }
    sc_obb box = {0};
    if (st == SC_OK)
        box = sc_obb_fit(v3, n);
    double ext[3] = {box.half[0], box.half[1], box.half[2]};
    int thin = 0;
    for (int a = 1; a < 3; ++a)
        thin = ext[a] < ext[thin] ? a : thin;
    const double big = fmax(ext[0], fmax(ext[1], ext[2]));
    const double diag = 2 * sqrt(ext[0] * ext[0] + ext[1] * ext[1] + ext[2] * ext[2]);
    int others_tiny = 0;
    for (int a = 0; a < 3; ++a)
        others_tiny += a != thin && ext[a] <= 1e-12 * (big > 0 ? big : 1);
    if (st == SC_OK && (big <= 0 || others_tiny))
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                          "control net is collinear or a point (degenerate face)");
    /* Relative flatness below 1e-9 is beyond what qhull's precision handling resolves. */
    const int flat = st == SC_OK && ext[thin] <= 1e-9 * big;
    if (st == SC_OK && !flat) {
        sc_error qerr = {0};
        st = run_qhull(pts, uvs, n, out, &qerr);
        if (st == SC_ERR_NOMEM && err)
            *err = qerr;
        if (st == SC_OK || st == SC_ERR_NOMEM) {
            free(pts), free(uvs), free(v3);
            return st;
        }
        st = SC_OK; /* qhull's precision trouble on nearly flat input: the prism below */
    }
    if (st != SC_OK) {
        free(pts), free(uvs), free(v3);
        return st;
    }
    /* Prism around the best-fit plane, thick enough to cover the residual flatness. */
    const double h =
        fmax(fmax(min_half_thickness > 0 ? min_half_thickness : 1e-6 * diag, 2 * ext[thin]), 1e-300);
    const sc_vec3 nrm = box.axis[thin];
    for (int i = 0; i < n; ++i) {
        double *p = pts + 3 * i, *q = pts + 3 * (n + i);
        const double off = sc_v3_dot(sc_v3_sub(v3[i], box.center), nrm);
        for (int c = 0; c < 3; ++c) {
            const double nc = c == 0 ? nrm.x : c == 1 ? nrm.y : nrm.z;
            q[c] = p[c] - nc * off - nc * h;
            p[c] = p[c] - nc * off + nc * h;
        }
        uvs[2 * (n + i)] = uvs[2 * i], uvs[2 * (n + i) + 1] = uvs[2 * i + 1];
    }
    st = run_qhull(pts, uvs, 2 * n, out, err);
    out->flat = 1;
    free(pts), free(uvs), free(v3);
    return st;
}

void sc_volume_hull_free(sc_volume_hull *h)
{
    if (!h)
        return;
    free(h->pos), free(h->uv), free(h->tris), free(h->planes);
    memset(h, 0, sizeof *h);
}

sc_status sc_volume_hulls_build(const sc_volume_faces *faces, sc_volume_hull **out, sc_error *err)
{
    if (!faces || !out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_volume_hulls_build: bad arguments");
    *out = sc_calloc((size_t)(faces->n_faces > 0 ? faces->n_faces : 1), sizeof **out);
    if (!*out)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %d hulls", faces->n_faces);
    for (int i = 0; i < faces->n_faces; ++i) {
        sc_status st = sc_volume_hull_build(&faces->faces[i].surf, 0, &(*out)[i], err);
        if (st != SC_OK) {
            sc_error_prefix(err, "face %d (cell %d side %d)", i, faces->faces[i].cell, faces->faces[i].side);
            if (err)
                err->entity = i;
            sc_volume_hulls_free(*out, i);
            *out = NULL;
            return st;
        }
    }
    return SC_OK;
}

void sc_volume_hulls_free(sc_volume_hull *h, int n)
{
    for (int i = 0; h && i < n; ++i)
        sc_volume_hull_free(&h[i]);
    free(h);
}

/* Face parameters at point p on triangle tri, by barycentric interpolation (clamped). */
/* Face parameters at hull point p, interpolated over triangle tri (weights clamped). */
static void tri_uv(const sc_volume_hull *h, int tri, sc_vec3 p, double uv[2])
{
    const int *t = h->tris + 3 * tri;
    sc_vec3 a = sc_v3(h->pos[3 * t[0]], h->pos[3 * t[0] + 1], h->pos[3 * t[0] + 2]);
    sc_vec3 b = sc_v3(h->pos[3 * t[1]], h->pos[3 * t[1] + 1], h->pos[3 * t[1] + 2]);
    sc_vec3 c = sc_v3(h->pos[3 * t[2]], h->pos[3 * t[2] + 1], h->pos[3 * t[2] + 2]);
    sc_vec3 n = sc_v3_cross(sc_v3_sub(b, a), sc_v3_sub(c, a));
    double nn = sc_v3_dot(n, n);
    double wb = nn > 0 ? sc_v3_dot(sc_v3_cross(sc_v3_sub(p, a), sc_v3_sub(c, a)), n) / nn : 0;
    double wc = nn > 0 ? sc_v3_dot(sc_v3_cross(sc_v3_sub(b, a), sc_v3_sub(p, a)), n) / nn : 0;
    wb = fmin(fmax(wb, 0), 1), wc = fmin(fmax(wc, 0), 1 - wb);
    const double wa = 1 - wb - wc;
    for (int k = 0; k < 2; ++k)
        uv[k] = wa * h->uv[2 * t[0] + k] + wb * h->uv[2 * t[1] + k] + wc * h->uv[2 * t[2] + k];
}

int sc_volume_hull_ray(const sc_volume_hull *h, const double o[3], const double d[3], double *t0, double *t1,
                       double uv0[2], double uv1[2])
{
    double lo = -INFINITY, hi = INFINITY;
    int tri_lo = -1, tri_hi = -1;
    const sc_vec3 O = sc_v3(o[0], o[1], o[2]), D = sc_v3(d[0], d[1], d[2]);
    for (int i = 0; i < h->n_tris; ++i) {
        /* Inside: n.x <= offset. */
        const double *pl = h->planes + 4 * i;
        const sc_vec3 n = sc_v3(pl[0], pl[1], pl[2]);
        const double den = sc_v3_dot(n, D), num = pl[3] - sc_v3_dot(n, O);
        if (den == 0) {
            if (num < 0)
                return 0;
            continue;
        }
        const double tp = num / den;
        if (den < 0 && tp > lo)
            lo = tp, tri_lo = i;
        else if (den > 0 && tp < hi)
            hi = tp, tri_hi = i;
    }
    if (tri_lo < 0 || tri_hi < 0)
        return 0;
    if (lo > hi) {
        /* A ray through a point on the boundary of a thin part of the hull may see lo pass hi
         * by rounding (supporting planes hold the net to 1e-9 of its extent): within that it
         * touches the hull there, as a rasteriser would draw it. */
        double ext = 0;
        for (int k = 0; k < 3; ++k) {
            double mn = INFINITY, mx = -INFINITY;
            for (int v = 0; v < h->n_verts; ++v)
                mn = fmin(mn, h->pos[3 * v + k]), mx = fmax(mx, h->pos[3 * v + k]);
            ext += (mx - mn) * (mx - mn);
        }
        if (lo - hi > 4e-9 * sqrt(ext / sc_v3_dot(D, D)))
            return 0;
        const double swap = lo; /* the gap between the two is where it touches */
        lo = hi, hi = swap;
    }
    *t0 = lo, *t1 = hi;
    if (uv0)
        tri_uv(h, tri_lo, sc_v3_add(O, sc_v3_scale(D, lo)), uv0);
    if (uv1)
        tri_uv(h, tri_hi, sc_v3_add(O, sc_v3_scale(D, hi)), uv1);
    return 1;
}
