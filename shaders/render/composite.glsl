#version 450 core
// Shade-composite pass (thesis §5.5.4): the A-buffer fragments in front of the opaque surface are
// shaded and blended front to back (eq. 5.1), then the G-buffer surface (or the background)
// behind them. common/abuffer_traverse.glsl delivers the fragments in depth order for every
// insertion strategy. The C reference of the blend (termination rules included) is
// src/render/abuffer_reference.c. SC_COMPOSITE_ABUFFER 0: a frame of opaque geometry only, which
// neither cleared nor wrote the A-buffer — its lists are not read (src/render/frame.c).
#include "common/abuffer.glsl"
#include "common/shading.glsl"
#include "render/tonemap.glsl"

bool sc_composite_fragment(sc_fragment_record f);
#include "common/abuffer_traverse.glsl"

// Front-to-back blending stops when less than this transmittance is left (below 8-bit output
// precision). Early-termination strategies stop at the saturation threshold instead (below).
#define SC_COMPOSITE_MIN_TRANSMITTANCE (1.0 / 1024.0)
// Consecutive fragments of one object and face — or of one object, both with contour coverage
// (sc_contour_coverage: faces meeting along a contour each carry that contour's coverage) —
// within this relative depth of each other are one surface whose partial coverages are
// correlated (C reference: sc_abuffer_same_surface, src/render/abuffer_reference.h). Generous
// on purpose: at a silhouette the sheet before the contour and the one behind it (both
// rasterised, two-sided) can be 10-20 % apart in depth within one pixel at coarse tessellation
// (the sphere of tests/test_silhouette.c at 64²), and both carry the same contour coverage.
#define SC_COMPOSITE_SAME_SURFACE 0.25

layout(binding = 0) uniform sampler2D sc_gb_depth;
layout(binding = 1) uniform sampler2D sc_gb_normal;
layout(binding = 2) uniform sampler2D sc_gb_albedo;
layout(binding = 3) uniform sampler2D sc_gb_material;
layout(binding = 4) uniform isampler2D sc_gb_ids;

uniform mat4 sc_inverse_projection;
uniform vec2 sc_viewport;  // width, height in pixels
uniform vec3 sc_background; // linear
uniform int sc_unlit;       // 1: colour = albedo (debugging, analytic tests)

layout(location = 0) out vec4 sc_color;

// Eye-space point at linear depth d on the ray through this pixel's centre.
vec3 eye_position(float d)
{
    vec2 ndc = 2.0 * gl_FragCoord.xy / sc_viewport - 1.0;
    vec4 q = sc_inverse_projection * vec4(ndc, -1.0, 1.0);
    vec3 ray = q.xyz / q.w;
    return ray * (d / -ray.z);
}

vec3 shade(float depth, vec3 n, vec3 albedo, vec2 material)
{
    if (sc_unlit != 0)
        return albedo;
    return sc_shade(eye_position(depth), n, albedo, material.x, material.y, ivec2(gl_FragCoord.xy) / sc_light_tile);
}

vec3 color_acc = vec3(0.0);
float transmittance = 1.0;
bool saturated = false;
// The surface the last blended fragment belongs to (object, face, depth) and the coverage its
// fragments in this pixel reached so far (see sc_composite_fragment()).
ivec2 group_ids = ivec2(-1, -1);
bool group_contour = false;
float group_depth = 0.0;
float group_alpha = 0.0;

// Early termination (Fig. 5.6): once the accumulated opacity reaches sc_saturation, the next
// fragment — the next list entry, or the G-buffer's, where the insertion wrote the first
// fragment it rejected — is blended as opaque and ends the pixel. That makes the image
// independent of the order in which the fragments arrived (docs/abuffer.md).
bool sc_composite_fragment(sc_fragment_record f)
{
    vec4 aa = unpackUnorm4x8(f.albedo_alpha);
    vec4 material_contour = unpackUnorm4x8(f.material);
    vec2 material = material_contour.xy;
    bool contour = material_contour.z > 0.5;
    vec3 c = shade(f.depth, sc_oct_decode(unpackSnorm2x16(f.normal)), aa.rgb, material);
    float a = aa.a;
    if (f.object_id == group_ids.x && (f.face_id == group_ids.y || (contour && group_contour)) &&
        f.depth - group_depth <= SC_COMPOSITE_SAME_SURFACE * f.depth) {
        // Two partial fragments of one surface at one depth (the sheets meeting at a contour,
        // two triangles' shares of an edge) cover correlated parts of the pixel: together they
        // cover max(a1, a2), not a1 + (1 - a1) a2.
        float merged = max(group_alpha, a);
        a = group_alpha < 1.0 ? (merged - group_alpha) / (1.0 - group_alpha) : 0.0;
        group_alpha = merged;
    } else {
        group_ids = ivec2(f.object_id, f.face_id);
        group_alpha = a;
    }
    group_contour = contour;
    group_depth = f.depth;
    if (saturated)
        a = 1.0;
    color_acc += transmittance * a * c;
    transmittance *= 1.0 - a;
#if SC_ABUFFER_EARLY_TERMINATION
    saturated = 1.0 - transmittance >= sc_saturation;
    return transmittance > 0.0;
#else
    return transmittance > SC_COMPOSITE_MIN_TRANSMITTANCE;
#endif
}

void main()
{
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    bool opaque = texelFetch(sc_gb_ids, pixel, 0).x >= 0;
    float opaque_depth = opaque ? texelFetch(sc_gb_depth, pixel, 0).x : 1.0 / 0.0;
#if SC_COMPOSITE_ABUFFER
    sc_abuffer_traverse(sc_abuffer_pixel(pixel), opaque_depth);
#endif
    vec3 back = sc_background;
    if (opaque) {
        vec4 albedo = texelFetch(sc_gb_albedo, pixel, 0);
        // Opaque speculation (src/render/frame.c): a twin program wrote a transparent fragment
        // here as opaque and marked it with albedo alpha 0. Only the visible surface counts: a
        // transparent fragment hidden behind an opaque one is hidden in the true image too.
        if (albedo.a < 0.5)
            atomicAdd(sc_speculation_missed, 1u);
        back = shade(opaque_depth, texelFetch(sc_gb_normal, pixel, 0).xyz, albedo.rgb,
                     texelFetch(sc_gb_material, pixel, 0).xy);
    }
    color_acc += transmittance * back;
    sc_color = vec4(sc_srgb_encode(sc_tonemap_apply(color_acc)), 1.0);
}
