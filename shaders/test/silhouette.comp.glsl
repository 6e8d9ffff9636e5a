#version 450
// Test kernel: the silhouette functions (surface/silhouette.glsl) on query records, so that
// tests/test_silhouette.c compares them with the C reference (src/render/surface/silhouette.c).
layout(local_size_x = 64) in;
#include "surface/silhouette.glsl"
// per query, 7 vec4: n, p, g (xyz), the shading normal's minimum cosine (g.w); screen triangle
// s0 s1 | s2, edge index, a coverage; cosines c0 c1 c2, a fold rate; pixel q, pixel scale (P00 W, P11 H)
layout(std430, binding = 0) readonly buffer queries_buf { vec4 queries[]; };
// per query, 4 vec4: oriented n + cosine; shading normal + coverage of q by the edge's line;
// line + contour flag; the oriented n made outward by the line, the covered cosine
layout(std430, binding = 1) writeonly buffer results_buf { vec4 results[]; };
uniform uint u_count;
uniform sampler2D u_table;
void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= u_count)
        return;
    vec4 q[7];
    for (int k = 0; k < 7; ++k)
        q[k] = queries[7u * i + uint(k)];
    vec3 o = sc_silhouette_orient(q[0].xyz, q[1].xyz, q[2].xyz);
    vec2 s[3] = vec2[3](q[3].xy, q[3].zw, q[4].xy);
    float c[3] = float[3](q[5].x, q[5].y, q[5].z);
    vec3 line;
    bool contour = sc_silhouette_contour_edge(s, c, int(q[4].z), line);
    results[4u * i] = vec4(o, sc_silhouette_cosine(q[1].xyz, o));
    results[4u * i + 1u] = vec4(sc_silhouette_shading_normal(o, q[1].xyz, q[2].w), sc_silhouette_coverage(line, q[6].xy, u_table));
    results[4u * i + 2u] = vec4(line, contour ? 1.0 : 0.0);
    results[4u * i + 3u] = vec4(sc_silhouette_outward(o, line, q[6].zw), sc_silhouette_covered_cosine(q[5].w, q[4].w));
}
