/* Ray casting the transparent fragments of the A-buffer into a warped view (thesis §6.6.3), the
 * C reference of shaders/warp/raycast.comp.glsl.
 *
 * A target pixel's ray, mapped into the source image by the inverse warp matrix, is a straight
 * segment in (px, py, w) — w = 1/z is affine along it, since the map is projective — from the
 * front of the fragments (the min-max tree's largest w) to the target's warped opaque depth
 * (w = 0 at a hole or the background). It walks the min-max quadtree (minmax_tree.h) without a
 * stack after Tevs et al.: in the node under the ray's current start it compares the ray's w
 * range up to the node's exit with the node's [lo, hi]; on overlap it descends one level, at a
 * pixel it intersects the fragments' boxes, else it moves the start to the node's exit, and
 * ascends one level whenever that exit is also a boundary of the parent node (no sibling in the
 * ray's direction). Boxes the ray meets are blended front to back (eq. 5.1, the compositor's
 * termination rule) unless they overlap the box of the surface hit last (the next pixels of
 * that surface: each box reaches its neighbours' centres); then the opaque colour behind. */
#ifndef SC_RENDER_WARP_ABUFFER_RAYCAST_H
#define SC_RENDER_WARP_ABUFFER_RAYCAST_H

#include "render/warp/minmax_tree.h"
#include "render/warp/warp_grid.h"

typedef struct sc_raycast_stats {
    long rays;   /* rays that met the tree (not empty of fragments along them) */
    long steps;  /* traversal steps, all rays */
    long blends; /* fragments blended */
} sc_raycast_stats;

/* The inverse of the warp matrix M (stereo_camera.h) as floats, mapping (px', py', 1, w') of the
 * target to the source's homogeneous (px, py, 1, w). -1 when M is singular. */
int sc_raycast_inverse(const double M[16], float inv[16]);
/* Where every ray starts: the largest w of all boxes (the top level's largest hi). */
float sc_minmax_tree_front(const sc_minmax_tree *t);
/* Blends the fragments along pixel (x, y)'s ray over the opaque colour back (linear) into
 * out (sRGB). w_end: the target's warped opaque w (<= 0: none); front: sc_minmax_tree_front. */
void sc_abuffer_raycast_pixel(const sc_warp_fragments *f, const sc_minmax_tree *t, const float inv[16],
                              float front, int x, int y, float w_end, const float back[3], uint8_t out[3],
                              sc_raycast_stats *stats);
/* Every pixel of dst: its rgba holds the warped, hole-filled opaque layer, its w the warped
 * opaque depth (-1 = hole); the fragments are blended over it in place. stats may be NULL. */
void sc_abuffer_raycast(const sc_warp_fragments *f, const sc_minmax_tree *t, const float inv[16],
                        sc_warp_target *dst, sc_raycast_stats *stats);

#endif
