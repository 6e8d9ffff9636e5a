// Output of the isosurface renderer through the shared seam, for both backends: pass 3
// (pass3_raycast.comp.glsl) and the C backend's upload (iso_cpu_write.comp.glsl). The opaque hit
// goes into the G-buffer channels (images, layout of src/render/gbuffer.h) unless earlier
// geometry is nearer; semi-transparent hits in front of both go into the A-buffer
// (common/abuffer.glsl). Each hit goes through the shared shader interface first: the object's
// material (thesis §5.5.1) sees it as a fragment — eye-space position, normal, the transfer
// function's colour as albedo, opacity — and may change any of it or discard it; where the
// material makes the opaque hit transparent it goes into the A-buffer (what lies behind it
// stays unseen: the ray stopped there), where it makes a transparent hit opaque it goes into the
// G-buffer. Host side: src/render/volume/iso_renderer.c.

layout(r32f, binding = 0) uniform image2D gb_depth;
layout(rgba16f, binding = 1) uniform image2D gb_normal;
layout(rgba8, binding = 2) uniform image2D gb_albedo;
layout(rg8, binding = 3) uniform image2D gb_material;
layout(rg32i, binding = 4) uniform iimage2D gb_ids;
layout(rg32f, binding = 5) uniform image2D gb_uv;

uniform float u_roughness, u_metalness;
uniform int u_object_id;
uniform vec2 u_eye_per_depth; // eye-space x, y at the image corner (1, 1) in NDC: per unit of depth,
uniform int u_eye_orthographic; // or, when this is 1, at every depth

#include "common/material_interface.glsl"
#include "common/interface_record.glsl"
@material_uniforms@
@material_methods@

// A simple built-in transfer function: blue - cyan - green - yellow - red over s in [0, 1]
// (s: the value's position in the transfer range, iso_cpu.c colour_of / pass 3 colour_of).
vec3 iso_transfer(float s)
{
    vec3 c0 = vec3(0.05, 0.15, 0.85), c1 = vec3(0.0, 0.7, 0.85), c2 = vec3(0.1, 0.75, 0.15), c3 = vec3(0.95, 0.85, 0.05),
         c4 = vec3(0.85, 0.1, 0.05);
    float x = s * 4.0;
    if (x < 1.0)
        return mix(c0, c1, x);
    if (x < 2.0)
        return mix(c1, c2, x - 1.0);
    if (x < 3.0)
        return mix(c2, c3, x - 2.0);
    return mix(c3, c4, min(x - 3.0, 1.0));
}

// Linear eye depth of what earlier renderers drew at px, 0 = nothing.
float iso_prior_depth(ivec2 px) { return imageLoad(gb_depth, px).x; }

// Fills the interface with a hit at pixel px and runs the material; false when it discarded it.
bool iso_shade(ivec2 px, float depth, vec3 normal, float colour, float alpha, int id, vec2 uv)
{
    sc_pixel = vec2(px) + 0.5;
    vec2 ndc = 2.0 * sc_pixel / sc_material_viewport - 1.0;
    sc_position = vec3(ndc * u_eye_per_depth * (u_eye_orthographic != 0 ? 1.0 : depth), -depth);
    sc_normal = normal;
    sc_albedo = iso_transfer(colour);
    sc_roughness = u_roughness;
    sc_metalness = u_metalness;
    sc_alpha = alpha;
    sc_object_id = u_object_id;
    sc_face_id = id;
    sc_uv = uv;
    sc_material_discarded = false;
    @invoke_material@
    return !sc_material_discarded;
}

// The shaded hit into the G-buffer if it is nearer than what is there, or into the A-buffer.
// SC_MATERIAL_SPECULATIVE 1, the opaque-speculative twin (src/render/frame.c): every hit goes
// to the G-buffer, one with alpha < 1 marked by albedo alpha 0 for the composite to count.
void iso_submit(ivec2 px)
{
    vec3 n = sc_normal; // as the ray caster oriented it (a material that changes it normalises it)
#if SC_MATERIAL_SPECULATIVE
    const float mark = sc_alpha < 1.0 ? 0.0 : 1.0;
#else
    const float mark = 1.0;
    if (sc_alpha < 1.0) {
        if (sc_alpha > 0.0)
            sc_abuffer_insert(px, sc_interface_record(n));
        return;
    }
#endif
    float prior = iso_prior_depth(px), depth = -sc_position.z;
    if (prior > 0.0 && !(depth < prior))
        return;
    imageStore(gb_depth, px, vec4(depth, 0.0, 0.0, 0.0));
    imageStore(gb_normal, px, vec4(n, 0.0));
    imageStore(gb_albedo, px, vec4(sc_albedo, mark));
    imageStore(gb_material, px, vec4(sc_roughness, sc_metalness, 0.0, 0.0));
    imageStore(gb_ids, px, ivec4(sc_object_id, sc_face_id, 0, 0));
    imageStore(gb_uv, px, vec4(sc_uv, 0.0, 0.0));
}

// The opaque hit (depth: linear eye depth; normal: eye space; id: cell or boundary face), if it
// is nearer than what is there.
void iso_write_opaque(ivec2 px, float prior, float depth, vec3 normal, float colour, int id, vec2 uv)
{
    if (prior > 0.0 && !(depth < prior))
        return;
    if (iso_shade(px, depth, normal, colour, 1.0, id, uv))
        iso_submit(px);
}

// A semi-transparent hit; the caller stops at the first one behind `front` (the opaque hit or
// earlier geometry).
void iso_write_transparent(ivec2 px, float depth, vec3 normal, float colour, float alpha, int id, vec2 uv)
{
    if (iso_shade(px, depth, normal, colour, alpha, id, uv))
        iso_submit(px);
}
