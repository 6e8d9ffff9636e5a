// Physically based shading after Karis 2013 (thesis §5.5.4 [66]): Lambert diffuse + GGX specular
// with Smith height-correlated visibility and Schlick Fresnel, in eye space, under directional,
// point and spot lights. Only the lights whose bits are set in the pixel's light-grid tile are
// evaluated (§5.5.3; src/render/light/light_grid.c fills the grid). C reference:
// src/render/shading.c (same names, same formulas).

const float SC_PI = 3.14159265358979;
// Bindings and record layout: src/render/light/light_grid.h (SC_LIGHT_BUFFER_BINDING,
// SC_LIGHT_GRID_BINDING, sc_light_record) — keep in step.
#define SC_LIGHT_DIRECTIONAL 0
#define SC_LIGHT_POINT 1
#define SC_LIGHT_SPOT 2
struct sc_light_record {
    vec4 position_type;      // eye-space position, type
    vec4 direction_range;    // unit direction (towards a directional light; a spot's axis), range
    vec4 radiance_cos_outer; // colour * intensity, spot cut-off cosine
    vec4 cos_inner;          // x: spot full-intensity cosine
};
layout(std430, binding = 15) readonly buffer sc_light_buffer
{
    sc_light_record sc_lights[];
};
// Bit-field grid: layer-major, one uint per tile and layer of 32 lights (Fig. 5.7).
layout(std430, binding = 16) readonly buffer sc_light_grid_buffer
{
    uint sc_light_grid[];
};
uniform ivec3 sc_light_grid_size; // tiles in x, in y, layers
uniform int sc_light_tile;        // tile edge in pixels
uniform float sc_light_ambient;

float sc_ggx_d(float n_h, float a2)
{
    float d = n_h * n_h * (a2 - 1.0) + 1.0;
    return a2 / (SC_PI * d * d);
}

float sc_smith_v(float n_v, float n_l, float a2)
{
    float gv = n_l * sqrt(n_v * n_v * (1.0 - a2) + a2);
    float gl = n_v * sqrt(n_l * n_l * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-7);
}

// Light arriving at p: l receives the unit direction towards the light; returns the radiance.
vec3 sc_light_incident(sc_light_record light, vec3 p, out vec3 l)
{
    int type = int(light.position_type.w);
    if (type == SC_LIGHT_DIRECTIONAL) {
        l = light.direction_range.xyz;
        return light.radiance_cos_outer.xyz;
    }
    vec3 d = light.position_type.xyz - p;
    float dist2 = dot(d, d);
    l = d * inversesqrt(max(dist2, 1e-12));
    // Karis 2013, eq. 9: windowed inverse square, exactly zero from the range on.
    float range = light.direction_range.w;
    float x = dist2 / (range * range);
    float window = clamp(1.0 - x * x, 0.0, 1.0);
    float falloff = window * window / (dist2 + 1.0);
    if (type == SC_LIGHT_SPOT) {
        float cos_outer = light.radiance_cos_outer.w;
        float cd = -dot(l, light.direction_range.xyz);
        float t = clamp((cd - cos_outer) / max(light.cos_inner.x - cos_outer, 1e-4), 0.0, 1.0);
        falloff *= t * t;
    }
    return light.radiance_cos_outer.xyz * falloff;
}

// p: eye-space position, n: unit normal facing the viewer, tile: the pixel's light-grid tile.
// Returns linear radiance.
vec3 sc_shade(vec3 p, vec3 n, vec3 albedo, float roughness, float metalness, ivec2 tile)
{
    // Terms common to every light, computed once per fragment (§5.5.4).
    vec3 v = normalize(-p);
    float n_v = max(dot(n, v), 1e-4);
    float a = max(roughness * roughness, 2e-3);
    float a2 = a * a;
    vec3 f0 = mix(vec3(0.04), albedo, metalness);
    vec3 diffuse = (1.0 - metalness) * albedo / SC_PI;
    vec3 color = sc_light_ambient * albedo;
    int cell = tile.y * sc_light_grid_size.x + tile.x;
    int layer_size = sc_light_grid_size.x * sc_light_grid_size.y;
    for (int layer = 0; layer < sc_light_grid_size.z; ++layer) {
        uint bits = sc_light_grid[layer * layer_size + cell];
        while (bits != 0u) {
            int i = 32 * layer + findLSB(bits);
            bits &= bits - 1u;
            vec3 l;
            vec3 radiance = sc_light_incident(sc_lights[i], p, l);
            float n_l = dot(n, l);
            if (n_l <= 0.0)
                continue;
            vec3 h = normalize(l + v);
            // v.h <= 1 only in exact arithmetic: where v and l almost coincide (the head light at
            // the image centre) it rounds above 1, and pow() of a negative base is NaN, a black pixel.
            vec3 f = f0 + (1.0 - f0) * pow(clamp(1.0 - dot(v, h), 0.0, 1.0), 5.0);
            vec3 spec = f * sc_ggx_d(max(dot(n, h), 0.0), a2) * sc_smith_v(n_v, n_l, a2);
            color += ((1.0 - f) * diffuse + spec) * (SC_PI * radiance) * n_l;
        }
    }
    return color;
}

// Linear -> sRGB transfer (IEC 61966-2-1).
vec3 sc_srgb_encode(vec3 c)
{
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
