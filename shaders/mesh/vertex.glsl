#version 450 core
// Triangle mesh, vertex stage: pulls corner gl_VertexID of a non-indexed draw of 3 n vertices.
#include "mesh/buffers.glsl"

uniform mat4 sc_mvp; // for positions relative to the mesh's origin, like sc_model_view
out vec3 v_eye_position;

void main()
{
    uint i = 3u * sc_indices[gl_VertexID];
    vec4 p = vec4(sc_positions[i], sc_positions[i + 1u], sc_positions[i + 2u], 1.0);
    v_eye_position = (sc_model_view * p).xyz;
    gl_Position = sc_mvp * p;
}
