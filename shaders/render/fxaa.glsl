#version 450 core
// FXAA post pass (Lottes 2009, the thesis's [78]; a baseline of thesis Table 3.4). Pixels whose
// local luma contrast is below the thresholds are copied unchanged, so only edges are touched.
// On an edge: find its orientation from the 3x3 luma neighbourhood, walk along it both ways to
// its ends, and resample the source half a pixel across the edge, weighted by the position along
// the edge span (plus a sub-pixel term for single-pixel features).

layout(binding = 0) uniform sampler2D sc_source; // sRGB-encoded colour, bilinear, clamped
layout(location = 0) out vec4 sc_color;

#define SC_FXAA_EDGE_THRESHOLD (1.0 / 8.0)
#define SC_FXAA_EDGE_THRESHOLD_MIN (1.0 / 24.0)
#define SC_FXAA_SUBPIXEL 0.75
#define SC_FXAA_SEARCH_STEPS 10

const float SC_FXAA_STEP[SC_FXAA_SEARCH_STEPS] = float[](1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 4.0, 8.0);

float sc_luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }

float luma_at(ivec2 p, ivec2 size) { return sc_luma(texelFetch(sc_source, clamp(p, ivec2(0), size - 1), 0).rgb); }

void main()
{
    ivec2 size = textureSize(sc_source, 0);
    vec2 texel = 1.0 / vec2(size);
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 center = texelFetch(sc_source, p, 0);
    float m = sc_luma(center.rgb);
    float n = luma_at(p + ivec2(0, 1), size), s = luma_at(p + ivec2(0, -1), size);
    float e = luma_at(p + ivec2(1, 0), size), w = luma_at(p + ivec2(-1, 0), size);
    float lo = min(m, min(min(n, s), min(e, w)));
    float hi = max(m, max(max(n, s), max(e, w)));
    float range = hi - lo;
    if (range < max(SC_FXAA_EDGE_THRESHOLD_MIN, hi * SC_FXAA_EDGE_THRESHOLD)) {
        sc_color = center;
        return;
    }
    float ne = luma_at(p + ivec2(1, 1), size), nw = luma_at(p + ivec2(-1, 1), size);
    float se = luma_at(p + ivec2(1, -1), size), sw = luma_at(p + ivec2(-1, -1), size);

    // A horizontal edge changes luma vertically.
    float horizontal = abs(nw + ne - 2.0 * n) + 2.0 * abs(w + e - 2.0 * m) + abs(sw + se - 2.0 * s);
    float vertical = abs(nw + sw - 2.0 * w) + 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e);
    bool is_horizontal = horizontal >= vertical;

    float l_neg = is_horizontal ? s : w; // the two neighbours across the edge
    float l_pos = is_horizontal ? n : e;
    float g_neg = abs(l_neg - m), g_pos = abs(l_pos - m);
    float step_across = is_horizontal ? texel.y : texel.x;
    float local_avg;
    if (g_neg >= g_pos) {
        step_across = -step_across;
        local_avg = 0.5 * (l_neg + m);
    } else {
        local_avg = 0.5 * (l_pos + m);
    }
    float gradient = 0.25 * max(g_neg, g_pos);

    vec2 uv = (vec2(p) + 0.5) * texel;
    vec2 edge_uv = uv;
    if (is_horizontal)
        edge_uv.y += 0.5 * step_across;
    else
        edge_uv.x += 0.5 * step_across;
    vec2 along = is_horizontal ? vec2(texel.x, 0.0) : vec2(0.0, texel.y);

    vec2 uv1 = edge_uv - along, uv2 = edge_uv + along;
    float end1 = sc_luma(texture(sc_source, uv1).rgb) - local_avg;
    float end2 = sc_luma(texture(sc_source, uv2).rgb) - local_avg;
    bool done1 = abs(end1) >= gradient, done2 = abs(end2) >= gradient;
    for (int i = 1; i < SC_FXAA_SEARCH_STEPS && !(done1 && done2); ++i) {
        if (!done1) {
            uv1 -= along * SC_FXAA_STEP[i];
            end1 = sc_luma(texture(sc_source, uv1).rgb) - local_avg;
            done1 = abs(end1) >= gradient;
        }
        if (!done2) {
            uv2 += along * SC_FXAA_STEP[i];
            end2 = sc_luma(texture(sc_source, uv2).rgb) - local_avg;
            done2 = abs(end2) >= gradient;
        }
    }
    float d1 = is_horizontal ? uv.x - uv1.x : uv.y - uv1.y;
    float d2 = is_horizontal ? uv2.x - uv.x : uv2.y - uv.y;
    bool nearer1 = d1 < d2;
    float offset = 0.5 - min(d1, d2) / (d1 + d2);
    // Only blend towards the end whose luma moves away from the centre's side of the edge.
    bool center_smaller = m < local_avg;
    if (((nearer1 ? end1 : end2) < 0.0) == center_smaller)
        offset = 0.0;

    float avg = (2.0 * (n + s + e + w) + ne + nw + se + sw) / 12.0;
    float sub = clamp(abs(avg - m) / range, 0.0, 1.0);
    sub = (-2.0 * sub + 3.0) * sub * sub;
    offset = max(offset, sub * sub * SC_FXAA_SUBPIXEL);

    vec2 final_uv = uv;
    if (is_horizontal)
        final_uv.y += offset * step_across;
    else
        final_uv.x += offset * step_across;
    sc_color = vec4(texture(sc_source, final_uv).rgb, center.a);
}
