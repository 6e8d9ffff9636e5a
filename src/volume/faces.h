/* Cell faces and adjacency (thesis §4.4, §4.6.4, §4.8).
 *
 * A face is a boundary slice of its cell's control net (u, v or w fixed at 0 or 1), i.e. a rational
 * Bézier surface. Two cells' faces with the same control net (up to the 8 symmetries of the grid,
 * so that neighbouring patches may be parameterised differently) form one TRANSITION face, stored
 * once with both cells; all other faces are OUTER boundary faces. Faces collapsed to an edge or a
 * point are dropped: every ray through them also hits an adjacent face (§4.8).
 *
 * Matching tolerance: control points match when they are within `tolerance` (absolute) of each
 * other, by default 1e-7 x the diagonal of the model's AABB, and the weights (normalised by the
 * net's first weight) agree to 1e-7 relative. Conforming interfaces carry identical control points up
 * to the rounding of the file they came from (G+Smo XML prints ~16 digits, others 8–10), far
 * below 1e-7; distinct faces of a valid model are at least a cell apart, far above it. */
#ifndef SC_VOLUME_FACES_H
#define SC_VOLUME_FACES_H

#include "volume/cells.h"

/* Side numbering: side = 2 * dir + value, dir 0/1/2 = u/v/w, value 0/1 = parameter 0/1. */
#define SC_FACE_SIDE_DIR(side)   ((side) >> 1)
#define SC_FACE_SIDE_VALUE(side) ((side)&1)

typedef struct sc_volume_face {
    int cell, side;         /* owner cell and the side of it this face is */
    int neighbor;           /* the cell on the other side, -1 for an outer boundary face */
    int neighbor_side;      /* that cell's side, -1 if outer */
    int neighbor_sym;       /* grid symmetry from this net to the neighbour's (bit 0 transpose,
                               bit 1 flip u, bit 2 flip v; see sc_volume_face_neighbor_uvw) */
    sc_bezier_surface surf; /* slice of the owner's net: surface u = first free direction of the
                               owner (in u, v, w order), surface v = the second; [u0,u1]x[v0,v1] =
                               [0,1]^2 */
} sc_volume_face;

typedef struct sc_volume_faces {
    sc_volume_face *faces;
    int n_faces;      /* outer + transition */
    int n_outer;      /* faces with neighbor == -1 */
    int n_transition; /* shared faces, each stored once */
    int n_degenerate; /* cell faces dropped as collapsed to an edge/point */
    double tolerance; /* absolute matching tolerance that was used */
} sc_volume_faces;

typedef struct sc_volume_faces_desc {
    double rel_tolerance; /* of the model AABB diagonal; 0 = 1e-7 */
} sc_volume_faces_desc;

/* desc may be NULL (defaults). Faces are ordered by owner cell, then side. */
sc_status sc_volume_faces_build(const sc_volume_cells *cells, const sc_volume_faces_desc *desc,
                                sc_volume_faces **out, sc_error *err);
void sc_volume_faces_destroy(sc_volume_faces *f);

/* Culling of §4.6.1.1: a face's hull is drawn if it is outer boundary or the attribute bounds of
 * one of its cells contain the isovalue. */
int sc_volume_face_visible(const sc_volume_faces *faces, const sc_volume_cells *cells, int face, double iso);

/* Face parameters (surface u, v) -> owner-cell parameters uvw for a face on `side`. */
static inline void sc_volume_face_to_cell(int side, const double uv[2], double uvw[3])
{
    const int dir = SC_FACE_SIDE_DIR(side), a = dir == 0 ? 1 : 0, b = dir == 2 ? 1 : 2;
    uvw[dir] = SC_FACE_SIDE_VALUE(side), uvw[a] = uv[0], uvw[b] = uv[1];
}
/* Owner-cell parameters of a point on a transition face -> the neighbour cell's parameters of
 * the same point (through neighbor_sym). */
void sc_volume_face_neighbor_uvw(const sc_volume_face *f, const double owner_uvw[3], double out[3]);

/* And back: the two free coordinates. */
static inline void sc_volume_cell_to_face(int side, const double uvw[3], double uv[2])
{
    const int dir = SC_FACE_SIDE_DIR(side), a = dir == 0 ? 1 : 0, b = dir == 2 ? 1 : 2;
    uv[0] = uvw[a], uv[1] = uvw[b];
}

#endif
