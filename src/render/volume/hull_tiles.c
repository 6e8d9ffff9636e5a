#include "render/volume/hull_tiles.h"

#include "core/alloc.h"
#include "core/error.h"
#include "volume/ray_intervals.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Tile range [x0, x1] x [y0, y1] of face f's hull, or 0 when it is off screen. */
static int face_tiles(const sc_volume_hull *h, const sc_camera *c, const sc_hull_tiles *t, int r[4])
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    int behind = 0;
    for (int v = 0; v < h->n_verts && !behind; ++v) {
        double px, py, depth;
        const double *p = h->pos + 3 * v;
        if (!sc_camera_project(c, sc_v3(p[0], p[1], p[2]), &px, &py, &depth)) {
            behind = 1;
            break;
        }
        lo[0] = fmin(lo[0], px), hi[0] = fmax(hi[0], px), lo[1] = fmin(lo[1], py), hi[1] = fmax(hi[1], py);
    }
    if (behind) {
        r[0] = r[1] = 0, r[2] = t->nx - 1, r[3] = t->ny - 1;
        return 1;
    }
    /* One pixel of margin for the rounding of the projection against that of the ray. */
    const double x0 = floor((lo[0] - 1) / t->tile), x1 = floor((hi[0] + 1) / t->tile);
    const double y0 = floor((lo[1] - 1) / t->tile), y1 = floor((hi[1] + 1) / t->tile);
    if (!(x1 >= 0 && y1 >= 0 && x0 < t->nx && y0 < t->ny))
        return 0;
    r[0] = x0 < 0 ? 0 : (int)x0, r[1] = y0 < 0 ? 0 : (int)y0;
    r[2] = x1 >= t->nx ? t->nx - 1 : (int)x1, r[3] = y1 >= t->ny ? t->ny - 1 : (int)y1;
    return 1;
}

sc_status sc_hull_tiles_build(const sc_volume_cells *cells, const sc_volume_faces *faces,
                              const sc_volume_hull *hulls, const sc_camera *c, const double *iso, int n_iso,
                              int tile, sc_hull_tiles *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    if (tile < 1 || c->width < 1 || c->height < 1)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "hull tiles: tile %d for a %dx%d view", tile,
                            c->width, c->height);
    out->tile = tile, out->nx = (c->width + tile - 1) / tile, out->ny = (c->height + tile - 1) / tile;
    const size_t n_tiles = (size_t)out->nx * (size_t)out->ny;
    out->start = sc_calloc(n_tiles + 1, sizeof *out->start);
    if (!out->start)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %zu tiles", n_tiles);
    /* Two passes: count per tile, then fill (CSR). */
    for (int pass = 0; pass < 2; ++pass) {
        for (int f = 0; f < faces->n_faces; ++f) {
            int r[4];
            if (!sc_volume_face_visible_any(faces, cells, f, iso, n_iso) || !face_tiles(&hulls[f], c, out, r))
                continue;
            for (int y = r[1]; y <= r[3]; ++y)
                for (int x = r[0]; x <= r[2]; ++x) {
                    const size_t k = (size_t)y * (size_t)out->nx + (size_t)x;
                    if (pass == 0)
                        ++out->start[k + 1];
                    else
                        out->faces[out->start[k]++] = f;
                }
        }
        if (pass == 0) {
            for (size_t k = 0; k < n_tiles; ++k) {
                if (out->start[k + 1] > INT32_MAX - out->start[k]) {
                    sc_hull_tiles_free(out);
                    return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "hull tiles: too many entries");
                }
                out->start[k + 1] += out->start[k];
            }
            out->n_entries = out->start[n_tiles];
            out->faces = sc_calloc((size_t)out->n_entries + 1, sizeof *out->faces);
            if (!out->faces) {
                sc_hull_tiles_free(out);
                return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for %ld tile entries",
                                    (long)out->n_entries);
            }
        }
    }
    /* The fill pass moved every start to its tile's end: shift back. */
    memmove(out->start + 1, out->start, n_tiles * sizeof *out->start);
    out->start[0] = 0;
    return SC_OK;
}

void sc_hull_tiles_free(sc_hull_tiles *t)
{
    if (!t)
        return;
    free(t->start), free(t->faces);
    memset(t, 0, sizeof *t);
}

const int *sc_hull_tiles_at(const sc_hull_tiles *t, double px, double py, int *count)
{
    const double x = floor(px / t->tile), y = floor(py / t->tile);
    if (!(x >= 0 && y >= 0 && x < t->nx && y < t->ny)) {
        *count = 0;
        return NULL;
    }
    const size_t k = (size_t)y * (size_t)t->nx + (size_t)x;
    *count = t->start[k + 1] - t->start[k];
    return t->faces + t->start[k];
}
