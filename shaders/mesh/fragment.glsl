#version 450 core
// Triangle mesh, fragment stage, on the shared shader interface (thesis Fig. 5.5): map the
// rasterisation output, apply the material, submit. The normal is the file's interpolated vertex
// normal where the mesh has them, else the exact face normal of triangle gl_PrimitiveID. With a
// displacement stage the face normal comes from the interpolated (displaced) positions.
#include "common/fragment_interface.glsl"
#include "mesh/buffers.glsl"

uniform int sc_mesh_object_id;
in vec3 v_eye_position;
in vec3 v_eye_normal;
in vec2 v_uv;

@material_uniforms@
@material_methods@

void main()
{
#if SC_MATERIAL_DISPLACEMENT
    vec3 n = cross(dFdx(v_eye_position), dFdy(v_eye_position));
#else
    uint t = uint(gl_PrimitiveID);
    vec3 a = sc_mesh_eye_vertex(3u * t), b = sc_mesh_eye_vertex(3u * t + 1u), c = sc_mesh_eye_vertex(3u * t + 2u);
    vec3 n = cross(b - a, c - a);
#endif
    sc_position = v_eye_position;
    sc_normal = dot(n, n) > 0.0 ? n : vec3(0.0, 0.0, 1.0); // degenerate: face the viewer
#if SC_MESH_HAS_NORMALS
    if (dot(v_eye_normal, v_eye_normal) > 0.0)
        sc_normal = v_eye_normal;
#endif
    sc_uv = v_uv;
    sc_object_id = sc_mesh_object_id;
    sc_face_id = gl_PrimitiveID;
    sc_pixel = gl_FragCoord.xy;
    sc_back_facing = !gl_FrontFacing;
    @invoke_material@
    submit_fragment();
}
