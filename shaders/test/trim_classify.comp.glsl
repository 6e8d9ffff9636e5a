#version 450
// Runs the three GLSL trim classifiers and the GLSL coverage estimation on the same points
// (test_trim_gpu.c): all three classifiers are included in one shader, as the tests (not the
// renderer) do, so a duplicate definition between them fails to compile. The words of the three
// methods' buffers are concatenated in one SSBO; face_offset[m] is the face record of the point
// in method m's part; j is the point's Jacobian, row-major like sc_trim_coverage's; radius the
// boundary search radius (the same float the C classifier gets).
layout(local_size_x = 64) in;

#define SC_TRIM_WORDS_BINDING 0
#include "trim/classify_kd.glsl"
#include "trim/classify_double_binary.glsl"
#include "trim/classify_curve_list.glsl"
#include "trim/coverage.glsl"

struct sc_test_point {
    vec2 p;
    uint face_offset[3]; // kd, double-binary, curve-list
    float radius;        // boundary search radius in face units
    float j[4];
};
struct sc_test_result {
    uint inside; // bit m: inside by method m
    float coverage[3];
    int curve_evals[3];
};
layout(std430, binding = 1) readonly buffer points_block { sc_test_point points[]; };
layout(std430, binding = 2) writeonly buffer result_block { sc_test_result results[]; };
uniform uint n;
uniform sampler2D table;

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= n)
        return;
    sc_test_point q = points[i];
    mat2 J = mat2(q.j[0], q.j[2], q.j[1], q.j[3]); // columns dp/dx, dp/dy
    sc_trim_hit h[3];
    h[0] = sc_trim_kd_classify(q.face_offset[0], q.p, q.radius);
    h[1] = sc_trim_double_binary_classify(q.face_offset[1], q.p, q.radius);
    h[2] = sc_trim_curve_list_classify(q.face_offset[2], q.p, q.radius);
    sc_test_result r;
    r.inside = (h[0].inside ? 1u : 0u) | (h[1].inside ? 2u : 0u) | (h[2].inside ? 4u : 0u);
    r.coverage[0] = sc_trim_coverage(h[0].inside, h[0].has_boundary, h[0].closest, h[0].seg_start, h[0].seg_end, J, table);
    r.coverage[1] = sc_trim_coverage(h[1].inside, h[1].has_boundary, h[1].closest, h[1].seg_start, h[1].seg_end, J, table);
    r.coverage[2] = sc_trim_coverage(h[2].inside, h[2].has_boundary, h[2].closest, h[2].seg_start, h[2].seg_end, J, table);
    r.curve_evals[0] = h[0].curve_evals;
    r.curve_evals[1] = h[1].curve_evals;
    r.curve_evals[2] = h[2].curve_evals;
    results[i] = r;
}
