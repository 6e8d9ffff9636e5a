#version 450 core
// Light-culling pass (thesis §5.5.3, Fig. 5.7c): a proxy fragment sets its light's bit in the
// tile's word of layer light / 32.
layout(std430, binding = 16) buffer sc_light_grid_buffer
{
    uint sc_light_grid[];
};
uniform ivec3 sc_light_grid_size; // tiles in x, in y, layers
flat in int sc_light_index;

void main()
{
    ivec2 tile = ivec2(gl_FragCoord.xy);
    int word = ((sc_light_index >> 5) * sc_light_grid_size.y + tile.y) * sc_light_grid_size.x + tile.x;
    atomicOr(sc_light_grid[word], 1u << uint(sc_light_index & 31));
}
