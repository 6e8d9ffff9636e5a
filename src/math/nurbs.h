/* NURBS curves, surfaces and volumes (thesis §2.1.2, eq. 2.5–2.8) and their evaluation.
 *
 * Storage convention, used everywhere in Splinecast:
 *  - control points are Euclidean (not premultiplied by the weight), `dim` doubles each;
 *  - weights are always present (1.0 for non-rational data) and must be > 0;
 *  - knots are clamped or unclamped, non-decreasing, n_ctrl + degree + 1 of them;
 *  - surfaces/volumes index control points with u fastest: ctrl[((k * n_v + j) * n_u + i) * dim].
 * The evaluation domain of a curve is [knots[degree], knots[n_ctrl]] (eq. 2.6 with the last span
 * closed). */
#ifndef SC_MATH_NURBS_H
#define SC_MATH_NURBS_H

#include "math/vec.h"
#include "splinecast/sc_status.h"

/* Highest degree Splinecast accepts in any direction. CAD exports seen in the thesis go to 13+;
 * the GPU paths are written for arbitrary degree, this bound only sizes stack buffers. */
#define SC_MAX_DEGREE 31
/* Largest magnitude accepted for a control-point coordinate or a knot. Real models stay far
 * below it in any unit; it keeps squared distances, model sizes and tolerances derived from
 * them finite (a coordinate of 1e155 squares to infinity and once made every tolerance inf). */
#define SC_COORD_MAX 1e30
/* Weights must lie in [1/SC_WEIGHT_MAX, SC_WEIGHT_MAX]: homogeneous points w*P and the w^2 of
 * rational derivatives then stay finite and non-zero. */
#define SC_WEIGHT_MAX 1e100
/* Largest dimension of a control point (3 for geometry; volume fields may carry a few more). */
#define SC_MAX_DIM 8

typedef struct sc_nurbs_curve {
    int degree;
    int n_ctrl;
    int dim;         /* 2 for trim curves in a surface domain, 3 for model-space curves */
    double *knots;   /* n_ctrl + degree + 1 */
    double *ctrl;    /* n_ctrl * dim */
    double *weights; /* n_ctrl */
} sc_nurbs_curve;

typedef struct sc_nurbs_surface {
    int degree_u, degree_v;
    int n_u, n_v;
    int dim;         /* 3 */
    double *knots_u; /* n_u + degree_u + 1 */
    double *knots_v; /* n_v + degree_v + 1 */
    double *ctrl;    /* n_u * n_v * dim, u fastest */
    double *weights; /* n_u * n_v */
} sc_nurbs_surface;

typedef struct sc_nurbs_volume {
    int degree[3];
    int n[3];
    int dim;          /* 3 for geometry, k for a field sharing the basis */
    double *knots[3]; /* n[d] + degree[d] + 1 each */
    double *ctrl;     /* n[0]*n[1]*n[2]*dim, index ((k*n1 + j)*n0 + i) */
    double *weights;  /* n[0]*n[1]*n[2] */
} sc_nurbs_volume;

/* Allocate zero-filled arrays for the given sizes (weights set to 1). On failure returns
 * SC_ERR_NOMEM or SC_ERR_INVALID (degree < 1 or > SC_MAX_DEGREE, n_ctrl <= degree, dim out of
 * range) and leaves the object empty. */
sc_status sc_nurbs_curve_init(sc_nurbs_curve *c, int degree, int n_ctrl, int dim);
sc_status sc_nurbs_surface_init(sc_nurbs_surface *s, int degree_u, int degree_v, int n_u, int n_v);
sc_status sc_nurbs_volume_init(sc_nurbs_volume *v, const int degree[3], const int n[3], int dim);
/* The segment from a to b (dim coordinates each) as a degree-1 curve over [0, 1]. */
sc_status sc_nurbs_line(const double *a, const double *b, int dim, sc_nurbs_curve *out);
/* Deep copy; dst must be uninitialised or freed. */
sc_status sc_nurbs_curve_copy(sc_nurbs_curve *dst, const sc_nurbs_curve *src);
sc_status sc_nurbs_surface_copy(sc_nurbs_surface *dst, const sc_nurbs_surface *src);
void sc_nurbs_curve_free(sc_nurbs_curve *c);
void sc_nurbs_surface_free(sc_nurbs_surface *s);
void sc_nurbs_volume_free(sc_nurbs_volume *v);

/* The shape check every reader does before it allocates: degree in [1, SC_MAX_DEGREE], at least
 * degree+1 control points, and n_knots == n_ctrl + degree + 1 (pass n_knots < 0 where the
 * reader derives the knot count itself). `what` names the object ("curve", "surface u").
 * Returns SC_OK or SC_ERR_INVALID with a message saying which rule is broken. */
sc_status sc_nurbs_check_shape(int degree, long long n_ctrl, long long n_knots, const char *what,
                               sc_error *err);

/* Checks knots non-decreasing, finite, at most SC_COORD_MAX in magnitude, domain non-empty,
 * multiplicities at most degree+1 inside; weights in [1/SC_WEIGHT_MAX, SC_WEIGHT_MAX]; control
 * points finite and at most SC_COORD_MAX in magnitude. Every reader calls these (IGES, STEP,
 * G+Smo, VTU), so one rule set decides what is "absurd". Returns SC_OK or SC_ERR_INVALID with a
 * message naming the first bad value. */
sc_status sc_nurbs_curve_validate(const sc_nurbs_curve *c, sc_error *err);
sc_status sc_nurbs_surface_validate(const sc_nurbs_surface *s, sc_error *err);
sc_status sc_nurbs_volume_validate(const sc_nurbs_volume *v, sc_error *err);

/* Knot span index i with knots[i] <= t < knots[i+1], clamped to [degree, n_ctrl-1]
 * (Piegl & Tiller A2.1). */
int sc_nurbs_find_span(int degree, int n_ctrl, const double *knots, double t);
/* The degree+1 non-zero basis functions N_{span-degree..span}^degree(t) (eq. 2.6–2.7 via the
 * Cox–de Boor triangle, Piegl & Tiller A2.2). */
void sc_nurbs_basis(int span, double t, int degree, const double *knots, double *out);

/* Point on the curve (dim values) at t; t is clamped to the domain. */
void sc_nurbs_curve_eval(const sc_nurbs_curve *c, double t, double *out);
void sc_nurbs_curve_domain(const sc_nurbs_curve *c, double *t0, double *t1);
/* Point (3 values) on the surface. */
void sc_nurbs_surface_eval(const sc_nurbs_surface *s, double u, double v, double *out);
void sc_nurbs_surface_domain(const sc_nurbs_surface *s, double *u0, double *u1, double *v0, double *v1);
/* Reverses a curve's direction in place (same point set, parameter domain kept). */
void sc_nurbs_curve_reverse(sc_nurbs_curve *c);
/* Point (dim values) in the volume. */
void sc_nurbs_volume_eval(const sc_nurbs_volume *vol, const double uvw[3], double *out);

#endif
