/* The renderer: draws a scene from a camera into an offscreen target or the current window,
 * with every object on the frame pipeline of DESIGN.md (G-buffer, A-buffer, crack fill,
 * compositing): trimmed NURBS models by the three-pass surface renderer (thesis ch. 3), meshes
 * by rasterisation, volumes by the isosurface ray caster (ch. 4), all in one image.
 *
 *   sc_gpu_context *gpu = NULL;
 *   sc_gpu_context_create(&(sc_gpu_desc){ .volumes = true }, &gpu, &err);
 *   sc_renderer *r = NULL;
 *   sc_renderer_create(gpu, &(sc_renderer_desc){ .width = 640, .height = 480 }, &r, &err);
 *   const sc_frame *frame = NULL;
 *   sc_renderer_render(r, scene, &camera, &frame, &err);
 *   ...
 *   sc_renderer_destroy(r);
 *
 * The renderer keeps each object's GPU data (uploaded patches, trim partitions, cells, hulls)
 * between frames and re-uploads an object only when its revision changed (sc_object_info), so a
 * new camera or a hidden object costs one frame, not a rebuild. The camera's size should match
 * the renderer's (the renderer uses its own size and the camera's aspect otherwise). Same thread
 * as the GPU context. */
#ifndef SPLINECAST_SC_RENDERER_H
#define SPLINECAST_SC_RENDERER_H

#include "splinecast/sc_camera.h"
#include "splinecast/sc_export.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_progress.h"
#include "splinecast/sc_scene.h"
#include "splinecast/sc_status.h"

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Anti-aliasing (thesis Table 3.4, plus whole-image supersampling). */
typedef enum sc_antialias {
    SC_ANTIALIAS_COVERAGE = 0, /* coverage estimation of §3.5.4 for trim edges and silhouettes (default) */
    SC_ANTIALIAS_NONE,         /* binary trimming at the pixel centre */
    SC_ANTIALIAS_FXAA,         /* binary trimming and an FXAA post pass */
    SC_ANTIALIAS_SUPERSAMPLE,  /* aa_samples x aa_samples trim classifications per pixel (the thesis's
                                  shader "MSAA": trim edges only, silhouettes stay aliased) */
    SC_ANTIALIAS_SSAA          /* the whole image rendered at aa_samples x the size (no other AA) and
                                  box-filtered in linear light: silhouettes, trim edges, shading. G-buffer
                                  reads (channels, picking) give each pixel's middle sample */
} sc_antialias;

/* Trim classification (thesis Table 3.3). */
typedef enum sc_trimming {
    SC_TRIMMING_KD = 0,        /* curve sets + SAH kd-tree, Alg. 3.1 (default) */
    SC_TRIMMING_DOUBLE_BINARY, /* SF2009 [123] */
    SC_TRIMMING_CURVE_LIST     /* every curve per fragment */
} sc_trimming;

/* Where volumes are ray cast (thesis ch. 4): both backends run the same algorithm and give the
 * same image. */
typedef enum sc_volume_backend {
    SC_VOLUME_BACKEND_AUTO = 0, /* the C backend on a software renderer (llvmpipe), else the GPU */
    SC_VOLUME_BACKEND_GPU,      /* passes 1-3 as GL passes */
    SC_VOLUME_BACKEND_CPU       /* passes 1-3 in C on every core, the image written by the GPU */
} sc_volume_backend;

/* Tone mapping of the linear radiance before the sRGB encoding (thesis §5.5.5's post-processing;
 * after exposure). */
typedef enum sc_tonemap {
    SC_TONEMAP_NONE = 0, /* clamp to [0, 1] (default) */
    SC_TONEMAP_REINHARD, /* c / (1 + c) per channel */
    SC_TONEMAP_ACES      /* Narkowicz's fit of the ACES filmic curve */
} sc_tonemap;

typedef enum sc_render_target {
    SC_TARGET_OFFSCREEN = 0, /* framebuffer objects only; read the frame back */
    SC_TARGET_WINDOW         /* also copied to the current context's default framebuffer */
} sc_render_target;

typedef struct sc_renderer_desc {
    int width, height;         /* pixels; 0 = 512 x 512 */
    sc_antialias aa;           /* zero = coverage */
    int aa_samples;            /* SC_ANTIALIAS_SUPERSAMPLE, SC_ANTIALIAS_SSAA: 2..8; 0 = 4 */
    sc_trimming trimming;      /* zero = kd */
    bool no_crack_fill;        /* skip the 2.5D crack detection and fill (§3.6.3) */
    bool single_pass;          /* no pre-tessellation: levels clamp at the hardware limit (Fig. 3.9) */
    double pixels_per_segment; /* tessellation target; 0 = 4 */
    const float *background;   /* 3 linear RGB values; NULL = the light grey of `splinecast render` */
    sc_abuffer_insert abuffer; /* A-buffer strategy (thesis §5.6, docs/abuffer.md); zero = PreSortCS.
                                  SC_ERR_UNSUPPORTED where the driver cannot run it (64-bit atomics) */
    float abuffer_saturation;  /* early-termination threshold of the "*" strategies in (0, 1); 0 = 0.98 */
    sc_render_target target;
    sc_volume_backend volume_backend; /* zero = auto */
    /* Light culling (thesis §5.5.3): how the light proxies are rasterised into the light grid;
     * zero = the probe's choice (sc_gpu_caps.light_raster). SC_ERR_UNSUPPORTED for conservative
     * rasterisation where the driver lacks it. */
    sc_light_raster light_grid;
    sc_tonemap tonemap; /* zero = none */
    float exposure;     /* linear radiance is multiplied by this before tone mapping; 0 = 1 */
    /* Post pass (§5.5.5): a one-pixel line in outline_color (linear RGB; all zero = black) on the
     * nearer side of every change of object or face in the G-buffer: silhouettes and face
     * borders, the CAD look. */
    bool outline;
    float outline_color[3];
    /* stages "upload" and "render"; NULL = silent. A frame with volumes reports "render" as
     * rays done out of 1000 while it ray casts (from the ray caster's threads, one at a time). */
    sc_progress_fn progress;
    void *progress_user;
} sc_renderer_desc;

typedef struct sc_renderer sc_renderer;

/* The context must be current. Fails with SC_ERR_INVALID for out-of-range fields. */
SC_API sc_status sc_renderer_create(sc_gpu_context *gpu, const sc_renderer_desc *desc, sc_renderer **out,
                                    sc_error *err);
/* Accepts NULL. */
SC_API void sc_renderer_destroy(sc_renderer *renderer);
/* Changes size, AA, trimming or background; GPU data is rebuilt only where the change needs it. */
SC_API sc_status sc_renderer_configure(sc_renderer *renderer, const sc_renderer_desc *desc, sc_error *err);
/* Prepares the scene (sc_scene_prepare), uploads what changed, and renders the visible objects.
 * *frame (may be NULL) receives the frame. Perspective and orthographic cameras both work for
 * every kind of object (volumes: parallel rays from the eye plane). */
SC_API sc_status sc_renderer_render(sc_renderer *renderer, sc_scene *scene, const sc_camera *camera,
                                    const sc_frame **frame, sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
