/* The grid-based ray caster of Üffinger et al. [141], the baseline that thesis §4.6 and §4.8
 * (Fig. 4.14) compare the ray-interval lists with: every face is bounded by a parallelepiped, the
 * parallelepipeds are sorted into a regular 3D grid, and each ray walks the grid (3D DDA),
 * intersects the parallelepipeds of the faces listed in the grid cells it passes and hands the
 * resulting [t0, t1] intervals to the face kernel. Here the output is the same ascending
 * sc_face_interval list that passes 1+2 give (ray_intervals.h), so sc_volume_raycast_cpu runs
 * unchanged on both: "both approaches use the same kernel for the actual isosurface intersection"
 * (§4.8).
 *
 * Parallelepiped: the oriented box (math/bbox.h, PCA axes or the AABB if smaller) of the face's
 * Euclidean control points. With positive weights a rational Bézier face is a convex combination
 * of those points (convex-hull property), so the face lies inside their hull and hence inside any
 * box around them. Each half extent is padded by 1e-9 of the net's diagonal against rounding and
 * raised to at least 1e-6 of it, the half thickness hull.h gives planar nets, so a flat face
 * gets the same thin slab as its hull prism and the kernel's flat-hull path applies alike.
 *
 * Initial guesses (what Newton starts from, §4.6.3): a face interpolates its four corner control
 * points, so the bilinear patch through them approximates the face at low curvature. The entry
 * and exit points of the parallelepiped are projected onto the plane normal to the corner
 * quadrilateral's diagonal cross product, and the bilinear map of the projected corners is
 * inverted there (Newton, 8 steps from the centre, clamped to [0,1]^2). The hull's guess (hull.h)
 * instead interpolates the control points' (i/p, j/q) over the hull triangle it hits.
 *
 * Grid: regular over the AABB of all parallelepipeds (which contains the model). A face is listed
 * in every grid cell its parallelepiped overlaps, by the separating-axis test of two boxes (15
 * axes; exact for boxes, the cell grown by 1e-9 of the grid diagonal so rounding cannot drop an
 * overlap). The list is independent of the isovalue, as in [141]: culling by the isovalue
 * (sc_volume_face_visible, outer faces always) happens per face test, so changing the isovalue
 * needs no rebuild — but a ray also walks the grid cells whose faces are all culled, which is the
 * thesis's point that such grids "do not allow us to focus on just those cells which contain a
 * given isovalue" (§4.3).
 *
 * Resolution heuristic (when not given): cubic grid cells of one edge length h, chosen so that
 * the mean number of faces listed per non-empty grid cell is at most faces_per_cell (default 4):
 * a coarser grid walks fewer cells but tests more faces per cell, a finer one repeats large faces
 * in many cells. The mean falls as h shrinks, so h is found by bisection on log h (12 steps)
 * between one cell along the longest side and max_grid_cells cells in all; the coarsest h that
 * meets the target is taken, or the finest allowed if none does (very uneven face sizes: §4.8
 * "even grids with a very high resolution contained grid cells with more than thousand faces"). */
#ifndef SC_VOLUME_GRID_CASTER_H
#define SC_VOLUME_GRID_CASTER_H

#include "math/bbox.h"
#include "volume/ray_face.h"

#include <stddef.h>

typedef struct sc_grid_caster_desc {
    int resolution[3];     /* grid cells along x, y, z; all 0 = the heuristic above */
    double faces_per_cell; /* heuristic target; 0 = 4 */
    int max_grid_cells;    /* heuristic's cap on the grid cell count; 0 = 1 << 20 */
} sc_grid_caster_desc;

/* A face's parallelepiped and what its initial guesses are computed from. */
typedef struct sc_grid_face {
    sc_obb box;
    sc_vec3 plane_origin, plane_u, plane_v; /* orthonormal projection plane of the corners */
    double corner[4][2]; /* corners (0,0), (1,0), (0,1), (1,1) of the face in plane coordinates */
} sc_grid_face;

typedef struct sc_grid_caster {
    int n_faces;
    sc_grid_face *faces; /* per face of the sc_volume_faces it was built from, same order */
    sc_box3 bounds;      /* grid domain */
    int res[3];          /* grid cells along x, y, z */
    double cell[3];      /* grid cell edge lengths */
    int *start;          /* res[0]*res[1]*res[2] + 1 offsets into list; cell index (z*res1+y)*res0+x */
    int *list;           /* face indices per grid cell */
    long n_entries;      /* = start[n_cells] */
    int n_nonempty;      /* grid cells listing at least one face */
    int max_per_cell;    /* longest cell list */
    size_t bytes;        /* memory of faces, start and list */
} sc_grid_caster;

/* Builds the parallelepipeds and the grid of the faces; desc may be NULL. Errors: no faces, a negative or
 * partly zero resolution, more than 1 << 26 grid cells, a bad face degree or a non-finite control point
 * (entity = face) give SC_ERR_INVALID; more than INT_MAX list entries or no memory SC_ERR_NOMEM. */
sc_status sc_grid_caster_build(const sc_volume_faces *faces, const sc_grid_caster_desc *desc,
                               sc_grid_caster **out, sc_error *err);
void sc_grid_caster_destroy(sc_grid_caster *g);

static inline int sc_grid_caster_n_cells(const sc_grid_caster *g)
{
    return g->res[0] * g->res[1] * g->res[2];
}
/* Box of grid cell (x, y, z). */
sc_box3 sc_grid_caster_cell_box(const sc_grid_caster *g, int x, int y, int z);

/* 3D DDA (Amanatides–Woo) state: visits the grid cells a ray passes in ascending t. */
typedef struct sc_grid_dda {
    const sc_grid_caster *g;
    double o[3], d[3];
    int cell[3], step[3];
    double t_end; /* where the ray leaves the grid */
    int done;
} sc_grid_dda;

/* Starts a walk along o + t d for t >= t_min; returns 0 (and a finished walk) if that part of the
 * ray misses the grid. */
int sc_grid_dda_begin(const sc_grid_caster *g, const sc_ray_frame *fr, double t_min, sc_grid_dda *it);
/* Writes the next grid cell's index and returns 1, or returns 0 when the ray has left the grid.
 * Where the ray crosses an edge or corner exactly, the axes are stepped one at a time, so a
 * cell that it only touches there may be visited as well (harmless: conservative). */
int sc_grid_dda_next(sc_grid_dda *it, int *cell_index);

/* Per-ray "already tested" marks (mailboxing): a face listed in several grid cells is tested
 * once per ray. One mailbox per thread. */
typedef struct sc_grid_mailbox {
    unsigned *stamp; /* per face: the ray that last tested it */
    unsigned ray;
    int n_faces;
} sc_grid_mailbox;

sc_status sc_grid_mailbox_init(sc_grid_mailbox *mb, const sc_grid_caster *g, sc_error *err);
void sc_grid_mailbox_free(sc_grid_mailbox *mb);

/* Ray o + t d (d unit) against the parallelepiped of face f: 1 with the entry/exit [t0, t1]
 * (t0 <= t1) and the initial guesses if it is hit. */
int sc_grid_caster_face_ray(const sc_grid_caster *g, int f, const sc_ray_frame *fr, sc_face_interval *iv);

typedef struct sc_grid_ray_stats {
    long grid_cells; /* grid cells visited */
    long box_tests;  /* ray–parallelepiped tests (after mailbox and culling) */
} sc_grid_ray_stats;

/* The grid's counterpart of sc_volume_ray_intervals, with its contract: intervals of the faces
 * visible for any of the n_iso isovalues (all if n_iso == 0) whose parallelepiped the ray meets
 * with t1 >= 0, ascending in t0; returns the count written (at most max_out; *total, if not NULL,
 * receives how many there were). faces and cells are those the grid was built from, mb was
 * initialised for g (else nothing is listed). stats may be NULL (counts are added). */
int sc_grid_caster_ray(const sc_grid_caster *g, sc_grid_mailbox *mb, const sc_volume_cells *cells,
                       const sc_volume_faces *faces, const sc_ray_frame *fr, const double *iso, int n_iso,
                       sc_face_interval *out, int max_out, int *total, sc_grid_ray_stats *stats);

#endif
