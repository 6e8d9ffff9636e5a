/* The isosurface renderer of NURBS-volume models (thesis ch. 4): passes 1-3 of the ray caster as
 * one geometry renderer of the frame (render/frame.h), so isosurfaces compose with other geometry.
 *
 *   pass 1  hull proxies of the faces that survive isovalue culling (§4.6.1) -> interval lists
 *   pass 2  per-pixel depth sort (§4.6.2)
 *   pass 3  shaders/volume/pass3_raycast.comp.glsl, the GLSL mirror of src/volume's C references:
 *           root isolation on faces, segment classification, adaptive iso search (§4.5-4.6.5)
 *
 * Output through the same seam as the surface renderer: the first opaque hit (an opaque
 * isosurface, or the model boundary when it is opaque) goes into the G-buffer channels (depth =
 * linear eye depth, eye-space normal, albedo from a built-in transfer function over the field,
 * ids = (object id, cell id for isosurfaces / face id for the boundary), uv = the hit's cell
 * parameters u, v); semi-transparent isosurfaces and a transparent boundary go into the A-buffer.
 * A G-buffer depth already written by earlier renderers stops the rays (early termination) and
 * is only overwritten by nearer hits. The hardware depth attachment is not written (a compute
 * pass cannot), so renderers that rely on the depth test should be added before this one.
 *
 * Two backends of passes 1-3: the GPU one above, and the C backend (iso_cpu.h: the pass-3 C
 * reference on all cores, its hits written through the same output code by a small compute
 * shader). SC_ISO_BACKEND_AUTO picks the C backend on software renderers (llvmpipe), where it
 * is an order of magnitude faster than the rasterised pass 3 on the same cores.
 *
 * Pass 3 is one large double-precision shader with every function inlined; llvmpipe's LLVM
 * optimisation of it takes minutes (measured: > 100 s, not waited for), unoptimised it compiles
 * in about a second and renders the test scenes correctly. It is compiled only when the GPU
 * backend draws; a context created with sc_gpu_desc.volumes sets GALLIVM_PERF=nopt (llvmpipe
 * only; a value the user set wins). Per-ray arrays live in scratch SSBOs (see the shader), so
 * pass 3 runs in 64 x 64 tiles. */
#ifndef SC_RENDER_VOLUME_ISO_RENDERER_H
#define SC_RENDER_VOLUME_ISO_RENDERER_H

#include "render/frame.h"
#include "render/material/material_gpu.h"
#include "render/volume/interval_list.h"
#include "render/volume/iso_cpu.h"
#include "render/volume/pass2.h"
#include "volume/hull.h"
#include "volume/raycast_cpu.h"

#define SC_ISO_MAX_VALUES 8

typedef enum sc_iso_boundary {
    SC_ISO_BOUNDARY_OFF = 0, /* the boundary is not drawn (only classifies segments) */
    SC_ISO_BOUNDARY_OPAQUE,  /* first entry into the model, coloured by the field; rays stop there */
    SC_ISO_BOUNDARY_TRANSPARENT
} sc_iso_boundary;

typedef enum sc_iso_backend {
    SC_ISO_BACKEND_AUTO = 0, /* the C backend on a software renderer, else the GPU */
    SC_ISO_BACKEND_GPU,      /* passes 1-3 as GL passes */
    SC_ISO_BACKEND_CPU       /* passes 1-3 in C on all cores (iso_cpu.h), written by the GPU */
} sc_iso_backend;

typedef struct sc_iso_renderer_desc {
    const double *values; /* isovalues (1..SC_ISO_MAX_VALUES) */
    const float *alphas;  /* per value, NULL = all opaque; alpha < 1: semi-transparent */
    int n_values;
    sc_iso_boundary boundary;
    float boundary_alpha;        /* transparent boundary; 0 = 0.3 */
    double range_min, range_max; /* transfer function range; both 0 = the field's range */
    int object_id;
    sc_face_method face_method; /* comparison variants of the C references */
    sc_iso_method iso_method;
    double equidistant_step;     /* SC_ISO_EQUIDISTANT; 0 = one pixel */
    uint32_t ilist_budget_pages; /* initial interval-list budget; 0 = one page per pixel */
    sc_ilist_sort sort;
    sc_iso_backend backend;
    int threads;                 /* C backend: 0 = every online core */
    sc_iso_progress_fn progress; /* fraction of the frame's rays done, NULL = none; the GPU
                                    backend reports per row of pass-3 tiles */
    void *progress_user;
    /* A programmable material (sc_material.h) run on every hit, isosurfaces and boundary, after
     * the transfer function's colour; NULL = none. Its displacement stage does not apply (no
     * vertices). The caller keeps it alive while the renderer exists. */
    const sc_material *program;
} sc_iso_renderer_desc;

/* What the last draw did (for `bench iso` and the tests). */
typedef struct sc_iso_renderer_stats {
    sc_ilist_stats ilist;
    int reruns;                           /* pass-1 re-runs after an interval-list overflow */
    uint32_t budget;                      /* interval-list budget in pages after the draw */
    double ms_lists, ms_sort, ms_raycast; /* GPU time of passes 1, 2, 3; the C backend: 0, 0 and
                                             the wall time of its passes 1-3 */
    int faces_drawn;                      /* hulls rasterised after culling */
    sc_iso_backend backend;               /* the one that drew (GPU or CPU) */
    int threads;                          /* C backend: threads that ran */
} sc_iso_renderer_stats;

typedef struct sc_iso_renderer sc_iso_renderer;

/* Uploads cells (Bézier geometry + field coefficients), faces with adjacency and the hull meshes
 * once; the caller keeps owning them and keeps them alive until the renderer is destroyed (the C
 * backend reads them at every draw). Compiles the output program for the frame's A-buffer
 * variant. SC_ERR_UNSUPPORTED for a cell degree above 7. */
sc_status sc_iso_renderer_create(const sc_frame *frame, const sc_volume_cells *cells,
                                 const sc_volume_faces *faces, const sc_volume_hull *hulls,
                                 const sc_iso_renderer_desc *desc, sc_iso_renderer **out, sc_error *err);
void sc_iso_renderer_destroy(sc_iso_renderer *r);
/* New isovalues and opacities (desc's values / alphas / n_values) for the next draws: only the
 * face culling is redone on the CPU; the uploaded model, the hulls and the compiled pass-3
 * program stay (the values are uniforms). */
sc_status sc_iso_renderer_set_values(sc_iso_renderer *r, const double *values, const float *alphas, int n,
                                     sc_error *err);
/* An sc_geometry_draw_fn: pass it with the renderer to sc_frame_add_geometry. */
sc_status sc_iso_renderer_draw(void *renderer, const sc_frame *frame, sc_error *err);
/* Adds it to the frame: as speculative geometry (render/frame.c) where its material may write
 * alpha and every layer and the boundary are opaque now, else as A-buffer geometry. Add it again
 * after sc_iso_renderer_set_values changes the opacities (a stale registration stays correct:
 * its twin's transparent hits make the frame miss and redraw). */
sc_status sc_iso_renderer_add_to_frame(sc_iso_renderer *renderer, sc_frame *frame, sc_error *err);
void sc_iso_renderer_get_stats(const sc_iso_renderer *r, sc_iso_renderer_stats *stats);
/* Warnings, not errors: SC_ERR_INVALID with a message naming the first problem, SC_OK when
 * there is none. Problems: an isovalue outside the field's range (the bounds of its Bézier
 * coefficients, which contain every value, so no isosurface can exist there); a geometry that
 * folds over itself (volume/folds.h: isosurfaces and boundary are ill-defined there). The CLI
 * prints them and fails with --strict. */
sc_status sc_iso_renderer_check(const sc_iso_renderer *r, sc_error *warning);
/* The backend draws will use (AUTO resolved against the frame's context). */
sc_iso_backend sc_iso_renderer_backend(const sc_iso_renderer *r);
/* Pixel footprint in world units the draw uses (t_min and the root-isolation offset): the
 * height of one pixel at the distance of the model centre (orthographic: at every depth). */
double sc_iso_renderer_pixel(const sc_camera *camera, sc_box3 model_box);

#endif
