// Tessellation pass, vertex stage: one vertex per sub-patch (GL_PATCHES with 1 vertex); the
// sub-patch index is all the later stages need.
#version 450
flat out uint v_sub;
void main()
{
    v_sub = uint(gl_VertexID);
}
