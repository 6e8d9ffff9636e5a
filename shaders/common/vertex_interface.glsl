// What a material's displacement stage (thesis §5.5.1.1) may read and move, in the vertex-level
// stage of a renderer (mesh/vertex.glsl, surface/surface.tese.glsl): the eye-space position and
// normal and the texture / surface coordinates.
vec3 sc_position, sc_normal;
vec2 sc_uv;
