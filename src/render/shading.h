/* Shading model, C reference of shaders/common/shading.glsl (same names, same formulas): PBR
 * after Karis ("Real Shading in Unreal Engine 4", 2013; thesis §5.5.4 [66]) — Lambert diffuse +
 * GGX specular with Smith height-correlated visibility and Schlick Fresnel — under any number of
 * directional, point and spot lights in eye space. The compositor uploads the lights, so C and
 * GLSL cannot disagree on them. */
#ifndef SC_RENDER_SHADING_H
#define SC_RENDER_SHADING_H

#include "math/vec.h"
#include "splinecast/sc_scene.h"

enum { SC_LIGHT_RIG_DEFAULT_COUNT = 3 };

/* One light in eye space (what sc_scene_lights makes of an sc_light_desc). */
typedef struct sc_light {
    sc_light_type type;
    sc_vec3 position;  /* point, spot */
    sc_vec3 direction; /* unit; directional: towards the light; spot: the cone's axis (the way it shines) */
    sc_vec3 radiance;  /* colour * intensity; directional: a white Lambert surface facing it reflects this */
    double range;      /* point, spot: the contribution is exactly zero from this distance on */
    double cos_inner, cos_outer; /* spot: cosines of the full-intensity and the cut-off half-angle */
} sc_light;

/* The lights of a frame; lights is not owned (the frame copies them). */
typedef struct sc_light_rig {
    const sc_light *lights;
    int count;
    double ambient;
} sc_light_rig;

/* Headlight 0.6, key light 0.45 from the upper left, fill 0.2 from the right (directional, white),
 * ambient 0.06: the lights of a scene that has none. */
sc_light_rig sc_light_rig_default(void);

/* The light arriving at eye-space point p from light: *l receives the unit direction towards it;
 * returns the radiance (zero beyond a point or spot light's range and outside a spot's cone). */
sc_vec3 sc_light_incident(const sc_light *light, sc_vec3 p, sc_vec3 *l);

/* Linear radiance leaving eye-space point p with unit normal n (facing the viewer), lit by every
 * light of the rig. */
sc_vec3 sc_shade(const sc_light_rig *rig, sc_vec3 p, sc_vec3 n, sc_vec3 albedo, double roughness,
                 double metalness);
/* Linear -> sRGB transfer (IEC 61966-2-1) of one channel, clamped to [0, 1]. */
double sc_srgb_encode(double c);

#endif
