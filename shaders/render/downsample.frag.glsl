#version 450 core
// Whole-image supersampling resolve: the mean, in linear light, of the u_k x u_k samples of the
// sRGB-encoded source that this pixel covers. C reference: sc_image_downsample_rgba8
// (src/render/image_metrics.c).
#include "common/shading.glsl"

layout(binding = 0) uniform sampler2D sc_source; // sRGB-encoded colour at u_k x this size
uniform int u_k;
layout(location = 0) out vec4 sc_color;

vec3 srgb_decode(vec3 c)
{
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

void main()
{
    ivec2 base = ivec2(gl_FragCoord.xy) * u_k;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < u_k; ++j)
        for (int i = 0; i < u_k; ++i)
            sum += srgb_decode(texelFetch(sc_source, base + ivec2(i, j), 0).rgb);
    sc_color = vec4(sc_srgb_encode(sum / float(u_k * u_k)), 1.0);
}
