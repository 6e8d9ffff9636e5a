#version 450
// Tessellation pass, evaluation stage: Horner evaluation of the rational Bézier patch with both
// partial derivatives (§2.1.4.2) at the sub-patch's domain point; passes the face-domain (u,v)
// on for per-fragment trimming; then the material's displacement stage (thesis §5.5.1.1).
layout(quads, equal_spacing, ccw) in;

#include "surface/patch.glsl"
#include "common/bezier.glsl"

layout(std430, binding = SC_SURFACE_BINDING_SUBPATCHES) readonly buffer sc_sub_buf { sc_subpatch sc_subs[]; };

uniform mat4 u_mvp;
uniform mat4 u_model_view;
uniform mat4 u_projection;

flat in uint c_sub[];
#include "surface/vertex.glsl"
out sc_surface_vertex vtx;

#include "common/vertex_interface.glsl"
@material_uniforms@
@material_displacement@

void main()
{
    sc_subpatch s = sc_subs[c_sub[0]];
    sc_gpu_patch P = sc_patches[s.patch_index];
    vec2 st = vec2(mix(s.s0, s.s1, gl_TessCoord.x), mix(s.t0, s.t1, gl_TessCoord.y));
    int du = int(P.info.y & 0xffffu), dv = int(P.info.y >> 16);
    vec3 ds_du, ds_dv;
    vec3 x = sc_bezier_surface_eval(P.info.x, du, dv, st, ds_du, ds_dv);
    vec3 n = cross(ds_du, ds_dv);
    if ((P.info.w & 1u) != 0u)
        n = -n;
    gl_Position = u_mvp * vec4(x, 1.0);
    vtx.position = (u_model_view * vec4(x, 1.0)).xyz;
    vtx.normal = mat3(u_model_view) * n;
    vtx.uv = vec2(mix(P.domain.x, P.domain.y, st.x), mix(P.domain.z, P.domain.w, st.y));
    vtx.face = P.info.z;
    vtx.patch_index = s.patch_index;
    vtx.flags = P.info.w;
    vtx.edge = vec3(0.0, 0.0, 1.0); // no silhouette edge (surface.geom.glsl sets them)
#if SC_MATERIAL_DISPLACEMENT
    sc_position = vtx.position, sc_normal = vtx.normal, sc_uv = vtx.uv;
    @invoke_displacement@
    vtx.position = sc_position, vtx.normal = sc_normal; // uv stays the trim domain's
    gl_Position = u_projection * vec4(sc_position, 1.0);
#endif
}
