#version 450
// Pass 3 of the isosurface ray caster (thesis §4.5, §4.6.3-4.6.5, Fig. 4.3): one invocation per
// pixel walks its depth-sorted interval list (passes 1-2), intersects the ray with each listed
// face by sampling-based root isolation, classifies the segments between face hits with
// adjacency and searches the segments of candidate cells for the isosurfaces by adaptive
// sampling and bisection, front to back with early ray termination.
//
// GLSL mirror of the C references in src/volume/ (point_eval.c, ray_face.c, ray_segment.c,
// iso_search.c, raycast_cpu.c, hermite.h): same function names, same tolerances, bounded loops,
// no recursion. Double precision throughout, as the references, so that the Newton tolerances
// (1e-11 x cell size) mean the same here. Output through the shared seam: the opaque hit into the
// G-buffer channels (images, layout of src/render/gbuffer.h), semi-transparent hits into the
// A-buffer with sc_abuffer_insert (common/abuffer.glsl). Host side: src/render/volume/iso_renderer.c.
//
// Compile time: Mesa inlines every call and unrolls loops with a small constant trip count, which
// multiplies the trivariate evaluation into a shader llvmpipe needs minutes to compile. Hence the
// loops around evaluations run to data-dependent bounds (degrees, list lengths, uniforms; the host
// guarantees they fit the arrays), each heavy function has few call sites, and process() and the
// face intersection are called from one place in main().
#extension GL_ARB_gpu_shader_fp64 : enable
layout(local_size_x = 8, local_size_y = 8) in;

#include "volume/interval_list.glsl"
#include "common/abuffer.glsl"
#include "volume/iso_output.glsl"

#define MAXP 8                  // control points per direction (degree <= 7, checked on the host)
#define MAX_FACE_HITS 16        // hits of one ray with one face
#define MAX_RAY_HITS 32         // SC_RAYCAST_MAX_FACE_HITS is 64 in C; a GPU ray keeps 32
#define MAX_LAYERS 8            // isovalues
#define MAX_TRANSPARENT 16      // SC_RAYCAST_MAX_LAYERS
#define MAX_LIST 4096           // guard on interval-list walks (lists are complete, never cyclic)
#define INF_T 1.0e300LF

struct Cell {
    int deg0, deg1, deg2, offset; // degrees, first control point (5 doubles each)
    int degree_max, pad0, pad1, pad2;
    double size, attr_min, attr_max, pad3;
};
struct Face {
    int cell, side, neighbor, neighbor_side;
    int neighbor_sym, degree_u, degree_v, pad;
};
layout(std430, binding = 5) readonly buffer Cells { Cell cells[]; };
// Per control point (w x, w y, w z, w, w f): geometry and field share the weights (§4.2).
layout(std430, binding = 6) readonly buffer CellPoints { double cell_points[]; };
layout(std430, binding = 7) readonly buffer Faces { Face faces[]; };

uniform ivec2 u_size;
uniform ivec2 u_tile_origin;               // of the TILE x TILE block this dispatch covers
uniform dvec3 u_eye, u_right, u_up, u_back; // camera frame (sc_camera_ray)
uniform double u_tan_half_fov, u_aspect;
uniform double u_ortho_half_height;         // > 0: orthographic, parallel rays from the eye plane
uniform double u_pixel;                     // pixel footprint in world units
uniform int u_n_layers;
uniform double u_iso[MAX_LAYERS];
uniform float u_alpha[MAX_LAYERS];          // 1 = opaque
uniform int u_boundary;                     // 0 off, 1 opaque, 2 transparent
uniform float u_boundary_alpha;
uniform double u_range_min, u_range_max;    // transfer function range
uniform int u_face_method;                  // 0 root isolation (§4.6.3), 1 two hits (Fig. 4.12)
uniform int u_iso_method;                   // 0 adaptive (eq. 4.9-4.15), 1 equidistant
uniform double u_equidistant_step;          // 0 = pixel
uniform int u_point_eval_iters;             // 24 (point_eval.h default)
uniform int u_newton_iters;                 // 16 (ray_face.h default)
uniform int u_face_samples;                 // 64
uniform int u_iso_samples;                  // 4096
uniform int u_guess_tries;                  // 2: predicted guess, then the previous sample's (iso_search.c)

// ---------------------------------------------------------------------------------------------
// Small helpers (explicit branches instead of dynamic vector indexing, see src/render/volume/README.md)

double comp3(dvec3 v, int i) { return i == 0 ? v.x : (i == 1 ? v.y : v.z); }
dvec3 col3(dmat3 m, int i) { return i == 0 ? m[0] : (i == 1 ? m[1] : m[2]); }

// faces.h: sc_volume_face_to_cell / sc_volume_cell_to_face.
dvec3 sc_volume_face_to_cell(int side, dvec2 uv)
{
    int dir = side >> 1;
    double val = double(side & 1);
    if (dir == 0)
        return dvec3(val, uv.x, uv.y);
    if (dir == 1)
        return dvec3(uv.x, val, uv.y);
    return dvec3(uv.x, uv.y, val);
}
dvec2 sc_volume_cell_to_face(int side, dvec3 uvw)
{
    int dir = side >> 1;
    if (dir == 0)
        return uvw.yz;
    if (dir == 1)
        return uvw.xz;
    return uvw.xy;
}
// faces.c: sc_volume_face_neighbor_uvw.
dvec3 sc_volume_face_neighbor_uvw(Face f, dvec3 owner_uvw)
{
    dvec2 uv = sc_volume_cell_to_face(f.side, owner_uvw);
    int sym = f.neighbor_sym < 0 ? 0 : f.neighbor_sym;
    double s = (sym & 2) != 0 ? 1.0 - uv.x : uv.x, t = (sym & 4) != 0 ? 1.0 - uv.y : uv.y;
    dvec2 nb = (sym & 1) != 0 ? dvec2(t, s) : dvec2(s, t);
    return sc_volume_face_to_cell(f.neighbor_side < 0 ? f.side : f.neighbor_side, nb);
}

// ---------------------------------------------------------------------------------------------
// Cell evaluation (math/bezier.h sc_bezier_volume_eval for geometry and field at once): the
// Bernstein values and derivatives of each direction, then one sum over the control points.

void bernstein(int n, double t, out double b[MAXP], out double db[MAXP])
{
    for (int i = 0; i < MAXP; ++i)
        b[i] = 0.0LF, db[i] = 0.0LF;
    b[0] = 1.0LF;
    double s = 1.0LF - t;
    // Raise to degree n - 1, take the derivative n (B_{i-1}^{n-1} - B_i^{n-1}), raise once more.
    for (int k = 1; k < n; ++k) {
        double prev = 0.0LF;
        for (int i = 0; i <= k; ++i) {
            double cur = b[i];
            b[i] = s * cur + t * prev;
            prev = cur;
        }
    }
    if (n < 1)
        return;
    double prev = 0.0LF;
    for (int i = 0; i <= n; ++i) {
        double cur = i < n ? b[i] : 0.0LF;
        db[i] = double(n) * (prev - cur);
        b[i] = s * cur + t * prev;
        prev = cur;
    }
}

// Point x, Jacobian jac (column d = dx/du_d), field value f and its uvw gradient.
void cell_eval(int c, dvec3 uvw, out dvec3 x, out dmat3 jac, out double f, out dvec3 grad)
{
    Cell cl = cells[c];
    double bu[MAXP], dbu[MAXP], bv[MAXP], dbv[MAXP], bw[MAXP], dbw[MAXP];
    bernstein(cl.deg0, uvw.x, bu, dbu);
    bernstein(cl.deg1, uvw.y, bv, dbv);
    bernstein(cl.deg2, uvw.z, bw, dbw);
    dvec4 h = dvec4(0.0LF), hu = dvec4(0.0LF), hv = dvec4(0.0LF), hw = dvec4(0.0LF); // w x, w y, w z, w
    dvec4 fh = dvec4(0.0LF);                                                          // w f and its 3 partials
    int idx = cl.offset;
    for (int k = 0; k <= cl.deg2; ++k) {
        for (int j = 0; j <= cl.deg1; ++j) {
            for (int i = 0; i <= cl.deg0; ++i) {
                uint p = uint(idx) * 5u;
                dvec4 P = dvec4(cell_points[p], cell_points[p + 1u], cell_points[p + 2u], cell_points[p + 3u]);
                double F = cell_points[p + 4u];
                double b = bu[i] * bv[j] * bw[k];
                double b_u = dbu[i] * bv[j] * bw[k], b_v = bu[i] * dbv[j] * bw[k], b_w = bu[i] * bv[j] * dbw[k];
                h += b * P, hu += b_u * P, hv += b_v * P, hw += b_w * P;
                fh += dvec4(b, b_u, b_v, b_w) * F;
                ++idx;
            }
        }
    }
    // Quotient rule on the homogeneous sums.
    x = h.xyz / h.w;
    jac[0] = (hu.xyz - x * hu.w) / h.w;
    jac[1] = (hv.xyz - x * hv.w) / h.w;
    jac[2] = (hw.xyz - x * hw.w) / h.w;
    f = fh.x / h.w;
    grad = dvec3(fh.y - f * hu.w, fh.z - f * hv.w, fh.w - f * hw.w) / h.w;
}

// ---------------------------------------------------------------------------------------------
// Point evaluation (§4.5; point_eval.c)

struct sc_ray_frame {
    dvec3 o, d;   // origin, unit direction
    dvec3 n0, n1; // orthonormal, normal to d; n2 = d
};

struct sc_point_eval {
    dvec3 uvw;
    dvec3 x;
    dmat3 jac;
    int iterations;
    bool converged;
    bool inside;
};

sc_ray_frame sc_volume_ray_frame(dvec3 o, dvec3 d)
{
    sc_ray_frame fr;
    fr.o = o;
    fr.d = d / sqrt(dot(d, d));
    // n0: d crossed with the axis least parallel to it, so it is never near zero.
    dvec3 D = abs(fr.d), e = dvec3(0.0LF);
    if (D.x <= D.y && D.x <= D.z)
        e.x = 1.0LF;
    else if (D.y <= D.z)
        e.y = 1.0LF;
    else
        e.z = 1.0LF;
    dvec3 n0 = cross(fr.d, e);
    fr.n0 = n0 / sqrt(dot(n0, n0));
    fr.n1 = cross(fr.d, fr.n0);
    return fr;
}

// Solves the 3x3 system a x = b (row-major in m), partial pivoting. Returns false if singular.
bool sc_volume_solve3(dmat3 a_cols, dvec3 b, out dvec3 x)
{
    // Rows (a | b) as named vectors and the swaps as explicit branches (no indexed arrays).
    dvec4 r0 = dvec4(a_cols[0].x, a_cols[1].x, a_cols[2].x, b.x);
    dvec4 r1 = dvec4(a_cols[0].y, a_cols[1].y, a_cols[2].y, b.y);
    dvec4 r2 = dvec4(a_cols[0].z, a_cols[1].z, a_cols[2].z, b.z);
    x = dvec3(0.0LF);
    dvec3 am = max(max(abs(r0.xyz), abs(r1.xyz)), abs(r2.xyz));
    double scale = max(max(am.x, am.y), am.z);
    if (!(scale > 0.0LF) || isinf(scale) || isnan(scale))
        return false;
    // Column 0: pivot, then eliminate.
    if (abs(r1.x) > abs(r0.x) && abs(r1.x) >= abs(r2.x)) {
        dvec4 t = r0;
        r0 = r1, r1 = t;
    } else if (abs(r2.x) > abs(r0.x)) {
        dvec4 t = r0;
        r0 = r2, r2 = t;
    }
    // Relative to the matrix scale: a pivot at rounding level means a singular Jacobian.
    if (!(abs(r0.x) > 1e-14LF * scale))
        return false;
    r1 -= (r1.x / r0.x) * r0;
    r2 -= (r2.x / r0.x) * r0;
    // Column 1.
    if (abs(r2.y) > abs(r1.y)) {
        dvec4 t = r1;
        r1 = r2, r2 = t;
    }
    if (!(abs(r1.y) > 1e-14LF * scale))
        return false;
    r2 -= (r2.y / r1.y) * r1;
    if (!(abs(r2.z) > 1e-14LF * scale))
        return false;
    double x2 = r2.w / r2.z;
    double x1 = (r1.w - r1.z * x2) / r1.y;
    double x0 = (r0.w - r0.y * x1 - r0.z * x2) / r0.x;
    x = dvec3(x0, x1, x2);
    return !(isinf(x.x + x.y + x.z) || isnan(x.x + x.y + x.z));
}

// du/dt = J^-1 d (eq. 4.13).
bool sc_volume_param_velocity(dmat3 jac, dvec3 d, out dvec3 dudt) { return sc_volume_solve3(jac, d, dudt); }

// Solves C(uvw) = o + t d from uvw0 (eq. 4.2-4.6); steps limited to 0.5 per coordinate and the
// iterate to [-1, 2]^3 so that a poor guess cannot run off where the polynomial explodes.
bool sc_volume_point_eval(int cell, sc_ray_frame fr, double t, dvec3 uvw0, double eps, int max_iter,
                          double itol, out sc_point_eval pe)
{
    dvec3 u = uvw0;
    pe.converged = false, pe.inside = false, pe.iterations = 0;
    pe.uvw = u, pe.x = dvec3(0.0LF), pe.jac = dmat3(1.0LF);
    int pinned_run = 0;
    for (int it = 0; it <= max_iter; ++it) {
        double fv;
        dvec3 gv;
        cell_eval(cell, u, pe.x, pe.jac, fv, gv);
        // eq. 4.4: distances of C(u) to the three planes through the sample point.
        dvec3 r = pe.x - fr.o;
        dvec3 f = dvec3(dot(fr.n0, r), dot(fr.n1, r), dot(fr.d, r) - t);
        // eq. 4.6: row j = n_j . dC/du, n_j . dC/dv, n_j . dC/dw (J = N^T jac).
        dmat3 J = transpose(dmat3(fr.n0, fr.n1, fr.d)) * pe.jac;
        pe.uvw = u;
        double fn = sqrt(dot(f, f));
        if (isinf(fn) || isnan(fn))
            return false;
        if (fn <= eps) {
            pe.converged = true;
            pe.inside = all(greaterThanEqual(u, dvec3(-itol))) && all(lessThanEqual(u, dvec3(1.0LF + itol)));
            return true;
        }
        if (it == max_iter)
            break;
        dvec3 step;
        if (!sc_volume_solve3(J, f, step))
            return false;
        // eq. 4.3, with the step and the iterate limited; SC_POINT_EVAL_MAX_PINNED (6) steps in
        // a row pushed out of the clamp box end it (point_eval.h).
        dvec3 next = u - clamp(step, dvec3(-0.5LF), dvec3(0.5LF));
        bool pinned = any(lessThan(next, dvec3(-1.0LF))) || any(greaterThan(next, dvec3(2.0LF)));
        u = clamp(next, dvec3(-1.0LF), dvec3(2.0LF));
        pinned_run = pinned ? pinned_run + 1 : 0;
        if (pinned_run >= 6)
            return false;
        pe.iterations = it + 1;
    }
    return false;
}

// ---------------------------------------------------------------------------------------------
// Cubic Hermite extremum test (Fig. 4.6; hermite.h): the first s in (0, h) where the interpolant
// of (g0, m0), (g1, m1) has an extremum of sign opposite to g0.
bool sc_hermite_sign_extremum(double g0, double m0, double g1, double m1, double h, out double s_out)
{
    s_out = 0.0LF;
    if (!(h > 0.0LF))
        return false;
    // p(x) = a x^3 + b x^2 + c x + g0 on x in [0,1].
    double c = m0 * h, b = 3.0LF * (g1 - g0) - 2.0LF * m0 * h - m1 * h, a = 2.0LF * (g0 - g1) + m0 * h + m1 * h;
    double roots[2];
    int nr = 0;
    // p'(x) = 3a x^2 + 2b x + c.
    double A = 3.0LF * a, B = 2.0LF * b, C = c;
    if (abs(A) <= 1e-14LF * (abs(B) + abs(C))) {
        if (B != 0.0LF)
            roots[0] = -C / B, nr = 1;
    } else {
        double disc = B * B - 4.0LF * A * C;
        if (disc >= 0.0LF) {
            double q = -0.5LF * (B + (B >= 0.0LF ? sqrt(disc) : -sqrt(disc)));
            double r0 = q / A, r1 = q != 0.0LF ? C / q : r0;
            roots[0] = min(r0, r1), roots[1] = max(r0, r1), nr = 2;
        }
    }
    for (int i = 0; i < 2; ++i) {
        if (i >= nr)
            break;
        double x = roots[i];
        if (!(x > 0.0LF && x < 1.0LF))
            continue;
        double p = ((a * x + b) * x + c) * x + g0;
        if ((g0 > 0.0LF && p <= 0.0LF) || (g0 < 0.0LF && p >= 0.0LF)) {
            s_out = x * h;
            return true;
        }
    }
    return false;
}

// ---------------------------------------------------------------------------------------------
// Ray-face intersection (§4.6.3; ray_face.c)

struct sc_face_interval {
    int face;
    double t0, t1;     // ray parameters where it enters / leaves the hull
    dvec3 uvw0, uvw1;  // initial guesses (owner-cell parameters) there
};

struct sc_face_hit {
    double t;
    int face;
    dvec3 uvw;       // owner-cell parameters
    bool entering;   // the ray enters the owner cell here
    int cell_before; // -1 outside the model
    int cell_after;
};

// A sample of the signed distance g along the ray.
struct face_sample { // `sample` in ray_face.c (a GLSL keyword)
    double t, g, dg;
    dvec3 uvw;
    dvec3 dudt; // parameter velocity J^-1 d: predicts the next sample's parameters
    bool valid;
};

struct face_ctx {
    Face face;
    int geom; // owner cell
    int face_index, dir, value;
    double eps, pixel;
    int max_newton;
};

// Globals are initialised here so that no function reads them before main() sets them.
sc_ray_frame g_fr = sc_ray_frame(dvec3(0.0LF), dvec3(0.0LF, 0.0LF, 1.0LF), dvec3(1.0LF, 0.0LF, 0.0LF), dvec3(0.0LF, 1.0LF, 0.0LF));
// Per-ray arrays live in this invocation's slot of scratch SSBOs: private arrays indexed by a
// variable are lowered by Mesa to a conditional copy per element at every access, which made the
// shader uncompilable; buffer memory is addressed directly. The host dispatches tiles of
// TILE x TILE pixels, one slot each.
#define TILE 64
uint g_slot = 0u;
layout(std430, binding = 11) buffer ScratchFaceHits { sc_face_hit scr_face_hits[]; };
layout(std430, binding = 12) buffer ScratchRayHits { sc_face_hit scr_ray_hits[]; };
#define g_face_hits(i) scr_face_hits[g_slot * uint(MAX_FACE_HITS) + uint(i)]
#define g_hits(i) scr_ray_hits[g_slot * uint(MAX_RAY_HITS) + uint(i)]

void take_sample(face_ctx c, double t, dvec3 guess, out face_sample s)
{
    s.t = t, s.valid = false, s.uvw = guess, s.g = 0.0LF, s.dg = 0.0LF, s.dudt = dvec3(0.0LF);
    sc_point_eval pe;
    if (!sc_volume_point_eval(c.geom, g_fr, t, guess, c.eps, u_point_eval_iters, 1e-9LF, pe))
        return;
    dvec3 dudt;
    if (!sc_volume_param_velocity(pe.jac, g_fr.d, dudt))
        return;
    s.uvw = pe.uvw;
    s.dudt = dudt;
    s.g = c.value != 0 ? 1.0LF - comp3(pe.uvw, c.dir) : comp3(pe.uvw, c.dir);
    s.dg = c.value != 0 ? -comp3(dudt, c.dir) : comp3(dudt, c.dir);
    s.valid = true;
}

// The sample at t after a: Newton from the first-order prediction a.uvw + (t - a.t) a.dudt, else
// from a's parameters (two tries through one call site: the shader's size, see the top).
void take_sample_after(face_ctx c, face_sample a, double t, out face_sample s)
{
    for (int k = a.valid ? 0 : 1; k < 2; ++k) {
        dvec3 guess = k == 0 ? clamp(a.uvw + (t - a.t) * a.dudt, dvec3(-1.0LF), dvec3(2.0LF)) : a.uvw;
        take_sample(c, t, guess, s);
        if (s.valid)
            return;
    }
}

void fill_cells(face_ctx c, inout sc_face_hit h)
{
    int owner = c.face.cell, other = c.face.neighbor;
    h.cell_after = h.entering ? owner : other;
    h.cell_before = h.entering ? other : owner;
}

// Newton on F(u,v,t) = S(u,v) - o - t d = 0 from (uv, t); the face is its cell's boundary slice,
// so S and its partials are the cell's point and Jacobian columns at the face's parameters.
// Converges inside the face with parameter slack 1e-7 (a ray through an edge hits both faces).
bool refine(face_ctx c, dvec2 uv, double t, out sc_face_hit hit)
{
    hit.t = t, hit.face = c.face_index, hit.uvw = dvec3(0.5LF), hit.entering = false;
    hit.cell_before = -1, hit.cell_after = -1;
    int a = c.dir == 0 ? 1 : 0, b = c.dir == 2 ? 1 : 2;
    for (int it = 0; it <= c.max_newton; ++it) {
        dvec3 S, gv;
        dmat3 jac;
        double fv;
        cell_eval(c.geom, sc_volume_face_to_cell(c.face.side, uv), S, jac, fv, gv);
        dvec3 F = S - g_fr.o - t * g_fr.d;
        dmat3 J = dmat3(col3(jac, a), col3(jac, b), -g_fr.d);
        if (isinf(F.x + F.y + F.z) || isnan(F.x + F.y + F.z))
            return false;
        if (sqrt(dot(F, F)) <= c.eps) {
            double tol = 1e-7LF;
            if (uv.x < -tol || uv.x > 1.0LF + tol || uv.y < -tol || uv.y > 1.0LF + tol)
                return false;
            uv = clamp(uv, dvec2(0.0LF), dvec2(1.0LF));
            hit.t = t;
            hit.uvw = sc_volume_face_to_cell(c.face.side, uv);
            return true;
        }
        dvec3 step;
        if (it == c.max_newton || !sc_volume_solve3(J, F, step))
            return false;
        uv = clamp(uv - clamp(step.xy, dvec2(-0.5LF), dvec2(0.5LF)), dvec2(-1.0LF), dvec2(2.0LF));
        t -= step.z;
    }
    return false;
}

// Entering the owner cell at a hit: g increases along the ray there.
bool entering_at(face_ctx c, dvec3 uvw)
{
    dvec3 x, gv, dudt;
    dmat3 jac;
    double fv;
    cell_eval(c.geom, uvw, x, jac, fv, gv);
    if (!sc_volume_param_velocity(jac, g_fr.d, dudt))
        return false;
    return c.value != 0 ? comp3(dudt, c.dir) < 0.0LF : comp3(dudt, c.dir) > 0.0LF;
}

// Appends h to g_face_hits keeping it sorted and free of duplicates (closer than 1e-3 pixel).
int add_hit(int n, sc_face_hit h, double pixel)
{
    for (int i = 0; i < n; ++i) {
        if (abs(g_face_hits(i).t - h.t) <= 1e-3LF * pixel)
            return n;
    }
    if (n >= MAX_FACE_HITS)
        return n;
    int at = n;
    for (; at > 0; --at) {
        if (!(g_face_hits(at - 1).t > h.t))
            break;
        g_face_hits(at) = g_face_hits(at - 1);
    }
    g_face_hits(at) = h;
    return n + 1;
}

// A root of g is bracketed by a and b: refine from the linear interpolation; if Newton lands
// outside the bracket (another root), locate this one by bisection of g first.
bool bracketed(face_ctx c, face_sample a, face_sample b, out sc_face_hit hit)
{
    double lam = a.g / (a.g - b.g);
    double t = a.t + lam * (b.t - a.t);
    dvec3 uvw = a.uvw + lam * (b.uvw - a.uvw);
    dvec2 uv = sc_volume_cell_to_face(c.face.side, uvw);
    // Only a root inside the bracket counts: next to a root just found, the interpolated guess
    // can slide back onto it and the bracketed one would be lost.
    double slack = 1e-9LF * (b.t - a.t);
    if (refine(c, uv, t, hit) && hit.t >= a.t - slack && hit.t <= b.t + slack) {
        hit.entering = a.g < b.g;
        fill_cells(c, hit);
        return true;
    }
    face_sample lo = a, hi = b;
    for (int it = 0; it < 48; ++it) {
        if (!(hi.t - lo.t > 1e-3LF * c.pixel))
            break;
        face_sample m;
        take_sample(c, 0.5LF * (lo.t + hi.t), lo.uvw, m);
        if (!m.valid)
            break;
        if ((m.g > 0.0LF) == (lo.g > 0.0LF))
            lo = m;
        else
            hi = m;
    }
    double l2 = lo.g / (lo.g - hi.g);
    t = lo.t + l2 * (hi.t - lo.t);
    uvw = lo.uvw + l2 * (hi.uvw - lo.uvw);
    uv = sc_volume_cell_to_face(c.face.side, uvw);
    if (!refine(c, uv, t, hit))
        return false;
    hit.entering = a.g < b.g;
    fill_cells(c, hit);
    return true;
}

face_ctx init_ctx(sc_face_interval iv, double pixel)
{
    face_ctx c;
    c.face = faces[iv.face];
    c.geom = c.face.cell;
    c.face_index = iv.face;
    c.dir = c.face.side >> 1;
    c.value = c.face.side & 1;
    double size = cells[c.geom].size;
    c.eps = 1e-11LF * (size > 0.0LF ? size : 1.0LF);
    c.pixel = pixel;
    c.max_newton = u_newton_iters;
    return c;
}

// ray_face.c valid_edge: the valid sample nearest to bad_t between good and bad_t, by bisection of
// the boundary between converged and failed point evaluations, guessing from the valid side.
face_sample valid_edge(face_ctx c, face_sample good, double bad_t, inout int used, int max_samples)
{
    for (int it = 0; it < 8; ++it) {
        if (!(used < max_samples && abs(good.t - bad_t) > 0.5LF * c.pixel))
            break;
        face_sample m;
        take_sample(c, 0.5LF * (good.t + bad_t), good.uvw, m);
        ++used;
        if (m.valid)
            good = m;
        else
            bad_t = m.t;
    }
    return good;
}

// ray_face.c two_starts: Newton on the face from the hull's entry and exit guesses (Fig. 4.12).
int two_starts(face_ctx c, sc_face_interval iv, int n)
{
    for (int e = 0; e < 2; ++e) {
        dvec2 uv = sc_volume_cell_to_face(c.face.side, e != 0 ? iv.uvw1 : iv.uvw0);
        sc_face_hit h;
        if (!refine(c, uv, e != 0 ? iv.t1 : iv.t0, h))
            continue;
        h.entering = entering_at(c, h.uvw);
        fill_cells(c, h);
        n = add_hit(n, h, c.pixel);
    }
    return n;
}

// All hits of the ray with the interval's face into g_face_hits, ascending in t; returns their
// number. sampling: sc_volume_ray_face of ray_face.c (root isolation, then the two Newton starts);
// false: sc_volume_ray_face_two (the two starts only), one function so that it has one call site.
int sc_volume_ray_face(sc_face_interval iv, double pixel, bool sampling)
{
    face_ctx c = init_ctx(iv, pixel);
    double len = iv.t1 - iv.t0;
    int n = 0;
    if (sampling && len < pixel) {
        // Flat hull seen from the top: one hit at most (§4.6.3).
        dvec2 uv = sc_volume_cell_to_face(c.face.side, 0.5LF * (iv.uvw0 + iv.uvw1));
        sc_face_hit h;
        if (refine(c, uv, 0.5LF * (iv.t0 + iv.t1), h)) {
            h.entering = entering_at(c, h.uvw);
            fill_cells(c, h);
            n = add_hit(n, h, c.pixel);
        }
        return n;
    }
    int deg = max(c.face.degree_u, c.face.degree_v);
    double max_step = len / double(max(deg, 1));
    int max_samples = u_face_samples;
    face_sample a, b;
    int used = max_samples; // no sampling: straight to the two starts (their one call site)
    if (sampling) {
        take_sample(c, iv.t0, iv.uvw0, a);
        used = 1;
    }
    for (; used < max_samples;) {
        if (!(a.t < iv.t1))
            break;
        // Next sample one pixel past the linearly extrapolated root, within the step limit.
        double step = max_step;
        if (a.valid && a.dg != 0.0LF) {
            double est = -a.g / a.dg;
            if (est >= 0.0LF && est + c.pixel < max_step)
                step = est + c.pixel;
        }
        take_sample_after(c, a, min(a.t + step, iv.t1), b);
        ++used;
        // One call site each for valid_edge and bracketed (the shader's size, see the top).
        face_sample lo = a, hi = b;
        bool have = false;
        if (a.valid != b.valid) {
            face_sample e = valid_edge(c, a.valid ? a : b, a.valid ? b.t : a.t, used, max_samples);
            if (!a.valid)
                a = e;
            else if ((a.g > 0.0LF) != (e.g > 0.0LF))
                hi = e, have = true;
        }
        if (a.valid && b.valid && (a.g > 0.0LF) == (b.g > 0.0LF) && b.t > a.t && used < max_samples) {
            double s;
            // Fig. 4.6: the interpolant dips across zero between the samples; look there.
            if (sc_hermite_sign_extremum(a.g, a.dg, b.g, b.dg, b.t - a.t, s) && s > 0.5LF * c.pixel) {
                take_sample_after(c, a, a.t + s, b);
                ++used;
            }
        }
        if (a.valid && b.valid && (a.g > 0.0LF) != (b.g > 0.0LF))
            lo = a, hi = b, have = true;
        sc_face_hit h;
        if (have && bracketed(c, lo, hi, h))
            n = add_hit(n, h, c.pixel);
        if (!b.valid)
            b.uvw = a.uvw; // keep the last good guess
        a = b;
    }
    return two_starts(c, iv, n);
}


// ---------------------------------------------------------------------------------------------
// Ray-segment classification with adjacency (§4.6.4; ray_segment.c)

struct sc_ray_segment {
    double t0, t1;
    int cell; // -1: outside the model (or undecided)
    dvec3 uvw0;
};

// Parameters of hit h in `cell` (one of the hit face's two cells), else the cell centre.
dvec3 hit_uvw(sc_face_hit h, int cell)
{
    Face f = faces[h.face];
    if (cell == f.cell)
        return h.uvw;
    if (cell == f.neighbor)
        return sc_volume_face_neighbor_uvw(f, h.uvw);
    return dvec3(0.5LF);
}

bool sc_volume_ray_segment(sc_face_hit a, sc_face_hit b, out sc_ray_segment seg)
{
    seg.t0 = a.t, seg.t1 = b.t, seg.cell = -1, seg.uvw0 = dvec3(0.5LF);
    if (!(b.t > a.t))
        return false;
    int cell = a.cell_after;
    if (a.cell_after != b.cell_before) {
        cell = -1;
        // The candidates that exist (>= 0), in order; one point evaluation site.
        int n_cand = 0, cands[2];
        sc_face_hit from[2];
        if (a.cell_after >= 0)
            cands[n_cand] = a.cell_after, from[n_cand] = a, ++n_cand;
        if (b.cell_before >= 0)
            cands[n_cand] = b.cell_before, from[n_cand] = b, ++n_cand;
        for (int k = 0; k < n_cand; ++k) {
            int cand = cands[k];
            if (cell >= 0)
                break;
            dvec3 guess = hit_uvw(from[k], cand);
            sc_point_eval pe;
            if (sc_volume_point_eval(cand, g_fr, 0.5LF * (a.t + b.t), guess, 1e-11LF * cells[cand].size, u_point_eval_iters, 1e-7LF,
                                     pe) &&
                pe.inside)
                cell = cand;
        }
    }
    if (cell < 0)
        return false;
    seg.cell = cell;
    seg.uvw0 = hit_uvw(a, cell);
    return true;
}

// ---------------------------------------------------------------------------------------------
// Isosurface search in a segment (§4.6.5; iso_search.c)

struct iso_sample {
    double t, f, df; // f = Psi - rho0 and df/dt
    dvec3 uvw;
    dvec3 dudt; // parameter velocity J^-1 d (eq. 4.13): predicts the next sample's guess
    bool valid;
};

struct sc_iso_hit {
    double t;
    dvec3 uvw;
    dvec3 normal;
    int cell;
    double value;
};

struct transparent_rec {
    sc_iso_hit h;
    int layer; // layer index, -1 for the boundary
    int face;
};
layout(std430, binding = 13) buffer ScratchIsoHits { sc_iso_hit scr_iso_hits[]; };
layout(std430, binding = 14) buffer ScratchTransparent { transparent_rec scr_transparent[]; };
#define g_iso_hits(i) scr_iso_hits[g_slot * uint(MAX_TRANSPARENT) + uint(i)]
#define g_transparent(i) scr_transparent[g_slot * uint(MAX_TRANSPARENT) + uint(i)].h
#define g_transparent_layer(i) scr_transparent[g_slot * uint(MAX_TRANSPARENT) + uint(i)].layer
#define g_transparent_face(i) scr_transparent[g_slot * uint(MAX_TRANSPARENT) + uint(i)].face

void iso_eval(int cell, double iso, double eps, double t, dvec3 guess, out iso_sample s)
{
    s.t = t, s.valid = false, s.uvw = guess, s.dudt = dvec3(0.0LF), s.f = 0.0LF, s.df = 0.0LF;
    // Slack 1e-6 in parameters: segment ends come from face hits accurate to ~1e-10.
    sc_point_eval pe;
    bool ok = sc_volume_point_eval(cell, g_fr, t, guess, eps, u_point_eval_iters, 1e-6LF, pe);
    if (!ok || !pe.inside)
        return;
    dvec3 x, grad, dudt;
    dmat3 jac;
    double psi;
    cell_eval(cell, pe.uvw, x, jac, psi, grad);
    if (!sc_volume_param_velocity(pe.jac, g_fr.d, dudt))
        return;
    s.uvw = pe.uvw;
    s.dudt = dudt;
    s.f = psi - iso;
    s.df = dot(dudt, grad); // eq. 4.12
    s.valid = true;
}

// World-space unit normal of the field (grad_x = J^-T grad_u), facing -d.
bool sc_volume_iso_normal(int cell, dvec3 uvw, dvec3 d, out dvec3 n)
{
    dvec3 x, grad;
    dmat3 jac;
    double psi;
    cell_eval(cell, uvw, x, jac, psi, grad);
    n = -d;
    // grad_u = J^T grad_x  =>  grad_x = J^-T grad_u.
    dvec3 m;
    if (!sc_volume_solve3(transpose(jac), grad, m))
        return false;
    double len = sqrt(dot(m, m));
    if (!(len > 0.0LF))
        return false;
    n = dot(m, d) > 0.0LF ? -m / len : m / len;
    return true;
}

// Newton's initial guess for the sample at t after a: the first-order prediction
// a.uvw + (t - a.t) a.dudt, clamped into the cell (iso_search.c: a's own parameters are a poor
// guess an adaptive step of up to t_max ahead).
// Where the prediction fails, a's own parameters are tried (next to a degenerate face du/dt is
// huge; iso_search.c). u_guess_tries (2) is a uniform so that the loop is not unrolled.
void iso_eval_from(int cell, double iso, double eps, iso_sample a, double t, out iso_sample s)
{
    dvec3 guess = clamp(a.uvw + (t - a.t) * a.dudt, dvec3(0.0LF), dvec3(1.0LF));
    for (int k = 0; k < u_guess_tries; ++k) {
        iso_eval(cell, iso, eps, t, guess, s);
        if (s.valid)
            break;
        guess = a.uvw;
    }
}

// The sample dt ahead of a (at most t_end); a failed point evaluation halves the step down to
// t_min before the ray is taken to have left the cell (iso_search.c). Adds the evaluations to used.
void iso_step(int cell, double iso, double eps, iso_sample a, double dt, double t_min, double t_end,
              out iso_sample b, inout int used)
{
    for (int it = 0; it < 64; ++it) {
        iso_eval_from(cell, iso, eps, a, min(a.t + dt, t_end), b);
        ++used;
        if (b.valid || !(0.5LF * dt >= t_min))
            break;
        dt *= 0.5LF;
    }
}

// Refinement of a bracketed crossing down to eps_t (iso_search.c refine_crossing): Newton steps
// from the bracket end with the smaller |f|, aimed eps_t / 4 past the predicted root, the midpoint
// where Newton leaves the bracket or after a step that did not halve it; then the regula-falsi
// point of the last bracket.
sc_iso_hit refine_crossing(int cell, double iso, double eps, iso_sample lo, iso_sample hi, double eps_t)
{
    bool slow = false;
    for (int it = 0; it < 64; ++it) {
        if (!(hi.t - lo.t > eps_t))
            break;
        double width = hi.t - lo.t, mid = 0.5LF * (lo.t + hi.t);
        bool from_lo = abs(lo.f) <= abs(hi.f);
        iso_sample base = from_lo ? lo : hi;
        double t = mid;
        if (!slow && base.df != 0.0LF) {
            double tn = base.t - base.f / base.df + (from_lo ? 0.25LF : -0.25LF) * eps_t;
            if (tn > lo.t && tn < hi.t)
                t = tn;
        }
        iso_sample m;
        iso_eval_from(cell, iso, eps, base, t, m);
        if (!m.valid)
            break;
        if ((m.f > 0.0LF) == (lo.f > 0.0LF))
            lo = m;
        else
            hi = m;
        slow = t != mid && hi.t - lo.t > 0.5LF * width;
    }
    sc_iso_hit hit;
    double lam = lo.f / (lo.f - hi.f);
    hit.t = lo.t + lam * (hi.t - lo.t);
    hit.uvw = lo.uvw + lam * (hi.uvw - lo.uvw);
    hit.value = iso;
    hit.cell = cell;
    dvec3 n;
    sc_volume_iso_normal(cell, hit.uvw, g_fr.d, n);
    hit.normal = n;
    return hit;
}

// Crossings of iso in the segment into g_iso_hits(first..), ascending; returns their number.
// Adaptive steps (eq. 4.10-4.11) unless equidistant; stops at a sample that leaves the cell.
int search(sc_ray_segment seg, double iso, bool equidistant, double t_min, double step, int first, int max_hits)
{
    int cell = seg.cell;
    Cell cl = cells[cell];
    double eps = 1e-11LF * (cl.size > 0.0LF ? cl.size : 1.0LF);
    double t_max = cl.size / (2.0LF * double(max(cl.degree_max, 1)));
    double eps_t = 1e-2LF * t_min;
    int max_samples = u_iso_samples;
    iso_sample a, b;
    iso_eval(cell, iso, eps, seg.t0, seg.uvw0, a);
    if (!a.valid) {
        iso_eval(cell, iso, eps, seg.t0, dvec3(0.5LF), a);
        if (!a.valid)
            return 0;
    }
    int n = 0, used = 1;
    for (; used < max_samples;) {
        if (!(a.t < seg.t1 && n < max_hits))
            break;
        double dt = step;
        if (!equidistant) {
            double delta = a.df != 0.0LF ? -a.f / a.df : -1.0LF;            // eq. 4.11
            dt = delta >= 0.0LF && delta < t_max ? max(t_min, delta) : t_max; // eq. 4.10
        }
        iso_step(cell, iso, eps, a, dt, t_min, seg.t1, b, used);
        if (!b.valid)
            break; // left the cell: the segment ends here
        if (!equidistant && (a.f > 0.0LF) == (b.f > 0.0LF) && used < max_samples) {
            double s;
            if (sc_hermite_sign_extremum(a.f, a.df, b.f, b.df, b.t - a.t, s) && s > 0.5LF * t_min) {
                iso_sample e;
                iso_eval_from(cell, iso, eps, a, a.t + s, e);
                ++used;
                if (e.valid)
                    b = e;
            }
        }
        if ((a.f > 0.0LF) != (b.f > 0.0LF)) {
            g_iso_hits(first + n) = refine_crossing(cell, iso, eps, a, b, eps_t);
            ++n;
        }
        a = b;
    }
    return n;
}

// sc_volume_iso_search (adaptive) and sc_volume_iso_search_equidistant of iso_search.c are this
// one function with `equidistant` from u_iso_method, so that search() has a single call site.

// ---------------------------------------------------------------------------------------------
// Whole ray (raycast_cpu.c) and output

int g_n_hits = 0, g_next = 0;
// Result: the opaque hit (kind 1 isosurface, 2 boundary) and the transparent records in front of it.
int g_opaque_kind = 0;
sc_iso_hit g_opaque = sc_iso_hit(0.0LF, dvec3(0.0LF), dvec3(0.0LF), -1, 0.0LF);
int g_opaque_layer = -1, g_opaque_face = -1;
int g_n_transparent = 0;
bool g_boundary_seen = false;

void insert_hit(sc_face_hit h, double pixel)
{
    for (int i = 0; i < g_n_hits; ++i) {
        if (g_hits(i).face == h.face && abs(g_hits(i).t - h.t) <= 1e-3LF * pixel)
            return;
    }
    if (g_n_hits >= MAX_RAY_HITS)
        return;
    int at = g_n_hits++;
    for (; at > g_next; --at) {
        if (!(g_hits(at - 1).t > h.t))
            break;
        g_hits(at) = g_hits(at - 1);
    }
    g_hits(at) = h;
}

void add_transparent(sc_iso_hit h, int layer, int face)
{
    if (g_n_transparent >= MAX_TRANSPARENT)
        return;
    int at = g_n_transparent++;
    for (; at > 0; --at) {
        if (!(g_transparent(at - 1).t > h.t))
            break;
        g_transparent(at) = g_transparent(at - 1);
        g_transparent_layer(at) = g_transparent_layer(at - 1);
        g_transparent_face(at) = g_transparent_face(at - 1);
    }
    g_transparent(at) = h;
    g_transparent_layer(at) = layer;
    g_transparent_face(at) = face;
}

// The model boundary where the ray first enters it: field value, and the face normal facing -d.
sc_iso_hit boundary_hit(sc_face_hit b)
{
    sc_iso_hit h;
    Face f = faces[b.face];
    dvec3 x, grad;
    dmat3 jac;
    double psi;
    cell_eval(f.cell, b.uvw, x, jac, psi, grad);
    int dir = f.side >> 1, ia = dir == 0 ? 1 : 0, ib = dir == 2 ? 1 : 2;
    dvec3 n = cross(col3(jac, ia), col3(jac, ib));
    double len = sqrt(dot(n, n));
    n = len > 0.0LF ? n / len : -g_fr.d;
    h.t = b.t, h.uvw = b.uvw, h.cell = f.cell, h.value = psi;
    h.normal = dot(n, g_fr.d) > 0.0LF ? -n : n;
    return h;
}

// Processes the segments whose end hit lies before `limit`; returns true when an opaque hit ends the ray.
bool process(double limit)
{
    for (; g_next < g_n_hits;) {
        sc_face_hit b = g_hits(g_next);
        if (!(b.t < limit))
            break;
        if (b.cell_before < 0 && b.entering && faces[b.face].neighbor < 0 && !g_boundary_seen) {
            g_boundary_seen = true;
            if (u_boundary != 0) {
                sc_iso_hit bh = boundary_hit(b);
                if (u_boundary == 1) {
                    g_opaque = bh, g_opaque_kind = 2, g_opaque_layer = -1, g_opaque_face = b.face;
                    ++g_next;
                    return true;
                }
                add_transparent(bh, -1, b.face);
            }
        }
        ++g_next;
        if (g_next == 1)
            continue;
        sc_ray_segment seg;
        if (!sc_volume_ray_segment(g_hits(g_next - 2), b, seg))
            continue;
        Cell cl = cells[seg.cell];
        double best = INF_T;
        for (int l = 0; l < u_n_layers; ++l) {
            double iso = u_iso[l];
            if (iso < cl.attr_min || iso > cl.attr_max)
                continue; // the cell cannot contain this isosurface
            bool opaque = u_alpha[l] >= 1.0;
            int max_hits = opaque ? 1 : MAX_TRANSPARENT;
            bool equidistant = u_iso_method == 1;
            double step = equidistant && u_equidistant_step > 0.0LF ? u_equidistant_step : u_pixel;
            int n = search(seg, iso, equidistant, u_pixel, step, 0, max_hits);
            for (int k = 0; k < n; ++k) {
                sc_iso_hit h = g_iso_hits(k);
                if (opaque) {
                    if (h.t < best)
                        best = h.t, g_opaque = h, g_opaque_kind = 1, g_opaque_layer = l, g_opaque_face = -1;
                } else {
                    add_transparent(h, l, -1);
                }
            }
        }
        if (best < INF_T)
            return true;
    }
    return false;
}

// The value's position in the transfer range (iso_cpu.c colour_of).
float colour_of(double value)
{
    return u_range_max > u_range_min ? float(clamp((value - u_range_min) / (u_range_max - u_range_min), 0.0LF, 1.0LF)) : 0.5;
}

vec3 eye_normal(dvec3 n) { return vec3(normalize(dvec3(dot(n, u_right), dot(n, u_up), dot(n, u_back)))); }

void main()
{
    ivec2 px = u_tile_origin + ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= u_size.x || px.y >= u_size.y)
        return;
    g_slot = gl_GlobalInvocationID.y * uint(TILE) + gl_GlobalInvocationID.x;
    // sc_camera_ray at the pixel centre; GL rows are bottom-up, the camera's pixel y runs down.
    double sx = 2.0LF * (double(px.x) + 0.5LF) / double(u_size.x) - 1.0LF;
    double sy = 2.0LF * (double(px.y) + 0.5LF) / double(u_size.y) - 1.0LF;
    if (u_ortho_half_height > 0.0LF)
        g_fr = sc_volume_ray_frame(u_eye + (sx * u_ortho_half_height * u_aspect) * u_right +
                                       (sy * u_ortho_half_height) * u_up,
                                   -u_back);
    else
        g_fr = sc_volume_ray_frame(u_eye, sx * u_tan_half_fov * u_aspect * u_right + sy * u_tan_half_fov * u_up -
                                              u_back);
    double cos_view = -dot(g_fr.d, u_back); // eye depth = t cos_view
    g_boundary_seen = false;
    // Early termination at opaque geometry another renderer drew before.
    float prior = iso_prior_depth(px);
    double t_stop = prior > 0.0 ? double(prior) / cos_view : INF_T;

    uint pix = ilist_pixel(uvec2(px));
    uint head = ilist_head[pix];
    uint e = head;
    for (int guard = 0; guard < MAX_LIST; ++guard) {
        bool at_end = e == ILIST_END;
        sc_face_interval iv;
        iv.face = 0, iv.t0 = INF_T, iv.t1 = INF_T, iv.uvw0 = dvec3(0.5LF), iv.uvw1 = dvec3(0.5LF);
        if (!at_end) {
            uint w = e * ILIST_WORDS;
            uint next = ilist_entry[w + 2u];
            uint fw = ilist_entry[w + 1u];
            bool back = (fw & ILIST_BACK) != 0u;
            iv.face = int(fw & ~ILIST_BACK);
            double depth = double(uintBitsToFloat(ilist_entry[w]));
            dvec3 guess = dvec3(uintBitsToFloat(ilist_entry[w + 3u]), uintBitsToFloat(ilist_entry[w + 4u]),
                                uintBitsToFloat(ilist_entry[w + 5u]));
            bool have = false;
            if (!back) {
                // The interval runs from this front entry to the next back entry of the same face.
                iv.t0 = depth / cos_view, iv.uvw0 = guess;
                uint f = next;
                for (int g2 = 0; g2 < MAX_LIST; ++g2) {
                    if (f == ILIST_END)
                        break;
                    uint fw2 = ilist_entry[f * ILIST_WORDS + 1u];
                    if (fw2 == (uint(iv.face) | ILIST_BACK)) {
                        iv.t1 = double(uintBitsToFloat(ilist_entry[f * ILIST_WORDS])) / cos_view;
                        iv.uvw1 = dvec3(uintBitsToFloat(ilist_entry[f * ILIST_WORDS + 3u]),
                                        uintBitsToFloat(ilist_entry[f * ILIST_WORDS + 4u]),
                                        uintBitsToFloat(ilist_entry[f * ILIST_WORDS + 5u]));
                        have = true;
                        break;
                    }
                    f = ilist_entry[f * ILIST_WORDS + 2u];
                }
            } else {
                // A back entry without a front one in front of it: the eye is inside the hull.
                have = true;
                uint f = head;
                for (int g2 = 0; g2 < MAX_LIST; ++g2) {
                    if (f == e || f == ILIST_END)
                        break;
                    if (ilist_entry[f * ILIST_WORDS + 1u] == uint(iv.face))
                        have = false;
                    f = ilist_entry[f * ILIST_WORDS + 2u];
                }
                iv.t0 = 0.0LF, iv.uvw0 = guess;
                iv.t1 = depth / cos_view, iv.uvw1 = guess;
            }
            e = next;
            if (!have)
                continue;
            at_end = iv.t0 > t_stop;
        }
        // Hits in front of this interval's entry are final (face hits lie inside their hull);
        // at the end of the list every hit is.
        if (process(at_end ? INF_T : iv.t0) || at_end)
            break;
        int n = sc_volume_ray_face(iv, u_pixel, u_face_method != 1);
        for (int k = 0; k < n; ++k) {
            insert_hit(g_face_hits(k), u_pixel);
        }
    }

    double opaque_depth = g_opaque_kind != 0 ? g_opaque.t * cos_view : INF_T;
    if (g_opaque_kind != 0)
        iso_write_opaque(px, prior, float(opaque_depth), eye_normal(g_opaque.normal), colour_of(g_opaque.value),
                         g_opaque_kind == 1 ? g_opaque.cell : g_opaque_face, vec2(g_opaque.uvw.xy));
    double front = min(opaque_depth, prior > 0.0 ? double(prior) : INF_T);
    for (int k = 0; k < g_n_transparent; ++k) {
        sc_iso_hit h = g_transparent(k);
        double depth = h.t * cos_view;
        if (!(depth < front))
            break; // transparent layers behind the opaque one are not seen
        int layer = g_transparent_layer(k);
        float alpha = layer >= 0 ? u_alpha[layer] : u_boundary_alpha;
        iso_write_transparent(px, float(depth), eye_normal(h.normal), colour_of(h.value), alpha,
                              layer >= 0 ? h.cell : g_transparent_face(k), vec2(h.uvw.xy));
    }
}
