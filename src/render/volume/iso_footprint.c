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
} mark_ctx;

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
                                 int n_iso, double box_pixels, sc_iso_footprint *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    out->width = c->width, out->height = c->height;
    out->mask = sc_calloc((size_t)c->width * (size_t)c->height, 1);
    if (!out->mask)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for a %dx%d isosurface footprint",
                            c->width, c->height);
    mark_ctx m = {.cam = c, .f = out};
    const double px = box_pixels > 0 ? box_pixels : 4;
    for (int i = 0; i < cells->n_cells && !out->all; ++i) {
        /* Refinement stops at boxes of about px pixels: finer ones cost more to mark than the
         * rays they would save. */
        const sc_iso_boxes_desc d = {
            .iso = iso, .n_iso = n_iso, .min_size = px * pixel_size_at(c, cells->cells[i].aabb)};
        if (sc_volume_iso_boxes(&cells->cells[i], &d, mark_box, &m) < 0)
            out->all = 1;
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
    free(f->mask);
    memset(f, 0, sizeof *f);
}
