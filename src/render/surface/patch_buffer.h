/* GPU form of a model's Bézier patches: one record per patch plus one pool of homogeneous float
 * control points, uploaded once (thesis §3.4: "the parametric description ... passed to the GPU").
 *
 * Positions are recentred on the model's bounding-box centre before the conversion to float, so
 * that a part modelled far from the origin keeps its precision (DESIGN.md: "GPU data in float,
 * recentred per object"); the renderer composes its view matrix with the same offset. */
#ifndef SC_RENDER_SURFACE_PATCH_BUFFER_H
#define SC_RENDER_SURFACE_PATCH_BUFFER_H

#include "model/model.h"

#include <stddef.h>
#include <stdint.h>

/* std430 layout, 96 bytes; mirrored by `struct sc_gpu_patch` in shaders/surface/patch.glsl. */
typedef struct sc_gpu_patch {
    float obb_center[3];  /* recentred model space */
    float e_u;            /* max control-polygon length along u, eq. 3.6 */
    float obb_axis[3][4]; /* axis_i * half_extent_i in xyz; obb_axis[0][3] = e_v (eq. 3.7) */
    uint32_t ctrl_offset; /* first control point in the point pool */
    uint32_t degrees;     /* degree_u | degree_v << 16 */
    uint32_t face;        /* face index (G-buffer face id, trim face index) */
    uint32_t flags;       /* bit 0: face reversed; bit 1: face trimmed */
    float domain[4];      /* u0, u1, v0, v1 of the patch in its face's (u,v) domain */
} sc_gpu_patch;

typedef struct sc_patch_buffer {
    int n_patches;
    sc_gpu_patch *patches;
    size_t n_points;
    float *points;    /* n_points * 4: [w*x, w*y, w*z, w], recentred */
    float *cones;     /* n_patches * 4: unit axis of the normal cone, cosine of its half-angle; the
                         cosine is -2 where no cone narrower than a half-space holds the normals
                         (normal_cone.h) */
    double origin[3]; /* what was subtracted from every position */
    double radius;    /* half the diagonal of the model's control-point box */
} sc_patch_buffer;

/* Packs every face's patches (sc_face_extract_patches must have run). */
sc_status sc_patch_buffer_build(const sc_model *m, sc_patch_buffer *out, sc_error *err);
void sc_patch_buffer_free(sc_patch_buffer *b);

/* Maximal control-polygon lengths of a patch along u and v (eq. 3.6–3.7), Euclidean. */
void sc_patch_polygon_lengths(const sc_bezier_surface *p, double *e_u, double *e_v);

#endif
