#version 450
// Tessellation pass, fragment stage (thesis §3.6.2): the fragment's face-domain (u,v) is
// classified against the face's trim data (§3.5.3) and its pixel coverage estimated (§3.5.4),
// with --aa coverage times its coverage by the surface's own silhouette (silhouette.glsl); the
// object's material (its visibility stage, spliced at @invoke_material@; it multiplies the
// coverage into sc_alpha) runs, and the shared shader interface routes the fragment — covered
// and opaque → G-buffer, partially covered or transparent → A-buffer, trimmed → discarded.
//
// Compile-time choices (defines from src/render/surface/surface_renderer.c):
//   SC_TRIM_METHOD  0 kd-tree (ours), 1 SF2009 double-binary, 2 curve list   (Table 3.3)
//   SC_AA_MODE      0 none, 1 coverage (§3.5.4), 2 supersampled trim classification ss:k
//   SC_AA_SAMPLES   k for ss:k (k x k samples over the pixel's footprint in the domain)
//   SC_TRIMMED      1: the bin of trimmed patches (render/surface/estimate.h), 0: no trim code

#include "surface/patch.glsl"
#define SC_RENDERER_DISCARDS 1 // trimmed and uncovered fragments
#include "common/fragment_interface.glsl"
#include "trim/hit.glsl"
// All three classifiers are included unconditionally: the composer pulls each file in once per
// stage, so an #include inside an inactive #if would swallow a file that a later include needs.
// The unused ones cost nothing after dead-code elimination.
#include "trim/classify_kd.glsl"
#include "trim/classify_double_binary.glsl"
#include "trim/classify_curve_list.glsl"
#if SC_TRIM_METHOD == 0
#define SC_TRIM_CLASSIFY sc_trim_kd_classify
#elif SC_TRIM_METHOD == 1
#define SC_TRIM_CLASSIFY sc_trim_double_binary_classify
#else
#define SC_TRIM_CLASSIFY sc_trim_curve_list_classify
#endif
#include "trim/coverage.glsl"
#include "surface/silhouette.glsl"
#include "common/bezier.glsl"
#include "surface/contour.glsl"

layout(std430, binding = SC_SURFACE_BINDING_TRIM_FACES) readonly buffer sc_trim_faces_buf { uint sc_trim_face_offset[]; };
layout(std430, binding = SC_SURFACE_BINDING_FACE_COLORS) readonly buffer sc_face_colors_buf {
    vec4 sc_face_color[]; // per face: (albedo, alpha), (roughness, metalness, 0, 0) — per-face materials
};
uniform sampler2D u_coverage_table;
uniform int u_object_id;
uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform vec2 u_viewport;

#include "surface/vertex.glsl"
in sc_surface_vertex vtx;

@material_uniforms@
@material_methods@

// Fraction of the pixel covered by the face's kept region; `search` false: the parity alone.
float trim_coverage(uint face_offset, vec2 p, mat2 J, bool search)
{
#if SC_AA_MODE == 2
    // Shader "MSAA" of Table 3.4: k x k classifications over the pixel footprint p + J * offset,
    // parity only (search radius 0: no boundary search, nothing uses it).
    float kept = 0.0;
    for (int j = 0; j < SC_AA_SAMPLES; ++j)
        for (int i = 0; i < SC_AA_SAMPLES; ++i) {
            vec2 o = (vec2(i, j) + 0.5) / float(SC_AA_SAMPLES) - 0.5;
            kept += SC_TRIM_CLASSIFY(face_offset, p + J * o, 0.0).inside ? 1.0 : 0.0;
        }
    return kept / float(SC_AA_SAMPLES * SC_AA_SAMPLES);
#elif SC_AA_MODE == 1
    // The boundary search reaches as far as a piece can still make the coverage fractional
    // (coverage.glsl, sc_trim_coverage_radius); beyond it the coverage is 0 or 1 anyway.
    sc_trim_hit hit = SC_TRIM_CLASSIFY(face_offset, p, search ? sc_trim_coverage_radius(J) : 0.0);
    return sc_trim_coverage(hit.inside, hit.has_boundary, hit.closest, hit.seg_start, hit.seg_end, J,
                            u_coverage_table);
#else
    // none / fxaa: the parity alone (search radius 0)
    return SC_TRIM_CLASSIFY(face_offset, p, 0.0).inside ? 1.0 : 0.0;
#endif
}

// Coverage of the pixel by the surface's own silhouette: a fragment of a triangle or fin along a
// contour edge (surface.geom.glsl) finds the exact contour on its patch (contour.glsl) and takes
// the box-filtered coverage of the contour's screen tangent at the foot of its pixel centre.
// Where that search fails (a pole's degenerate normals made the geometry stage see a contour
// edge that is none, or the contour runs into one) the pixel is treated as without silhouette
// AA: the triangle's own fragments are covered, the fin's are not. Fragments more than
// SC_SILHOUETTE_SEARCH_BAND pixels inside the triangle's contour edge are covered without a
// search: the edge is a chord of the contour, within a fraction of a pixel of it. Where it
// succeeds the shading normal n is made to point away from the covered side
// (sc_silhouette_outward): the sheet beyond the contour would be shaded as the inside; and a
// partially covered one is shaded with the mean cosine of its covered part
// (sc_silhouette_covered_cosine), not the grazing one at its centre.
#define SC_SILHOUETTE_SEARCH_BAND (SC_COVERAGE_D_MAX + 1.0)
float silhouette_coverage(inout vec3 n, inout float shade_cosine)
{
    const bool fin = (vtx.flags & SC_SILHOUETTE_FIN) != 0u;
    bool search = vtx.edge != vec3(0.0, 0.0, 1.0) && dot(vtx.edge.xy, gl_FragCoord.xy) + vtx.edge.z < SC_SILHOUETTE_SEARCH_BAND;
    float coverage = fin ? 0.0 : 1.0;
    // A GPU skips the search (~12 patch evaluations) where no fragment of a warp needs it.
    // llvmpipe does not: it runs this body masked for every SIMD group, as a 0-trip loop or an if
    // alike (measured: sphere top view, no fragment searching, 230 ms against 13-33 ms with the
    // search compiled out), so there every fragment of a patch in the fins' bins pays for it.
    for (int once = 0; once < (search ? 1 : 0); ++once) {
        sc_gpu_patch P = sc_patches[vtx.patch_index];
        vec2 st = (vtx.uv - P.domain.xz) / (P.domain.yw - P.domain.xz);
        sc_contour_view view = sc_contour_view(u_model_view, u_projection, u_viewport);
        vec3 line = vtx.edge;
        float fold_rate;
        if (sc_contour_line(P.info.x, int(P.info.y & 0xffffu), int(P.info.y >> 16), view, st, gl_FragCoord.xy, line,
                            fold_rate)) {
            coverage = sc_silhouette_coverage(line, gl_FragCoord.xy, u_coverage_table);
            n = sc_silhouette_outward(n, line, vec2(u_projection[0][0], u_projection[1][1]) * u_viewport);
            shade_cosine = coverage < 1.0 ? sc_silhouette_covered_cosine(fold_rate, coverage) : shade_cosine;
        }
    }
    return coverage;
}

void main()
{
    float coverage = 1.0, shade_cosine = SC_SILHOUETTE_MIN_COSINE;
    // Derivatives outside any branch: they need uniform control flow.
    mat2 J = mat2(dFdx(vtx.uv), dFdy(vtx.uv)); // eq. 3.3
    vec3 n = sc_silhouette_orient(vtx.normal, vtx.position, cross(dFdx(vtx.position), dFdy(vtx.position)));
#if SC_AA_MODE == 1
    coverage = silhouette_coverage(n, shade_cosine);
#endif
    const float contour_coverage = coverage;
#if SC_TRIMMED
    // Independent edges: the product. In the silhouette's band (coverage < 1: the fins and the
    // pixels inside the contour edge) the surface is seen at a grazing angle, where J and with it
    // the boundary search's radius grow without bound and the search visits most of the face's
    // curve sets; there the trim edge keeps its parity (issue #13 §2: on corpus hammer.iges at
    // 128² this search was half of coverage AA's fragment time).
    coverage *= trim_coverage(sc_trim_face_offset[vtx.face], vtx.uv, J, coverage >= 1.0);
#endif
    if (coverage <= 0.0)
        discard;
    sc_position = vtx.position;
    sc_normal = sc_silhouette_shading_normal(n, vtx.position, shade_cosine);
    sc_uv = vtx.uv;
    sc_face_id = int(vtx.face);
    sc_object_id = u_object_id;
    const int face = 2 * int(vtx.face);
    const vec4 face_albedo = sc_face_color[face], face_material = sc_face_color[face + 1];
    sc_albedo = face_albedo.rgb;
    sc_roughness = face_material.x;
    sc_metalness = face_material.y;
    // Coverage within float noise of 1 counts as fully covered, so interior fragments keep the
    // G-buffer path (and early depth) instead of filling the A-buffer.
    sc_alpha = (coverage >= 0.999 ? 1.0 : coverage) * face_albedo.a;
    sc_contour_coverage = contour_coverage < 0.999;
    sc_pixel = gl_FragCoord.xy;
    sc_back_facing = dot(vtx.normal, vtx.position) > 0.0;
    @invoke_material@
    submit_fragment();
}
