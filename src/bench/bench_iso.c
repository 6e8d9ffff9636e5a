/* bench iso (sc_bench.h; `splinecast bench iso` in apps/splinecast/cmd_bench_iso.c parses into the
 * descriptor).
 * Table 4.2 of the thesis for the isosurface ray caster: list fragments and GPU time of list
 * generation (pass 1), sorting (pass 2) and ray casting (pass 3) for the beam sample and every
 * volume of ../shared/data/volumes (field x*y + z fitted on each patch), and the variant
 * comparisons of the C references on N pixel rays of the same view rendered at --ray-size
 * (default 1024x1024, the thesis's window for ch. 4; the pixel footprint sets t_min and the
 * equidistant step): adaptive vs equidistant (one-pixel step) point evaluations (Fig. 4.15), and
 * rays whose first isosurface hit disagrees with the independent reference
 * (sc_volume_iso_reference) for adaptive sampling, equidistant sampling and the two-hit
 * heuristic (Fig. 4.12), so that the evaluation counts are compared at measured accuracy.
 * --max-cells skips bigger models (llvmpipe runs the unoptimised pass 3 at a few hundred cells
 * for minutes). Rows are printed as they are measured. Dispatched by `splinecast bench` (cmd_bench.c).
 * A second table compares the interval method with the grid-based ray caster of [141] (Fig. 4.14)
 * on every pixel of a --grid-size frame (default --size) of the same view, both in C on the CPU. */
#include "bench/bench_iso_vtk.h"
#include "splinecast/sc_bench.h"

#include "core/alloc.h"
#include "core/clock.h"
#include "core/error.h"
#include "io/gismo_xml.h"
#include "render/volume/hull_tiles.h"
#include "render/volume/iso_renderer.h"
#include "volume/field_fit.h"
#include "volume/grid_caster.h"
#include "volume/iso_reference.h"
#include "volume/ray_intervals.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_MODELS = 64, GRID_CMP_REPEATS = 3, GRID_CMP_METHODS = 3 };

typedef struct bench_row {
    char name[64];
    int cells, faces_drawn;
    unsigned long long fragments;
    double ms_lists, ms_sort, ms_raycast;
    long evals_adaptive, evals_equidistant;
    int rays, miss_root, miss_equidistant, miss_two;
} bench_row;

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Cells of a file: the beam's von_mises, otherwise the generated field. */
static sc_status load_cells(const char *path, const char *field, const sc_expr *gen, sc_volume_cells **out,
                            sc_error *err)
{
    sc_volume_model *m = NULL;
    sc_status st = sc_gismo_xml_read(path, &m, err);
    if (st == SC_OK && !field)
        st = sc_field_add_expr(m, "gen", gen, err);
    if (st == SC_OK)
        st = sc_volume_cells_from_model(m, field ? field : "gen", SC_VOLUME_REDUCE_MAGNITUDE, out, err);
    sc_volume_model_destroy(m);
    return st;
}

/* Cells (see load_cells), faces and hulls of a file; models above max_cells (> 0) are skipped
 * with SC_ERR_UNSUPPORTED. The caller frees what was built, also on failure. */
static sc_status load_scene(const char *path, const char *field, const sc_expr *gen, int max_cells,
                            sc_volume_cells **cells, sc_volume_faces **faces, sc_volume_hull **hulls,
                            sc_error *err)
{
    sc_status st = load_cells(path, field, gen, cells, err);
    if (st == SC_OK && max_cells > 0 && (*cells)->n_cells > max_cells)
        st = sc_error_set(err, SC_ERR_UNSUPPORTED, path, 0, -1, "%d cells > --max-cells %d",
                          (*cells)->n_cells, max_cells);
    if (st == SC_OK)
        st = sc_volume_faces_build(*cells, NULL, faces, err);
    if (st == SC_OK)
        st = sc_volume_hulls_build(*faces, hulls, err);
    return st;
}

/* One CPU ray with the given variants; returns the first opaque hit's t or INFINITY. */
static double cpu_ray(const sc_volume_cells *cells, const sc_volume_faces *faces, const sc_volume_hull *hulls,
                      const sc_ray_frame *fr, double iso, double pixel, sc_face_method fm, sc_iso_method im,
                      long *evals)
{
    sc_raycast_result res;
    const double t = sc_volume_raycast_first_hit(cells, faces, hulls, fr, iso, pixel, fm, im, &res);
    if (evals)
        *evals += res.iso_point_evals;
    return t;
}

sc_status sc_bench_iso_camera(const sc_volume_cells *cells, int w, int h, sc_camera *cam, sc_error *err)
{
    const double diag = sc_box3_diag(cells->aabb);
    const sc_vec3 centre = sc_v3_scale(sc_v3_add(cells->aabb.min, cells->aabb.max), 0.5);
    sc_status st = sc_camera_view("iso", centre, 0.5 * diag, w, h, cam, err);
    if (st == SC_OK) {
        sc_camera_fit(cam, centre, 0.5 * diag);
        sc_camera_zoom(cam, 1.8);
    }
    return st;
}

static sc_status bench_model(sc_gpu_context *gpu, const char *path, const char *field, const sc_expr *gen,
                             int w, int h, int rw, int rh, int rays, int max_cells, bench_row *row,
                             sc_error *err)
{
    sc_volume_cells *cells = NULL;
    sc_volume_faces *faces = NULL;
    sc_volume_hull *hulls = NULL;
    sc_frame *frame = NULL;
    sc_iso_renderer *r = NULL;
    sc_status st = load_scene(path, field, gen, max_cells, &cells, &faces, &hulls, err);
    if (st != SC_OK)
        goto done;
    const double iso = 0.5 * (cells->attr_min + cells->attr_max), diag = sc_box3_diag(cells->aabb);
    sc_camera cam;
    st = sc_bench_iso_camera(cells, w, h, &cam, err);
    if (st != SC_OK)
        goto done;
    const sc_frame_desc fd = {.width = w, .height = h};
    const sc_iso_renderer_desc d = {.values = &iso, .n_values = 1, .backend = SC_ISO_BACKEND_GPU};
    st = sc_frame_create(gpu, &fd, &frame, err);
    if (st == SC_OK)
        st = sc_iso_renderer_create(frame, cells, faces, hulls, &d, &r, err);
    if (st == SC_OK) {
        sc_frame_set_camera(frame, &cam);
        st = sc_frame_add_geometry(frame, sc_iso_renderer_draw, r, err);
    }
    if (st == SC_OK)
        st = sc_frame_render(frame, err); /* warm-up: first-use costs of the driver */
    if (st == SC_OK)
        st = sc_frame_render(frame, err);
    if (st != SC_OK)
        goto done;
    sc_iso_renderer_stats s;
    sc_iso_renderer_get_stats(r, &s);
    const char *base = strrchr(path, '/');
    snprintf(row->name, sizeof row->name, "%s", base ? base + 1 : path);
    row->cells = cells->n_cells, row->faces_drawn = s.faces_drawn;
    row->fragments = (unsigned long long)s.ilist.fragments;
    row->ms_lists = s.ms_lists, row->ms_sort = s.ms_sort, row->ms_raycast = s.ms_raycast;
    /* Variant comparisons on a fixed pseudo-random set of pixels (seed 12345) of the same view
     * at the ray resolution. */
    sc_camera rcam;
    st = sc_bench_iso_camera(cells, rw, rh, &rcam, err);
    if (st != SC_OK)
        goto done;
    const double pixel = sc_iso_renderer_pixel(&rcam, cells->aabb), tol = 1e-3 * diag;
    uint64_t seed = 12345;
    for (int k = 0; k < rays; ++k) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        const double px = (double)((seed >> 33) % (uint64_t)rw) + 0.5;
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        const double py = (double)((seed >> 33) % (uint64_t)rh) + 0.5;
        sc_vec3 o, dir;
        sc_camera_ray(&rcam, px, py, &o, &dir);
        const double oo[3] = {o.x, o.y, o.z}, dd[3] = {dir.x, dir.y, dir.z};
        sc_ray_frame fr;
        sc_volume_ray_frame(oo, dd, &fr);
        double t_ref;
        int c_ref;
        const double ref =
            sc_volume_iso_reference(cells, oo, dd, iso, NULL, &t_ref, &c_ref) ? t_ref : INFINITY;
        const double ta = cpu_ray(cells, faces, hulls, &fr, iso, pixel, SC_FACE_ROOT_ISOLATION,
                                  SC_ISO_ADAPTIVE, &row->evals_adaptive);
        const double te = cpu_ray(cells, faces, hulls, &fr, iso, pixel, SC_FACE_ROOT_ISOLATION,
                                  SC_ISO_EQUIDISTANT, &row->evals_equidistant);
        const double t2 =
            cpu_ray(cells, faces, hulls, &fr, iso, pixel, SC_FACE_TWO_HITS, SC_ISO_ADAPTIVE, NULL);
        row->miss_root += isinf(ref) != isinf(ta) || (!isinf(ref) && fabs(ta - ref) > tol);
        row->miss_equidistant += isinf(ref) != isinf(te) || (!isinf(ref) && fabs(te - ref) > tol);
        row->miss_two += isinf(ref) != isinf(t2) || (!isinf(ref) && fabs(t2 - ref) > tol);
        ++row->rays;
    }
done:
    sc_iso_renderer_destroy(r);
    sc_frame_destroy(frame);
    if (hulls)
        sc_volume_hulls_free(hulls, faces->n_faces);
    sc_volume_faces_destroy(faces);
    sc_volume_cells_destroy(cells);
    return st;
}

/* The GPU rows' setting and the table head. */
static void print_header(FILE *f, int w, int h, int rw, int rh, const char *device)
{
    fprintf(f, "%dx%d, %s; variants on C rays at %dx%d\n\n", w, h, device, rw, rh);
    fprintf(f, "| model | cells | faces drawn | #fragments | list generation ms | sorting ms | ray casting "
               "ms | GPU ms "
               "| point evals adaptive/equidistant | misses adaptive / equidistant / two hits (of rays) |\n");
    fprintf(f, "|---|---|---|---|---|---|---|---|---|---|\n");
}

static void print_rows(FILE *f, const bench_row *rows, int n)
{
    for (int i = 0; i < n; ++i) {
        const bench_row *r = &rows[i];
        const double ratio =
            r->evals_equidistant > 0 ? (double)r->evals_adaptive / (double)r->evals_equidistant : 0;
        fprintf(
            f, "| %s | %d | %d | %llu | %.1f | %.1f | %.1f | %.1f | %ld / %ld (%.3f) | %d / %d / %d (%d) |\n",
            r->name, r->cells, r->faces_drawn, r->fragments, r->ms_lists, r->ms_sort, r->ms_raycast,
            r->ms_lists + r->ms_sort + r->ms_raycast, r->evals_adaptive, r->evals_equidistant, ratio,
            r->miss_root, r->miss_equidistant, r->miss_two, r->rays);
    }
}

/* --- interval method vs the grid-based ray caster of Üffinger et al. [141] (§4.8, Fig. 4.14) --- */

typedef struct method_stats {
    double ms_list, ms_kernel; /* interval list generation | sc_volume_raycast_cpu */
    long rays_kernel;          /* rays with a non-empty list */
    long intervals;            /* face intervals handed to the kernel */
    long point_evals;          /* all of the kernel's (face sampling, segments, isosurface search) */
    int disagree;              /* first hit differs from sc_volume_iso_reference (1e-3 diag) */
} method_stats;

typedef struct grid_row {
    char name[64];
    int cells, faces, pixels;
    method_stats ms[GRID_CMP_METHODS]; /* interval method, grid, grid with the two-hit heuristic */
    double ms_grid_build, grid_mean_per_cell;
    size_t grid_bytes;
    int grid_res[3], grid_max_per_cell;
    long grid_cells_visited, box_tests;
} grid_row;

/* One pixel's ray through one method: the list (timed), then the kernel (timed). */
/* The interval method's list is that of the hulls in the pixel's screen tile (hull_tiles.h, the
 * CPU stand-in for pass 1's rasterisation), the grid's that of its traversal. */
static double grid_cmp_ray(const sc_volume_cells *cells, const sc_volume_faces *faces,
                           const sc_volume_hull *hulls, const sc_hull_tiles *tiles, double px, double py,
                           const sc_grid_caster *grid, sc_grid_mailbox *mb, sc_face_method fm,
                           const sc_ray_frame *fr, double iso, double pixel, sc_grid_ray_stats *gs,
                           method_stats *ms)
{
    static sc_face_interval iv[SC_RAYCAST_MAX_INTERVALS];
    const double t0 = sc_clock_now();
    int n_cand = 0;
    const int *cand = grid ? NULL : sc_hull_tiles_at(tiles, px, py, &n_cand);
    const int n =
        grid ? sc_grid_caster_ray(grid, mb, cells, faces, fr, &iso, 1, iv, SC_RAYCAST_MAX_INTERVALS, NULL, gs)
             : sc_volume_ray_intervals_among(cells, faces, hulls, fr, &iso, 1, cand, n_cand, iv,
                                             SC_RAYCAST_MAX_INTERVALS, NULL);
    const double t1 = sc_clock_now();
    const sc_iso_layer layer = {.value = iso, .opaque = 1};
    const sc_raycast_desc d = {.pixel = pixel, .layers = &layer, .n_layers = 1, .face_method = fm};
    sc_raycast_result res;
    sc_volume_raycast_cpu(cells, faces, fr, iv, n, &d, &res);
    ms->ms_list += 1e3 * (t1 - t0), ms->ms_kernel += 1e3 * (sc_clock_now() - t1);
    ms->rays_kernel += n > 0, ms->intervals += n, ms->point_evals += res.point_evals;
    return res.hit ? res.opaque.t : INFINITY;
}

/* Ray of pixel k (row-major) of a frame w pixels wide. */
static void grid_cmp_pixel(const sc_camera *cam, int w, int k, sc_ray_frame *fr)
{
    sc_vec3 o, dir;
    sc_camera_ray(cam, k % w + 0.5, k / w + 0.5, &o, &dir);
    const double oo[3] = {o.x, o.y, o.z}, dd[3] = {dir.x, dir.y, dir.z};
    sc_volume_ray_frame(oo, dd, fr);
}

/* Every pixel of a w x h frame of the Table 4.2 view, single-threaded C, both methods. */
static sc_status grid_cmp_model(const char *path, const char *field, const sc_expr *gen, int w, int h,
                                int max_cells, grid_row *row, sc_error *err)
{
    sc_volume_cells *cells = NULL;
    sc_volume_faces *faces = NULL;
    sc_volume_hull *hulls = NULL;
    sc_grid_caster *grid = NULL;
    sc_grid_mailbox mb = {0};
    sc_status st = load_scene(path, field, gen, max_cells, &cells, &faces, &hulls, err);
    const double t_build = sc_clock_now();
    if (st == SC_OK)
        st = sc_grid_caster_build(faces, NULL, &grid, err);
    row->ms_grid_build = 1e3 * (sc_clock_now() - t_build);
    if (st == SC_OK)
        st = sc_grid_mailbox_init(&mb, grid, err);
    sc_camera cam;
    const double diag = cells ? sc_box3_diag(cells->aabb) : 0;
    if (st == SC_OK)
        st = sc_bench_iso_camera(cells, w, h, &cam, err); /* the view of the Table 4.2 rows */
    if (st != SC_OK)
        goto done;
    const char *base = strrchr(path, '/');
    snprintf(row->name, sizeof row->name, "%s", base ? base + 1 : path);
    row->cells = cells->n_cells, row->faces = faces->n_faces, row->pixels = w * h;
    row->grid_bytes = grid->bytes, row->grid_max_per_cell = grid->max_per_cell;
    memcpy(row->grid_res, grid->res, sizeof row->grid_res);
    row->grid_mean_per_cell = grid->n_nonempty ? (double)grid->n_entries / grid->n_nonempty : 0;
    const double iso = 0.5 * (cells->attr_min + cells->attr_max), tol = 1e-3 * diag;
    const double pixel = sc_iso_renderer_pixel(&cam, cells->aabb);
    const int n_px = w * h;
    double *t_first = sc_calloc((size_t)n_px * GRID_CMP_METHODS, sizeof *t_first);
    if (!t_first) {
        st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "no memory for %d pixels", n_px);
        goto done;
    }
    /* One method at a time over the whole frame, alternating, GRID_CMP_REPEATS times, keeping the
     * fastest pass of each: interleaved per pixel, the second method ran on caches the first had
     * warmed for the same ray (~20 % faster kernels on identical work), and the machine is shared.
     * Method 2 is [141] as published: the grid's intervals with the two-hit heuristic. */
    sc_grid_ray_stats gs = {0};
    for (int rep = 0; rep < GRID_CMP_REPEATS; ++rep)
        for (int m = 0; m < GRID_CMP_METHODS; ++m) {
            method_stats pass = {0};
            const sc_face_method fm = m == 2 ? SC_FACE_TWO_HITS : SC_FACE_ROOT_ISOLATION;
            sc_hull_tiles tiles = {0};
            if (m == 0) { /* binning the hulls is part of the interval method's list step */
                const double tb = sc_clock_now();
                st = sc_hull_tiles_build(cells, faces, hulls, &cam, &iso, 1, 8, &tiles, err);
                pass.ms_list += 1e3 * (sc_clock_now() - tb);
                if (st != SC_OK) {
                    free(t_first);
                    goto done;
                }
            }
            for (int k = 0; k < n_px; ++k) {
                sc_ray_frame fr;
                grid_cmp_pixel(&cam, w, k, &fr);
                t_first[GRID_CMP_METHODS * k + m] =
                    grid_cmp_ray(cells, faces, hulls, &tiles, k % w + 0.5, k / w + 0.5, m ? grid : NULL, &mb,
                                 fm, &fr, iso, pixel, m == 1 && rep == 0 ? &gs : NULL, &pass);
            }
            sc_hull_tiles_free(&tiles);
            method_stats *best = &row->ms[m];
            if (rep == 0)
                *best = pass;
            best->ms_list = fmin(best->ms_list, pass.ms_list);
            best->ms_kernel = fmin(best->ms_kernel, pass.ms_kernel);
        }
    for (int k = 0; k < n_px; ++k) {
        sc_ray_frame fr;
        grid_cmp_pixel(&cam, w, k, &fr);
        double t_ref;
        int c_ref;
        const double ref =
            sc_volume_iso_reference(cells, fr.o, fr.d, iso, NULL, &t_ref, &c_ref) ? t_ref : INFINITY;
        for (int m = 0; m < GRID_CMP_METHODS; ++m) {
            const double t = t_first[GRID_CMP_METHODS * k + m];
            row->ms[m].disagree += isinf(ref) != isinf(t) || (!isinf(ref) && fabs(t - ref) > tol);
        }
    }
    free(t_first);
    row->grid_cells_visited = gs.grid_cells, row->box_tests = gs.box_tests;
done:
    sc_grid_mailbox_free(&mb);
    sc_grid_caster_destroy(grid);
    if (hulls)
        sc_volume_hulls_free(hulls, faces->n_faces);
    sc_volume_faces_destroy(faces);
    sc_volume_cells_destroy(cells);
    return st;
}

static void grid_cmp_header(FILE *f, int w, int h)
{
    fprintf(
        f,
        "%dx%d pixels per model (every pixel of the Table 4.2 view), isovalue = mid-range, single-threaded "
        "C on the CPU, the same kernel (sc_volume_raycast_cpu, adaptive search) for all. interval = hull "
        "lists + root isolation; grid = the lists of [141] + root isolation; grid 2-hit = the lists of "
        "[141] + the two-hit heuristic (as [141] publishes it). list = interval list generation (ray-hull "
        "intervals of every culled face | grid DDA + parallelepiped slabs), kernel = pass 3; rays = rays "
        "with a non-empty list; intervals = face intervals processed; evals = point evaluations; wrong = "
        "pixels whose first hit differs from sc_volume_iso_reference by more than 1e-3 of the model "
        "diagonal. Preprocessing of the grid (not in the ms): build ms, KiB, resolution, mean / max "
        "faces per non-empty grid cell.\n\n",
        w, h);
    fprintf(f,
            "| model | cells | faces | interval: list ms | kernel ms | total ms | rays | intervals | evals | "
            "wrong | grid: list ms | kernel ms | total ms | rays | intervals | evals | wrong | grid cells "
            "walked | box tests | time grid/interval | kernel time grid/interval | evals grid/interval | "
            "grid 2-hit: kernel ms | evals | wrong | grid build ms | grid KiB | grid res | faces/cell mean, "
            "max |\n");
    fprintf(f,
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
            "---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n");
}

static void grid_cmp_print(FILE *f, const grid_row *r)
{
    const method_stats *a = &r->ms[0], *b = &r->ms[1], *c = &r->ms[2];
    const double ta = a->ms_list + a->ms_kernel, tb = b->ms_list + b->ms_kernel;
    fprintf(f,
            "| %s | %d | %d | %.1f | %.1f | %.1f | %ld | %ld | %ld | %d | %.1f | %.1f | %.1f | %ld | %ld | "
            "%ld | %d "
            "| %ld | %ld | %.2f | %.2f | %.2f | %.1f | %ld | %d | %.1f | %.1f | %dx%dx%d | %.2f, %d |\n",
            r->name, r->cells, r->faces, a->ms_list, a->ms_kernel, ta, a->rays_kernel, a->intervals,
            a->point_evals, a->disagree, b->ms_list, b->ms_kernel, tb, b->rays_kernel, b->intervals,
            b->point_evals, b->disagree, r->grid_cells_visited, r->box_tests, ta > 0 ? tb / ta : 0,
            a->ms_kernel > 0 ? b->ms_kernel / a->ms_kernel : 0,
            a->point_evals > 0 ? (double)b->point_evals / (double)a->point_evals : 0, c->ms_kernel,
            c->point_evals, c->disagree, r->ms_grid_build, (double)r->grid_bytes / 1024.0, r->grid_res[0],
            r->grid_res[1], r->grid_res[2], r->grid_mean_per_cell, r->grid_max_per_cell);
}

/* The comparison table over all models, printed as measured and appended (with machine, date
 * and command) to o->append if given. */
static sc_status grid_cmp_run(char **paths, int n_paths, const sc_expr *gen, int w, int h, int max_cells,
                              const sc_bench_output *o, sc_error *err)
{
    FILE *out = o->out ? o->out : stdout, *log = o->log ? o->log : stderr;
    char *table = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&table, &len);
    if (!mem)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for the results table");
    grid_cmp_header(mem, w, h);
    fprintf(out, "\n### bench iso: interval method vs grid [141] (thesis §4.8, Fig. 4.14)\n\n");
    grid_cmp_header(out, w, h);
    /* Over all models, per method: total ms, kernel ms, point evaluations, wrong pixels. */
    double total[GRID_CMP_METHODS] = {0}, kernel[GRID_CMP_METHODS] = {0};
    long evals[GRID_CMP_METHODS] = {0}, wrong[GRID_CMP_METHODS] = {0};
    for (int i = 0; i < n_paths; ++i) {
        sc_error e = {0};
        grid_row row = {0};
        if (grid_cmp_model(paths[i], i == 0 ? "von_mises" : NULL, gen, w, h, max_cells, &row, &e) != SC_OK) {
            fprintf(log, "bench iso: %s skipped (grid comparison): %s\n", paths[i], e.message);
            continue;
        }
        grid_cmp_print(out, &row), grid_cmp_print(mem, &row);
        fflush(out);
        for (int m = 0; m < GRID_CMP_METHODS; ++m) {
            total[m] += row.ms[m].ms_list + row.ms[m].ms_kernel, kernel[m] += row.ms[m].ms_kernel;
            evals[m] += row.ms[m].point_evals, wrong[m] += row.ms[m].disagree;
        }
    }
    const char *fair =
        "\nAll models: total ms interval %.1f, grid %.1f (grid/interval %.2f); kernel alone %.1f vs %.1f ms "
        "(%.2f); point evaluations %ld vs %ld (%.2f); wrong pixels %ld vs %ld. Grid with the two-hit "
        "heuristic: kernel %.1f ms, %ld point evaluations, %ld wrong pixels. Times: the fastest of %d passes "
        "per method (alternating).\n"
        "Lists: the interval method's list step is the CPU stand-in for pass 1's rasterisation: the culled "
        "hulls binned into 8x8-pixel screen tiles by their projected bounding boxes (render/volume/"
        "hull_tiles.c, timed with the list), then each ray intersected with its tile's hulls, sorted; the "
        "grid's list step is its traversal, what [141] does per ray on the GPU too.\n";
    for (int k = 0; k < 2; ++k)
        fprintf(k ? mem : out, fair, total[0], total[1], total[0] > 0 ? total[1] / total[0] : 0, kernel[0],
                kernel[1], kernel[0] > 0 ? kernel[1] / kernel[0] : 0, evals[0], evals[1],
                evals[0] > 0 ? (double)evals[1] / (double)evals[0] : 0, wrong[0], wrong[1], kernel[2],
                evals[2], wrong[2], GRID_CMP_REPEATS);
    fclose(mem);
    const sc_status st =
        o->append
            ? sc_bench_append(o->append, "bench iso: interval method vs grid [141] (thesis §4.8, Fig. 4.14)",
                              table, o->argc, o->argv, err)
            : SC_OK;
    free(table);
    return st;
}

/* Keeps the paths that contain one of the comma-separated parts of `models` (all if NULL). */
static int keep_models(char **paths, int n, const char *models)
{
    if (!models)
        return n;
    int kept = 0;
    for (int i = 0; i < n; ++i) {
        int match = 0;
        for (const char *p = models; *p && !match;) {
            const size_t len = strcspn(p, ",");
            char part[256];
            snprintf(part, sizeof part, "%.*s", (int)(len < sizeof part ? len : sizeof part - 1), p);
            match = len > 0 && strstr(paths[i], part) != NULL;
            p += len + (p[len] == ',');
        }
        if (match)
            paths[kept++] = paths[i];
        else
            free(paths[i]);
    }
    return kept;
}

sc_status sc_bench_iso_run(const sc_bench_iso_desc *desc, sc_error *err)
{
    const sc_bench_iso_desc d = desc ? *desc : (sc_bench_iso_desc){0};
    const int w = d.width ? d.width : 64, h = d.height ? d.height : 64;
    const int rw = d.ray_width ? d.ray_width : 1024, rh = d.ray_height ? d.ray_height : 1024;
    const int rays = d.rays ? (d.rays < 0 ? 0 : d.rays) : 100, max_cells = d.max_cells;
    FILE *out = d.output.out ? d.output.out : stdout, *log = d.output.log ? d.output.log : stderr;
    if (w < 1 || h < 1 || rw < 1 || rh < 1 || w > 16384 || h > 16384 || rw > 16384 || rh > 16384 ||
        d.grid_width < 0 || d.grid_height < 0 || max_cells < 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "bench iso: a size or count is out of range");
    char *paths[MAX_MODELS];
    int n_paths = 0;
    paths[n_paths++] = strdup("samples/beam_stress.xml");
    DIR *dir = opendir("../shared/data/volumes");
    for (struct dirent *e; dir && (e = readdir(dir)) && n_paths < MAX_MODELS;) {
        const size_t len = strlen(e->d_name);
        if (len > 4 && !strcmp(e->d_name + len - 4, ".xml")) {
            char buf[512];
            snprintf(buf, sizeof buf, "../shared/data/volumes/%s", e->d_name);
            paths[n_paths++] = strdup(buf);
        }
    }
    if (dir)
        closedir(dir);
    qsort(paths + 1, (size_t)n_paths - 1, sizeof *paths, cmp_str);
    n_paths = keep_models(paths, n_paths, d.models);
    if (d.vs_vtk) {
        const sc_status vst = sc_bench_iso_vtk_run(&d, paths, n_paths, err);
        for (int i = 0; i < n_paths; ++i)
            free(paths[i]);
        return vst;
    }
    sc_gpu_context *gpu = NULL;
    sc_expr *gen = NULL;
    bench_row *rows = calloc((size_t)n_paths, sizeof *rows);
    int n_rows = 0;
    sc_status st = rows ? sc_gpu_context_create(&(sc_gpu_desc){.volumes = true}, &gpu, err)
                        : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        st = sc_expr_parse("x*y + z", &gen, err);
    char device[320] = "?";
    if (st == SC_OK) { /* the renderer that timed the rows; GALLIVM_PERF only affects llvmpipe */
        const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
        snprintf(device, sizeof device, "%s%s", caps->renderer,
                 caps->software ? ", pass 3 unoptimised (GALLIVM_PERF=nopt)" : "");
    }
    if (st == SC_OK) {
        fprintf(out, "\n### bench iso (thesis Table 4.2 and §4.8 variants)\n\n");
        print_header(out, w, h, rw, rh, device);
    }
    for (int i = 0; st == SC_OK && i < n_paths; ++i) {
        sc_error e = {0};
        if (bench_model(gpu, paths[i], i == 0 ? "von_mises" : NULL, gen, w, h, rw, rh, rays, max_cells,
                        &rows[n_rows], &e) == SC_OK) {
            print_rows(out, &rows[n_rows], 1);
            fflush(out);
            ++n_rows;
        } else {
            fprintf(log, "bench iso: %s skipped: %s\n", paths[i], e.message);
        }
    }
    if (st == SC_OK) {
        char *table = NULL;
        size_t len = 0;
        FILE *f = d.output.append ? open_memstream(&table, &len) : NULL;
        if (d.output.append && !f)
            st = sc_error_set(err, SC_ERR_NOMEM, d.output.append, 0, -1, "no memory for the results table");
        if (f) {
            print_header(f, w, h, rw, rh, device);
            print_rows(f, rows, n_rows);
            fclose(f);
            st = sc_bench_append(d.output.append, "bench iso (thesis Table 4.2 and §4.8 variants)", table,
                                 d.output.argc, d.output.argv, err);
        }
        free(table);
    }
    if (st == SC_OK)
        st = grid_cmp_run(paths, n_paths, gen, d.grid_width ? d.grid_width : w,
                          d.grid_width ? d.grid_height : h, max_cells, &d.output, err);
    sc_expr_destroy(gen);
    sc_gpu_context_destroy(gpu);
    free(rows);
    for (int i = 0; i < n_paths; ++i)
        free(paths[i]);
    return st;
}
