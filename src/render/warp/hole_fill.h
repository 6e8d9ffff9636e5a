/* Hole filling after the grid warp (thesis §6.6.2) and the baselines it is compared with
 * (Table 6.2).
 *
 * Ours: a depth-aware low-pass pyramid of the warped image — each level averages the 2x2 texels
 * below it that are not holes and not nearer than their mean (inverse depth at most the mean w),
 * so foreground objects dissolve and background spreads into holes (Fig. 6.9); a hole pixel
 * searches its background border along the epipolar direction with steps 1, 2, 4, ... and reads
 * the level whose texel size covers that distance (bilinear over the level's valid texels), going
 * up while that is a hole too; a hole one pixel deep takes the border pixel itself (level 0), and
 * the strip uncovered at the image border (no border that way) is extrapolated like stretch.
 * Stretch inpainting: the first non-hole pixel along the same direction, repeated. */
#ifndef SC_RENDER_WARP_HOLE_FILL_H
#define SC_RENDER_WARP_HOLE_FILL_H

#include "render/warp/warp_grid.h"

typedef enum sc_hole_fill {
    SC_HOLE_FILL_PYRAMID = 0, /* ours */
    SC_HOLE_FILL_STRETCH,     /* stretch inpainting */
    SC_HOLE_FILL_NONE
} sc_hole_fill;

/* Fills the holes of t (w < 0) in place; dir is the unit epipolar direction in which nearer points
 * move (sc_stereo_disparity_scale): the background border lies the other way. Returns the number
 * of hole pixels found, or -1 when out of memory. */
long sc_hole_fill_run(sc_warp_target *t, sc_hole_fill method, const double dir[2]);

#endif
