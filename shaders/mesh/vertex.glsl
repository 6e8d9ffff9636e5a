#version 450 core
// Triangle mesh, vertex stage: pulls corner gl_VertexID of a non-indexed draw of 3 n vertices.
#include "mesh/buffers.glsl"

uniform mat4 sc_projection;
out vec3 v_eye_position;

void main()
{
    v_eye_position = sc_mesh_eye_vertex(uint(gl_VertexID));
    gl_Position = sc_projection * vec4(v_eye_position, 1.0);
}
