// Exposure and tone mapping of linear radiance (thesis §5.5.5). C reference:
// src/render/tonemap.c (same formulas). sc_tonemap: 0 none, 1 Reinhard, 2 ACES (Narkowicz 2015).
uniform int sc_tonemap;
uniform float sc_exposure;

vec3 sc_tonemap_apply(vec3 c)
{
    c *= sc_exposure;
    if (sc_tonemap == 1)
        return c / (1.0 + c);
    if (sc_tonemap == 2)
        return c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14);
    return c;
}
