/* Random trimmed faces for the trim tests: closed loops of random rational NURBS curves,
 * loops of many short curves and exact rational circles, all closed exactly (consecutive curves
 * share their end control points). */
#ifndef SC_TEST_TRIM_FACES_H
#define SC_TEST_TRIM_FACES_H

#include "test_util.h"

#include "model/model.h"

/* Random clamped rational NURBS curve from a to b: degree 1..5, up to 3 extra control points,
 * random interior knots (some repeated), weights in [0.3, 3], interior control points jittered
 * by up to `jitter` times the chord length. */
void sc_test_random_curve(sc_rng *rng, sc_vec2 a, sc_vec2 b, double jitter, sc_nurbs_curve *out);
/* Star-shaped loop around c: n vertices at sorted random angles, radii in [0.7r, r], joined by
 * random curves (jitter 0.25); reversed = clockwise. */
void sc_test_star_loop(sc_rng *rng, sc_vec2 c, double r, int n, int reversed, sc_face *face);
/* Circle of n short rational cubic curves; vertices get relative radial noise `noise` and the
 * inner control points a perpendicular jitter of 10*noise of the chord (0.02: wobbly, many
 * monotone runs; 0.001: smooth like a fitted intersection curve, few runs). */
void sc_test_many_curves_loop(sc_rng *rng, sc_vec2 c, double r, int n, double noise, sc_face *face);
/* Exact circle: one rational quadratic NURBS (quarters = 0) or four quarter arcs (quarters = 1). */
void sc_test_circle_loop(sc_vec2 c, double r, int quarters, int reversed, sc_face *face);

#endif
