/* Isosurface intersection in a ray segment (thesis §4.6.5): adaptive sampling and a bracketed
 * refinement.
 *
 * From a sample s with value Psi and derivative dPsi/dt = (J^-1 d) . grad_u Psi (eq. 4.12–4.15)
 * the next sample lies delta = (rho0 - Psi) / (dPsi/dt) ahead (eq. 4.11), clamped as eq. 4.10:
 * max(t_min, delta) if 0 <= delta < t_max, else t_max. t_min is one pixel footprint (the least
 * separation of two crossings that is resolved), t_max = S / 2n (S cell size, n degree). Between
 * same-signed samples the cubic extremum test of Fig. 4.6 looks for thin features; a bracketed
 * crossing is refined by Newton steps on f(t) kept inside the bracket (bisection where they
 * fail) until the bracket is at most eps_t wide. The normal is the field gradient in world space, grad_x =
 * J^-T grad_u (chain rule through the geometry), normalised and turned towards the ray origin. Equidistant
 * sampling (Fig. 4.15) has the same interface for comparison. C reference of the pass-3 GLSL functions of the
 * same names: bounded loops, no recursion. */
#ifndef SC_VOLUME_ISO_SEARCH_H
#define SC_VOLUME_ISO_SEARCH_H

#include "volume/ray_segment.h"

typedef struct sc_iso_desc {
    double t_min;    /* one pixel footprint in world units (> 0) */
    double t_max;    /* 0 = S / 2n of the cell */
    double step;     /* equidistant sampling only: the step; 0 = t_min */
    double eps_t;    /* refinement stops below this bracket width; 0 = 1e-2 t_min (a hundredth
                        of a pixel in depth, invisible) */
    int max_samples; /* 0 = 4096 */
    int no_extremum; /* 1 disables the cubic extremum test (adaptive only) */
} sc_iso_desc;

typedef struct sc_iso_hit {
    double t;
    double uvw[3];
    double normal[3];
    int cell;
    double value; /* the isovalue */
} sc_iso_hit;

typedef struct sc_iso_stats {
    long point_evals;  /* samples + refinement steps, each one Newton point evaluation */
    long bisect_evals; /* the refinement's share of point_evals */
    long newton;       /* Newton iterations inside them */
} sc_iso_stats;

/* Crossings of isovalue iso in the segment, ascending; returns their number (<= max_hits).
 * Stops early at a sample that leaves the cell. stats may be NULL. */
int sc_volume_iso_search(const sc_volume_cell *cell, const sc_ray_frame *fr, const sc_ray_segment *seg,
                         double iso, const sc_iso_desc *desc, sc_iso_hit *hits, int max_hits,
                         sc_iso_stats *stats);
int sc_volume_iso_search_equidistant(const sc_volume_cell *cell, const sc_ray_frame *fr,
                                     const sc_ray_segment *seg, double iso, const sc_iso_desc *desc,
                                     sc_iso_hit *hits, int max_hits, sc_iso_stats *stats);

/* World-space unit normal of the field at cell parameters uvw (J^-T grad_u Psi), facing -d.
 * Returns 0 where the gradient vanishes or J is singular. */
int sc_volume_iso_normal(const sc_volume_cell *cell, const double uvw[3], const double d[3], double n[3]);

#endif
