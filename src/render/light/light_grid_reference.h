/* The light grid's geometry and its C reference (thesis §5.5.3, Fig. 5.7): the screen is cut into
 * square tiles; each light's volume gets a proxy, the rectangle that bounds its projection, in
 * grid units (tile (i, j) covers [i, i + 1] x [j, j + 1], y up as in GL window coordinates); a
 * tile's bit-field word k holds lights 32k..32k+31 of the visible lights. The GPU pass
 * (light_grid.c) rasterises these proxies; sc_light_grid_reference sets the bits of every tile a
 * proxy touches, which is what conservative rasterisation produces. */
#ifndef SC_RENDER_LIGHT_GRID_REFERENCE_H
#define SC_RENDER_LIGHT_GRID_REFERENCE_H

#include "render/camera.h"
#include "render/shading.h"

#include <stdbool.h>
#include <stdint.h>

enum { SC_LIGHT_TILE = 16 }; /* default tile edge in pixels */

typedef struct sc_light_grid_layout {
    int tile;             /* tile edge, pixels */
    int tiles_x, tiles_y; /* ceil(viewport / tile) */
    int layers;           /* ceil(visible lights / 32), at least 1 */
} sc_light_grid_layout;

/* Screen bound of one light in grid units: [x0, x1] x [y0, y1]. */
typedef struct sc_light_proxy {
    float x0, y0, x1, y1;
} sc_light_proxy;

sc_light_grid_layout sc_light_grid_layout_make(int width, int height, int tile, int visible_lights);
/* Bits of tile (x, y) in layer k: bits[(k * tiles_y + y) * tiles_x + x]. */
size_t sc_light_grid_words(const sc_light_grid_layout *g);

/* A sphere containing the light's volume (point: the range; spot: the cone's sector). false for
 * directional lights, which have no bounded volume. */
bool sc_light_bounding_sphere(const sc_light *light, sc_vec3 *center, double *radius);

/* The proxy of an eye-space light for camera (viewport camera->width x height, tiles of tile
 * pixels): the exact bounding rectangle of the projected bounding sphere (perspective: of its
 * tangent cone; orthographic: of its shadow), clamped to the viewport; the whole viewport for a
 * directional light and for a sphere that reaches the eye plane. Returns false when the light
 * cannot reach any pixel (outside the viewport, before the near or beyond the far plane). */
bool sc_light_proxy_bounds(const sc_light *light, const sc_camera *camera, int tile, sc_light_proxy *out);

/* Clears bits (sc_light_grid_words) and sets bit i of every tile proxy i touches (closed). */
void sc_light_grid_reference(const sc_light_proxy *proxies, int count, const sc_light_grid_layout *g,
                             uint32_t *bits);

#endif
