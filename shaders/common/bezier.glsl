// Rational Bézier evaluation by Horner's method in Bernstein basis (thesis §2.1.4.1, Fig. 2.2) and
// its adaptation with derivatives (§2.1.4.2, Fig. 2.5, Floater's eq. 2.10). GLSL mirror of
// src/math/bezier.c; control points are homogeneous [w*x, w*y, w*z, w] in an SSBO the includer
// declares as `vec4 sc_patch_points[]` (surfaces) before including this file.
//
// Register use is constant in the degree: the inner Horner sums are formed on the fly, so no
// array of intermediate points is kept (the reason the thesis prefers Horner to de Casteljau).
#ifndef SC_BEZIER_GLSL
#define SC_BEZIER_GLSL

// Horner over points base, base+stride, ... (degree+1 points) at t; homogeneous result.
vec4 sc_horner4(uint base, uint stride, int degree, float t)
{
    float s = 1.0 - t;
    float tn = 1.0;
    float bc = 1.0;
    vec4 c = sc_patch_points[base] * s;
    for (int i = 1; i < degree; ++i) {
        tn *= t;
        bc *= float(degree - i + 1) / float(i);
        c = (c + tn * bc * sc_patch_points[base + uint(i) * stride]) * s;
    }
    c += tn * t * sc_patch_points[base + uint(degree) * stride];
    return c;
}

// Row/column j of the control grid evaluated at t; `along_u` selects the direction the
// evaluation runs in. Grid is u fastest with (du+1) points per row.
vec4 sc_grid_line(uint base, int du, int dv, int j, bool along_u, float t)
{
    if (along_u)
        return sc_horner4(base + uint(j * (du + 1)), 1u, du, t);
    return sc_horner4(base + uint(j), uint(du + 1), dv, t);
}

// Point and derivative along one direction of a tensor-product patch (§2.1.4.2): each line
// across the other direction is evaluated by plain Horner at `t_other`, and the resulting curve
// of homogeneous points feeds the derivative adaptation at `t`. Returns the Euclidean point in
// xyz; `d` receives the Euclidean derivative.
vec3 sc_surface_dir(uint base, int du, int dv, bool dir_u, float t, float t_other, out vec3 d)
{
    int p = dir_u ? du : dv;
    // Lines across: for dir_u, line i runs along v (column i); for dir_v, row j runs along u.
    float s = 1.0 - t;
    float tn = 1.0;
    float bc = 1.0;
    vec4 q_prev = sc_grid_line(base, du, dv, 0, !dir_u, t_other);
    if (p == 1) {
        vec4 q1 = sc_grid_line(base, du, dv, 1, !dir_u, t_other);
        vec4 c = mix(q_prev, q1, t);
        d = (q1.w * q_prev.w / (c.w * c.w)) * (q1.xyz / q1.w - q_prev.xyz / q_prev.w);
        return c.xyz / c.w;
    }
    vec4 q_cur = sc_grid_line(base, du, dv, 1, !dir_u, t_other);
    vec4 b0 = s * q_prev; // Horner of lines 0..p-1 (degree p-1)
    vec4 b1 = s * q_cur;  // Horner of lines 1..p   (degree p-1)
    for (int i = 1; i <= p - 2; ++i) {
        tn *= t;
        bc *= float(p - i) / float(i);
        vec4 q_next = sc_grid_line(base, du, dv, i + 1, !dir_u, t_other);
        b0 = (b0 + tn * bc * q_cur) * s;
        b1 = (b1 + tn * bc * q_next) * s;
        q_cur = q_next;
    }
    vec4 q_last = sc_grid_line(base, du, dv, p, !dir_u, t_other);
    b0 += tn * t * q_cur;
    b1 += tn * t * q_last;
    vec4 c = s * b0 + t * b1;
    d = float(p) * (b0.w * b1.w / (c.w * c.w)) * (b1.xyz / b1.w - b0.xyz / b0.w);
    return c.xyz / c.w;
}

// Point, dS/du and dS/dv of the patch at (u, v) in [0,1]^2 (two passes, as the thesis notes:
// the auxiliary points differ per direction).
vec3 sc_bezier_surface_eval(uint base, int du, int dv, vec2 uv, out vec3 ds_du, out vec3 ds_dv)
{
    vec3 p = sc_surface_dir(base, du, dv, true, uv.x, uv.y, ds_du);
    sc_surface_dir(base, du, dv, false, uv.y, uv.x, ds_dv);
    return p;
}

#endif
