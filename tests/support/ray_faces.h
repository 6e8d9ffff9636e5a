/* CPU ray casting against a model's exact trimmed faces: the independent reference the surface
 * rendering accuracy tests compare the G-buffer against. Nothing of the GPU path is reused: hits
 * come from Newton iteration on the exact Bézier patches (started from a fine flat grid over each
 * patch, culled by the patch's control-point box, which contains it for positive weights), and
 * inside/outside from the brute-force trim reference (trim/reference.h). */
#ifndef SC_TEST_RAY_FACES_H
#define SC_TEST_RAY_FACES_H

#include "model/model.h"

typedef struct sc_test_ray_hit {
    int face;        /* -1: the ray hits no untrimmed point */
    double t;        /* ray parameter (unit direction: distance from the origin) */
    double u, v;     /* in the face's surface domain */
    double cos_view; /* |cos| between the ray and the surface normal; small = grazing */
} sc_test_ray_hit;

typedef struct sc_test_ray_faces sc_test_ray_faces;

/* grid: flat cells per patch side used for the Newton start points (16 is plenty for the
 * samples: a cell is a small fraction of a patch whose curvature the Newton step resolves). */
sc_test_ray_faces *sc_test_ray_faces_create(const sc_model *model, int grid);
void sc_test_ray_faces_destroy(sc_test_ray_faces *rf);
/* Nearest untrimmed hit of the ray o + t d (t > 0, d unit). */
sc_test_ray_hit sc_test_ray_faces_cast(const sc_test_ray_faces *rf, sc_vec3 o, sc_vec3 d);
/* Brute-force trim classification of the face's (u, v): 1 inside, 0 trimmed away. */
int sc_test_ray_faces_inside(const sc_test_ray_faces *rf, int face, double u, double v);
/* Distance of (u, v) to the face's nearest trim curve (in its domain; huge without loops). */
double sc_test_ray_faces_trim_distance(const sc_test_ray_faces *rf, int face, double u, double v);

#endif
