/* Convex hulls of face control nets (QuickHull [7] via libqhull_r), the proxy geometry that pass 1
 * rasterises into the per-pixel interval lists (thesis §4.4, §4.6.1.2).
 *
 * By the convex-hull property (positive weights) the face lies inside the hull of its Euclidean
 * control points. Each hull vertex carries the face parameters (i/p, j/q) of the control point it
 * is: by linear precision of the Bernstein basis these are the parameters a bilinear face would
 * have there, so interpolating them over a hull triangle gives the initial guess of §4.6.3.
 * Planar nets (every face of an axis-aligned box) have no 3D hull; they become a thin prism of
 * half-thickness h around their plane, which still contains the face and keeps front and back
 * fragments distinct. */
#ifndef SC_VOLUME_HULL_H
#define SC_VOLUME_HULL_H

#include "math/bezier.h"
#include "volume/faces.h"

typedef struct sc_volume_hull {
    int n_verts, n_tris;
    double *pos;    /* 3 per vertex */
    double *uv;     /* 2 per vertex: face parameters of the control point it came from */
    int *tris;      /* 3 per triangle, counter-clockwise seen from outside (outward normal) */
    double *planes; /* 4 per triangle: unit outward normal n and offset c of its facet, inside
                       n.x <= c (qhull's normal, offset to the farthest control point) */
    int flat;       /* 1 if the net was planar and a prism was built */
} sc_volume_hull;

/* Hull of surface s (homogeneous net, positive weights). min_half_thickness is the prism half
 * thickness for planar nets in world units; 0 = 1e-6 x the net's diagonal. Errors (qhull
 * failure, collinear net, NaN) return SC_ERR_INVALID with qhull's message; never exits. */
sc_status sc_volume_hull_build(const sc_bezier_surface *s, double min_half_thickness, sc_volume_hull *out,
                               sc_error *err);
void sc_volume_hull_free(sc_volume_hull *h);
/* Hulls of all faces (array of faces->n_faces); *out is allocated. Error entity = face index. */
sc_status sc_volume_hulls_build(const sc_volume_faces *faces, sc_volume_hull **out, sc_error *err);
void sc_volume_hulls_free(sc_volume_hull *h, int n);

/* What rasterising the hull gives one pixel: ray o + t d (d need not be unit) enters at t0 and
 * leaves at t1 (t0 <= t1), with the face parameters interpolated over the entry and exit
 * triangles. Returns 0 if the ray misses the hull. Exact for the convex polyhedron of the facet
 * planes (clipping by each). */
int sc_volume_hull_ray(const sc_volume_hull *h, const double o[3], const double d[3], double *t0, double *t1,
                       double uv0[2], double uv1[2]);

#endif
