/* Shading model, C reference of shaders/common/shading.glsl (same names, same formulas): Lambert
 * diffuse + GGX specular (Smith height-correlated visibility, Schlick Fresnel) under a light rig
 * fixed to the camera. The compositor uploads the rig, so C and GLSL cannot disagree on it. */
#ifndef SC_RENDER_SHADING_H
#define SC_RENDER_SHADING_H

#include "math/vec.h"

enum { SC_LIGHT_COUNT = 3 };

typedef struct sc_light_rig {
    sc_vec3 direction[SC_LIGHT_COUNT]; /* eye space, unit, towards the light */
    double intensity[SC_LIGHT_COUNT];  /* irradiance / pi: a white Lambert surface facing it reflects this */
    double ambient;
} sc_light_rig;

/* Headlight 0.6, key light 0.45 from the upper left, fill 0.2 from the right, ambient 0.06. */
sc_light_rig sc_light_rig_default(void);

/* Linear radiance leaving eye-space point p with unit normal n (facing the viewer). */
sc_vec3 sc_shade(const sc_light_rig *rig, sc_vec3 p, sc_vec3 n, sc_vec3 albedo, double roughness,
                 double metalness);
/* Linear -> sRGB transfer (IEC 61966-2-1) of one channel, clamped to [0, 1]. */
double sc_srgb_encode(double c);

#endif
