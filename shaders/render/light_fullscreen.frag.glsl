#version 450 core
// Light-culling pass, full-screen fallback (thesis Fig. 5.8d): one fragment per tile tests every
// visible light's proxy rectangle (grid units) against the tile [x, x + 1] x [y, y + 1], closed,
// as the C reference does (src/render/light/light_grid_reference.c), and writes the tile's words.
layout(std430, binding = 16) buffer sc_light_grid_buffer
{
    uint sc_light_grid[];
};
layout(std430, binding = 17) readonly buffer sc_light_proxy_buffer
{
    vec4 sc_light_proxies[];
};
uniform ivec3 sc_light_grid_size;
uniform int sc_light_count;

void main()
{
    ivec2 tile = ivec2(gl_FragCoord.xy);
    vec2 lo = vec2(tile), hi = lo + 1.0;
    for (int layer = 0; layer < sc_light_grid_size.z; ++layer) {
        uint bits = 0u;
        int n = min(32, sc_light_count - 32 * layer);
        for (int b = 0; b < n; ++b) {
            vec4 r = sc_light_proxies[32 * layer + b];
            if (r.x <= hi.x && r.z >= lo.x && r.y <= hi.y && r.w >= lo.y)
                bits |= 1u << uint(b);
        }
        sc_light_grid[(layer * sc_light_grid_size.y + tile.y) * sc_light_grid_size.x + tile.x] = bits;
    }
}
