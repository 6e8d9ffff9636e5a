/* Triangle-mesh renderer: the simplest geometry on the shared shader interface. Vertex pulling
 * from SSBOs (positions, indices), exact flat face normals from gl_PrimitiveID, face id =
 * triangle index, one constant and optionally one programmable material per mesh; transparent materials go to
 * the A-buffer. Positions are uploaded recentred on the mesh's bounding-box centre (DESIGN.md: GPU data in
 * float, recentred per object). */
#ifndef SC_RENDER_MESH_MESH_RENDERER_H
#define SC_RENDER_MESH_MESH_RENDERER_H

#include "model/mesh.h"
#include "render/frame.h"
#include "render/material/material_constant.h"
#include "render/material/material_gpu.h"

typedef struct sc_mesh_renderer_desc {
    sc_constant_material material; /* all zero = sc_constant_material_default() */
    /* A programmable material (sc_material.h) run after the constant one, or NULL; the caller
     * keeps it alive while the renderer exists. */
    const sc_material *program;
    int object_id; /* written to the G-/A-buffer ids */
} sc_mesh_renderer_desc;

typedef struct sc_mesh_renderer sc_mesh_renderer;

/* Uploads the mesh (which the caller keeps owning) and compiles for frame's A-buffer variant. */
sc_status sc_mesh_renderer_create(const sc_frame *frame, const sc_mesh *mesh,
                                  const sc_mesh_renderer_desc *desc, sc_mesh_renderer **renderer,
                                  sc_error *err);
void sc_mesh_renderer_destroy(sc_mesh_renderer *renderer);
/* The renderer's GL program (tests inspect its active resources). */
GLuint sc_mesh_renderer_program(const sc_mesh_renderer *renderer);
/* Whether its program has the A-buffer path (else add it with sc_frame_add_opaque_geometry). */
bool sc_mesh_renderer_transparent(const sc_mesh_renderer *renderer);
/* Whether it has an opaque-speculative twin of its program (src/render/frame.c): its material
 * may write alpha < 1 but need not. */
bool sc_mesh_renderer_speculative(const sc_mesh_renderer *renderer);
/* Adds it to the frame the way its programs need: speculative, A-buffer or opaque geometry. */
sc_status sc_mesh_renderer_add_to_frame(sc_mesh_renderer *renderer, sc_frame *frame, sc_error *err);
/* An sc_geometry_draw_fn: pass it with the renderer to sc_frame_add_geometry. */
sc_status sc_mesh_renderer_draw(void *renderer, const sc_frame *frame, sc_error *err);

#endif
