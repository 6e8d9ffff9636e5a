/* One frame (DESIGN.md "Data flow of one frame"): the G-buffer, the A-buffer, the geometry
 * renderers and the pass pipeline
 *     clear -> geometry -> abuffer (overflow check: grow + restart) -> crackfill -> lights
 *     (light culling, §5.5.3) -> composite -> outline -> fxaa | downsample (whole-image
 *     supersampling)
 * with per-pass GPU timings. Renderers register a draw callback and compile their programs with
 * sc_frame_shader_defines so that they write the A-buffer variant this frame uses. */
#ifndef SC_RENDER_FRAME_H
#define SC_RENDER_FRAME_H

#include "render/abuffer.h"
#include "render/camera.h"
#include "render/composite.h"
#include "render/crackfill.h"
#include "render/fxaa.h"
#include "render/gbuffer.h"
#include "render/material/material_cache.h"
#include "render/outline.h"
#include "render/pass.h"
#include "render/shading.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"

#include <stdint.h>

typedef struct sc_frame_desc {
    int width, height;         /* pixels, required */
    size_t abuffer_budget;     /* initial A-buffer pool in fragments; default 4 per pixel */
    size_t abuffer_max_budget; /* growth limit; default what one SSBO holds */
    sc_abuffer_insert insert;  /* A-buffer strategy (thesis §5.6); default PreSortCS */
    float abuffer_saturation;  /* early-termination threshold of the "*" strategies; 0 = 0.98 */
    bool no_fxaa;              /* start with the FXAA pass disabled */
    sc_shading shading;        /* default PBR */
    float background[3];       /* linear RGB; default black (the commands use SC_FRAME_BACKGROUND) */
    int max_restarts;          /* overflow re-renders per frame; default 2 */
    bool crack_fill;           /* 2.5D crack detection + 3x3 fill on the G-buffer (thesis §3.6.3) */
    double crack_tolerance;    /* object-space tolerance the fill is moved closer by, model units */
    /* Whole-image supersampling (SSAA): every buffer, the camera the renderers see and every pass
     * up to the composite run at supersample x the size, and a last pass box-filters each
     * supersample x supersample block in linear light into the width x height image
     * (render/downsample.h). 0 or 1 = off; at most 8. FXAA is not run on a supersampled frame. */
    int supersample;
    sc_light_raster light_raster; /* light-grid rasterisation (§5.5.3); zero = the probe's choice */
    int light_tile;               /* light-grid tile edge in pixels; 0 = SC_LIGHT_TILE */
    sc_tonemap tonemap;           /* composite's output transform; zero = none */
    float exposure;               /* 0 = 1 */
    bool outline;                 /* start with the outline post pass enabled */
    float outline_color[3];       /* linear RGB */
} sc_frame_desc;

/* The light grey background every command renders on (`render`, `iso`), as an initialiser. */
#define SC_FRAME_BACKGROUND                                                                                  \
    {                                                                                                        \
        0.92f, 0.93f, 0.95f                                                                                  \
    }

typedef struct sc_frame sc_frame;

/* Draws the renderer's geometry into the bound G-buffer (depth test on) and A-buffer. */
typedef sc_status (*sc_geometry_draw_fn)(void *renderer, const sc_frame *frame, sc_error *err);

sc_status sc_frame_create(sc_gpu_context *gpu, const sc_frame_desc *desc, sc_frame **frame, sc_error *err);
void sc_frame_destroy(sc_frame *frame);
/* Adds a renderer drawn in the geometry pass (in the order added). The frame does not own it. */
sc_status sc_frame_add_geometry(sc_frame *frame, sc_geometry_draw_fn draw, void *renderer, sc_error *err);
/* The same for a renderer whose programs were compiled without the A-buffer path
 * (SC_MATERIAL_TRANSPARENT 0): a frame of such geometry only skips the A-buffer's clear, resolve
 * and traversal (thesis §5.6, opaque-only). */
sc_status sc_frame_add_opaque_geometry(sc_frame *frame, sc_geometry_draw_fn draw, void *renderer,
                                       sc_error *err);
/* The same for a renderer whose programs have the A-buffer path and an opaque-speculative twin
 * (SC_MATERIAL_SPECULATIVE 1): it draws the twin while sc_frame_speculating (frame.c). */
sc_status sc_frame_add_speculative_geometry(sc_frame *frame, sc_geometry_draw_fn draw, void *renderer,
                                            sc_error *err);
/* The same for speculative geometry whose partial fragments come from edge coverage (the NURBS
 * renderer's coverage / supersampled AA): most views show an edge, so while any such geometry is
 * in the frame it speculates only after a frame whose A-buffer stayed empty, never on a
 * countdown after a miss (frame.c). */
sc_status sc_frame_add_edge_geometry(sc_frame *frame, sc_geometry_draw_fn draw, void *renderer,
                                     sc_error *err);
/* During the geometry pass: whether speculative geometry draws its opaque twin; afterwards:
 * whether the last frame was drawn so (false after a miss, which drew it again). */
bool sc_frame_speculating(const sc_frame *frame);
/* Frames drawn again because speculative geometry met a transparent fragment, since creation. */
unsigned sc_frame_speculation_misses(const sc_frame *frame);
/* Whether the last frame drew programs with the A-buffer path (so cleared it where needed,
 * resolved it and, if anything was inserted, composited its lists). */
bool sc_frame_abuffer_used(const sc_frame *frame);
/* Drops every renderer added (the renderers themselves stay the caller's). */
void sc_frame_clear_geometry(sc_frame *frame);
void sc_frame_set_camera(sc_frame *frame, const sc_camera *camera);
/* Eye-space lights of the next frames (copied); NULL = sc_light_rig_default() (the initial rig). */
sc_status sc_frame_set_lights(sc_frame *frame, const sc_light_rig *rig, sc_error *err);
/* The light grid of the last frame (visible lights, layout, mode; sc_light_grid_read). */
const sc_light_grid *sc_frame_light_grid(const sc_frame *frame);
/* An opaque pointer for whoever drives the frame (the public renderer: picking needs its scene). */
void sc_frame_set_owner(sc_frame *frame, void *owner);
void *sc_frame_owner(const sc_frame *frame);
/* Copies the last frame's final image into the default framebuffer of the current context
 * (window mode), at the lower left corner. */
sc_status sc_frame_present(const sc_frame *frame, sc_error *err);
/* The camera the renderers draw with: the one set, at the G-buffer's size (supersample x it). */
const sc_camera *sc_frame_camera(const sc_frame *frame);
/* G-buffer samples per image pixel along x and y (1 without supersampling). */
int sc_frame_supersample(const sc_frame *frame);
/* The final image's size (the G-buffer's divided by the supersampling). */
void sc_frame_image_size(const sc_frame *frame, int *width, int *height);
/* Renders one frame through the enabled passes. */
sc_status sc_frame_render(sc_frame *frame, sc_error *err);
/* The final image (after the last enabled of composite / fxaa / downsample) as RGBA8, rows
 * bottom-up, at the frame's width x height. */
sc_status sc_frame_read_color(const sc_frame *frame, uint8_t *rgba, size_t size, sc_error *err);

/* Defines for renderer programs: the A-buffer bindings and insertion variant. */
void sc_frame_shader_defines(const sc_frame *frame, sc_shader_define out[SC_ABUFFER_DEFINE_COUNT]);

sc_pipeline *sc_frame_pipeline(sc_frame *frame);
/* The frame's cache of renderer programs (material_cache.h); renderers created for the frame get
 * their material-spliced programs from it and release them before the frame is destroyed. */
sc_program_cache *sc_frame_program_cache(const sc_frame *frame);
/* Pixels the crack fill filled in the last frame (0 when it is disabled). */
unsigned sc_frame_cracks_filled(const sc_frame *frame);
const sc_gbuffer *sc_frame_gbuffer(const sc_frame *frame);
const sc_abuffer *sc_frame_abuffer(const sc_frame *frame);
/* What the frame's context offers (e.g. caps->software, for a renderer choosing its backend). */
const sc_gpu_caps *sc_frame_caps(const sc_frame *frame);
void sc_frame_set_shading(sc_frame *frame, sc_shading shading);
/* What the composite pass shades with (a C re-shade of read-back fragments needs both). */
sc_shading sc_frame_shading(const sc_frame *frame);
const sc_light_rig *sc_frame_lights(const sc_frame *frame);
const float *sc_frame_background(const sc_frame *frame); /* linear RGB */

#endif
