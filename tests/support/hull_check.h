/* The face-hull property the isosurface ray caster relies on (thesis §4.4, §4.6.1.2), checked by
 * sampling: every face point lies inside every facet plane of its hull (the planes
 * sc_volume_hull_ray clips by), and the ray interval
 * sc_volume_hull_ray gives through a face point contains that point's depth. Shared by the unit
 * test on generated volumes and the corpus test. */
#ifndef SC_TEST_HULL_CHECK_H
#define SC_TEST_HULL_CHECK_H

#include "test_util.h"

#include "volume/faces.h"

/* Builds the hulls of fs and checks `samples` random points per face; distances in world units,
 * tolerance tol. Adds the number of prism (flat) and qhull (solid) hulls to *flat and *solid.
 * Fails the running cmocka test with the face, point and facet on a violation. */
void hull_check_faces(const sc_volume_faces *fs, sc_rng *rng, int samples, double tol, int *flat, int *solid);

#endif
