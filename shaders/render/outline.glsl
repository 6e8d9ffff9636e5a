#version 450 core
// Outline post pass (thesis §5.5.5): a covered pixel is drawn in sc_outline_color when a
// 4-neighbour inside the image has another (object, face) and is background or at least as
// far — a one-pixel line on the nearer side of silhouettes and face borders. C reference:
// sc_outline_reference in src/render/outline.c.
layout(binding = 0) uniform sampler2D sc_source; // the composited image (sRGB-encoded)
layout(binding = 1) uniform sampler2D sc_gb_depth;
layout(binding = 2) uniform isampler2D sc_gb_ids; // object (-1: background), face
uniform vec3 sc_outline_color;                    // sRGB-encoded
layout(location = 0) out vec4 sc_color;

bool marks(ivec2 id, float depth, ivec2 q)
{
    if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, textureSize(sc_gb_ids, 0))))
        return false;
    ivec2 other = texelFetch(sc_gb_ids, q, 0).xy;
    if (other == id)
        return false;
    return other.x < 0 || texelFetch(sc_gb_depth, q, 0).x >= depth;
}

void main()
{
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 id = texelFetch(sc_gb_ids, p, 0).xy;
    sc_color = texelFetch(sc_source, p, 0);
    if (id.x < 0)
        return;
    float d = texelFetch(sc_gb_depth, p, 0).x;
    if (marks(id, d, p + ivec2(1, 0)) || marks(id, d, p - ivec2(1, 0)) || marks(id, d, p + ivec2(0, 1)) ||
        marks(id, d, p - ivec2(0, 1)))
        sc_color.rgb = sc_outline_color;
}
