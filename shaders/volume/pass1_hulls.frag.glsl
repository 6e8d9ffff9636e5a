#version 450
// Pass 1 (thesis §4.6.1.2), fragment stage: no intersection here, only an entry per fragment of
// both front and back faces (depth test off); the pair bounds the face's hits along the ray.
#include "volume/interval_list.glsl"
in float v_depth;
in vec3 v_guess;
flat in uint v_face;
void main()
{
    ilist_append(uvec2(gl_FragCoord.xy), v_depth, v_face, !gl_FrontFacing, v_guess);
}
