/* The adaptive warp grid (thesis §6.5.1.4) and its warp (§6.6.1).
 *
 * Building: every 32 x 32 tile starts as one cell; a cell is split into its quadtree children
 * until its node is a SURFACE whose estimated bending is within tolerance, or it is one pixel.
 * The irregular grid (§6.5.1.3) merges two children of a split node into one 2:1 rectangle where
 * both pass and are linked to each other: of the 8 merge types of Fig. 6.6 (none, both rows,
 * both columns, one row and two cells, one column and two cells) the one with fewest cells.
 * The bending estimate of a w x h cell is k * error * (w^2 + h^2) / 8 disparity pixels: a
 * function whose second differences along rows and columns are at most `error` (a bowl of
 * Hessian error * I at worst) deviates from its linear interpolation over a right triangle with
 * legs w, h by at most error / 2 * R^2, R^2 = (w^2 + h^2) / 4 its circumradius squared — for a
 * square twice the 1D bound error * s^2 / 8 along an edge, which let a warped bowl stray 1.57
 * times the tolerance (tests/test_warp_grid_faithful.c). Mixed terms (a saddle w = c x y) pass
 * the row/column tests unseen. Didyk's grid has no such term (its range test bounds the whole
 * disparity spread).
 *
 * Warping (grid_warp.c): each cell is a quad whose corners lie on the pixel-corner lattice; a
 * corner takes its w between pixels (the mean of the four pixels around it) where those four
 * are linked to each other, else from the cell's own corner pixel, extrapolated half a pixel
 * along the cell's diagonal — so connected surfaces stay watertight and discontinuities tear
 * instead of stretching rubber sheets. One combined warp matrix M (source pixel -> eye ->
 * world -> target eye -> target pixel) takes a source point to the target: o = M (px, py, 1, w),
 * px' = o0 / o2, py' = o1 / o2, w' = o3 / o2 (stereo_camera.c builds it). */
#ifndef SC_RENDER_WARP_GRID_H
#define SC_RENDER_WARP_GRID_H

#include "render/warp/warp_quadtree.h"

#include <stdbool.h>
#include <stdint.h>

typedef struct sc_warp_cell {
    int32_t x, y, w, h; /* pixels [x, x + w) x [y, y + h), clipped at the image border */
} sc_warp_cell;

typedef struct sc_warp_grid {
    sc_warp_cell *cells;
    size_t count, capacity;
} sc_warp_grid;

/* tolerance: bending tolerance in disparity pixels; 0 = 0.25. irregular: 2:1 merges (the tree
 * must be a partial cross-kernel one). Returns 0, or -1 when out of memory. */
int sc_warp_grid_build(const sc_warp_pyramid *p, sc_warp_reduction reduction, bool irregular,
                       const sc_warp_params *params, float tolerance, sc_warp_grid *grid);
/* The uniform grid of 1-pixel cells: the rubber-sheet baseline needs it, since an adaptive grid's
 * T-junctions tear where a sheet stretches. Returns 0, or -1 when out of memory. */
int sc_warp_grid_pixels(int width, int height, sc_warp_grid *grid);
void sc_warp_grid_free(sc_warp_grid *grid);

/* What the cells are (bench warp's explanation of a grid's size): out[0] whole 32x32 tiles,
 * out[1] other cells over background only (w == 0 in every pixel; w is width wide), out[2] cells
 * of 1 or 2 pixels on a surface, out[3] the rest. */
enum {
    SC_WARP_CELL_TILE = 0,
    SC_WARP_CELL_BACKGROUND,
    SC_WARP_CELL_PIXELS,
    SC_WARP_CELL_OTHER,
    SC_WARP_CELL_KINDS
};
void sc_warp_grid_classify(const sc_warp_grid *grid, const float *w, int width,
                           size_t out[SC_WARP_CELL_KINDS]);

/* The warp's outputs, width x height, top row first. */
typedef struct sc_warp_target {
    int width, height;
    uint8_t *rgba; /* sRGB RGBA8; holes keep alpha 0 */
    float *w;      /* inverse eye depth of the target; -1 = hole */
} sc_warp_target;

typedef struct sc_warp_source {
    int width, height;
    const uint8_t *rgba;         /* sRGB RGBA8, top row first */
    const float *w;              /* inverse eye depth, 0 = background */
    const sc_warp_pyramid *tree; /* level 0 links pick the corner depths and the texture filter */
} sc_warp_source;

typedef struct sc_warp_options {
    bool rubber_sheets; /* baseline: every corner between pixels, every lookup linear */
    bool nearest_only;  /* no adaptive filtering: nearest lookups everywhere */
} sc_warp_options;

/* Clears the target to holes and rasterises the grid's cells warped by M (row-major 4x4) with a
 * nearest-wins test on w'. Returns the number of triangles drawn. */
size_t sc_warp_grid_render(const sc_warp_source *src, const sc_warp_grid *grid, const double M[16],
                           const sc_warp_options *opt, sc_warp_target *dst);
/* 1 when the four pixels around the lattice point (X, Y) exist and are linked to each other. */
int sc_warp_corner_connected(const sc_warp_pyramid *p, int X, int Y);

#endif
