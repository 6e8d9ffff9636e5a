// GPU patch records and sub-patches; mirrors src/render/surface/patch_buffer.h and estimate.h.
#ifndef SC_SURFACE_PATCH_GLSL
#define SC_SURFACE_PATCH_GLSL

struct sc_gpu_patch {
    vec4 obb_center_eu;   // xyz: OBB centre (recentred), w: e_u (eq. 3.6)
    vec4 obb_axis[3];     // xyz: axis * half extent; obb_axis[0].w: e_v (eq. 3.7)
    uvec4 info;           // ctrl_offset, degree_u | degree_v << 16, face, flags
    vec4 domain;          // u0, u1, v0, v1 in the face's (u,v) domain
};

struct sc_subpatch {
    uint patch_index;
    float s0, s1, t0, t1;
    float tess_u, tess_v;
};

// SSBO bindings of the surface renderer, after the A-buffer's 0..2 (src/render/abuffer.c);
// mirrored by SC_SURFACE_BINDING_* in src/render/surface/surface_renderer.h.
#define SC_SURFACE_BINDING_PATCHES 3
#define SC_SURFACE_BINDING_POINTS 4
#define SC_SURFACE_BINDING_SUBPATCHES 5
#define SC_SURFACE_BINDING_DRAW 6
#define SC_SURFACE_BINDING_TRIM_FACES 8
#define SC_SURFACE_BINDING_FACE_COLORS 9
#define SC_SURFACE_BINDING_CONES 14
// trim/curve_words.glsl reads the trim words at SC_TRIM_WORDS_BINDING.
#define SC_TRIM_WORDS_BINDING 7

// Sub-patch bins, each drawn by its own tessellation program so that a program carries only the
// code its patches need (llvmpipe runs both sides of every branch for a whole SIMD group, so
// code skipped per patch still costs there): bit 0 trimmed (the trim classification), bit 1 in
// coverage AA a possible silhouette (the geometry stage's fins). Mirrors sc_surface_bin in
// src/render/surface/estimate.h.
#define SC_SURFACE_BINS 4
uint sc_surface_bin(uint flags, bool contour)
{
    return ((flags & 2u) != 0u ? 1u : 0u) | (contour ? 2u : 0u);
}

layout(std430, binding = SC_SURFACE_BINDING_PATCHES) readonly buffer sc_patches_buf { sc_gpu_patch sc_patches[]; };
layout(std430, binding = SC_SURFACE_BINDING_POINTS) readonly buffer sc_points_buf { vec4 sc_patch_points[]; };

#endif
