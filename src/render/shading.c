#include "render/shading.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

sc_light_rig sc_light_rig_default(void)
{
    static sc_light rig[SC_LIGHT_RIG_DEFAULT_COUNT];
    const sc_vec3 direction[SC_LIGHT_RIG_DEFAULT_COUNT] = {sc_v3(0, 0, 1), sc_v3_norm(sc_v3(-0.5, 0.75, 0.5)),
                                                           sc_v3_norm(sc_v3(0.75, -0.25, 0.4333))};
    const double intensity[SC_LIGHT_RIG_DEFAULT_COUNT] = {0.6, 0.45, 0.2};
    for (int i = 0; i < SC_LIGHT_RIG_DEFAULT_COUNT; ++i)
        rig[i] = (sc_light){.type = SC_LIGHT_DIRECTIONAL,
                            .direction = direction[i],
                            .radiance = sc_v3(intensity[i], intensity[i], intensity[i])};
    return (sc_light_rig){rig, SC_LIGHT_RIG_DEFAULT_COUNT, 0.06};
}

sc_vec3 sc_light_incident(const sc_light *light, sc_vec3 p, sc_vec3 *l)
{
    if (light->type == SC_LIGHT_DIRECTIONAL) {
        *l = light->direction;
        return light->radiance;
    }
    sc_vec3 d = sc_v3_sub(light->position, p);
    double dist2 = sc_v3_dot(d, d);
    *l = sc_v3_scale(d, 1.0 / sqrt(fmax(dist2, 1e-12)));
    /* Karis 2013, eq. 9: inverse square, windowed by (1 - (d/r)^4)^2 so that it ends at the range
     * (the light grid culls exactly there) and regularised by + 1 at the light. */
    double x = dist2 / (light->range * light->range);
    double window = fmin(fmax(1.0 - x * x, 0.0), 1.0);
    double falloff = window * window / (dist2 + 1.0);
    if (light->type == SC_LIGHT_SPOT) {
        double cd = -sc_v3_dot(*l, light->direction);
        double t =
            fmin(fmax((cd - light->cos_outer) / fmax(light->cos_inner - light->cos_outer, 1e-4), 0.0), 1.0);
        falloff *= t * t;
    }
    return sc_v3_scale(light->radiance, falloff);
}

static double ggx_d(double n_h, double a2)
{
    double d = n_h * n_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

static double smith_v(double n_v, double n_l, double a2)
{
    double gv = n_l * sqrt(n_v * n_v * (1.0 - a2) + a2);
    double gl = n_v * sqrt(n_l * n_l * (1.0 - a2) + a2);
    return 0.5 / fmax(gv + gl, 1e-7);
}

sc_vec3 sc_shade(const sc_light_rig *rig, sc_vec3 p, sc_vec3 n, sc_vec3 albedo, double roughness,
                 double metalness)
{
    /* Terms common to every light are computed once (thesis §5.5.4). */
    sc_vec3 v = sc_v3_norm(sc_v3_scale(p, -1));
    double n_v = fmax(sc_v3_dot(n, v), 1e-4);
    double a = fmax(roughness * roughness, 2e-3);
    double a2 = a * a;
    const double alb[3] = {albedo.x, albedo.y, albedo.z};
    double out[3];
    for (int c = 0; c < 3; ++c)
        out[c] = rig->ambient * alb[c];
    for (int i = 0; i < rig->count; ++i) {
        sc_vec3 l;
        sc_vec3 radiance = sc_light_incident(&rig->lights[i], p, &l);
        const double rad[3] = {radiance.x, radiance.y, radiance.z};
        double n_l = sc_v3_dot(n, l);
        if (n_l <= 0)
            continue;
        sc_vec3 h = sc_v3_norm(sc_v3_add(l, v));
        double fw = pow(fmin(fmax(1.0 - sc_v3_dot(v, h), 0.0), 1.0), 5.0); /* v.h may round above 1 */
        double ds = ggx_d(fmax(sc_v3_dot(n, h), 0.0), a2) * smith_v(n_v, n_l, a2);
        for (int c = 0; c < 3; ++c) {
            double f0 = 0.04 + (alb[c] - 0.04) * metalness;
            double f = f0 + (1.0 - f0) * fw;
            double diffuse = (1.0 - metalness) * alb[c] / PI;
            out[c] += ((1.0 - f) * diffuse + f * ds) * (PI * rad[c]) * n_l;
        }
    }
    return sc_v3(out[0], out[1], out[2]);
}

double sc_srgb_encode(double c)
{
    c = fmin(fmax(c, 0.0), 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
