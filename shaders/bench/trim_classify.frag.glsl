#version 450
// Table 3.3 on the GPU (apps/splinecast/cmd_bench_trim_gpu.c): the viewport shows one face's
// parameter domain, every fragment classifies its (u,v) with the method SC_TRIM_METHOD (0 kd,
// 1 double-binary, 2 curve list, as in surface/surface.frag.glsl) and writes the answer; the
// boundary search reaches u_radius face units (0: the parity alone, as SF2009 [123] computes).
// The composer resolves #include once per stage and ignores #if, so what the classifiers
// share is included here, outside the method switch: included first inside a disabled
// branch, it would be skipped in the enabled one.
#include "trim/curve_words.glsl"
#if SC_TRIM_METHOD == 0
#include "trim/classify_kd.glsl"
#define SC_TRIM_CLASSIFY sc_trim_kd_classify
#elif SC_TRIM_METHOD == 1
#include "trim/classify_double_binary.glsl"
#define SC_TRIM_CLASSIFY sc_trim_double_binary_classify
#else
#include "trim/classify_curve_list.glsl"
#define SC_TRIM_CLASSIFY sc_trim_curve_list_classify
#endif

uniform uint u_face_offset;
uniform float u_radius;  // boundary search radius in face units (0: parity only)
uniform vec4 u_domain;   // umin, vmin, umax, vmax
uniform vec2 u_viewport; // width, height in pixels
layout(location = 0) out vec4 o_kept;

void main()
{
    vec2 p = mix(u_domain.xy, u_domain.zw, gl_FragCoord.xy / u_viewport);
    // has_boundary goes out too (a channel the R8 target drops), so that no compiler can drop
    // the boundary search as dead code: the timed work is what the renderer's coverage does.
    sc_trim_hit h = SC_TRIM_CLASSIFY(u_face_offset, p, u_radius);
    o_kept = vec4(h.inside ? 1.0 : 0.0, h.has_boundary ? 1.0 : 0.0, 0.0, 0.0);
}
