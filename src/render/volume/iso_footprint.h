/* The screen footprint of a frame's isosurfaces: the pixels whose ray can meet one (thesis ch. 4,
 * the convex hull property of §4.4 through volume/iso_boxes.h). Every subcell box that can hold
 * an isovalue is projected and its screen rectangle marked; the projection of a box in front of
 * the eye is the convex hull of its projected corners, so a ray through an unmarked pixel
 * centre meets no such box and hence no isosurface. The C backend skips those rays entirely:
 * before this, rays through the volume that miss the isosurface paid for root isolation on
 * every face they crossed, most of a frame's time on curved models. */
#ifndef SC_RENDER_VOLUME_ISO_FOOTPRINT_H
#define SC_RENDER_VOLUME_ISO_FOOTPRINT_H

#include "render/camera.h"
#include "volume/cells.h"

typedef struct sc_iso_footprint {
    int width, height;   /* the camera's */
    unsigned char *mask; /* width * height, camera pixel rows (y down, as sc_camera_project) */
    int all;             /* every pixel is a candidate (mask NULL): a box reaches behind the eye or a
                            weight is not positive */
    long n_boxes;        /* subcell boxes projected */
    long n_pixels;       /* pixels marked */
    /* Per square screen tile (tile x tile pixels, camera rows), the cells with a box there,
     * ascending: a ray of that tile can meet an isosurface only in those cells. */
    int tile, nx, ny;
    int *tile_start; /* nx * ny + 1 offsets into tile_cells */
    int *tile_cells;
} sc_iso_footprint;

/* Marks the footprint of the n_iso isovalues of every cell for camera c, with the cell lists of
 * tiles of `tile` pixels (the hull tiles' size); boxes are refined down to about `box_pixels`
 * pixels across (0 = 4) at their distance. SC_ERR_INVALID for tile < 1, SC_ERR_NOMEM. */
sc_status sc_iso_footprint_build(const sc_volume_cells *cells, const sc_camera *c, const double *iso,
                                 int n_iso, int tile, double box_pixels, sc_iso_footprint *out,
                                 sc_error *err);
void sc_iso_footprint_free(sc_iso_footprint *f);

/* Whether the ray through camera pixel (px, py) (integer pixel, y down) can meet an isosurface. */
static inline int sc_iso_footprint_at(const sc_iso_footprint *f, int px, int py)
{
    return f->all || f->mask[(size_t)py * (size_t)f->width + (size_t)px];
}

/* Whether tile (tx, ty) lists `cell` (always when f->all). */
int sc_iso_footprint_tile_has(const sc_iso_footprint *f, int tx, int ty, int cell);

#endif
