/* Cubic Hermite interpolation of a function sampled with its derivative at two points, and its
 * first extremum between them: the test of thesis Fig. 4.6 that catches roots a pair of
 * same-signed samples would hide (a double root, a tangential hit, a thin feature). Used by
 * ray-face root isolation (§4.6.3) and by the isosurface search (§4.6.5). */
#ifndef SC_VOLUME_HERMITE_H
#define SC_VOLUME_HERMITE_H

#include <math.h>

/* g(t) on [0, h] with g(0) = g0, g'(0) = m0, g(h) = g1, g'(h) = m1. Writes the first s in
 * (0, h) where the interpolant has an extremum of sign opposite to g0 (so that roots may lie
 * between the samples) and returns 1; returns 0 if there is none. */
static inline int sc_hermite_sign_extremum(double g0, double m0, double g1, double m1, double h,
                                           double *s_out)
{
    if (!(h > 0))
        return 0;
    /* p(x) = a x^3 + b x^2 + c x + g0 on x in [0,1]. */
    const double c = m0 * h, b = 3 * (g1 - g0) - 2 * m0 * h - m1 * h, a = 2 * (g0 - g1) + m0 * h + m1 * h;
    double roots[2];
    int nr = 0;
    /* p'(x) = 3a x^2 + 2b x + c. */
    const double A = 3 * a, B = 2 * b, C = c;
    if (fabs(A) <= 1e-14 * (fabs(B) + fabs(C))) {
        if (B != 0)
            roots[nr++] = -C / B;
    } else {
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
            const double q = -0.5 * (B + copysign(sqrt(disc), B));
            double r0 = q / A, r1 = q != 0 ? C / q : r0;
            if (r0 > r1) {
                double t = r0;
                r0 = r1, r1 = t;
            }
            roots[nr++] = r0, roots[nr++] = r1;
        }
    }
    for (int i = 0; i < nr; ++i) {
        const double x = roots[i];
        if (!(x > 0 && x < 1))
            continue;
        const double p = ((a * x + b) * x + c) * x + g0;
        if ((g0 > 0 && p <= 0) || (g0 < 0 && p >= 0)) {
            *s_out = x * h;
            return 1;
        }
    }
    return 0;
}

#endif
