#version 450
// Runs the three GLSL trim classifiers on the same points (test_trim_gpu.c): all three are
// included in one shader, as the tests (not the renderer) do, so a duplicate definition between
// them fails to compile. The words of the three methods' buffers are concatenated in one SSBO;
// face_offset[m] is the face record of point i in method m's part.
layout(local_size_x = 64) in;

#define SC_TRIM_WORDS_BINDING 0
#include "trim/classify_kd.glsl"
#include "trim/classify_double_binary.glsl"
#include "trim/classify_curve_list.glsl"

struct sc_test_point {
    vec2 p;
    uint face_offset[3]; // kd, double-binary, curve-list
    uint pad;
};
layout(std430, binding = 1) readonly buffer points_block { sc_test_point points[]; };
// bit m: inside by method m
layout(std430, binding = 2) writeonly buffer result_block { uint results[]; };
uniform uint n;

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= n)
        return;
    sc_test_point q = points[i];
    uint bits = 0u;
    if (sc_trim_kd_classify(q.face_offset[0], q.p).inside)
        bits |= 1u;
    if (sc_trim_double_binary_classify(q.face_offset[1], q.p).inside)
        bits |= 2u;
    if (sc_trim_curve_list_classify(q.face_offset[2], q.p).inside)
        bits |= 4u;
    results[i] = bits;
}
