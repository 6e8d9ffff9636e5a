/* Stereo images: both eyes rendered (the ground truth) or one view warped to the eyes by the
 * hybrid image warping of thesis ch. 6 — an adaptive warp grid from a surface-estimation
 * quadtree of the depth buffer (§6.5), grid warping with connectedness-aware corners and
 * filtering (§6.6.1) and depth-aware hole filling (§6.6.2) — composed side by side, top-bottom,
 * as a red-cyan anaglyph or as two images.
 *
 *   sc_stereo_pair pair = {0};
 *   if (sc_stereo_render(renderer, &renderer_desc, scene, &camera,
 *                        &(sc_stereo_desc){ .eye_separation = 0.05, .warp = SC_STEREO_WARP_CYCLOPS },
 *                        &pair, &err) == SC_OK)
 *       sc_stereo_write(&pair, SC_STEREO_ANAGLYPH, "out/part.png", NULL, &err);
 *   sc_stereo_pair_free(&pair);
 *
 * Eyes have parallel view axes and off-axis frusta converging at the camera's target (the plane
 * there has zero disparity). Transparent and partially covered fragments (the A-buffer) are ray
 * cast into each eye (§6.6.3) over the warped opaque layer. The grid warp runs on the CPU (the
 * quadtree reductions and the ray casting also have a GLSL version). Same thread as the renderer. */
#ifndef SPLINECAST_SC_STEREO_H
#define SPLINECAST_SC_STEREO_H

#include "splinecast/sc_camera.h"
#include "splinecast/sc_export.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"
#include "splinecast/sc_status.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sc_stereo_layout {
    SC_STEREO_SIDE_BY_SIDE = 0, /* left | right, 2W x H */
    SC_STEREO_TOP_BOTTOM,       /* left above right, W x 2H */
    SC_STEREO_ANAGLYPH,         /* red from the left eye, green and blue from the right, W x H */
    SC_STEREO_PAIR              /* two images OUT.left.png and OUT.right.png */
} sc_stereo_layout;

typedef enum sc_stereo_warp {
    SC_STEREO_WARP_NONE = 0, /* render both eyes (the ground truth) */
    SC_STEREO_WARP_CYCLOPS,  /* render the centre view, warp it to both eyes (§6.7) */
    SC_STEREO_WARP_ALTERNATE /* render the left eye, warp it to the right (one frame of
                                alternate-frame warping, where the eyes take turns) */
} sc_stereo_warp;

typedef enum sc_stereo_grid {
    SC_STEREO_GRID_IRREGULAR = 0, /* partial cross kernel + 2:1 cells, §6.5.1.3 (default) */
    SC_STEREO_GRID_PARTIAL_CROSS, /* partial cross-kernel reduction, §6.5.1.2 */
    SC_STEREO_GRID_CROSS,         /* cross-kernel reduction, §6.5.1.1 */
    SC_STEREO_GRID_DIDYK          /* min/max disparity quadtree of Didyk et al. (baseline) */
} sc_stereo_grid;

typedef enum sc_stereo_fill {
    SC_STEREO_FILL_PYRAMID = 0,   /* depth-aware low-pass pyramid + epipolar border search (§6.6.2) */
    SC_STEREO_FILL_STRETCH,       /* stretch inpainting along the epipolar direction (baseline) */
    SC_STEREO_FILL_RUBBER_SHEETS, /* no tearing: every grid corner between pixels (baseline) */
    SC_STEREO_FILL_NONE           /* holes stay transparent black */
} sc_stereo_fill;

typedef enum sc_stereo_transparency {
    SC_STEREO_TRANSPARENCY_RAYCAST = 0,  /* A-buffer ray casting over the warped opaque layer (§6.6.3) */
    SC_STEREO_TRANSPARENCY_OPAQUE_DEPTH, /* baseline: the final image warped at the opaque depth
                                            (glass painted on what is behind it, Fig. 6.7c) */
    SC_STEREO_TRANSPARENCY_NEAREST_DEPTH /* baseline: the final image warped at the nearest of the
                                            opaque and the fragment depths (Fig. 6.7d) */
} sc_stereo_transparency;

typedef struct sc_stereo_desc {
    double eye_separation; /* model units between the eyes; 0 = 1/30 of the convergence distance */
    double convergence;    /* eye depth of zero disparity; 0 = the camera's target distance */
    sc_stereo_warp warp;
    sc_stereo_grid grid;
    sc_stereo_fill fill;
    float epsilon;     /* collinearity tolerance of eq. 6.2 in disparity pixels; 0 = 0.5 */
    float tolerance;   /* bending tolerance of a grid cell in disparity pixels; 0 = 0.25 */
    float didyk_range; /* Didyk grid: disparity range of a cell in pixels; 0 = 1 */
    bool gpu_quadtree; /* build the quadtree and refine the grid with the GLSL compute passes (the
                          same tree and cells as the C reference, read back for the warp); the
                          context must be current */
    sc_stereo_transparency transparency;
    bool gpu_raycast; /* ray cast with the GLSL compute pass (same result as the C reference) */
    /* Ray casting keeps the colours as the rendered view shaded them (view-dependent highlights
     * then move with their surfaces). Default (false): the frame is deferred-shaded, so the
     * opaque layer's and the fragments' shading inputs are shaded again as each eye sees them,
     * before they are warped and ray cast. */
    bool source_shading;
} sc_stereo_desc;

/* What a stereo render did. Times are wall-clock milliseconds on this machine (renders include
 * read-back). */
typedef struct sc_stereo_stats {
    double render_ms;     /* all renders */
    double preprocess_ms; /* quadtree + grid (once per source view) */
    double quadtree_ms;   /* of which the quadtree (GPU: upload, passes and read-back) */
    double warp_ms;       /* grid warping, all warped eyes */
    double fill_ms;       /* hole filling, all warped eyes */
    size_t cells;         /* grid cells of the (last) source view */
    size_t triangles;     /* triangles warped, all eyes */
    long holes;           /* hole pixels before filling, all eyes */
    int shift_px[2];      /* image shift sigma of the left and right eye (off-axis frusta) */
    double raycast_ms;    /* A-buffer ray casting, all warped eyes (min-max tree in preprocess_ms) */
    size_t fragments;     /* A-buffer fragments of the (last) source view after merging */
    long raycast_steps;   /* quadtree traversal steps, all rays of all warped eyes (C ray caster) */
    double shade_ms;      /* shading the layer and fragments again in each warped eye (C) */
    /* Of the grid cells: whole 32x32 tiles, other cells over background only, cells of 1 or 2
     * pixels on a surface (silhouettes, creases). */
    size_t tile_cells, background_cells, pixel_cells;
} sc_stereo_stats;

/* Both eyes, sRGB RGBA8, top row first. */
typedef struct sc_stereo_pair {
    int width, height;
    uint8_t *left, *right;
    sc_stereo_stats stats;
} sc_stereo_pair;

/* Renders (and warps) the pair with a renderer created with renderer_desc, which it
 * reconfigures for the wider eye renders and leaves at the camera's size. Orthographic cameras
 * are SC_ERR_UNSUPPORTED; a separation <= 0 or >= the convergence distance SC_ERR_INVALID. */
SC_API sc_status sc_stereo_render(sc_renderer *renderer, const sc_renderer_desc *renderer_desc,
                                  sc_scene *scene, const sc_camera *camera, const sc_stereo_desc *desc,
                                  sc_stereo_pair *out, sc_error *err);
/* Accepts NULL and a zeroed pair. */
SC_API void sc_stereo_pair_free(sc_stereo_pair *pair);

/* The composed image of a layout other than PAIR: *width x *height RGBA8, malloc'ed (the caller
 * frees); NULL when out of memory. */
SC_API uint8_t *sc_stereo_compose(const sc_stereo_pair *pair, sc_stereo_layout layout, int *width,
                                  int *height);
/* Writes png (ending in .png), or for PAIR OUT.left.png and OUT.right.png; paths (may be NULL)
 * receive the files written (the second empty unless PAIR). Errors name the file. */
SC_API sc_status sc_stereo_write(const sc_stereo_pair *pair, sc_stereo_layout layout, const char *png,
                                 char paths[2][1024], sc_error *err);

/* Names: "sbs", "tb", "anaglyph", "pair"; "none", "cyclops", "alternate"; "irregular",
 * "partial-cross", "cross", "didyk"; "pyramid", "stretch", "rubber-sheets", "none"; "raycast",
 * "opaque-depth", "nearest-depth". SC_ERR_INVALID lists the accepted names when the name is unknown. */
SC_API sc_status sc_stereo_layout_parse(const char *name, sc_stereo_layout *out, sc_error *err);
SC_API sc_status sc_stereo_warp_parse(const char *name, sc_stereo_warp *out, sc_error *err);
SC_API sc_status sc_stereo_grid_parse(const char *name, sc_stereo_grid *out, sc_error *err);
SC_API sc_status sc_stereo_fill_parse(const char *name, sc_stereo_fill *out, sc_error *err);
SC_API sc_status sc_stereo_transparency_parse(const char *name, sc_stereo_transparency *out, sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
