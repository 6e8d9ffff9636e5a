/* bench iso --vs-vtk (issue 13 §3): per volume (field x fitted on each patch's basis, isovalue
 * c = 0.5137 of the x range, so the isosurface is the plane x = c) at N x N (default 512^2):
 *  - ours: the C backend of the ray caster (render/volume/iso_cpu.c, all cores), wall time of
 *    passes 1-3;
 *  - VTK 9 through python3-vtk9, ParaView's workflow: our VTU writer (io/vtu.c) -> Tessellate
 *    (vtkTessellatorFilter, levels 2 and 3) -> Contour (bench/vtk_tessellate_contour.py), the
 *    time of the two filters (reading and rendering not counted, which favours VTK);
 *  - accuracy of both against the exact section (volume/boundary_mesh.h: closed-form ray-plane
 *    point, inside by crossing parity of a Cox-de Boor boundary mesh): pixels whose coverage
 *    disagrees, and the median eye-depth error / model diagonal. VTK's triangles are rastered by
 *    ray casting them (math/tri_bvh.h) with the same camera rays.
 * Folded volumes (volume/folds.h) have no exact reference and are skipped. */
#define _POSIX_C_SOURCE 200809L /* popen, getpid */
#include "bench/bench_iso_vtk.h"

#include "core/clock.h"
#include "core/error.h"
#include "io/gismo_xml.h"
#include "io/vtu.h"
#include "math/tri_bvh.h"
#include "render/volume/iso_cpu.h"
#include "render/volume/iso_renderer.h"
#include "volume/boundary_mesh.h"
#include "volume/expr.h"
#include "volume/field_fit.h"
#include "volume/folds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define FRACTION       0.5137 /* of the x range: not at a knot, where the plane could be an interface */
#define MESH_TRIANGLES 400000 /* the oracle's mesh, as tests/corpus_iso_exact.c */
#define N_LEVELS       2

static const int k_levels[N_LEVELS] = {2, 3};

typedef struct accuracy {
    long wrong;        /* coverage disagreements */
    double median_err; /* eye depth / diag over pixels both cover */
} accuracy;

typedef struct vtk_row {
    char name[64];
    int cells, threads;
    double ms_ours, cpu_ms_ours; /* wall, and CPU of all its threads */
    long rays;                   /* pixels our renderer traced (inside the isosurfaces' footprint) */
    accuracy ours;
    double ms_vtk[N_LEVELS]; /* Tessellate + Contour */
    long tris_vtk[N_LEVELS];
    accuracy vtk[N_LEVELS];
} vtk_row;

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* image: eye depths (0 = none), rows bottom-up like the oracle's. */
static accuracy compare(const float *image, const double *expected, int n, double diag)
{
    accuracy a = {0};
    double *errs = malloc(sizeof(double) * (size_t)n);
    long common = 0;
    for (int i = 0; i < n; ++i) {
        if ((expected[i] > 0) != (image[i] > 0))
            ++a.wrong;
        else if (expected[i] > 0 && errs)
            errs[common++] = fabs(image[i] - expected[i]) / diag;
    }
    if (errs && common) {
        qsort(errs, (size_t)common, sizeof *errs, cmp_double);
        a.median_err = errs[common / 2];
    }
    free(errs);
    return a;
}

/* The unit ray of GL pixel (x, y) (rows bottom-up) and its cos to the view axis. */
static void pixel_ray(const sc_camera *cam, const double back[3], int x, int y, double o[3], double d[3],
                      double *cos_view)
{
    sc_vec3 oo, dd;
    sc_camera_ray(cam, x + 0.5, cam->height - (y + 0.5), &oo, &dd);
    o[0] = oo.x, o[1] = oo.y, o[2] = oo.z, d[0] = dd.x, d[1] = dd.y, d[2] = dd.z;
    *cos_view = -(d[0] * back[0] + d[1] * back[1] + d[2] * back[2]);
}

/* A python3 that imports vtk (Debian's bindings are for /usr/bin/python3), or NULL. */
static const char *find_python(void)
{
    static const char *candidates[] = {"/usr/bin/python3", "python3"};
    for (int i = 0; i < 2; ++i) {
        char cmd[128];
        snprintf(cmd, sizeof cmd, "%s -c 'import vtk' >/dev/null 2>&1", candidates[i]);
        if (system(cmd) == 0)
            return candidates[i];
    }
    return NULL;
}

/* Runs the VTK script for one level; its triangles rastered into depth. */
static sc_status run_vtk(const char *python, const char *vtu, double c, int level, const char *tri_path,
                         const sc_camera *cam, const double back[3], float *depth, double *ms, long *n_tris,
                         sc_error *err)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s bench/vtk_tessellate_contour.py %s x %.17g %d %s", python, vtu, c, level,
             tri_path);
    FILE *p = popen(cmd, "r");
    double ms_t = 0, ms_c = 0;
    int got = p ? fscanf(p, "%lf %lf %ld", &ms_t, &ms_c, n_tris) : 0;
    const int rc = p ? pclose(p) : -1;
    if (got != 3 || rc != 0)
        return sc_error_set(err, SC_ERR_IO, "bench/vtk_tessellate_contour.py", 0, -1, "VTK run failed: %s",
                            cmd);
    *ms = ms_t + ms_c;
    double *tris = malloc(sizeof(double) * 9 * (size_t)(*n_tris + 1));
    FILE *f = fopen(tri_path, "rb");
    const size_t read = f && tris ? fread(tris, sizeof(double) * 9, (size_t)*n_tris, f) : 0;
    if (f)
        fclose(f);
    if (!tris || read != (size_t)*n_tris) {
        free(tris);
        return sc_error_set(err, SC_ERR_IO, tri_path, 0, -1, "cannot read VTK's contour triangles");
    }
    sc_tri_bvh bvh;
    sc_status st = sc_tri_bvh_build(tris, (int)*n_tris, &bvh, err);
    for (int y = 0; st == SC_OK && y < cam->height; ++y)
        for (int x = 0; x < cam->width; ++x) {
            double o[3], d[3], cv, t, b1, b2;
            pixel_ray(cam, back, x, y, o, d, &cv);
            depth[y * cam->width + x] =
                sc_tri_bvh_first_hit(&bvh, o, d, &t, &b1, &b2) >= 0 ? (float)(t * cv) : 0;
        }
    sc_tri_bvh_free(&bvh);
    free(tris);
    return st;
}

static sc_status vtk_model(const char *path, const char *python, int size, vtk_row *row, sc_error *err)
{
    sc_volume_model *m = NULL;
    sc_volume_cells *cells = NULL;
    sc_volume_faces *faces = NULL;
    sc_volume_hull *hulls = NULL;
    sc_expr *e = NULL;
    sc_boundary_mesh mesh = {0};
    double *expected = NULL;
    float *depth = NULL;
    const char *base = strrchr(path, '/');
    snprintf(row->name, sizeof row->name, "%s", base ? base + 1 : path);
    sc_status st = sc_gismo_xml_read(path, &m, err);
    if (st == SC_OK)
        st = sc_expr_parse("x", &e, err);
    if (st == SC_OK)
        st = sc_field_add_expr(m, "x", e, err);
    if (st == SC_OK)
        st = sc_volume_cells_from_model(m, "x", 0, &cells, err);
    int first;
    if (st == SC_OK && sc_volume_cells_folded(cells, &first) > 0)
        st = sc_error_set(err, SC_ERR_UNSUPPORTED, path, 0, first,
                          "the geometry folds over itself (cell %d): no exact reference", first);
    if (st == SC_OK)
        st = sc_volume_faces_build(cells, NULL, &faces, err);
    if (st == SC_OK)
        st = sc_volume_hulls_build(faces, &hulls, err);
    if (st == SC_OK)
        st = sc_boundary_mesh_build(&mesh, m, MESH_TRIANGLES, err);
    sc_camera cam;
    if (st == SC_OK)
        st = sc_bench_iso_camera(cells, size, size, &cam, err);
    const int n = size * size;
    if (st == SC_OK &&
        (!(expected = malloc(sizeof *expected * (size_t)n)) || !(depth = malloc(sizeof *depth * (size_t)n))))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st != SC_OK)
        goto done;
    row->cells = cells->n_cells;
    const double c = mesh.lo[0] + FRACTION * (mesh.hi[0] - mesh.lo[0]), diag = sc_box3_diag(cells->aabb);
    double view[16];
    sc_camera_view_matrix(&cam, view);
    const double back[3] = {view[8], view[9], view[10]};
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            double o[3], d[3], cv;
            pixel_ray(&cam, back, x, y, o, d, &cv);
            double t = 0;
            if (fabs(d[0]) > 0) {
                const double tp = (c - o[0]) / d[0];
                const double q[3] = {c, o[1] + tp * d[1], o[2] + tp * d[2]};
                if (tp > 0 && sc_boundary_mesh_inside(&mesh, q))
                    t = tp;
            }
            expected[y * size + x] = t * cv;
        }
    /* Ours. */
    const sc_iso_layer layer = {.value = c, .opaque = 1};
    const sc_iso_cpu_desc d = {
        .camera = &cam, .layers = &layer, .n_layers = 1, .pixel = sc_iso_renderer_pixel(&cam, cells->aabb)};
    sc_iso_cpu_image im;
    const double t0 = 1e3 * sc_clock_now();
    const clock_t c0 = clock(); /* process CPU: nothing else of the bench runs meanwhile */
    st = sc_iso_cpu_render(cells, faces, hulls, &d, &im, err);
    row->ms_ours = 1e3 * sc_clock_now() - t0;
    row->cpu_ms_ours = 1e3 * (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (st != SC_OK)
        goto done;
    row->threads = im.threads, row->rays = im.rays;
    for (int i = 0; i < n; ++i)
        depth[i] = im.pixels[i].depth;
    sc_iso_cpu_image_free(&im);
    row->ours = compare(depth, expected, n, diag);
    /* VTK. */
    char vtu[256], tri[256];
    snprintf(vtu, sizeof vtu, "/tmp/sc_bench_iso_vtk_%d.vtu", (int)getpid());
    snprintf(tri, sizeof tri, "/tmp/sc_bench_iso_vtk_%d.tri", (int)getpid());
    st = sc_vtu_write(vtu, m, &(sc_vtu_desc){.binary = 1}, err);
    for (int l = 0; st == SC_OK && l < N_LEVELS; ++l) {
        st = run_vtk(python, vtu, c, k_levels[l], tri, &cam, back, depth, &row->ms_vtk[l], &row->tris_vtk[l],
                     err);
        if (st == SC_OK)
            row->vtk[l] = compare(depth, expected, n, diag);
    }
    remove(vtu), remove(tri);
done:
    free(expected), free(depth);
    sc_boundary_mesh_free(&mesh);
    sc_expr_destroy(e);
    if (hulls)
        sc_volume_hulls_free(hulls, faces->n_faces);
    sc_volume_faces_destroy(faces);
    sc_volume_cells_destroy(cells);
    sc_volume_model_destroy(m);
    return st;
}

static void print_header(FILE *f, int size)
{
    fprintf(
        f,
        "Isosurface x = c (c at 0.5137 of the x range) at %dx%d, \"iso\" view. ours: C backend "
        "(iso_cpu.c), wall ms of passes 1-3 on all cores and the CPU ms of its threads (on a loaded "
        "machine wall time is mostly waiting for a core, CPU ms is what a core did), rays: pixels it traced "
        "(the others lie outside the isosurface's screen footprint); VTK: Tessellate "
        "(vtkTessellatorFilter, level L, "
        "chord error 1e-3) + Contour, ms of the two filters only (reading, rendering not counted). wrong: "
        "pixels whose coverage differs from the exact section (closed-form plane point, inside by parity "
        "of a Cox-de Boor boundary mesh); err: median eye-depth error / model diagonal.\n\n"
        "| model | cells | ours ms | CPU ms | threads | rays | wrong | err | VTK L2 ms | tris | wrong | err "
        "| VTK "
        "L3 ms | "
        "tris | "
        "wrong | err | VTK L2 / ours |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        size, size);
}

static void print_row(FILE *f, const vtk_row *r)
{
    fprintf(f,
            "| %s | %d | %.0f | %.0f | %d | %ld | %ld | %.1e | %.0f | %ld | %ld | %.1e | %.0f | %ld | %ld | "
            "%.1e | "
            "%.2f |\n",
            r->name, r->cells, r->ms_ours, r->cpu_ms_ours, r->threads, r->rays, r->ours.wrong,
            r->ours.median_err, r->ms_vtk[0], r->tris_vtk[0], r->vtk[0].wrong, r->vtk[0].median_err,
            r->ms_vtk[1], r->tris_vtk[1], r->vtk[1].wrong, r->vtk[1].median_err,
            r->ms_ours > 0 ? r->ms_vtk[0] / r->ms_ours : 0);
}

sc_status sc_bench_iso_vtk_run(const sc_bench_iso_desc *desc, char **paths, int n_paths, sc_error *err)
{
    const int size = desc->vtk_size > 0 ? desc->vtk_size : 512;
    FILE *out = desc->output.out ? desc->output.out : stdout,
         *log = desc->output.log ? desc->output.log : stderr;
    if (size > 4096)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "bench iso --vs-vtk: size %d > 4096", size);
    const char *python = find_python();
    if (!python)
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1,
                            "bench iso --vs-vtk needs python3 with VTK (Debian: python3-vtk9)");
    char *table = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&table, &len);
    if (!mem)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "no memory for the results table");
    fprintf(out, "\n### bench iso --vs-vtk: C backend vs VTK Tessellate + Contour (issue 13 §3)\n\n");
    print_header(out, size), print_header(mem, size);
    double worst_ms = 0, sum_ours = 0, sum_vtk[N_LEVELS] = {0};
    long wrong_ours = 0, wrong_vtk[N_LEVELS] = {0};
    int rows = 0;
    for (int i = 0; i < n_paths; ++i) {
        sc_error e = {0};
        vtk_row r = {0};
        if (vtk_model(paths[i], python, size, &r, &e) != SC_OK) {
            fprintf(log, "bench iso --vs-vtk: %s skipped: %s\n", paths[i], e.message);
            continue;
        }
        print_row(out, &r), print_row(mem, &r);
        fflush(out);
        worst_ms = fmax(worst_ms, r.ms_ours), sum_ours += r.ms_ours, wrong_ours += r.ours.wrong, ++rows;
        for (int l = 0; l < N_LEVELS; ++l)
            sum_vtk[l] += r.ms_vtk[l], wrong_vtk[l] += r.vtk[l].wrong;
    }
    for (int k = 0; k < 2; ++k)
        fprintf(k ? mem : out,
                "\n%d models: ours %.0f ms in all (slowest frame %.0f ms), %ld wrong pixels; VTK level 2 "
                "%.0f ms, "
                "%ld wrong; level 3 %.0f ms, %ld wrong.\n",
                rows, sum_ours, worst_ms, wrong_ours, sum_vtk[0], wrong_vtk[0], sum_vtk[1], wrong_vtk[1]);
    fclose(mem);
    const sc_status st = desc->output.append
                             ? sc_bench_append(desc->output.append,
                                               "bench iso --vs-vtk: C backend vs VTK Tessellate + Contour",
                                               table, desc->output.argc, desc->output.argv, err)
                             : SC_OK;
    free(table);
    return st;
}
