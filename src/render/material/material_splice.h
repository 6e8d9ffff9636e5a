/* Splices an object's material into a renderer's programs (thesis §5.5.1.2, Fig. 5.5): the
 * placeholders every renderer template has —
 *   @material_uniforms@      uniform declarations (every stage that runs material code)
 *   @material_methods@       sc_view_dir(), sc_material_constant(), sc_material_visibility()
 *   @invoke_material@        runs them (fragment stage, or the ray caster's hit)
 *   @material_displacement@  sc_material_displacement() (vertex-level stage)
 *   @invoke_displacement@    runs it
 * — and the defines SC_MATERIAL_TRANSPARENT (0: no A-buffer path), SC_MATERIAL_DISPLACEMENT,
 * SC_MATERIAL_DISCARDS (0: no discard, so early depth testing stays possible) and
 * SC_MATERIAL_SPECULATIVE (1: the opaque-speculative twin, common/fragment_interface.glsl).
 * Material lines keep their material file's line numbers through the composer's line maps, so a
 * GLSL error is reported as "material.json:LINE". `discard` in a visibility stage becomes
 * "sc_material_discarded = true; return;", which fragment and compute stages alike can honour
 * (common/material_interface.glsl). */
#ifndef SC_RENDER_MATERIAL_SPLICE_H
#define SC_RENDER_MATERIAL_SPLICE_H

#include "gpu/shader_lib.h"
#include "render/material/material_constant.h"
#include "splinecast/sc_material.h"

#include <stdbool.h>

enum { SC_MATERIAL_PLACEHOLDER_COUNT = 5, SC_MATERIAL_DEFINE_COUNT = 4 };

typedef struct sc_material_splice_desc {
    const sc_constant_material *constant; /* NULL: the renderer sets albedo etc. itself */
    const sc_material *program;           /* NULL: no programmable stages */
    /* The renderer itself produces alpha < 1 (transparent isosurfaces, faces of alpha < 1). */
    bool renderer_transparent;
    /* The renderer produces alpha < 1 only in pixels an edge covers partially (the NURBS
     * renderer's coverage or supersampled AA at silhouettes and trim edges): the A-buffer path is
     * compiled in, but a frame that shows no edge needs none of it, so an otherwise opaque
     * material may speculate (docs/abuffer.md "Opaque-only frames"). */
    bool renderer_edges;
} sc_material_splice_desc;

typedef struct sc_material_splice {
    sc_shader_define placeholders[SC_MATERIAL_PLACEHOLDER_COUNT];
    sc_shader_line_map maps[SC_MATERIAL_PLACEHOLDER_COUNT];
    sc_shader_define defines[SC_MATERIAL_DEFINE_COUNT];
    bool transparent; /* the A-buffer path is compiled in */
    /* Alpha < 1 is a run-time outcome (the material may write it, or edge coverage makes it):
     * the renderer may compile an opaque-speculative twin (sc_material_splice_speculate,
     * frame.c). */
    bool speculative;
    char *text[SC_MATERIAL_PLACEHOLDER_COUNT];
    int *lines[SC_MATERIAL_PLACEHOLDER_COUNT];
} sc_material_splice;

sc_status sc_material_splice_build(const sc_material_splice_desc *desc, sc_material_splice *out,
                                   sc_error *err);
void sc_material_splice_free(sc_material_splice *s);
/* Switches the defines to the opaque-speculative twin (only where s->speculative). */
void sc_material_splice_speculate(sc_material_splice *s);
/* Fills a compose desc's placeholders (and maps) from the splice. */
void sc_material_splice_compose(const sc_material_splice *s, sc_shader_compose_desc *compose);

/* Whether GLSL (comments skipped) assigns sc_alpha: =, op=, ++ or -- on it. */
bool sc_material_source_writes_alpha(const char *glsl);

#endif
