#include "render/light/light_grid_reference.h"

#include <math.h>
#include <string.h>

sc_light_grid_layout sc_light_grid_layout_make(int width, int height, int tile, int visible_lights)
{
    if (tile <= 0)
        tile = SC_LIGHT_TILE;
    return (sc_light_grid_layout){.tile = tile,
                                  .tiles_x = (width + tile - 1) / tile,
                                  .tiles_y = (height + tile - 1) / tile,
                                  .layers = visible_lights > 0 ? (visible_lights + 31) / 32 : 1};
}

size_t sc_light_grid_words(const sc_light_grid_layout *g)
{
    return (size_t)g->tiles_x * (size_t)g->tiles_y * (size_t)g->layers;
}

bool sc_light_bounding_sphere(const sc_light *light, sc_vec3 *center, double *radius)
{
    if (light->type == SC_LIGHT_DIRECTIONAL)
        return false;
    /* A little more than the range: the shader's float arithmetic must not find light just
     * outside the sphere the grid was built from. */
    const double range = light->range * (1.0 + 1e-4);
    *center = light->position, *radius = range;
    if (light->type == SC_LIGHT_SPOT) {
        /* The sector of half-angle t and radius R: up to 45 degrees the sphere through the apex
         * and the cap's rim (centre R / (2 cos t) along the axis); wider, the sphere around the
         * rim circle (centre R cos t along the axis, radius R sin t), which holds apex and cap. */
        const double c = fmin(fmax(light->cos_outer, 0.0), 1.0), s = sqrt(1.0 - c * c);
        const double along = c >= sqrt(0.5) ? range / (2.0 * c) : range * c;
        *center = sc_v3_add(light->position, sc_v3_scale(light->direction, along));
        *radius = c >= sqrt(0.5) ? along : range * s;
    }
    return true;
}

/* Extent [lo, hi] of a sphere's perspective projection along one screen axis, as slopes x / z'
 * (z' = -z, the distance in front of the eye): the planes x = t z' tangent to the sphere. */
static void tangent_slopes(double cx, double zp, double r, double *lo, double *hi)
{
    const double a = zp * zp - r * r; /* > 0: the sphere lies in front of the eye plane */
    const double root = r * sqrt(cx * cx + a);
    *lo = (cx * zp - root) / a;
    *hi = (cx * zp + root) / a;
}

bool sc_light_proxy_bounds(const sc_light *light, const sc_camera *camera, int tile, sc_light_proxy *out)
{
    const double gw = (double)camera->width / tile, gh = (double)camera->height / tile;
    *out = (sc_light_proxy){0.0f, 0.0f, (float)gw, (float)gh};
    sc_vec3 c;
    double r;
    if (!sc_light_bounding_sphere(light, &c, &r))
        return true;
    const double zp = -c.z;
    if (zp + r < camera->near_plane || zp - r > camera->far_plane)
        return false;
    double p[16];
    sc_camera_projection_matrix(camera, p);
    double x0, x1, y0, y1; /* normalised device coordinates */
    if (camera->projection == SC_PROJECTION_ORTHOGRAPHIC) {
        x0 = p[0] * (c.x - r), x1 = p[0] * (c.x + r);
        y0 = p[5] * (c.y - r), y1 = p[5] * (c.y + r);
    } else if (zp > r * (1.0 + 1e-9)) {
        tangent_slopes(c.x, zp, r, &x0, &x1);
        tangent_slopes(c.y, zp, r, &y0, &y1);
        x0 *= p[0], x1 *= p[0], y0 *= p[5], y1 *= p[5];
    } else {
        return true; /* reaches the eye plane: its projection is unbounded */
    }
    if (x1 < -1.0 || x0 > 1.0 || y1 < -1.0 || y0 > 1.0)
        return false;
    /* Rounded outwards to float: the rectangle must contain the double one. */
    x0 = fmax(x0, -1.0), x1 = fmin(x1, 1.0), y0 = fmax(y0, -1.0), y1 = fmin(y1, 1.0);
    out->x0 = nextafterf((float)(0.5 * (x0 + 1.0) * gw), -INFINITY);
    out->x1 = nextafterf((float)(0.5 * (x1 + 1.0) * gw), INFINITY);
    out->y0 = nextafterf((float)(0.5 * (y0 + 1.0) * gh), -INFINITY);
    out->y1 = nextafterf((float)(0.5 * (y1 + 1.0) * gh), INFINITY);
    return true;
}

void sc_light_grid_reference(const sc_light_proxy *proxies, int count, const sc_light_grid_layout *g,
                             uint32_t *bits)
{
    memset(bits, 0, sc_light_grid_words(g) * sizeof *bits);
    const size_t layer = (size_t)g->tiles_x * (size_t)g->tiles_y;
    for (int i = 0; i < count; ++i) {
        const sc_light_proxy *q = &proxies[i];
        /* Tiles [x, x + 1] meeting [x0, x1]: x <= x1 and x + 1 >= x0. */
        const int tx0 = (int)fmax(ceil((double)q->x0 - 1.0), 0),
                  tx1 = (int)fmin(floor(q->x1), g->tiles_x - 1);
        const int ty0 = (int)fmax(ceil((double)q->y0 - 1.0), 0),
                  ty1 = (int)fmin(floor(q->y1), g->tiles_y - 1);
        uint32_t *words = bits + (size_t)(i / 32) * layer;
        for (int y = ty0; y <= ty1; ++y)
            for (int x = tx0; x <= tx1; ++x)
                words[(size_t)y * g->tiles_x + x] |= 1u << (i % 32);
    }
}
