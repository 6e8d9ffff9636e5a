/* C reference of passes 1 and 2 for one ray (thesis §4.6.1–4.6.2): the hulls of the faces that
 * survive culling (§4.6.1.1) are "rasterised" by intersecting the ray with them, and the list is
 * sorted by entry depth. The GPU builds the same list per pixel with the paged per-pixel lists of
 * §4.7; this is what the pass-3 references and tests consume. */
#ifndef SC_VOLUME_RAY_INTERVALS_H
#define SC_VOLUME_RAY_INTERVALS_H

#include "volume/hull.h"
#include "volume/ray_face.h"

/* Intervals of ray fr (unit direction) through the hulls of the faces visible for any of the
 * n_iso isovalues (all faces if n_iso == 0), ascending in t0; only t1 >= 0 is kept. Returns the
 * count written (at most max_out; *total, if not NULL, receives how many there were). */
int sc_volume_ray_intervals(const sc_volume_cells *cells, const sc_volume_faces *faces,
                            const sc_volume_hull *hulls, const sc_ray_frame *fr, const double *iso, int n_iso,
                            sc_face_interval *out, int max_out, int *total);

#endif
