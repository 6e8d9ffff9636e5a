#version 450
// Tessellation pass, vertex stage: one vertex per sub-patch (GL_PATCHES with 1 vertex); the
// sub-patch index is all the later stages need.
flat out uint v_sub;
void main()
{
    v_sub = uint(gl_VertexID);
}
