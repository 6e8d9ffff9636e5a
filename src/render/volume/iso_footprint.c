/* Screen footprint of the isosurfaces from subcell boxes (see iso_footprint.h). */
#include "render/volume/iso_footprint.h"

#include "core/alloc.h"
#include "core/error.h"
#include "volume/iso_boxes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct mark_ctx {
    const sc_camera *cam;
    sc_iso_footprint *f;
    int cell;       /* whose boxes are being marked */
    int *last_cell; /* per tile: the last cell listed there (boxes of a cell come together) */
    int *pairs;     /* (tile, cell) pairs */
    size_t n_pairs, cap_pairs;
    int nomem;
} mark_ctx;

static void list_cell(mark_ctx *m, int tile)
{
    if (m->last_cell[tile] == m->cell)
        return;
    if (m->n_pairs == m->cap_pairs) {
        const size_t cap = m->cap_pairs ? 2 * m->cap_pairs : 1024;
        int *p = realloc(m->pairs, cap * 2 * sizeof *p);
        if (!p) {
            m->nomem = 1;
            return;
        }
        m->pairs = p, m->cap_pairs = cap;
    }
    m->last_cell[tile] = m->cell;
    m->pairs[2 * m->n_pairs] = tile, m->pairs[2 * m->n_pairs + 1] = m->cell;
    ++m->n_pairs;
}

static void mark_box(void *user, const sc_box3 *b)
{
    mark_ctx *m = user;
    sc_iso_footprint *f = m->f;
    if (f->all)
        return;
    ++f->n_boxes;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int k = 0; k < 8; ++k) {
        const sc_vec3 q =
            sc_v3(k & 1 ? b->max.x : b->min.x, k & 2 ? b->max.y : b->min.y, k & 4 ? b->max.z : b->min.z);
        double px, py, depth;
        if (!sc_camera_project(m->cam, q, &px, &py, &depth)) {
            f->all = 1;
            return;
        }
        lo[0] = fmin(lo[0], px), hi[0] = fmax(hi[0], px), lo[1] = fmin(lo[1], py), hi[1] = fmax(hi[1], py);
    }
    /* Pixel i's centre is i + 0.5; one pixel of margin for the rounding of the projection
     * against that of the ray (as hull_tiles.c). */
    const double x0 = ceil(lo[0] - 1.5), x1 = floor(hi[0] + 0.5);
    const double y0 = ceil(lo[1] - 1.5), y1 = floor(hi[1] + 0.5);
    if (!(x1 >= 0 && y1 >= 0 && x0 < f->width && y0 < f->height))
        return;
    const int ix0 = x0 < 0 ? 0 : (int)x0, iy0 = y0 < 0 ? 0 : (int)y0;
    const int ix1 = x1 >= f->width ? f->width - 1 : (int)x1, iy1 = y1 >= f->height ? f->height - 1 : (int)y1;
    for (int y = iy0; y <= iy1; ++y)
        memset(f->mask + (size_t)y * (size_t)f->width + (size_t)ix0, 1, (size_t)(ix1 - ix0 + 1));
    for (int ty = iy0 / f->tile; ty <= iy1 / f->tile; ++ty)
        for (int tx = ix0 / f->tile; tx <= ix1 / f->tile; ++tx)
            list_cell(m, ty * f->nx + tx);
}

/* The (tile, cell) pairs as per-tile lists; cells stay ascending (pairs come cell by cell). */
static int build_lists(sc_iso_footprint *f, const mark_ctx *m)
{
    const size_t n_tiles = (size_t)f->nx * (size_t)f->ny;
    f->tile_start = sc_calloc(n_tiles + 1, sizeof *f->tile_start);
    f->tile_cells = sc_calloc(m->n_pairs + 1, sizeof *f->tile_cells);
    if (!f->tile_start || !f->tile_cells)
        return 0;
    for (size_t k = 0; k < m->n_pairs; ++k)
        ++f->tile_start[m->pairs[2 * k] + 1];
    for (size_t t = 0; t < n_tiles; ++t)
        f->tile_start[t + 1] += f->tile_start[t];
    int *fill = sc_calloc(n_tiles + 1, sizeof *fill);
    if (!fill)
        return 0;
    for (size_t k = 0; k < m->n_pairs; ++k) {
        const int t = m->pairs[2 * k];
        f->tile_cells[f->tile_start[t] + fill[t]++] = m->pairs[2 * k + 1];
    }
    free(fill);
    return 1;
}

int sc_iso_footprint_tile_has(const sc_iso_footprint *f, int tx, int ty, int cell)
{
    if (f->all)
        return 1;
    const int t = ty * f->nx + tx;
    int lo = f->tile_start[t], hi = f->tile_start[t + 1];
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (f->tile_cells[mid] < cell)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < f->tile_start[t + 1] && f->tile_cells[lo] == cell;
}

/* World size of one pixel at the nearest point of box b (perspective), or the view's (ortho). */
static double pixel_size_at(const sc_camera *c, sc_box3 b)
{
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC)
        return c->ortho_height / c->height;
    const sc_vec3 e = c->eye;
    const sc_vec3 q = sc_v3(fmin(fmax(e.x, b.min.x), b.max.x), fmin(fmax(e.y, b.min.y), b.max.y),
                            fmin(fmax(e.z, b.min.z), b.max.z));
    const double dist = sc_v3_len(sc_v3_sub(q, e));
    return 2 * dist * tan(0.5 * c->fov_y_deg * 3.14159265358979323846 / 180) / c->height;
}

sc_status sc_iso_footprint_build(const sc_volume_cells *cells, const sc_camera *c, const double *iso,
                                 int n_iso, int tile, double box_pixels, sc_iso_footprint *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    if (tile < 1)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "isosurface footprint: tile %d", tile);
    out->width = c->width, out->height = c->height;
    out->tile = tile, out->nx = (c->width + tile - 1) / tile, out->ny = (c->height + tile - 1) / tile;
    out->mask = sc_calloc((size_t)c->width * (size_t)c->height, 1);
    mark_ctx m = {.cam = c, .f = out};
    m.last_cell = malloc(sizeof *m.last_cell * (size_t)out->nx * (size_t)out->ny);
    if (!out->mask || !m.last_cell) {
        free(m.last_cell);
        sc_iso_footprint_free(out);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a %dx%d isosurface footprint",
                            c->width, c->height);
    }
    for (int k = 0; k < out->nx * out->ny; ++k)
        m.last_cell[k] = -1;
    const double px = box_pixels > 0 ? box_pixels : 4;
    for (int i = 0; i < cells->n_cells && !out->all && !m.nomem; ++i) {
        m.cell = i;
        /* Refinement stops at boxes of about px pixels: finer ones cost more to mark than the
         * rays they would save. */
        const sc_iso_boxes_desc d = {
            .iso = iso, .n_iso = n_iso, .min_size = px * pixel_size_at(c, cells->cells[i].aabb)};
        if (sc_volume_iso_boxes(&cells->cells[i], &d, mark_box, &m) < 0)
            out->all = 1;
    }
    const int listed = !m.nomem && (out->all || build_lists(out, &m));
    free(m.last_cell), free(m.pairs);
    if (!listed) {
        sc_iso_footprint_free(out);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for the isosurface footprint's tiles");
    }
    if (out->all) {
        free(out->mask);
        out->mask = NULL;
        out->n_pixels = (long)c->width * c->height;
        return SC_OK;
    }
    for (size_t k = 0; k < (size_t)c->width * (size_t)c->height; ++k)
        out->n_pixels += out->mask[k];
    return SC_OK;
}

void sc_iso_footprint_free(sc_iso_footprint *f)
{
    if (!f)
        return;
    free(f->mask), free(f->tile_start), free(f->tile_cells);
    memset(f, 0, sizeof *f);
}
