#version 450
// Surface-estimation quadtree of the depth buffer (thesis §6.5.1), GLSL mirror of
// src/render/warp/connectedness.c (u_stage 0: level 0, the collinearity tests of eq. 6.1-6.2 and
// the 8 connectedness bits) and quadtree_reduce.c with quadtree_didyk.c / cross_kernel.c
// (u_stage 1: one level up with the rule of u_reduction). Same names, same order of float
// operations, so that the trees agree bit for bit with the C reference.
layout(local_size_x = 8, local_size_y = 8) in;

#include "warp/warp_node.glsl"

layout(std430, binding = 13) readonly buffer w_buf
{
    float w[];
};
layout(std430, binding = 14) buffer node_buf
{
    warp_node nodes[];
};

uniform int u_stage;
uniform ivec2 u_size; // image
uniform float u_k, u_eps, u_didyk_range;
uniform int u_reduction; // 0 partial cross, 1 cross, 2 Didyk
uniform int u_child_level;
uniform ivec2 u_child_dims, u_parent_dims;
uniform int u_child_offset, u_parent_offset;

const uint LEFT = 0u, RIGHT = 1u, UP = 2u, DOWN = 3u, UP_LEFT = 4u, UP_RIGHT = 5u, DOWN_LEFT = 6u,
           DOWN_RIGHT = 7u;
const uint SURFACE = 256u, CROSS_OK = 512u;
const ivec2 k_dir[8] = ivec2[8](ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1), ivec2(-1, -1),
                                ivec2(1, -1), ivec2(-1, 1), ivec2(1, 1));

bool inside(ivec2 p)
{
    return p.x >= 0 && p.y >= 0 && p.x < u_size.x && p.y < u_size.y;
}

float w_px(ivec2 p)
{
    return w[p.y * u_size.x + p.x];
}

// w at p; outside the image the line through p - s and the pixel beyond it continued.
float w_at(ivec2 p, ivec2 s)
{
    if (inside(p))
        return w_px(p);
    float a = w_px(p - s);
    ivec2 b = p - 2 * s;
    if (!inside(b))
        return a;
    return 2.0 * a - w_px(b);
}

// eq. 6.1
float second_difference(float a, float b, float c)
{
    return abs((a - b) - (b - c));
}

// The link of one three-pixel line pair (no diagonal fallback); tested tells whether both
// lines were inside the image.
bool line_link(ivec2 p, uint d, out bool both_inside)
{
    ivec2 s = k_dir[d];
    both_inside = false;
    if (!inside(p + s))
        return false;
    float c = w_px(p), q = w_px(p + s);
    bool has_before = inside(p - s), has_beyond = inside(p + 2 * s);
    both_inside = has_before && has_beyond;
    if (has_before && u_k * second_difference(w_px(p - s), c, q) <= u_eps)
        return true;
    if (has_beyond && u_k * second_difference(c, q, w_px(p + 2 * s)) <= u_eps)
        return true;
    return false;
}

bool link(ivec2 p, uint d)
{
    bool both_inside;
    if (line_link(p, d, both_inside))
        return true;
    if (d < UP_LEFT || both_inside || !inside(p + k_dir[d]))
        return false;
    ivec2 s = k_dir[d];
    uint h = s.x < 0 ? LEFT : RIGHT, v = s.y < 0 ? UP : DOWN;
    bool unused;
    return (line_link(p, h, unused) && line_link(p + ivec2(s.x, 0), v, unused)) ||
           (line_link(p, v, unused) && line_link(p + ivec2(0, s.y), h, unused));
}

void connectedness(ivec2 p)
{
    float c = w_px(p);
    warp_node n;
    n.flags = SURFACE;
    n.error = 0.0;
    n.wmin = c;
    n.wmax = c;
    bool cross = true;
    for (uint d = RIGHT; d <= DOWN; d += 2u) {
        ivec2 s = k_dir[d];
        float f = second_difference(w_at(p - s, -s), c, w_at(p + s, s));
        if (u_k * f <= u_eps)
            n.error = max(n.error, f);
        else
            cross = false;
    }
    if (cross)
        n.flags |= CROSS_OK;
    for (uint d = 0u; d < 8u; ++d)
        if (link(p, d))
            n.flags |= 1u << d;
    nodes[p.y * u_size.x + p.x] = n;
}

bool has_bit(warp_node n, uint d)
{
    return ((n.flags >> d) & 1u) != 0u;
}

// sc_warp_merge_partial with present[] for the children that exist.
uint merge_partial(warp_node c[4], bool present[4])
{
    uint links = 0u;
    // the AND of a link bit over the present children of one side
    const ivec2 sides[4] = ivec2[4](ivec2(0, 2), ivec2(1, 3), ivec2(0, 1), ivec2(2, 3));
    for (uint d = 0u; d < 4u; ++d) {
        int a = sides[d].x, b = sides[d].y;
        if (!present[a] && !present[b])
            continue;
        if ((!present[a] || has_bit(c[a], d)) && (!present[b] || has_bit(c[b], d)))
            links |= 1u << d;
    }
    const uint corner_dir[4] = uint[4](UP_LEFT, UP_RIGHT, DOWN_LEFT, DOWN_RIGHT);
    for (int k = 0; k < 4; ++k)
        if (present[k])
            links |= c[k].flags & (1u << corner_dir[k]);
    for (int k = 0; k < 4; ++k)
        if (present[k] && (c[k].flags & SURFACE) == 0u)
            return links;
    // children linked both ways: (a, da, b, db)
    const ivec4 pairs[6] =
        ivec4[6](ivec4(0, RIGHT, 1, LEFT), ivec4(2, RIGHT, 3, LEFT), ivec4(0, DOWN, 2, UP),
                 ivec4(1, DOWN, 3, UP), ivec4(0, DOWN_RIGHT, 3, UP_LEFT), ivec4(1, DOWN_LEFT, 2, UP_RIGHT));
    for (int k = 0; k < 6; ++k) {
        ivec4 q = pairs[k];
        if (present[q.x] && present[q.z] && !(has_bit(c[q.x], uint(q.y)) && has_bit(c[q.z], uint(q.w))))
            return links;
    }
    return links | SURFACE;
}

void reduce(ivec2 p)
{
    warp_node c[4];
    bool present[4];
    warp_node n;
    n.flags = 0u;
    n.error = 0.0;
    n.wmin = 1.0 / 0.0;
    n.wmax = -1.0 / 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 q = 2 * p + ivec2(k & 1, k >> 1);
        present[k] = q.x < u_child_dims.x && q.y < u_child_dims.y;
        if (present[k]) {
            c[k] = nodes[u_child_offset + q.y * u_child_dims.x + q.x];
            n.error = max(n.error, c[k].error);
            n.wmin = min(n.wmin, c[k].wmin);
            n.wmax = max(n.wmax, c[k].wmax);
        }
    }
    if (u_reduction == 2)
        n.flags = u_k * (n.wmax - n.wmin) <= u_didyk_range ? SURFACE : 0u;
    else if (u_reduction == 1) {
        uint need = u_child_level == 0 ? CROSS_OK : SURFACE;
        n.flags = SURFACE;
        for (int k = 0; k < 4; ++k)
            if (present[k] && (c[k].flags & need) == 0u)
                n.flags = 0u;
    } else
        n.flags = merge_partial(c, present);
    nodes[u_parent_offset + p.y * u_parent_dims.x + p.x] = n;
}

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (u_stage == 0) {
        if (inside(p))
            connectedness(p);
    } else if (p.x < u_parent_dims.x && p.y < u_parent_dims.y)
        reduce(p);
}
