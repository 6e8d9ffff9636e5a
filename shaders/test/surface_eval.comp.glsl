#version 450
// Test kernel: evaluates sc_bezier_surface_eval (common/bezier.glsl) at query points so that
// tests/test_surface_gpu.c can compare it with the C Horner (src/math/bezier_eval.c).
layout(local_size_x = 64) in;
#include "surface/patch.glsl"
#include "common/bezier.glsl"
layout(std430, binding = 0) readonly buffer queries_buf { vec4 queries[]; }; // patch, u, v, -
layout(std430, binding = 1) writeonly buffer results_buf { vec4 results[]; }; // 3 per query
uniform uint u_count;
void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= u_count)
        return;
    vec4 q = queries[i];
    sc_gpu_patch P = sc_patches[uint(q.x)];
    vec3 du, dv;
    vec3 x = sc_bezier_surface_eval(P.info.x, int(P.info.y & 0xffffu), int(P.info.y >> 16), q.yz, du, dv);
    results[3u * i] = vec4(x, 0.0);
    results[3u * i + 1u] = vec4(du, 0.0);
    results[3u * i + 2u] = vec4(dv, 0.0);
}
