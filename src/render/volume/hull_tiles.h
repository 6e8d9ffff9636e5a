/* Screen tiles of face hulls: the CPU stand-in for the rasterisation of pass 1 (thesis §4.6.1.2)
 * in the C comparisons of `bench iso`. Every visible hull is listed in the square tiles that
 * the bounding box of its projected vertices touches; a pixel ray then meets only the hulls of
 * its tile instead of every hull of the model (sc_volume_ray_intervals over all faces, which
 * is O(faces) per ray and no model of what the GPU's rasteriser costs). The projection of a
 * convex hull in front of the eye is the convex hull of its projected vertices, so the box is
 * conservative; a hull with a vertex at or behind the eye plane goes into every tile. */
#ifndef SC_RENDER_VOLUME_HULL_TILES_H
#define SC_RENDER_VOLUME_HULL_TILES_H

#include "render/camera.h"
#include "volume/hull.h"

typedef struct sc_hull_tiles {
    int tile;   /* tile size in pixels */
    int nx, ny; /* tiles across and down */
    int *start; /* nx * ny + 1 offsets into faces */
    int *faces; /* face indices, ascending within a tile */
    long n_entries;
} sc_hull_tiles;

/* Bins the faces visible for any of the n_iso isovalues (all if n_iso == 0) for camera c.
 * SC_ERR_INVALID for tile < 1, SC_ERR_NOMEM. */
sc_status sc_hull_tiles_build(const sc_volume_cells *cells, const sc_volume_faces *faces,
                              const sc_volume_hull *hulls, const sc_camera *c, const double *iso, int n_iso,
                              int tile, sc_hull_tiles *out, sc_error *err);
void sc_hull_tiles_free(sc_hull_tiles *t);
/* The faces of the tile holding pixel coordinates (px, py) (*count of them; none off screen). */
const int *sc_hull_tiles_at(const sc_hull_tiles *t, double px, double py, int *count);

#endif
