#version 450
// A-buffer ray casting into a warped view (thesis §6.5.2, §6.6.3), GLSL mirror of
// src/render/warp/minmax_tree.c (u_stage 0: per pixel the min / max w of its fragments' boxes;
// u_stage 1: one level up, min / max of the four children) and abuffer_raycast.c (u_stage 2: per
// target pixel the stackless min-max quadtree traversal after Tevs et al., boxes blended front
// to back over the warped opaque layer). Same names, same order of float operations as the C.
layout(local_size_x = 8, local_size_y = 8) in;

struct warp_fragment {
    float w, extent, r, g, b, alpha;
};

layout(std430, binding = 13) readonly buffer first_buf
{
    uint first[];
};
layout(std430, binding = 14) readonly buffer frag_buf
{
    warp_fragment frags[];
};
layout(std430, binding = 15) buffer range_buf
{
    vec2 range[]; // lo, hi per node, level by level
};
layout(std430, binding = 16) buffer target_rgba_buf
{
    uint target_rgba[]; // sRGB RGBA8: in, the warped opaque layer; out, the composited pixel
};
layout(std430, binding = 17) readonly buffer target_w_buf
{
    float target_w[]; // warped opaque w, -1 = hole
};

const int TOP = 5; // SC_WARP_TILE_LEVEL
const float EMPTY_LO = 3.0e38;
const float MIN_TRANSMITTANCE = 1.0 / 1024.0;

uniform int u_stage;
uniform ivec2 u_size;   // source
uniform ivec2 u_target; // target
uniform int u_level;    // stage 1: the parent level
uniform int u_offset[TOP + 1];
uniform ivec2 u_dims[TOP + 1];
uniform float u_inv[16]; // target (px', py', 1, w') -> source, row-major
uniform float u_front;   // the largest hi of the top level
uniform int u_early_termination;
uniform float u_saturation;

vec2 node(int level, int x, int y)
{
    return range[u_offset[level] + y * u_dims[level].x + x];
}

void leaf_stage(ivec2 p)
{
    uint i0 = first[p.y * u_size.x + p.x], i1 = first[p.y * u_size.x + p.x + 1];
    float lo = EMPTY_LO, hi = -EMPTY_LO;
    for (uint i = i0; i < i1; ++i) {
        lo = min(lo, frags[i].w - frags[i].extent);
        hi = max(hi, frags[i].w + frags[i].extent);
    }
    range[p.y * u_size.x + p.x] = vec2(lo, hi);
}

void reduce_stage(ivec2 p)
{
    float lo = EMPTY_LO, hi = -EMPTY_LO;
    for (int c = 0; c < 4; ++c) {
        int cx = 2 * p.x + (c & 1), cy = 2 * p.y + (c >> 1);
        if (cx >= u_dims[u_level - 1].x || cy >= u_dims[u_level - 1].y)
            continue;
        vec2 r = node(u_level - 1, cx, cy);
        lo = min(lo, r.x), hi = max(hi, r.y);
    }
    range[u_offset[u_level] + p.y * u_dims[u_level].x + p.x] = vec2(lo, hi);
}

vec3 to_source(float x, float y, float w)
{
    float o[4];
    for (int r = 0; r < 4; ++r)
        o[r] = u_inv[4 * r] * x + u_inv[4 * r + 1] * y + u_inv[4 * r + 2] + u_inv[4 * r + 3] * w;
    return vec3(o[0] / o[2], o[1] / o[2], o[3] / o[2]);
}

void clip_axis(float p, float d, float lo, float hi, inout float s0, inout float s1)
{
    if (d == 0.0) {
        if (p < lo || p > hi)
            s1 = -1.0;
        return;
    }
    float a = (lo - p) / d, b = (hi - p) / d;
    if (a > b) {
        float s = a;
        a = b, b = s;
    }
    s0 = max(s0, a), s1 = min(s1, b);
}

vec3 acc = vec3(0.0);
float transmittance = 1.0;
bool saturated = false, done = false;

// sc_warp_blend_add of warp_fragments.c
void blend_add(vec3 rgb, float alpha)
{
    if (done)
        return;
    float a = saturated ? 1.0 : alpha;
    acc += transmittance * a * rgb;
    transmittance *= 1.0 - a;
    if (u_early_termination != 0) {
        saturated = 1.0 - transmittance >= u_saturation;
        done = !(transmittance > 0.0);
    } else {
        done = !(transmittance > MIN_TRANSMITTANCE);
    }
}

float srgb_decode(float c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

float srgb_encode(float c)
{
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

// blend_pixel of abuffer_raycast.c: the fragments of pixel p in front of we whose box (k = 1) or
// depth (k = 0) meets [lo, hi], front to back, skipping the surface hit last
void blend_pixel(uint p, float lo, float hi, float k, float we, inout float limit)
{
    for (uint i = first[p]; i < first[p + 1u] && !done; ++i) {
        warp_fragment g = frags[i];
        if (!(g.w > we) || g.w - k * g.extent > hi || g.w + k * g.extent < lo)
            continue;
        if (g.w + g.extent >= limit) {
            limit = min(limit, g.w - g.extent);
            continue;
        }
        blend_add(vec3(g.r, g.g, g.b), g.alpha);
        limit = g.w - g.extent;
    }
}

// blend_clamped of abuffer_raycast.c: the part of a ray outside the image meets the fragments of
// the border pixel nearest to (px, py)
void blend_clamped(float px, float py, float lo, float hi, float we, inout float limit)
{
    int x = clamp(int(floor(px)), 0, u_size.x - 1), y = clamp(int(floor(py)), 0, u_size.y - 1);
    blend_pixel(uint(y * u_size.x + x), lo, hi, 0.0, we, limit);
}

void raycast_stage(ivec2 px)
{
    uint i_px = uint(px.y * u_target.x + px.x);
    vec4 back8 = unpackUnorm4x8(target_rgba[i_px]);
    vec3 back = vec3(srgb_decode(back8.r), srgb_decode(back8.g), srgb_decode(back8.b));
    float we = max(target_w[i_px], 0.0);
    if (u_front > we) {
        vec3 p0 = to_source(float(px.x) + 0.5, float(px.y) + 0.5, u_front);
        vec3 p1 = to_source(float(px.x) + 0.5, float(px.y) + 0.5, we);
        float dx = p1.x - p0.x, dy = p1.y - p0.y, dw = p1.z - p0.z;
        float s0 = 0.0, s1 = 1.0;
        clip_axis(p0.x, dx, 0.0, float(u_size.x), s0, s1);
        clip_axis(p0.y, dy, 0.0, float(u_size.y), s0, s1);
        // outside the image: the border pixels' fragments (clamp to edge)
        s0 = min(max(s0, 0.0), 1.0);
        s1 = max(min(s1, 1.0), s0);
        float len = max(abs(dx), abs(dy));
        float nudge = len > 0.0 ? (1.0 / 1024.0) / len : 1.0;
        int level = TOP;
        float s = s0, limit = 1.0 / 0.0;
        int bound = 4 * (TOP + 1) * int(len + 2.0) + 64;
        int steps = 0;
        if (s0 > 0.0)
            blend_clamped(p0.x + s0 * dx, p0.y + s0 * dy, p0.z + s0 * dw, u_front, we, limit);
        while (s < s1 && !done && steps++ < bound) {
            float cs = min(s + nudge, s1);
            int size = 1 << level;
            int cx = int(floor((p0.x + cs * dx) / float(size))), cy = int(floor((p0.y + cs * dy) / float(size)));
            cx = clamp(cx, 0, u_dims[level].x - 1);
            cy = clamp(cy, 0, u_dims[level].y - 1);
            float se = s1;
            if (dx > 0.0)
                se = min(se, (float((cx + 1) * size) - p0.x) / dx);
            else if (dx < 0.0)
                se = min(se, (float(cx * size) - p0.x) / dx);
            if (dy > 0.0)
                se = min(se, (float((cy + 1) * size) - p0.y) / dy);
            else if (dy < 0.0)
                se = min(se, (float(cy * size) - p0.y) / dy);
            se = max(se, cs);
            float wa = p0.z + s * dw, wb = p0.z + se * dw;
            float rlo = min(wa, wb), rhi = max(wa, wb);
            vec2 n = node(level, cx, cy);
            if (n.x <= rhi && n.y >= rlo) {
                if (level > 0) {
                    --level;
                    continue;
                }
                blend_pixel(uint(cy * u_size.x + cx), rlo, rhi, 1.0, we, limit);
            }
            s = se;
            if (level < TOP) {
                float ns = min(s + nudge, s1);
                int nx = int(floor((p0.x + ns * dx) / float(size))), ny = int(floor((p0.y + ns * dy) / float(size)));
                if ((nx >> 1) != (cx >> 1) || (ny >> 1) != (cy >> 1))
                    ++level;
            }
        }
        if (s1 < 1.0)
            blend_clamped(p0.x + s1 * dx, p0.y + s1 * dy, we, p0.z + s1 * dw, we, limit);
    }
    vec3 c = acc + transmittance * back;
    vec4 o = vec4(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b), 1.0);
    target_rgba[i_px] = packUnorm4x8(o);
}

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (u_stage == 0 && p.x < u_size.x && p.y < u_size.y)
        leaf_stage(p);
    else if (u_stage == 1 && p.x < u_dims[u_level].x && p.y < u_dims[u_level].y)
        reduce_stage(p);
    else if (u_stage == 2 && p.x < u_target.x && p.y < u_target.y)
        raycast_stage(p);
}
