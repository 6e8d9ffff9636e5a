/* The GPU context: one OpenGL 4.5 core context, headless through EGL or adopted from the
 * application (the context of its GLFW/SDL/Qt window, made current before the call), and the
 * capabilities probed on it (DESIGN.md "Runtime and portability").
 *
 *   sc_gpu_context *gpu = NULL;
 *   sc_error err = {0};
 *   if (sc_gpu_context_create(&(sc_gpu_desc){ .debug = true }, &gpu, &err) != SC_OK) ...
 *   const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
 *   ...
 *   sc_gpu_context_destroy(gpu);
 *
 * A context is current on the thread that created it; all GL work of the library happens there.
 * Thread-safety: none — one context per thread, used from that thread only. */
#ifndef SPLINECAST_SC_GPU_H
#define SPLINECAST_SC_GPU_H

#include "splinecast/sc_export.h"

#include "splinecast/sc_status.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sc_gpu_mode {
    SC_GPU_HEADLESS = 0, /* EGL, no window; render to framebuffer objects */
    SC_GPU_CURRENT       /* the context current on this thread, owned by the application (a window's);
                            the library never creates or destroys it */
} sc_gpu_mode;

/* Which EGL platform a headless context uses. AUTO prefers a hardware EGL device (the NVIDIA
 * path: its surfaceless display would fall back to Mesa) and otherwise Mesa's surfaceless
 * platform; each is the other's fallback. */
typedef enum sc_gpu_platform {
    SC_GPU_PLATFORM_AUTO = 0,
    SC_GPU_PLATFORM_SURFACELESS, /* EGL_PLATFORM_SURFACELESS_MESA only */
    SC_GPU_PLATFORM_DEVICE       /* EGL_PLATFORM_DEVICE_EXT only */
} sc_gpu_platform;

typedef struct sc_gpu_desc {
    sc_gpu_mode mode;         /* default headless */
    sc_gpu_platform platform; /* headless only; default AUTO */
    /* SC_GPU_CURRENT: the application's own calls; NULL = sc_gpu_context_make_current fails and
     * sc_gpu_context_swap does nothing (the application presents). user is passed back. */
    void (*make_current)(void *user);
    void (*swap)(void *user);
    void *user;
    bool debug; /* debug context with KHR_debug output collected (see below) */
    /* The context will run the isosurface ray caster. Its pass-3 shader takes llvmpipe's LLVM
     * optimiser minutes, unoptimised about a second, so the library sets GALLIVM_PERF=nopt before
     * the driver loads (llvmpipe only; a GALLIVM_PERF the user set wins). Mesa reads it once per
     * process, at the first context: set this on the first context a process creates (with
     * SC_GPU_CURRENT, the application's context exists already: see sc_gpu_prepare_driver). */
    bool volumes;
} sc_gpu_desc;

/* A-buffer strategies (thesis §5.6, Table 5.1; docs/abuffer.md). "*" = early termination: a
 * fragment behind a pixel prefix whose accumulated opacity reached the saturation threshold
 * (default 0.98) is not stored. The 64-bit lock-free ones need GL_NV_shader_atomic_int64
 * (sc_gpu_caps.int64_atomics); all others run on every GL 4.5 driver. */
typedef enum sc_abuffer_insert {
    SC_ABUFFER_INSERT_CRITICAL_SECTION = 0, /* "PreSortCS": sorted insertion under a per-pixel lock */
    SC_ABUFFER_INSERT_POST_SORT,            /* "PostSort": unsorted push, sorted in a fixed local array */
    SC_ABUFFER_INSERT_LOCK_FREE,            /* "PreSortLF": 64-bit CAS on (depth, node) links [73] */
    SC_ABUFFER_INSERT_CRITICAL_SECTION_ET,  /* "PreSortCS*" */
    SC_ABUFFER_INSERT_LOCK_FREE_ET,         /* "PreSortLF*" */
    SC_ABUFFER_INSERT_LOCK_FREE_MERGE2_ET,  /* "PreSortLFMerge2*": two lists per pixel, merged */
    SC_ABUFFER_INSERT_POST_MERGE16,         /* "PostMerge16": unsorted push, in-place merge sort */
    SC_ABUFFER_INSERT_LOCK_FREE32,          /* "PreSortLF32": 32-bit CAS on node links, every GPU */
    SC_ABUFFER_INSERT_LOCK_FREE32_ET,       /* "PreSortLF32*" */
    SC_ABUFFER_INSERT_COUNT
} sc_abuffer_insert;

/* How the light-culling pass (thesis §5.5.3, Fig. 5.8) rasterises the light proxies into its
 * low-resolution grid (one pixel per tile). Every mode is conservative: no light touching a
 * tile is missing from it (tests/test_light_grid.c). */
typedef enum sc_light_raster {
    SC_LIGHT_RASTER_AUTO = 0,     /* the probe's choice: sc_gpu_caps.light_raster */
    SC_LIGHT_RASTER_CONSERVATIVE, /* "conservative": GL_NV_conservative_raster or
                                     GL_INTEL_conservative_rasterization (Fig. 5.8b) */
    SC_LIGHT_RASTER_MULTISAMPLE,  /* "multisample": proxies dilated by the sample pattern's covering
                                     radius, rasterised multisampled (Fig. 5.8c) */
    SC_LIGHT_RASTER_FULLSCREEN,   /* "fullscreen": one fragment per tile tests every proxy (Fig. 5.8d) */
    SC_LIGHT_RASTER_OFF,          /* "off": no culling, every light shades every pixel (a baseline) */
    SC_LIGHT_RASTER_COUNT
} sc_light_raster;

/* What the driver offers. Limits are the driver's GL_MAX_* values. */
typedef struct sc_gpu_caps {
    char renderer[256], vendor[256], version[256], glsl_version[64];
    char platform[32]; /* "egl-surfaceless", "egl-device" or "current" (adopted) */
    int gl_major, gl_minor;
    bool software; /* llvmpipe / softpipe / swrast: slow but exact */
    int max_tess_gen_level;
    long long max_ssbo_size; /* GL_MAX_SHADER_STORAGE_BLOCK_SIZE, bytes */
    int max_ssbo_bindings;
    int max_compute_work_group_size[3];
    int max_compute_work_group_invocations;
    int max_texture_size;
    int max_draw_buffers;
    bool tessellation;                /* GL 4.0+ tessellation stages */
    bool compute;                     /* GL 4.3+ compute shaders */
    bool gpu_shader_int64;            /* GL_ARB_gpu_shader_int64: 64-bit integer types, no atomics */
    bool int64_atomics;               /* GL_NV_shader_atomic_int64: 64-bit SSBO atomics */
    bool conservative_raster;         /* NV or INTEL conservative rasterisation */
    char conservative_raster_ext[48]; /* the extension used, "" if none */
    sc_abuffer_insert abuffer_insert; /* the A-buffer strategy the CLI uses unless told otherwise */
    sc_light_raster light_raster;     /* the light grid's rasterisation: conservative where the driver
                                         has it, else multisample */
    int max_samples;                  /* GL_MAX_SAMPLES (the multisample fallback uses up to 8) */
} sc_gpu_caps;

typedef struct sc_gpu_context sc_gpu_context;

/* Creates the context and makes it current (SC_GPU_CURRENT: adopts the current one). Fails with
 * SC_ERR_GPU naming what is missing (no EGL platform, no GL 4.5 core, no current context) — never
 * crashes without a GPU. */
SC_API sc_status sc_gpu_context_create(const sc_gpu_desc *desc, sc_gpu_context **ctx, sc_error *err);
/* The process-wide driver settings desc asks for (.volumes), which a driver reads when it loads:
 * sc_gpu_context_create applies them itself; with SC_GPU_CURRENT call this before the application
 * creates its own context (e.g. before glfwInit). */
SC_API void sc_gpu_prepare_driver(const sc_gpu_desc *desc);
/* Accepts NULL. */
SC_API void sc_gpu_context_destroy(sc_gpu_context *ctx);
/* Makes ctx current on the calling thread again (after another context was used). */
SC_API sc_status sc_gpu_context_make_current(sc_gpu_context *ctx, sc_error *err);
/* Presents the back buffer (SC_GPU_CURRENT with a swap callback; otherwise a no-op). */
SC_API void sc_gpu_context_swap(sc_gpu_context *ctx);
/* Draws rgba (width x height RGBA8, top row first: an image computed on the CPU, e.g. a composed
 * stereo pair) into the lower left of the default framebuffer's back buffer; ctx must be current.
 * Swap with sc_gpu_context_swap. */
SC_API sc_status sc_gpu_present_rgba8(sc_gpu_context *ctx, const uint8_t *rgba, int width, int height,
                                      sc_error *err);

SC_API const sc_gpu_caps *sc_gpu_context_caps(const sc_gpu_context *ctx);

/* Debug output (desc.debug): every KHR_debug message of type ERROR or severity HIGH counts as an
 * error. Returns the errors collected since the last call and clears them; the first error's text
 * goes to err (if non-NULL and there was one). Tests call this after each GL step. */
SC_API int sc_gpu_context_take_errors(sc_gpu_context *ctx, sc_error *err);

/* Prints caps as aligned "key: value" text. */
SC_API void sc_gpu_caps_print(const sc_gpu_caps *caps, FILE *out);
/* caps as a JSON object (malloc'ed string, caller frees); NULL on allocation failure. */
SC_API char *sc_gpu_caps_to_json(const sc_gpu_caps *caps);
/* The thesis's name of a strategy ("PreSortCS", "PreSortLF32*", ...); "unknown" if out of range. */
SC_API const char *sc_abuffer_insert_name(sc_abuffer_insert v);
/* Looks a strategy up by that name (case-insensitive). SC_ERR_INVALID listing the names if none. */
SC_API sc_status sc_abuffer_insert_parse(const char *name, sc_abuffer_insert *out, sc_error *err);
/* Whether the strategy runs on this driver (the 64-bit lock-free ones need int64_atomics). */
SC_API bool sc_abuffer_insert_available(const sc_gpu_caps *caps, sc_abuffer_insert v);
/* "auto", "conservative", "multisample", "fullscreen", "off"; "unknown" if out of range. */
SC_API const char *sc_light_raster_name(sc_light_raster v);
/* Looks a mode up by that name. SC_ERR_INVALID listing the names if none. */
SC_API sc_status sc_light_raster_parse(const char *name, sc_light_raster *out, sc_error *err);
/* Whether the mode runs on this driver (conservative needs one of the two extensions). */
SC_API bool sc_light_raster_available(const sc_gpu_caps *caps, sc_light_raster v);

#ifdef __cplusplus
}
#endif
#endif
