#version 450 core
// Triangle mesh, vertex stage: pulls corner gl_VertexID of a non-indexed draw of 3 n vertices,
// then runs the material's displacement stage (thesis §5.5.1.1) on the eye-space vertex.
#include "mesh/buffers.glsl"

uniform mat4 sc_mvp; // for positions relative to the mesh's origin, like sc_model_view
uniform mat4 sc_projection;
out vec3 v_eye_position;
out vec3 v_eye_normal; // the file's vertex normal in eye space (SC_MESH_HAS_NORMALS)
out vec2 v_uv;

#include "common/vertex_interface.glsl"

@material_uniforms@
@material_displacement@

void main()
{
    uint i = 3u * sc_indices[gl_VertexID];
    vec4 p = vec4(sc_positions[i], sc_positions[i + 1u], sc_positions[i + 2u], 1.0);
    sc_position = (sc_model_view * p).xyz;
#if SC_MESH_HAS_NORMALS
    // The model-view matrix is a rigid camera transform, so its 3x3 part maps normals.
    sc_normal = mat3(sc_model_view) * vec3(sc_vertex_normals[i], sc_vertex_normals[i + 1u], sc_vertex_normals[i + 2u]);
#else
    sc_normal = vec3(0.0);
#endif
#if SC_MESH_HAS_UVS
    uint j = 2u * sc_indices[gl_VertexID];
    sc_uv = vec2(sc_vertex_uvs[j], sc_vertex_uvs[j + 1u]);
#else
    sc_uv = vec2(0.0);
#endif
#if SC_MATERIAL_DISPLACEMENT
    @invoke_displacement@
    gl_Position = sc_projection * vec4(sc_position, 1.0);
#else
    gl_Position = sc_mvp * p; // one product with the double-precision composed matrix: exact as before
#endif
    v_eye_position = sc_position;
    v_eye_normal = sc_normal;
    v_uv = sc_uv;
}
