/* Shade-composite pass (thesis §5.5.4): shades the G-buffer and blends the A-buffer fragments in
 * front of it, front to back (shaders/render/composite.glsl), into an RGBA8 sRGB-encoded target. */
#ifndef SC_RENDER_COMPOSITE_H
#define SC_RENDER_COMPOSITE_H

#include "render/abuffer.h"
#include "render/camera.h"
#include "render/gbuffer.h"
#include "render/light/light_grid.h"
#include "render/tonemap.h"

typedef enum sc_shading {
    SC_SHADING_PBR = 0, /* Lambert + GGX under the tile's lights (shaders/common/shading.glsl) */
    SC_SHADING_UNLIT    /* colour = albedo: for analytic tests and buffer inspection */
} sc_shading;

typedef struct sc_composite {
    GLuint program;
    GLuint program_opaque; /* without the A-buffer traversal: frames of opaque geometry only */
    GLuint vao;            /* empty: the full-screen triangle has no attributes */
} sc_composite;

/* The programs are compiled for the A-buffer's insertion variant. */
sc_status sc_composite_create(sc_composite *c, const sc_abuffer *ab, sc_error *err);
void sc_composite_destroy(sc_composite *c);
/* Draws into the bound framebuffer (viewport = G-buffer size). background is linear RGB; the
 * light grid, built for this frame, lights the surfaces; the blended radiance is scaled by
 * exposure and tone mapped (render/tonemap.h) before the sRGB encoding. lists false: the frame wrote no
 * A-buffer fragments (and may not have cleared it), so the G-buffer alone is shaded. Either way, visible
 * G-buffer surfaces that an opaque-speculative twin marked transparent are counted into ab's
 * "speculation missed" (render/frame.c). */
sc_status sc_composite_run(const sc_composite *c, const sc_gbuffer *gb, const sc_abuffer *ab, bool lists,
                           const sc_camera *camera, sc_shading shading, const float background[3],
                           const sc_light_grid *lights, sc_tonemap tonemap, float exposure, sc_error *err);

#endif
