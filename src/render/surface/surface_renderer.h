/* The trimmed-NURBS surface renderer (thesis ch. 3, §3.6) as a geometry of the frame pipeline:
 *
 *   estimation  compute pass: OBB screen area per patch, tessellation factors (eq. 3.6–3.8),
 *               split into sub-patches where the level exceeds GL_MAX_TESS_GEN_LEVEL (§3.6.1);
 *               the sub-patch list has one bin per program (estimate.h: trimmed or not, fins or
 *               not), each grown and the pass re-run when it overflows; the counts are read back
 *               and each bin drawn by its own program
 *   tessellation Horner evaluation per tessellated vertex; per fragment trimming (Alg. 3.1) and
 *               coverage (§3.5.4); covered → G-buffer, partial → A-buffer, trimmed → discarded
 * The compositing pass (crack filling, §3.6.3) belongs to the frame (render/surface/crackfill).
 *
 * The model's patches, trim partitions (src/trim/partition.h) and the prefiltered coverage table
 * are uploaded once at creation. */
#ifndef SC_RENDER_SURFACE_SURFACE_RENDERER_H
#define SC_RENDER_SURFACE_SURFACE_RENDERER_H

#include "model/model.h"
#include "render/frame.h"
#include "render/material/material_gpu.h"
#include "trim/partition.h"

#include <stddef.h>

typedef enum sc_aa_mode {
    SC_AA_NONE = 0,   /* binary trimming at the pixel centre */
    SC_AA_COVERAGE,   /* coverage estimation of §3.5.4 (default) */
    SC_AA_FXAA,       /* binary trimming, FXAA post pass */
    SC_AA_SUPERSAMPLE /* k x k trim classifications per pixel (the thesis's shader MSAA) */
} sc_aa_mode;

/* A face's constant material beyond its colour (the model's face colours are the albedo). */
typedef struct sc_surface_face_material {
    float alpha; /* opacity (0, 1]; < 1 compiles the A-buffer path */
    float roughness, metalness;
} sc_surface_face_material;

typedef struct sc_surface_renderer_desc {
    sc_trim_method trim;       /* default SC_TRIM_KD */
    sc_aa_mode aa;             /* default SC_AA_COVERAGE (0 is NONE: set it explicitly) */
    int aa_samples;            /* k for SC_AA_SUPERSAMPLE, 2..8 */
    int single_pass;           /* 1: no pre-tessellation, factors clamped (Fig. 3.9 comparison) */
    double pixels_per_segment; /* tessellation target, default 4 */
    size_t subpatch_budget;    /* initial sub-patch list capacity; grown on overflow */
    int object_id;             /* written to the G-/A-buffer ids */
    int no_cull;               /* 1: no view-frustum culling in the estimation (its test's reference) */
    /* A programmable material (sc_material.h) after the face colours, or NULL; the caller keeps
     * it alive while the renderer exists. */
    const sc_material *program;
    /* Per face of the model (per-face materials), copied at creation; NULL = opaque, roughness
     * 0.5, metalness 0 for every face. */
    const sc_surface_face_material *faces;
} sc_surface_renderer_desc;

/* What the last draw did (for --json and the benchmarks). */
typedef struct sc_surface_stats {
    int patches;
    unsigned subpatches; /* drawn in the last frame */
    unsigned finned;     /* of them, drawn with the silhouette fins (a contour possible) */
    unsigned culled;     /* patches the estimation culled against the view frustum, last frame */
    int subpatch_grows;  /* times the sub-patch list overflowed and was grown */
    double estimate_ms, tessellate_ms;
    size_t trim_bytes, patch_bytes;
} sc_surface_stats;

typedef struct sc_surface_renderer sc_surface_renderer;

/* The model must have its patches extracted (sc_model_extract_patches; sc_model_load does it). */
sc_status sc_surface_renderer_create(const sc_frame *frame, const sc_model *model,
                                     const sc_surface_renderer_desc *desc, sc_surface_renderer **out,
                                     sc_error *err);
void sc_surface_renderer_destroy(sc_surface_renderer *r);
/* Whether its program has the A-buffer path: with coverage or supersampled anti-aliasing, or a
 * material that writes alpha (else add it with sc_frame_add_opaque_geometry). */
bool sc_surface_renderer_transparent(const sc_surface_renderer *r);
/* Whether it has opaque-speculative twins of its programs (render/frame.c): its material may
 * write alpha, or coverage / supersampled AA makes partial fragments at edges (and no face has a
 * constant alpha below 1). */
bool sc_surface_renderer_speculative(const sc_surface_renderer *r);
/* The tessellation program of a bin (render/surface/estimate.h), or its twin; 0 where not
 * compiled (yet: coverage-AA twins are compiled at their first speculative frame). Tests inspect
 * their active resources. */
GLuint sc_surface_renderer_program(const sc_surface_renderer *r, int bin, bool twin);
/* Adds it to the frame the way its programs need: speculative (a material that may write alpha,
 * or edge coverage, drawn by opaque twins while the frame speculates, render/frame.c), A-buffer
 * or opaque. */
sc_status sc_surface_renderer_add_to_frame(sc_surface_renderer *renderer, sc_frame *frame, sc_error *err);
/* An sc_geometry_draw_fn: pass it with the renderer to sc_frame_add_geometry. */
sc_status sc_surface_renderer_draw(void *renderer, const sc_frame *frame, sc_error *err);
const sc_surface_stats *sc_surface_renderer_stats(const sc_surface_renderer *r);
/* Centre subtracted from all positions (model coordinates of the GPU origin). */
void sc_surface_renderer_origin(const sc_surface_renderer *r, double origin[3]);

#endif
