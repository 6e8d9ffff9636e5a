/* Light-culling pass (thesis §5.5.3, Figs. 5.7–5.8): the frame's lights in eye space, the visible
 * ones uploaded for shading, and their proxies (light_grid_reference.h) rasterised into a
 * low-resolution grid — one pixel per tile — whose fragments set the light's bit with atomicOr,
 * 32 lights per layer and as many layers as needed. The rasterisation is conservative: with
 * GL_NV_conservative_raster / GL_INTEL_conservative_rasterization where the driver has one,
 * else by the fallbacks of Fig. 5.8 (sc_light_raster). The composite pass reads the grid
 * (shaders/common/shading.glsl) and shades each fragment only with its tile's lights. */
#ifndef SC_RENDER_LIGHT_GRID_H
#define SC_RENDER_LIGHT_GRID_H

#include "gpu/buffer.h"
#include "render/light/light_grid_reference.h"
#include "splinecast/sc_gpu.h"

/* SSBO bindings of shaders/common/shading.glsl and shaders/render/light_*.glsl. */
enum { SC_LIGHT_BUFFER_BINDING = 15, SC_LIGHT_GRID_BINDING = 16, SC_LIGHT_PROXY_BINDING = 17 };

/* One light as shading.glsl reads it (std430, 64 bytes). */
typedef struct sc_light_record {
    float position_type[4];      /* eye-space position, type (sc_light_type) */
    float direction_range[4];    /* unit direction, range */
    float radiance_cos_outer[4]; /* colour * intensity, spot cut-off cosine */
    float cos_inner[4];          /* x: spot full-intensity cosine */
} sc_light_record;

typedef struct sc_light_grid {
    sc_light_raster mode; /* resolved: never SC_LIGHT_RASTER_AUTO */
    GLenum conservative;  /* the enable of the conservative extension, or 0 */
    int samples;          /* multisample mode: samples per grid pixel */
    float dilation;       /* grid units the proxies grow by (multisample: the sample pattern's
                             L-infinity covering radius plus the rasteriser's snapping) */
    sc_light_grid_layout layout;
    double ambient;
    int visible;        /* lights in the grid and the light buffer */
    int *visible_index; /* bit i of the grid = rig light visible_index[i] */
    sc_light_proxy *proxies;
    sc_light_record *records;
    uint32_t *words; /* "off": the all-set grid */
    size_t capacity; /* of the three arrays above, lights */
    sc_gpu_buffer lights, grid, proxy_buffer;
    GLuint program_raster, program_fullscreen, fbo, rbo, vao;
    int fbo_width, fbo_height;
} sc_light_grid;

/* mode AUTO takes caps->light_raster; CONSERVATIVE without the extension is SC_ERR_UNSUPPORTED.
 * tile: tile edge in pixels, 0 = SC_LIGHT_TILE. */
sc_status sc_light_grid_create(sc_light_grid *grid, const sc_gpu_caps *caps, sc_light_raster mode, int tile,
                               sc_error *err);
void sc_light_grid_destroy(sc_light_grid *grid);
/* Culls rig's lights against camera's view, uploads the visible ones and fills the grid
 * (viewport camera->width x camera->height). */
sc_status sc_light_grid_build(sc_light_grid *grid, const sc_light_rig *rig, const sc_camera *camera,
                              sc_error *err);
/* Binds the light and grid buffers and sets shading.glsl's uniforms on program (in use). */
void sc_light_grid_bind(const sc_light_grid *grid, GLuint program);
/* The grid's words (sc_light_grid_words of grid->layout), for tests. */
sc_status sc_light_grid_read(const sc_light_grid *grid, uint32_t *bits, size_t count, sc_error *err);

#endif
