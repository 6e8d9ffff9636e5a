/* Point evaluation (thesis §4.5): the inverse mapping u = Phi^-1(p) of a point on a ray, by
 * Newton's method on the three orthogonal planes through the ray (eq. 4.2–4.6), with trivariate
 * Horner evaluation of the cell and its Jacobian (math/bezier.h).
 *
 * C reference of the GLSL function of the same name (pass 3): no recursion, at most max_iter
 * iterations, fixed-size state. The planes: n0, n1 span the plane normal to the ray direction and
 * n2 = d, so for p = o + t d the plane offsets are d_j = -n_j.o (j = 0, 1) and d_2 = -(d.o + t),
 * constant along the ray except the last; f = N^T (C(u) - o) - (0, 0, t). */
#ifndef SC_VOLUME_POINT_EVAL_H
#define SC_VOLUME_POINT_EVAL_H

#include "math/bezier.h"

typedef struct sc_ray_frame {
    double o[3], d[3]; /* origin, unit direction */
    double n[3][3];    /* n[0], n[1] orthonormal and normal to d; n[2] = d */
} sc_ray_frame;

typedef struct sc_point_eval_desc {
    double eps;        /* ||f|| tolerance in world units; 0 = 1e-12 (callers pass ~1e-11 x cell size) */
    int max_iter;      /* 0 = 24 */
    double inside_tol; /* slack in parameter space for "inside the cell"; 0 = 1e-9 */
} sc_point_eval_desc;

typedef struct sc_point_eval {
    double uvw[3];  /* cell parameters found */
    double x[3];    /* C(uvw) */
    double jac[9];  /* dC/duvw at uvw, jac[c*3+d] */
    int iterations; /* Newton steps taken */
    int converged;  /* ||f|| <= eps within max_iter */
    int inside;     /* converged and uvw in [0,1]^3 up to inside_tol */
} sc_point_eval;

/* x limited to [lo, hi] (x finite): a comparison, where fmin/fmax are library calls that glibc
 * does not inline, 8 % of a frame in the Newton loops before. */
static inline double sc_volume_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* Frame of the ray o + t d (d is normalised here; returns 0 for a zero direction). */
int sc_volume_ray_frame(const double o[3], const double d[3], sc_ray_frame *fr);

/* Consecutive Newton steps pushed out of the clamp box after which the evaluation fails early.
 * Measured on the corpus volumes (5 models, 64^2, 197 k converged evaluations): no evaluation that
 * converged had more than 2 such steps in a row, while 99.6 % of the 9.4 k that ran to max_iter
 * had 20 or more; they cost a fifth of the Newton iterations of a frame before. */
#define SC_POINT_EVAL_MAX_PINNED 6

/* Solves C(uvw) = o + t d for uvw starting from uvw0 (typically the previous sample's result or
 * the hull's interpolated guess). Returns out->converged. Steps are limited to 0.5 per coordinate
 * and the iterate to [-1, 2]^3 so that a poor guess cannot run off where the polynomial explodes
 * (SC_POINT_EVAL_MAX_PINNED steps in a row against that box end it);
 * a point outside the cell usually converges outside [0,1]^3 (inside = 0), which is how ray-face
 * root isolation classifies it (§4.6.3). */
int sc_volume_point_eval(const sc_bezier_volume *geom, const sc_ray_frame *fr, double t, const double uvw0[3],
                         const sc_point_eval_desc *desc, sc_point_eval *out);

/* The same for an arbitrary world point x (a frame through x with an arbitrary direction). */
int sc_volume_point_invert(const sc_bezier_volume *geom, const double x[3], const double uvw0[3],
                           const sc_point_eval_desc *desc, sc_point_eval *out);

/* Solves the 3x3 system a x = b (row-major), partial pivoting. Returns 0 if singular. */
int sc_volume_solve3(const double a[9], const double b[3], double x[3]);

/* du/dt = J^-1 d (eq. 4.13) from a Jacobian jac[c*3+d] and a world direction; 0 if singular. */
int sc_volume_param_velocity(const double jac[9], const double d[3], double dudt[3]);

#endif
