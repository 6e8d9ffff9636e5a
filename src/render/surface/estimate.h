/* Estimation pass (thesis §3.6.1), C reference of shaders/surface/estimate.glsl: the screen
 * area of a patch's projected OBB as the conservative footprint, the non-uniform tessellation
 * factors of eq. 3.6–3.8, and the split into rectangular sub-patches where a factor exceeds the
 * hardware limit (the role of the thesis's transform-feedback pre-tessellation, Fig. 3.7). */
#ifndef SC_RENDER_SURFACE_ESTIMATE_H
#define SC_RENDER_SURFACE_ESTIMATE_H

#include "render/surface/patch_buffer.h"

typedef struct sc_tess_desc {
    double pixels_per_segment; /* target edge length of a tessellated segment, pixels (default 4) */
    int max_level;             /* GL_MAX_TESS_GEN_LEVEL of the context (64 on llvmpipe) */
    int pretessellate;         /* 0: single-pass mode, factors clamped at max_level (Fig. 3.9) */
} sc_tess_desc;

/* One rectangular piece of a patch, with its domain range in the patch's Bézier [0,1]^2. */
typedef struct sc_subpatch {
    uint32_t patch;
    float s0, s1, t0, t1;
    float tess_u, tess_v;
} sc_subpatch;

/* Sub-patch bins (shaders/surface/patch.glsl), each drawn by its own tessellation program so
 * that a program carries only the code its patches need: llvmpipe executes both sides of every
 * branch for a whole SIMD group, so trim code skipped per patch by a flag still cost there
 * (bench aa, sphere sample, untrimmed, 128², CPU time per frame, two runs on the loaded 2-core
 * machine: --aa coverage 17.5 ms with a per-patch flag test, 6.3 ms with bins; --aa none 4.8 ms
 * and 3.1 ms; images identical). Bit 0: trimmed (the face's trim classification); bit 1: coverage AA and a
 * possible silhouette (the geometry stage's fins). */
enum { SC_SURFACE_BINS = 4 };
static inline unsigned sc_surface_bin(uint32_t flags, int contour)
{
    return ((flags & 2u) ? 1u : 0u) | (contour ? 2u : 0u);
}

/* Area in pixels of the convex hull of the 8 projected OBB corners (what Schmalstieg–Tobler's
 * silhouette lookup computes). mvp is column-major (GL), applied to recentred positions.
 * *culled = 1 when all corners are outside one clip plane. A box crossing the eye plane is
 * clamped to the whole viewport (conservative). */
double sc_obb_screen_area(const sc_gpu_patch *p, const float mvp[16], int width, int height, int *culled);

/* eq. 3.8 with the aspect taken as e_u/e_v: tau_u * tau_v = A / pixels_per_segment^2 and
 * tau_u / tau_v = e_u / e_v (see docs/design-notes.md for why not (e_u/e_v)^2). Each >= 1. */
void sc_tess_factors(double area, double e_u, double e_v, double pixels_per_segment, double *tau_u,
                     double *tau_v);

/* Sub-patches for one patch: k_u x k_v pieces with k = ceil(tau / max_level) when
 * pretessellating, else one piece with clamped factors. Writes at most `cap` entries to out and
 * returns how many are needed (0 when culled). */
int sc_estimate_patch(const sc_gpu_patch *p, uint32_t index, const float mvp[16], int width, int height,
                      const sc_tess_desc *d, sc_subpatch *out, int cap);

#endif
