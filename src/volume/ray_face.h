/* Ray–face intersection (thesis §4.6.3): sampling-based root isolation inside the interval that
 * the face's hull gives the ray, then Newton refinement of (u, v, t).
 *
 * A face is the isoparametric surface u_dir = value of its cell, so along the ray the signed
 * distance g(t) = u_dir(t) (value 0) or 1 - u_dir(t) (value 1), positive on the cell's side, has
 * a root at every face hit; u(t) comes from point evaluation (§4.5). Sampling starts at the hull
 * entry; after each sample the next root is estimated by linear extrapolation of g and the next
 * sample placed one pixel past it, the step limited to max_step (§4.8: S/n). Between two
 * same-signed samples the cubic Hermite extremum test (Fig. 4.6) places an extra sample where a
 * pair of roots may hide. Every bracketed root is refined by Newton on S(u,v) = o + t d.
 * A hull thinner than a pixel along the ray holds at most one hit and costs no point evaluation:
 * Newton starts from the mean of the two guesses.
 *
 * C reference of the pass-3 GLSL of the same names: bounded loops, no recursion. */
#ifndef SC_VOLUME_RAY_FACE_H
#define SC_VOLUME_RAY_FACE_H

#include "volume/faces.h"
#include "volume/point_eval.h"

/* One entry of a ray's interval list, as passes 1+2 produce it (§4.6.1–4.6.2). */
typedef struct sc_face_interval {
    int face;
    double t0, t1;         /* ray parameters (unit direction) where it enters / leaves the hull */
    double uv0[2], uv1[2]; /* face parameters interpolated over the hull there (initial guesses) */
} sc_face_interval;

typedef struct sc_face_hit {
    double t;
    int face;
    double uvw[3];   /* owner-cell parameters of the hit */
    int entering;    /* 1 if the ray enters the owner cell here */
    int cell_before; /* cell the ray is in just before the hit, -1 outside the model */
    int cell_after;  /* just after */
} sc_face_hit;

typedef struct sc_ray_face_desc {
    double pixel;    /* projected screen-space error in world units (> 0): offset past an
                        estimated root, flat-hull threshold, and the separation below which two
                        roots count as one */
    double max_step; /* sampling step limit; 0 = (t1 - t0) / face degree (§4.8) */
    int max_samples; /* 0 = 64 */
    int max_newton;  /* 0 = 16 */
    int no_extremum; /* 1 disables the cubic extremum test (for comparison only) */
} sc_ray_face_desc;

typedef struct sc_ray_face_stats {
    long point_evals; /* samples (each a Newton point evaluation) */
    long newton;      /* (u,v,t) refinement iterations */
} sc_ray_face_stats;

/* All hits of the ray with the interval's face, ascending in t; returns their number (at most
 * max_hits). stats may be NULL (counts are added). */
int sc_volume_ray_face(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                       const sc_face_interval *iv, const sc_ray_face_desc *desc, sc_face_hit *hits,
                       int max_hits, sc_ray_face_stats *stats);

/* The common two-intersection heuristic (thesis Fig. 4.12, after [141][41][83][123]): Newton from
 * the entry guess and from the exit guess, at most two hits. Same interface, for comparison. */
int sc_volume_ray_face_two(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_ray_frame *fr,
                           const sc_face_interval *iv, const sc_ray_face_desc *desc, sc_face_hit *hits,
                           int max_hits, sc_ray_face_stats *stats);

#endif
