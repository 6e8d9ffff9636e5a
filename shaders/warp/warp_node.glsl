// One surface-estimation quadtree node, the std430 mirror of sc_warp_node
// (src/render/warp/warp_quadtree.h): quadtree.comp.glsl writes them, grid.comp.glsl reads them.
#ifndef SC_WARP_NODE_GLSL
#define SC_WARP_NODE_GLSL
struct warp_node {
    uint flags;
    float error;
    float wmin, wmax;
};
#endif
