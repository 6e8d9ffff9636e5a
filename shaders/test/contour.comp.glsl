#version 450
// Test kernel: the contour search (surface/contour.glsl) on query records, so that
// tests/test_contour.c compares it with the C reference (src/render/surface/contour.c).
layout(local_size_x = 64) in;
#include "surface/patch.glsl"
#include "common/bezier.glsl"
#include "surface/contour.glsl"
// per query, 2 vec4: patch index, s, t; pixel centre q
layout(std430, binding = 0) readonly buffer queries_buf { vec4 queries[]; };
// per query, 1 vec4: the line (xyz) and 1 where the search succeeded; 1 vec4: the cosine at (s,t),
// the fold rate
layout(std430, binding = 1) writeonly buffer results_buf { vec4 results[]; };
uniform uint u_count;
uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform vec2 u_viewport;
void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= u_count)
        return;
    vec4 a = queries[2u * i], b = queries[2u * i + 1u];
    sc_gpu_patch P = sc_patches[uint(a.x)];
    int du = int(P.info.y & 0xffffu), dv = int(P.info.y >> 16);
    sc_contour_view view = sc_contour_view(u_model_view, u_projection, u_viewport);
    vec3 line = vec3(0.0, 0.0, 1.0);
    float fold_rate = 0.0;
    bool ok = sc_contour_line(P.info.x, du, dv, view, a.yz, b.xy, line, fold_rate);
    results[2u * i] = vec4(line, ok ? 1.0 : 0.0);
    results[2u * i + 1u] = vec4(sc_contour_cosine(P.info.x, du, dv, view, a.yz), fold_rate, 0.0, 0.0);
}
