// Silhouette coverage (issue #12 §1, beyond the thesis §3.7.1) — GLSL mirror of
// src/render/surface/silhouette.c; same names, same formulas; the header there has the argument.
#ifndef SC_SURFACE_SILHOUETTE_GLSL
#define SC_SURFACE_SILHOUETTE_GLSL

#include "trim/coverage.glsl"

#define SC_SILHOUETTE_MIN_COSINE 1e-3
// An edge is a contour edge when the contour is nearer than this to both its ends (pixels).
#define SC_SILHOUETTE_REACH 1.0
// A vertex normal shorter than this fraction of its triangle's longest is degenerate (a pole).
#define SC_SILHOUETTE_DEGENERATE 1e-3
// Vertex flag bit (above the patch flags) of the fins' primitives (surface.geom.glsl).
#define SC_SILHOUETTE_FIN 0x80000000u

// n flipped, if needed, to the side of the triangle (geometric normal g, any orientation) that
// faces the eye; p is the eye-space position. g = 0 leaves n unchanged.
vec3 sc_silhouette_orient(vec3 n, vec3 p, vec3 g)
{
    vec3 gv = dot(g, p) > 0.0 ? -g : g; // the side facing the eye
    return dot(n, gv) < 0.0 ? -n : n;
}

// c = n.(-p) / (|n| |p|); 1 where n or p is zero.
float sc_silhouette_cosine(vec3 p, vec3 n)
{
    float l = length(n) * length(p);
    return l > 0.0 ? -dot(n, p) / l : 1.0;
}

// Edge i (vertex i to i+1) of the screen triangle s (pixels) with vertex cosines c: true when it
// is an outer edge (the third vertex on the side where c grows) with the contour, by a Newton
// step on c|c| over the triangle's affine cosine field, within SC_SILHOUETTE_REACH of both ends.
// line = (n, -n.s_i) with n the edge's unit normal towards the triangle, so that
// dot(line.xy, q) + line.z is the signed pixel distance of q to the edge, positive inside.
bool sc_silhouette_contour_edge(vec2 s[3], float c[3], int i, out vec3 line)
{
    line = vec3(0.0, 0.0, 1.0);
    int j = (i + 1) % 3, k = (i + 2) % 3;
    vec2 e1 = s[1] - s[0], e2 = s[2] - s[0];
    float det = e1.x * e2.y - e1.y * e2.x;
    if (!(abs(det) > 1e-6))
        return false; // seen edge-on: no area, no screen gradient
    vec2 grad = vec2((c[1] - c[0]) * e2.y - (c[2] - c[0]) * e1.y, (c[2] - c[0]) * e1.x - (c[1] - c[0]) * e2.x) / det;
    float gl = length(grad);
    vec2 d = s[j] - s[i];
    float dl = length(d);
    if (!(gl > 0.0) || isinf(gl) || !(dl > 0.0))
        return false;
    vec2 n = vec2(-d.y, d.x) / dl;
    if (dot(n, s[k] - s[i]) < 0.0)
        n = -n;
    if (dot(n, grad) <= 0.0 || max(0.5 * c[i] / gl, 0.5 * c[j] / gl) >= SC_SILHOUETTE_REACH)
        return false;
    line = vec3(n, -dot(n, s[i]));
    return true;
}

// Box-filtered coverage of the pixel centred at q (pixels) by the inside of the edge line:
// the trim edges' table lookup (coverage.glsl); 1 a pixel or more inside.
float sc_silhouette_coverage(vec3 line, vec2 q, sampler2D table)
{
    float d = dot(line.xy, q) + line.z;
    if (!(d < SC_COVERAGE_D_MAX))
        return 1.0;
    vec2 a = abs(line.xy);
    return sc_coverage_table_lookup(table, d, atan(min(a.x, a.y), max(a.x, a.y)));
}

// n flipped, if needed, so that its screen trace points away from the covered side of the contour
// line (line.xy points towards it); pixel_scale = (P00 W, P11 H). The sheet beyond the contour is
// oriented inwards by its eye-facing side; at the contour both sheets share the outward sign.
vec3 sc_silhouette_outward(vec3 n, vec3 line, vec2 pixel_scale)
{
    return dot(n.xy / pixel_scale, line.xy) > 0.0 ? -n : n;
}

// The cosine a partially covered silhouette pixel is shaded with: the mean (2/3) sqrt(r a) of c
// over its covered part (c^2 = r delta inside a fold, coverage a), clamped.
#define SC_SILHOUETTE_MAX_SHADE_COSINE 0.5
float sc_silhouette_covered_cosine(float fold_rate, float coverage)
{
    float c = 2.0 / 3.0 * sqrt(max(fold_rate * coverage, 0.0));
    return min(max(c, SC_SILHOUETTE_MIN_COSINE), SC_SILHOUETTE_MAX_SHADE_COSINE);
}

// Unit shading normal: n normalised and bent towards v = -p until n.v >= min_cosine.
vec3 sc_silhouette_shading_normal(vec3 n, vec3 p, float min_cosine)
{
    vec3 nn = normalize(n), v = normalize(-p);
    float nv = dot(nn, v);
    if (nv >= min_cosine)
        return nn;
    return normalize(nn + (min_cosine - nv) * v);
}

#endif
