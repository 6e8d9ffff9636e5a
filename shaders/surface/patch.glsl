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
    uint patch;
    float s0, s1, t0, t1;
    float tess_u, tess_v;
};

layout(std430, binding = 0) readonly buffer sc_patches_buf { sc_gpu_patch sc_patches[]; };
layout(std430, binding = 1) readonly buffer sc_points_buf { vec4 sc_patch_points[]; };

#endif
