#version 450
// Pass 1 (thesis §4.6.1.2), vertex stage: convex-hull proxy vertices with their parameter-space
// initial guess. The face id is an instanced attribute (divisor 1) selected by each indirect
// command's baseInstance, so one multi-draw renders any subset of faces.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_guess;
layout(location = 2) in uint a_face;
uniform mat4 u_model_view;
uniform mat4 u_mvp;
out float v_depth;
out vec3 v_guess;
flat out uint v_face;
void main()
{
    // Eye depth is affine in the vertex position, so perspective-correct interpolation returns
    // the exact eye depth of the hull plane along each pixel's ray.
    v_depth = -(u_model_view * vec4(a_position, 1.0)).z;
    v_guess = a_guess;
    v_face = a_face;
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
