/* Benchmarks that reproduce the thesis's tables, as library functions: `splinecast bench NAME`
 * parses its arguments into one of the descriptors below and calls the function; tests and
 * other programs call them directly.
 *
 *   sc_error err = {0};
 *   if (sc_bench_aa_run(&(sc_bench_aa_desc){ .size = 128,
 *                                            .output = { .append = "bench/RESULTS.md" } }, &err) != SC_OK)
 *       ...
 *
 * Zero fields mean the documented default. Each bench prints its Markdown table(s) to
 * output.out as rows are measured and, with output.append, appends them together with the
 * machine (CPU model, cores), date and command line to a Markdown log (bench/RESULTS.md).
 * Models that cannot be imported are skipped with a line on output.log; the bench fails only
 * when nothing could be measured or the GPU / the log file fails. Benchmarks create their own
 * GPU context where they need one. Timings are honest measurements of this machine: compare
 * ratios within one run. Not thread-safe (one GL context per bench run). */
#ifndef SPLINECAST_SC_BENCH_H
#define SPLINECAST_SC_BENCH_H

#include "splinecast/sc_export.h"
#include "splinecast/sc_status.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Where a bench writes. */
typedef struct sc_bench_output {
    FILE *out;          /* tables as measured; NULL = stdout */
    FILE *log;          /* skipped models and notes; NULL = stderr */
    const char *append; /* Markdown log the tables are appended to; NULL = none */
    int argc;           /* the command recorded in the log, verbatim, argv[0] the program; argc 0 = */
    char *const *argv;  /* the process's own command line (/proc/self/cmdline) */
} sc_bench_output;

/* Appends "## title", machine, date, the command (argv, else the process's real command line) and
 * `table` (Markdown) to the file path, creating it with a short header if it is missing. SC_ERR_IO names
 * the file when it cannot be written. */
SC_API sc_status sc_bench_append(const char *path, const char *title, const char *table, int argc,
                                 char *const *argv, sc_error *err);

/* Thesis Table 3.3 on the CPU: each face's domain classified on a grid x grid lattice with the
 * kd, SF2009 double-binary and curve-list trim methods (parity alone, and with the coverage
 * boundary search); partition bytes and times relative to SF2009. */
typedef struct sc_bench_trim_desc {
    const char *const *files; /* IGES models; n_files 0 = every .igs/.iges of ../shared/data/iges */
    int n_files;
    int grid; /* lattice points per side per face; 0 = 64 (1..4096) */
    sc_bench_output output;
} sc_bench_trim_desc;
SC_API sc_status sc_bench_trim_run(const sc_bench_trim_desc *desc, sc_error *err);

/* Thesis Table 3.3 on the GPU: each trimmed face's domain drawn as a full-viewport triangle
 * into a size x size target whose fragment shader classifies with each method; GPU ms. */
typedef struct sc_bench_trim_gpu_desc {
    const char *const *files; /* as in sc_bench_trim_desc */
    int n_files;
    int size; /* target side in pixels; 0 = 256 */
    sc_bench_output output;
} sc_bench_trim_gpu_desc;
SC_API sc_status sc_bench_trim_gpu_run(const sc_bench_trim_gpu_desc *desc, sc_error *err);

/* Thesis Table 3.4 extended to silhouettes: a top-view close-up of trimtest (trim edges) and the
 * sphere and torus samples and corpus hammer.iges in the iso view (silhouettes; the corpus part
 * is skipped when ../shared/data is absent), each rendered with none / fxaa / ss:2 / ss:4 (trim
 * supersampling) / ssaa:2 / ssaa:4 (whole-image supersampling) / coverage anti-aliasing against a
 * reference x reference supersampled render of the whole image: RMSE, PSNR, SSIM, median GPU ms
 * and its ratio to none; under each table coverage against ssaa:4 (issue #12's target). */
typedef struct sc_bench_aa_desc {
    const char *model; /* trim-edge scene; NULL = samples/trimtest.igs (scene paths relative to the cwd) */
    int size;          /* image side in pixels; 0 = 128 (16..4096) */
    double zoom;       /* zoom of the trim scene's fitted top view; 0 = 2.5 */
    int frames;        /* timed frames per mode, the median is reported; 0 = 9 */
    int reference;     /* K x K supersampled reference; 0 = 16 (2..16, size * K <= 8192) */
    int trim_only;     /* 1: only the trim-edge scene */
    const char *samples_dir; /* sphere.igs and torus.igs; NULL = "samples" */
    const char *dump_dir;    /* non-NULL: each mode's image and its error image against the
                              * reference as PNGs in this (existing) folder */
    sc_bench_output output;
} sc_bench_aa_desc;
SC_API sc_status sc_bench_aa_run(const sc_bench_aa_desc *desc, sc_error *err);

/* Thesis Table 4.2 and the §4.8 variant comparisons for the isosurface ray caster over
 * samples/beam_stress.xml and every volume of ../shared/data/volumes, then the interval method
 * against the grid-based caster of [141] (Fig. 4.14). */
typedef struct sc_bench_iso_desc {
    int width, height;           /* GPU frame; 0 = 64 x 64 */
    int ray_width, ray_height;   /* resolution of the C variant rays; 0 = 1024 x 1024 */
    int rays;                    /* C rays per model; 0 = 100, negative = none */
    int max_cells;               /* models with more cells are skipped; 0 = no limit */
    int grid_width, grid_height; /* frame of the grid comparison; 0 = width x height */
    int vs_vtk;                  /* only the comparison with VTK's Tessellate + Contour (issue 13 §3):
                                    C backend vs VTK at vtk_size^2 against the exact plane x = c */
    int vtk_size;                /* 0 = 512 */
    const char *models;          /* comma-separated parts of file names: only the models whose path
                                    contains one of them (NULL = every model) */
    sc_bench_output output;
} sc_bench_iso_desc;
SC_API sc_status sc_bench_iso_run(const sc_bench_iso_desc *desc, sc_error *err);

/* Thesis Table 5.1 and Fig. 5.10 for the A-buffer strategies (§5.6) on the procedural stress
 * scenes of src/render/mesh/stress_scene.h at constant opacity 0.5, saturation 0.98: per
 * strategy the 1st stage (geometry pass: gathering, and sorting for pre-sort) and 2nd stage
 * (composite: sorting for post-sort, shading, blending) GPU ms, median of `frames`, and the
 * scene's transparent fragments; then Fig. 5.10 — draw time of 1..max_planes view-filling planes
 * front to back and back to front, opacity 0.3 and 0.6, saturation 0.99, with the default
 * early-terminating pre-sort — as a table and an SVG plot; then the hairball ratio pre-sort with
 * early termination / PostSort (thesis 58.0 / 780.4 ms); §5.6's opaque-only overhead (alpha
 * forced to 1.0 against the A-buffer path compiled out; the two variants' frames interleaved,
 * GPU, wall and process CPU time, with the per-frame ratios' median and quartiles); then the
 * lights table (§5.5.3–5.5.4):
 * the glass gallery under 1, 32, 256 and 1024 point lights, PBR, whole-frame GPU ms with the
 * light grid (the probe's rasterisation) and without culling (src/bench/bench_oit_lights.c). */
typedef struct sc_bench_oit_desc {
    int size;          /* square frame side in pixels; 0 = 128 (16..1024) */
    int frames;        /* timed frames per row, the median is reported; 0 = 3 */
    int max_planes;    /* Fig. 5.10 sweep up to this many planes; 0 = 64 (2..512) */
    int tubes;         /* hairball tubes; 0 = 1500 */
    const char *svg;   /* Fig. 5.10 plot written here; NULL = none */
    unsigned sections; /* SC_BENCH_OIT_* bits; 0 = all */
    sc_bench_output output;
} sc_bench_oit_desc;
/* sc_bench_oit_desc.sections: Table 5.1 with the hairball ratio, §5.6's opaque-only overhead,
 * Fig. 5.10's plane sweep, the lights table. */
enum {
    SC_BENCH_OIT_TABLE = 1u,
    SC_BENCH_OIT_OVERHEAD = 2u,
    SC_BENCH_OIT_PLANES = 4u,
    SC_BENCH_OIT_LIGHTS = 8u
};
SC_API sc_status sc_bench_oit_run(const sc_bench_oit_desc *desc, sc_error *err);

/* Thesis-size models (Table 3.1 class): for each size a model generated from the project's own
 * primitives (src/bench/scale_model.c: bicubic patches with elliptic holes of cubic pieces) is
 * written as IGES by the project's writer into `dir`, imported, preprocessed (trim partitions,
 * serially and on `threads` threads, checked byte-identical), uploaded and rendered: import,
 * preprocessing and GPU frame times, GPU upload bytes and the process's peak memory
 * (getrusage). The files are removed afterwards unless `keep`. */
typedef struct sc_bench_scale_desc {
    const int *faces; /* model sizes in faces; n_sizes 0 = 10 000, 40 000, 146 000 */
    int n_sizes;
    int holes_per_face; /* mean holes per face (4 cubic curves each, plus 4 outer lines); 0 = 1 */
    int width, height;  /* frame; 0 = 1280 x 720 */
    int frames;         /* timed frames after one warm-up, median reported; 0 = 3, < 0 = no rendering */
    int threads;        /* parallel preprocessing threads; 0 = every core */
    const char *dir;    /* where the IGES files go; NULL = $TMPDIR or /tmp */
    int keep;           /* keep the IGES files */
    sc_bench_output output;
} sc_bench_scale_desc;
SC_API sc_status sc_bench_scale_run(const sc_bench_scale_desc *desc, sc_error *err);

/* Thesis §6.7, Tables 6.1 and 6.2: stereo warping (include/splinecast/sc_stereo.h, cyclops) on a
 * CAD assembly of corpus IGES parts (../shared/data/iges, or the bundled samples), the hairball
 * and the glass gallery. Per scene and reduction (Didyk min/max, cross, partial cross kernel):
 * warp-grid triangles per eye and their ratio to Didyk's, quadtree ms in C and GLSL, grid and
 * warp ms, PSNR / SSIM (luma, Wang et al.) of the warped eyes against the rendered eyes; per
 * hole filling (rubber sheets, stretch inpainting, the depth-aware pyramid): PSNR / SSIM; and the
 * time of rendering one eye against warping it, in the same run. The grids at matched quality:
 * Didyk's grid over a sweep of its disparity threshold and the irregular grid over a sweep of its
 * bending tolerance, triangles and PSNR each, and per Didyk threshold the fewest irregular-grid
 * triangles within 0.1 dB of its PSNR. The centre view is rendered once per scene and size and
 * reused by every warp of it. */
typedef struct sc_bench_warp_desc {
    int width, height;        /* per eye; 0 = 512 x 288 */
    double separation;        /* eye separation / convergence distance; 0 = 1/30 */
    int tubes;                /* hairball tubes; 0 = 600 */
    const char *const *files; /* CAD parts; n_files 0 = the default corpus parts */
    int n_files;
    /* Fig. 6.15: the CAD and hairball scenes at 1280x720, 1920x1080, 2560x1440 and 3840x2160
     * (primitives and ms per stage, Didyk and the irregular grid) after the tables */
    int scaling;
    /* SVG plots: PREFIX-grids.svg (Fig. 6.12/6.13: triangles and grid + warp ms per reduction) and,
     * with scaling, PREFIX-scaling.svg (Fig. 6.15); NULL = none */
    const char *svg;
    sc_bench_output output;
} sc_bench_warp_desc;
SC_API sc_status sc_bench_warp_run(const sc_bench_warp_desc *desc, sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
