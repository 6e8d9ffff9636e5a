// The shared shader interface (thesis §5.5.1.2, Figs. 5.5 and 5.6): every renderer's fragment
// stage fills these variables, material code (spliced in at the placeholders) may change them, and
// submit_fragment() routes the result — opaque fragments to the G-buffer outputs (layout in
// src/render/gbuffer.h), transparent or partially covered ones (sc_alpha < 1) to the A-buffer
// (Fig. 5.6: unless an early-terminating A-buffer finds the pixel saturated in front of them —
// then they too go to the G-buffer).
//
// SC_MATERIAL_TRANSPARENT 0 compiles the A-buffer path out: materials that never change alpha
// keep early depth testing and pay nothing for transparency.

#ifndef SC_MATERIAL_TRANSPARENT
#define SC_MATERIAL_TRANSPARENT 1
#endif
// SC_MATERIAL_DISCARDS 0: the material never discards, so the shader keeps no discard for it.
#ifndef SC_MATERIAL_DISCARDS
#define SC_MATERIAL_DISCARDS 1
#endif
// SC_MATERIAL_SPECULATIVE 1 (with SC_MATERIAL_TRANSPARENT 1): the opaque-speculative twin of a
// program whose material may write alpha (src/render/frame.c). SSBO writes in a fragment shader
// turn early depth testing off even when never executed (thesis §5.5.2), and the thesis's own
// remedy, discarding against the bound depth, still runs every hidden fragment's shader. The twin
// has no SSBO access at all, so the driver keeps its early depth test (with a late depth write
// where the renderer or material discards, e.g. NURBS trimming): it writes every fragment to
// the G-buffer and marks one with alpha < 1 by albedo alpha 0. The composite counts marked
// visible surfaces (render/composite.glsl); a frame with any is drawn again at once with the
// A-buffer path, so no image ever shows the speculation.
#ifndef SC_MATERIAL_SPECULATIVE
#define SC_MATERIAL_SPECULATIVE 0
#endif
// SC_RENDERER_DISCARDS 1 (set by the including stage, e.g. the NURBS renderer's trimming): the
// renderer's own code may discard. Where neither it nor the material does, the twin also says
// early_fragment_tests outright (without it, llvmpipe's geometry pass of the opaque hairball
// ran 15-90 % slower in this session's loaded runs: the inferred early test is not guaranteed).
#ifndef SC_RENDERER_DISCARDS
#define SC_RENDERER_DISCARDS 0
#endif
#if SC_MATERIAL_SPECULATIVE && !SC_MATERIAL_DISCARDS && !SC_RENDERER_DISCARDS
layout(early_fragment_tests) in;
#endif

#include "common/material_interface.glsl"

layout(location = 0) out float sc_out_depth;
layout(location = 1) out vec4 sc_out_normal;
layout(location = 2) out vec4 sc_out_albedo;
layout(location = 3) out vec2 sc_out_material;
layout(location = 4) out ivec2 sc_out_ids;
layout(location = 5) out vec2 sc_out_uv;

#if SC_MATERIAL_TRANSPARENT && !SC_MATERIAL_SPECULATIVE
#include "common/abuffer.glsl"
#include "common/interface_record.glsl"
#endif

void submit_fragment()
{
#if SC_MATERIAL_DISCARDS
    if (sc_material_discarded)
        discard;
#endif
    vec3 n = normalize(sc_normal);
    if (dot(n, sc_position) > 0.0)
        n = -n; // two-sided: CAD and mesh data rarely agree on orientation
#if SC_MATERIAL_TRANSPARENT && !SC_MATERIAL_SPECULATIVE
    if (sc_alpha < 1.0) {
        if (sc_alpha > 0.0) {
            sc_fragment_record rec = sc_interface_record(n);
            // Fig. 5.6: a fragment the saturated pixel rejects is written to the G-buffer as
            // opaque; the compositor ends the pixel with it.
            if (sc_abuffer_insert(ivec2(gl_FragCoord.xy), rec))
                discard;
        } else {
            discard;
        }
    }
#if SC_ABUFFER_EARLY_TERMINATION
    else {
        // Opaque: transparent fragments behind it need not be inserted (manual Z-culling).
        sc_abuffer_cull_behind(sc_abuffer_pixel(ivec2(gl_FragCoord.xy)), -sc_position.z);
    }
#endif
#endif
    sc_out_depth = -sc_position.z;
    sc_out_normal = vec4(n, 0.0);
#if SC_MATERIAL_SPECULATIVE
    sc_out_albedo = vec4(sc_albedo, sc_alpha < 1.0 ? 0.0 : 1.0);
#else
    sc_out_albedo = vec4(sc_albedo, 1.0);
#endif
    sc_out_material = vec2(sc_roughness, sc_metalness);
    sc_out_ids = ivec2(sc_object_id, sc_face_id);
    sc_out_uv = sc_uv;
}
