#version 450
// Estimation pass (thesis §3.6.1): per patch, the screen area of its projected OBB, the
// tessellation factors of eq. 3.6–3.8 and, where they exceed the hardware limit, a split into
// rectangular sub-patches (our compute-shader equivalent of the transform-feedback
// pre-tessellation of Fig. 3.7: the output is the same — rectangles with their domain ranges).
// Mirrors src/render/surface/estimate.c; each bin of the sub-patch list is appended with an
// atomic counter, so the tessellation pass draws exactly what was written. Overflow is counted,
// never silently dropped: the host grows the bin and reruns.
layout(local_size_x = 64) in;

#include "surface/patch.glsl"

layout(std430, binding = SC_SURFACE_BINDING_SUBPATCHES) buffer sc_sub_buf { sc_subpatch sc_subs[]; };
// Per bin (patch.glsl, SC_SURFACE_BINS) the sub-patches written and needed, and the number of
// patches culled against the view frustum. Bin b's sub-patches occupy u_bin_first[b] onwards,
// at most u_bin_capacity[b]: each bin is drawn by its own program (surface_renderer.c).
layout(std430, binding = SC_SURFACE_BINDING_DRAW) buffer sc_draw_buf {
    uint bin_count[SC_SURFACE_BINS];
    uint bin_needed[SC_SURFACE_BINS];
    uint culled;
};

uniform mat4 u_mvp;
uniform vec2 u_viewport;
uniform float u_pixels_per_segment;
uniform float u_max_level;
uniform bool u_pretessellate;
uniform uint u_patch_count;
uniform uint u_bin_first[SC_SURFACE_BINS];
uniform uint u_bin_capacity[SC_SURFACE_BINS];
uniform bool u_fins;    // coverage AA: patches that may show a silhouette get the fins' bin
uniform vec4 u_eye;     // recentred model space: the eye (w = 1), or towards the viewer (w = 0, ortho)

// Per patch: unit axis of its normal cone, cosine of the half-angle (< -1: no cone).
layout(std430, binding = SC_SURFACE_BINDING_CONES) readonly buffer sc_cones_buf { vec4 sc_patch_cone[]; };

#define SC_NORMAL_CONE_MARGIN 0.02

// Whether n.v = 0 is possible on the patch (src/render/surface/normal_cone.h has the argument):
// the view vectors to the bounding sphere lie within phi of e - c, the normals within theta of
// the axis, so a contour needs the angle between them within theta + phi of 90 degrees.
bool sc_patch_may_show_contour(vec4 axis_cos, vec3 centre, float radius, vec4 eye)
{
    if (axis_cos.w < -1.0)
        return true;
    vec3 w = eye.w != 0.0 ? eye.xyz - centre : eye.xyz;
    float d = length(w);
    if (!(d > 0.0) || (eye.w != 0.0 && !(d > radius))) // the eye inside the sphere
        return true;
    float phi = eye.w != 0.0 ? asin(radius / d) : 0.0;
    float theta = acos(min(1.0, axis_cos.w));
    float beta = acos(clamp(dot(axis_cos.xyz, w) / d, -1.0, 1.0));
    return abs(beta - 0.5 * 3.14159265358979) < theta + phi + SC_NORMAL_CONE_MARGIN;
}
uniform bool u_no_cull; // draw patches outside the frustum too (the culling test's reference)

// Screen area of the projected box. A convex solid projects onto its silhouette exactly twice
// (once by its front faces, once by its back faces), so the silhouette area is half the sum of
// the absolute projected areas of the 6 faces — what the silhouette lookup of Schmalstieg and
// Tobler [117] yields, without sorting or a hull (valid while all corners are in front of the
// eye, which the caller checks). Corner c has bit a set for +axis a.
vec2 g_pts[8];

float box_area()
{
    float sum = 0.0;
    for (int a = 0; a < 3; ++a) {
        int b = 1 << ((a + 1) % 3), c = 1 << ((a + 2) % 3);
        for (int side = 0; side < 2; ++side) {
            int o = side << a;
            vec2 d0 = g_pts[o + b + c] - g_pts[o];
            vec2 d1 = g_pts[o + c] - g_pts[o + b];
            sum += abs(d0.x * d1.y - d0.y * d1.x);
        }
    }
    return 0.25 * sum; // 0.5 per quad (diagonal cross product) times 0.5 for the double cover
}

void main()
{
    uint index = gl_GlobalInvocationID.x;
    if (index >= u_patch_count)
        return;
    sc_gpu_patch P = sc_patches[index];
    int outside[6] = int[6](0, 0, 0, 0, 0, 0);
    bool behind = false;
    for (int c = 0; c < 8; ++c) {
        vec3 x = P.obb_center_eu.xyz;
        for (int a = 0; a < 3; ++a)
            x += (((c >> a) & 1) == 1 ? 1.0 : -1.0) * P.obb_axis[a].xyz;
        vec4 clip = u_mvp * vec4(x, 1.0);
        for (int a = 0; a < 3; ++a) {
            outside[2 * a] += clip[a] < -clip.w ? 1 : 0;
            outside[2 * a + 1] += clip[a] > clip.w ? 1 : 0;
        }
        if (clip.w <= 1e-6 * abs(clip.z) || clip.w <= 0.0) {
            behind = true;
            g_pts[c] = vec2(0.0);
            continue;
        }
        g_pts[c] = (clip.xy / clip.w * 0.5 + 0.5) * u_viewport;
    }
    // View-frustum culling: every OBB corner beyond one clip plane, so the patch (inside its OBB)
    // covers no pixel.
    for (int i = 0; i < 6; ++i)
        if (outside[i] == 8 && !u_no_cull) {
            atomicAdd(culled, 1u);
            return;
        }
    float area = behind ? u_viewport.x * u_viewport.y : box_area();

    // eq. 3.8 with aspect e_u/e_v (see sc_tess_factors)
    float segs = area / (u_pixels_per_segment * u_pixels_per_segment);
    float e_u = P.obb_center_eu.w, e_v = P.obb_axis[0].w;
    float ratio = (e_u > 0.0 && e_v > 0.0) ? clamp(e_u / e_v, 1e-3, 1e3) : 1.0;
    float tu = max(1.0, sqrt(segs * ratio));
    float tv = max(1.0, sqrt(segs / ratio));
    int ku = 1, kv = 1;
    if (u_pretessellate) {
        ku = int(min(ceil(tu / u_max_level), 64.0));
        kv = int(min(ceil(tv / u_max_level), 64.0));
    }
    float fu = min(tu / float(ku), u_max_level), fv = min(tv / float(kv), u_max_level);
    uint n = uint(ku * kv);
    float radius = length(vec3(length(P.obb_axis[0].xyz), length(P.obb_axis[1].xyz), length(P.obb_axis[2].xyz)));
    bool contour = u_fins && sc_patch_may_show_contour(sc_patch_cone[index], P.obb_center_eu.xyz, radius, u_eye);
    uint bin = sc_surface_bin(P.info.w, contour);
    uint first = atomicAdd(bin_needed[bin], n);
    if (first + n > u_bin_capacity[bin])
        return; // host sees needed > capacity, grows the bin and reruns
    atomicAdd(bin_count[bin], n);
    first += u_bin_first[bin];
    for (int j = 0; j < kv; ++j)
        for (int i = 0; i < ku; ++i) {
            sc_subpatch s;
            s.patch_index = index;
            s.s0 = float(i) / float(ku);
            s.s1 = float(i + 1) / float(ku);
            s.t0 = float(j) / float(kv);
            s.t1 = float(j + 1) / float(kv);
            s.tess_u = fu;
            s.tess_v = fv;
            sc_subs[first + uint(j * ku + i)] = s;
        }
}
