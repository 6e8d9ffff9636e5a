#include "render/volume/interval_list_ref.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct ref_frag {
    uint32_t pixel;
    sc_ilist_entry e;
} ref_frag;

static int cmp_frag(const void *a, const void *b)
{
    const ref_frag *x = a, *y = b;
    if (x->pixel != y->pixel)
        return x->pixel < y->pixel ? -1 : 1;
    if (x->e.depth != y->e.depth)
        return x->e.depth < y->e.depth ? -1 : 1;
    if (x->e.face != y->e.face)
        return x->e.face < y->e.face ? -1 : 1;
    return (int)x->e.back - (int)y->e.back;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* Column-major 4x4 times (p, 1). */
static void xform(const float m[16], const float *p, double out[4])
{
    for (int r = 0; r < 4; ++r)
        out[r] = (double)m[r] * p[0] + (double)m[4 + r] * p[1] + (double)m[8 + r] * p[2] + (double)m[12 + r];
}

typedef struct frag_list {
    ref_frag *v;
    size_t n, cap;
} frag_list;

/* Rasterises triangle t: pixel centres strictly inside (by more than eps pixels from every edge)
 * get an entry with perspective-correct depth and guess; centres within eps are flagged. */
static sc_status raster(const sc_hull_mesh_desc *m, uint32_t t, const float mv[16], const float mvp[16],
                        int W, int H, double eps, frag_list *fl, unsigned char *near_edge, sc_error *err)
{
    double x[3], y[3], w[3], d[3];
    const float *g[3];
    for (int i = 0; i < 3; ++i) {
        const float *p = &m->positions[3 * m->indices[3 * t + i]];
        double c[4], e[4];
        xform(mvp, p, c);
        xform(mv, p, e);
        if (!(c[3] > 0) || fabs(c[2]) > c[3])
            return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, (int)t,
                                "triangle %u leaves the depth range; the reference does not clip", t);
        x[i] = (c[0] / c[3] * 0.5 + 0.5) * W;
        y[i] = (c[1] / c[3] * 0.5 + 0.5) * H;
        w[i] = c[3];
        d[i] = -e[2];
        g[i] = &m->guesses[3 * m->indices[3 * t + i]];
    }
    double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (area == 0)
        return SC_OK;     /* GL rasterises nothing for a zero-area triangle */
    bool back = area < 0; /* counter-clockwise in window space (y up) faces the viewer */
    /* Edge i is opposite vertex i; its normalised function is the signed distance in pixels. */
    double len[3];
    for (int i = 0; i < 3; ++i) {
        int a = (i + 1) % 3, b = (i + 2) % 3;
        len[i] = hypot(x[b] - x[a], y[b] - y[a]);
    }
    int x0 = (int)fmax(0, floor(fmin(x[0], fmin(x[1], x[2])) - 1));
    int x1 = (int)fmin(W - 1, ceil(fmax(x[0], fmax(x[1], x[2])) + 1));
    int y0 = (int)fmax(0, floor(fmin(y[0], fmin(y[1], y[2])) - 1));
    int y1 = (int)fmin(H - 1, ceil(fmax(y[0], fmax(y[1], y[2])) + 1));
    for (int py = y0; py <= y1; ++py)
        for (int px = x0; px <= x1; ++px) {
            double cx = px + 0.5, cy = py + 0.5, lam[3], dmin = INFINITY;
            for (int i = 0; i < 3; ++i) {
                int a = (i + 1) % 3, b = (i + 2) % 3;
                lam[i] = ((x[b] - x[a]) * (cy - y[a]) - (cx - x[a]) * (y[b] - y[a])) / area;
                /* lam is positive inside whatever the winding; times |area| / len it is the
                 * distance to the edge in pixels. */
                double dist = lam[i] * fabs(area) / len[i];
                if (dist < dmin)
                    dmin = dist;
            }
            if (dmin < -eps)
                continue;
            if (dmin < eps) {
                near_edge[(size_t)py * W + px] = 1;
                continue;
            }
            double b[3], s = 0;
            for (int i = 0; i < 3; ++i)
                s += b[i] = lam[i] / w[i];
            ref_frag f = {.pixel = (uint32_t)((size_t)py * W + px)};
            double dep = 0, uvw[3] = {0, 0, 0};
            for (int i = 0; i < 3; ++i) {
                dep += b[i] / s * d[i];
                for (int k = 0; k < 3; ++k)
                    uvw[k] += b[i] / s * g[i][k];
            }
            f.e = (sc_ilist_entry){.depth = (float)dep,
                                   .face = m->triangle_face[t],
                                   .back = back,
                                   .uvw = {(float)uvw[0], (float)uvw[1], (float)uvw[2]}};
            if (sc_grow((void **)&fl->v, &fl->cap, fl->n + 1, sizeof *fl->v))
                return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1,
                                    "out of memory in the reference rasteriser");
            fl->v[fl->n++] = f;
        }
    return SC_OK;
}

sc_status sc_ilist_ref_build(const sc_hull_mesh_desc *m, const uint32_t *faces, uint32_t face_count,
                             const float mv[16], const float mvp[16], int W, int H, double eps,
                             sc_ilist_host *out, unsigned char **near_edge, sc_error *err)
{
    memset(out, 0, sizeof *out);
    *near_edge = NULL;
    if (W <= 0 || H <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "reference image %dx%d is invalid", W, H);
    size_t pixels = (size_t)W * (size_t)H;
    uint32_t *drawn = sc_calloc(face_count ? face_count : 1, sizeof *drawn);
    unsigned char *ne = sc_calloc(pixels, 1);
    out->offsets = sc_calloc(pixels + 1, sizeof *out->offsets);
    frag_list fl = {0};
    sc_status st = SC_OK;
    if (!drawn || !ne || !out->offsets)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the reference lists");
    if (st == SC_OK) {
        memcpy(drawn, faces, face_count * sizeof *drawn);
        qsort(drawn, face_count, sizeof *drawn, cmp_u32);
    }
    for (uint32_t t = 0; st == SC_OK && t < m->triangle_count; ++t)
        if (bsearch(&m->triangle_face[t], drawn, face_count, sizeof *drawn, cmp_u32))
            st = raster(m, t, mv, mvp, W, H, eps, &fl, ne, err);
    if (st == SC_OK && !(out->entries = sc_calloc(fl.n ? fl.n : 1, sizeof *out->entries)))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the reference lists");
    if (st == SC_OK) {
        qsort(fl.v, fl.n, sizeof *fl.v, cmp_frag);
        size_t k = 0;
        for (size_t p = 0; p < pixels; ++p) {
            out->offsets[p] = (uint32_t)k;
            while (k < fl.n && fl.v[k].pixel == p) {
                out->entries[k] = fl.v[k].e;
                ++k;
            }
        }
        out->offsets[pixels] = (uint32_t)k;
        out->width = W;
        out->height = H;
        *near_edge = ne;
        ne = NULL;
    } else {
        sc_ilist_host_free(out);
    }
    free(fl.v);
    free(drawn);
    free(ne);
    return st;
}
