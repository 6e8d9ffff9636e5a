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
// SC_MATERIAL_SPECULATIVE 1 (with SC_MATERIAL_TRANSPARENT 1, SC_MATERIAL_DISCARDS 0 and a
// renderer that never discards): the opaque-speculative twin of a program whose material may
// write alpha (src/render/frame.c). SSBO writes in a fragment shader turn early depth testing
// off even when never executed (thesis §5.5.2), and the thesis's own remedy, discarding against
// the bound depth, still runs every hidden fragment's shader. This twin keeps early depth tests
// (legal: it never discards, so a fragment that passes is a fragment that is written) and
// writes every fragment to the G-buffer; one with alpha < 1 is only counted, after which the
// frame is drawn again with the A-buffer path, so no image ever shows the speculation.
#ifndef SC_MATERIAL_SPECULATIVE
#define SC_MATERIAL_SPECULATIVE 0
#endif
#if SC_MATERIAL_SPECULATIVE
layout(early_fragment_tests) in;
#endif

#include "common/material_interface.glsl"

layout(location = 0) out float sc_out_depth;
layout(location = 1) out vec4 sc_out_normal;
layout(location = 2) out vec4 sc_out_albedo;
layout(location = 3) out vec2 sc_out_material;
layout(location = 4) out ivec2 sc_out_ids;
layout(location = 5) out vec2 sc_out_uv;

#if SC_MATERIAL_TRANSPARENT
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
#if SC_MATERIAL_SPECULATIVE
    if (sc_alpha < 1.0)
        atomicAdd(sc_speculation_missed, 1u);
#elif SC_MATERIAL_TRANSPARENT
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
    sc_out_albedo = vec4(sc_albedo, 1.0);
    sc_out_material = vec2(sc_roughness, sc_metalness);
    sc_out_ids = ivec2(sc_object_id, sc_face_id);
    sc_out_uv = sc_uv;
}
