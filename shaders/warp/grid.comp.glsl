#version 450
// The adaptive warp grid by iterative refinement (thesis §6.5.1.4), GLSL mirror of
// src/render/warp/warp_grid.c: one dispatch per level from the 32x32 tiles (level 5) down, one
// thread per node of the level's work list. A node that passes (a SURFACE whose bending is within
// the tolerance) becomes a cell; else its children do where they are pixels, or join the next
// level's work list — with the irregular grid (§6.5.1.3, Fig. 6.6) after the 2:1 pairs of
// children that pass became cells. Same float expressions as the C, so the cell sets agree
// exactly; only their order differs (breadth first here, depth first in the C).
layout(local_size_x = 64) in;

#include "warp/warp_node.glsl"

layout(std430, binding = 14) readonly buffer node_buf
{
    warp_node nodes[];
};
// Work lists, level l's at the pyramid's offset of level l: x | y << 16.
layout(std430, binding = 15) buffer list_buf
{
    uint list[];
};
// [0] cells emitted, [1 + l] entries of level l's work list.
layout(std430, binding = 16) buffer count_buf
{
    uint counts[];
};
layout(std430, binding = 17) writeonly buffer cell_buf
{
    ivec4 cells[]; // x, y, w, h in pixels
};

uniform ivec2 u_size;
uniform ivec2 u_dims[6];
uniform int u_offset[6];
uniform int u_level;
uniform float u_k, u_tolerance;
uniform bool u_didyk, u_irregular;

const uint LEFT = 0u, RIGHT = 1u, UP = 2u, DOWN = 3u, SURFACE = 256u;
const int TL = 0, TR = 1, BL = 2, BR = 3, TILE_LEVEL = 5;

bool passes(uint flags, float error, float w, float h)
{
    return (flags & SURFACE) != 0u && (u_didyk || u_k * error * (w * w + h * h) / 8.0 <= u_tolerance);
}

// The cell of nx x ny nodes of `level` from node (x, y), clipped to the image.
void emit(int level, ivec2 p, int nx, int ny)
{
    int x0 = p.x << level, y0 = p.y << level;
    int w = nx << level, h = ny << level;
    w = x0 + w > u_size.x ? u_size.x - x0 : w;
    h = y0 + h > u_size.y ? u_size.y - y0 : h;
    cells[atomicAdd(counts[0], 1u)] = ivec4(x0, y0, w, h);
}

// A child that did not merge: a pixel is a cell, a larger node the next iteration's work.
void refine(int level, ivec2 p)
{
    if (level == 0)
        emit(0, p, 1, 1);
    else
        list[u_offset[level] + int(atomicAdd(counts[1 + level], 1u))] = uint(p.x) | uint(p.y) << 16;
}

warp_node c[4];
bool present[4];

bool pair_passes(int level, int ka, int kb, uint da, uint db)
{
    if (!present[ka] || !present[kb])
        return false;
    float s = float(1 << level);
    float e = c[ka].error > c[kb].error ? c[ka].error : c[kb].error;
    return ((c[ka].flags >> da) & (c[kb].flags >> db) & 1u) != 0u &&
           passes(c[ka].flags & c[kb].flags, e, 2.0 * s, s);
}

void main()
{
    int i = int(gl_GlobalInvocationID.x), l = u_level;
    ivec2 p;
    if (l == TILE_LEVEL) {
        if (i >= u_dims[l].x * u_dims[l].y)
            return;
        p = ivec2(i % u_dims[l].x, i / u_dims[l].x);
    } else {
        if (i >= int(counts[1 + l]))
            return;
        uint e = list[u_offset[l] + i];
        p = ivec2(int(e & 0xffffu), int(e >> 16));
    }
    warp_node n = nodes[u_offset[l] + p.y * u_dims[l].x + p.x];
    float s = float(1 << l);
    if (l == 0 || passes(n.flags, n.error, s, s)) {
        emit(l, p, 1, 1);
        return;
    }
    int cl = l - 1;
    ivec2 cc[4];
    for (int k = 0; k < 4; ++k) {
        cc[k] = 2 * p + ivec2(k & 1, k >> 1);
        present[k] = cc[k].x < u_dims[cl].x && cc[k].y < u_dims[cl].y;
        if (present[k])
            c[k] = nodes[u_offset[cl] + cc[k].y * u_dims[cl].x + cc[k].x];
    }
    if (u_irregular) {
        bool top = pair_passes(cl, TL, TR, RIGHT, LEFT), bottom = pair_passes(cl, BL, BR, RIGHT, LEFT);
        bool left = pair_passes(cl, TL, BL, DOWN, UP), right = pair_passes(cl, TR, BR, DOWN, UP);
        int rows = int(top) + int(bottom), cols = int(left) + int(right);
        if (rows >= cols && rows > 0) {
            for (int r = 0; r < 2; ++r)
                if (r == 1 ? bottom : top)
                    emit(cl, 2 * p + ivec2(0, r), 2, 1);
                else
                    for (int k = 2 * r; k < 2 * r + 2; ++k)
                        if (present[k])
                            refine(cl, cc[k]);
            return;
        }
        if (cols > 0) {
            for (int q = 0; q < 2; ++q)
                if (q == 1 ? right : left)
                    emit(cl, 2 * p + ivec2(q, 0), 1, 2);
                else
                    for (int k = q; k < 4; k += 2)
                        if (present[k])
                            refine(cl, cc[k]);
            return;
        }
    }
    for (int k = 0; k < 4; ++k)
        if (present[k])
            refine(cl, cc[k]);
}
