#version 450 core
// One triangle covering the viewport (no vertex buffer: drawn with glDrawArrays(GL_TRIANGLES, 0, 3)).
void main()
{
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
