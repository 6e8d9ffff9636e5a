/* Independent CPU reference for the isosurface ray caster (tests only in spirit; no GPU
 * counterpart). It shares nothing with pass 3 but Horner evaluation: no hulls, faces, adjacency,
 * root isolation or adaptive steps. The ray is marched with a small fixed step; every sample is
 * located in the model by its own Newton inversion (previous cell first, then every cell whose
 * AABB holds the point, from nine starting guesses); where the ray enters or leaves the model
 * between two samples the boundary point is found by bisection and sampled too; the first sign
 * change of Psi - rho0 between two located samples is bisected. */
#ifndef SC_VOLUME_ISO_REFERENCE_H
#define SC_VOLUME_ISO_REFERENCE_H

#include "volume/cells.h"

typedef struct sc_iso_reference_desc {
    double step;           /* march step in world units; 0 = model diagonal / 4000 */
    double t_start, t_end; /* ray range; both 0 = the model AABB's range along the ray */
} sc_iso_reference_desc;

/* Field value at world point x: returns 1 and the value, the cell and its parameters if x lies in
 * a cell; cell_hint (-1 for none) and uvw_hint are tried first. */
int sc_volume_reference_locate(const sc_volume_cells *cells, const double x[3], int cell_hint,
                               const double uvw_hint[3], int *cell, double uvw[3], double *value);

/* First crossing of isovalue iso along o + t d (d unit): returns 1 with *t_hit and *cell_hit. */
int sc_volume_iso_reference(const sc_volume_cells *cells, const double o[3], const double d[3], double iso,
                            const sc_iso_reference_desc *desc, double *t_hit, int *cell_hit);

/* All crossings in ascending order (at most max_hits); returns their number. */
int sc_volume_iso_reference_all(const sc_volume_cells *cells, const double o[3], const double d[3],
                                double iso, const sc_iso_reference_desc *desc, double *t_hits, int *cell_hits,
                                int max_hits);

#endif
