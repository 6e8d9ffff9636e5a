// Curve coverage estimation (thesis §3.5.4, eq. 3.3-3.5) — GLSL mirror of src/trim/coverage.c;
// same function names, same comments. The table is the sc_coverage_table uploaded unchanged as
// a GL_R32F texture (width n_dist, height n_angles, GL_LINEAR, GL_CLAMP_TO_EDGE) whose distance
// axis spans [-SC_COVERAGE_D_MAX, SC_COVERAGE_D_MAX] pixels and angle axis [0, pi/4].
#ifndef SC_TRIM_COVERAGE_GLSL
#define SC_TRIM_COVERAGE_GLSL

#define SC_COVERAGE_D_MAX 1.0
#define SC_QUARTER_PI 0.78539816339744830962

// Bilinear lookup, clamped at the table's edges, alpha in [0, pi/4]. Texel centres sit at
// (i + 0.5) / size, so node i of an axis of n nodes is at (i + 0.5) / n:
//   s = (clamp(d) + d_max) / (2 d_max) * (n_dist-1) / n_dist + 0.5 / n_dist
//   t = alpha / (pi/4) * (n_angles-1) / n_angles + 0.5 / n_angles
float sc_coverage_table_lookup(sampler2D table, float d, float alpha)
{
    vec2 size = vec2(textureSize(table, 0));
    float x = (clamp(d, -SC_COVERAGE_D_MAX, SC_COVERAGE_D_MAX) + SC_COVERAGE_D_MAX) / (2.0 * SC_COVERAGE_D_MAX);
    float y = clamp(alpha / SC_QUARTER_PI, 0.0, 1.0);
    vec2 st = vec2(x, y) * (size - 1.0) / size + 0.5 / size;
    return texture(table, st).r;
}

// Coverage in [0,1] of the pixel centre p by the inside region, from a hit of hit.glsl whose
// points are offsets from p (so c - p is `closest` itself, exact even far from the origin):
// J = mat2(dFdx(p), dFdy(p)) (columns dp/dx, dp/dy: domain units per pixel),
// c' = J^-1 (c - p), s' = J^-1 s (s = seg_end - seg_start), d = distance of the pixel centre to
// the line through c' along s' with the sign of `inside`, then one table lookup. Binary when the
// hit holds no boundary, J is singular or not finite, or no line can be formed.
float sc_trim_coverage(bool inside, bool has_boundary, vec2 closest, vec2 seg_start, vec2 seg_end, mat2 J,
                       sampler2D table)
{
    float binary = inside ? 1.0 : 0.0;
    if (!has_boundary)
        return binary;
    // J^-1 by the adjugate; a (near-)singular J means the face is seen edge-on or the
    // derivatives are broken, and no pixel-space line exists (eq. 3.4-3.5 need the inverse).
    float det = determinant(J);
    float scale = abs(J[0][0]) + abs(J[0][1]) + abs(J[1][0]) + abs(J[1][1]);
    if (isnan(det) || isinf(det) || !(abs(det) > 1e-12 * scale * scale))
        return binary;
    mat2 inv = inverse(J);
    vec2 cp = inv * closest;                   // eq. 3.4 (closest is c - p)
    vec2 sp = inv * (seg_end - seg_start);     // eq. 3.5
    // Normalising s before or after the map only rescales s', so it is normalised once here.
    float ls = length(sp), lc = length(cp);
    vec2 n; // unit normal of the pixel-space line
    if (ls > 0.0 && !isinf(ls))
        n = vec2(-sp.y, sp.x) / ls;
    else if (lc > 0.0 && !isinf(lc)) // no direction left: the line through c' facing the centre
        n = cp / lc;
    else
        return binary;
    // The line stands for the boundary only near the known piece: a pixel centre far beyond the
    // piece's ends (e.g. beyond a corner whose other side the hit did not keep) is at least its
    // distance to the piece [a', b'] from the boundary, less one pixel of slack, which leaves
    // the narrowed pieces' small overshoot (len <= d/2, curve_words.glsl) to the line.
    vec2 ap = inv * seg_start; // seg_start is a - p
    float foot = ls > 0.0 ? clamp(-dot(ap, sp) / (ls * ls), 0.0, 1.0) : 0.0;
    float dist = max(abs(dot(n, cp)), length(ap + sp * foot) - 1.0);
    if (isnan(dist) || isinf(dist))
        return binary;
    float alpha = atan(min(abs(n.x), abs(n.y)), max(abs(n.x), abs(n.y)));
    return sc_coverage_table_lookup(table, inside ? dist : -dist, alpha);
}

// Search radius, in face units, that the coverage of a pixel with Jacobian J needs
// (sc_trim_*_classify's radius): (d_max + 1) * |J|_F. A piece at pixel distance D gives
// dist >= D - 1 above, and |dist| >= d_max reads table nodes that are exactly 0 or 1, so a
// piece farther than this cannot make the coverage fractional (coverage.h has the argument).
float sc_trim_coverage_radius(mat2 J)
{
    return (SC_COVERAGE_D_MAX + 1.0) * sqrt(dot(J[0], J[0]) + dot(J[1], J[1]));
}

#endif
