#version 450
// Tessellation pass, control stage: the factors estimated per sub-patch (eq. 3.8) become the
// inner levels; the outer levels use the same values so that the sub-patches of one patch meet
// without T-junctions (they share tess_u/tess_v by construction).
layout(vertices = 1) out;

#include "surface/patch.glsl"

layout(std430, binding = SC_SURFACE_BINDING_SUBPATCHES) readonly buffer sc_sub_buf { sc_subpatch sc_subs[]; };

flat in uint v_sub[];
flat out uint c_sub[];

void main()
{
    c_sub[gl_InvocationID] = v_sub[0];
    sc_subpatch s = sc_subs[v_sub[0]];
    gl_TessLevelInner[0] = s.tess_u;
    gl_TessLevelInner[1] = s.tess_v;
    gl_TessLevelOuter[0] = s.tess_v; // edge u = 0, runs along v
    gl_TessLevelOuter[1] = s.tess_u; // edge v = 0
    gl_TessLevelOuter[2] = s.tess_v; // edge u = 1
    gl_TessLevelOuter[3] = s.tess_u; // edge v = 1
}
