#version 450 core
// Light-culling pass (thesis §5.5.3, Fig. 5.7a): six vertices per visible light draw its proxy,
// the rectangle bounding its volume's projection in grid units
// (src/render/light/light_grid_reference.c), grown by sc_light_dilation, into a viewport of one
// pixel per tile.
layout(std430, binding = 17) readonly buffer sc_light_proxy_buffer
{
    vec4 sc_light_proxies[]; // x0, y0, x1, y1
};
uniform vec2 sc_light_grid_extent; // the viewport in grid units (tiles in x, in y)
uniform float sc_light_dilation;
flat out int sc_light_index;

void main()
{
    const vec2 corners[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
    int light = gl_VertexID / 6;
    vec4 r = sc_light_proxies[light];
    vec2 g = mix(r.xy - sc_light_dilation, r.zw + sc_light_dilation, corners[gl_VertexID % 6]);
    gl_Position = vec4(2.0 * g / sc_light_grid_extent - 1.0, 0.0, 1.0);
    sc_light_index = light;
}
