/* Pass 1 of the isosurface ray caster (thesis §4.6.1.2): rasterises the convex-hull proxies of
 * Bézier-cell faces into the per-pixel interval lists, one entry per fragment of front and back
 * faces, depth test off. Which faces to draw (the isovalue culling of §4.6.1.1) is the caller's
 * choice, passed as a list of face ids. */
#ifndef SC_RENDER_VOLUME_PASS1_H
#define SC_RENDER_VOLUME_PASS1_H

#include "render/volume/interval_list.h"

/* Triangle meshes of the hulls. Triangles are wound counter-clockwise seen from outside (so
 * gl_FrontFacing marks the near end of an interval). */
typedef struct sc_hull_mesh_desc {
    const float *positions; /* 3 floats per vertex, model units (recentred by the caller) */
    const float *guesses;   /* 3 floats per vertex: parameter-space uvw, Newton's start */
    uint32_t vertex_count;
    const uint32_t *indices;       /* 3 per triangle */
    const uint32_t *triangle_face; /* face id per triangle, <= SC_ILIST_MAX_FACE */
    uint32_t triangle_count;
} sc_hull_mesh_desc;

/* The uploaded mesh with its triangles grouped by face, so a face is one index range. */
typedef struct sc_hull_mesh sc_hull_mesh;
sc_status sc_hull_mesh_create(const sc_hull_mesh_desc *desc, sc_hull_mesh **out, sc_error *err);
void sc_hull_mesh_destroy(sc_hull_mesh *mesh);

typedef struct sc_pass1 sc_pass1;
sc_status sc_pass1_create(sc_pass1 **out, sc_error *err);
void sc_pass1_destroy(sc_pass1 *pass);

/* Appends the fragments of `faces` (ids present in the mesh; SC_ERR_INVALID otherwise) to the
 * lists as they are, without clearing: several draws may fill one frame. model_view and mvp are
 * column-major (sc_camera_gl_matrices); the viewport is the list's size. Leaves depth test and
 * face culling disabled and the default framebuffer bound. */
sc_status sc_pass1_draw(sc_pass1 *pass, const sc_hull_mesh *mesh, const uint32_t *faces, uint32_t face_count,
                        const float model_view[16], const float mvp[16], sc_ilist *list, sc_error *err);

/* A whole pass: clear, draw, read the counters; on overflow the budget grows to what was needed
 * and the pass runs again, at most three times. With interleaved allocation the second run always
 * fits (the fragment count per pixel, hence per counter, does not change between runs); with the
 * global page counter races vary the need, which the growth margin covers. stats describe the
 * final run; *reruns counts the repeats (may be NULL). */
sc_status sc_pass1_build(sc_pass1 *pass, const sc_hull_mesh *mesh, const uint32_t *faces, uint32_t face_count,
                         const float model_view[16], const float mvp[16], sc_ilist *list,
                         sc_ilist_stats *stats, int *reruns, sc_error *err);

#endif
