/* Passes 1-3 of the isosurface ray caster on the CPU, one image row per work item. */
#include "render/volume/iso_cpu.h"

#include "core/alloc.h"
#include "core/error.h"
#include "render/volume/hull_tiles.h"
#include "render/volume/iso_footprint.h"
#include "volume/ray_intervals.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Tile size of the hull bins: small enough that a tile's list is close to what the rasteriser
 * would give its pixels, large enough that binning stays cheap (bench iso uses the same). */
#define TILE 8

typedef struct row_out {
    sc_iso_cpu_record *rec;
    size_t n, cap;
    long point_evals, rays;
    int failed; /* out of memory for the records */
} row_out;

typedef struct job {
    const sc_volume_cells *cells;
    const sc_volume_faces *faces;
    const sc_volume_hull *hulls;
    const sc_iso_cpu_desc *desc;
    sc_hull_tiles tiles;
    sc_iso_footprint footprint; /* pixels whose ray can meet an isosurface (boundary off only) */
    int use_footprint;
    double iso[SC_RAYCAST_MAX_LAYERS];
    double right[3], up[3], back[3];
    sc_iso_cpu_image *im;
    row_out *rows;
    atomic_int next_row, rows_done;
    pthread_mutex_t progress_lock;
} job;

int sc_iso_cpu_cores(void)
{
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static float colour_of(const sc_iso_cpu_desc *d, double value)
{
    if (!(d->range_max > d->range_min))
        return 0.5f;
    const double s = (value - d->range_min) / (d->range_max - d->range_min);
    return (float)(s < 0 ? 0 : s > 1 ? 1 : s);
}

/* World normal -> eye space (rows right, up, back of the view matrix), as eye_normal() in pass 3. */
static void eye_normal(const job *j, const double n[3], float out[3])
{
    double e[3] = {dot3(n, j->right), dot3(n, j->up), dot3(n, j->back)};
    const double len = sqrt(dot3(e, e));
    for (int k = 0; k < 3; ++k)
        out[k] = (float)(len > 0 ? e[k] / len : 0);
}

static int push_record(row_out *r, const sc_iso_cpu_record *rec)
{
    if (r->n == r->cap) {
        const size_t cap = r->cap ? 2 * r->cap : 64;
        sc_iso_cpu_record *p = realloc(r->rec, cap * sizeof *p);
        if (!p)
            return r->failed = 1, 0;
        r->rec = p, r->cap = cap;
    }
    r->rec[r->n++] = *rec;
    return 1;
}

static void trace_pixel(const job *j, int x, int y, sc_face_interval *iv, row_out *ro)
{
    const sc_iso_cpu_desc *d = j->desc;
    const sc_camera *cam = d->camera;
    sc_iso_cpu_pixel *px = &j->im->pixels[(size_t)y * (size_t)cam->width + (size_t)x];
    memset(px, 0, sizeof *px);
    px->first = (int)ro->n;
    /* Pixel centre; GL rows are bottom-up, the camera's pixel y runs down (pass 3's main()). */
    const double cx = x + 0.5, cy = cam->height - y - 0.5;
    if (j->use_footprint && !sc_iso_footprint_at(&j->footprint, x, cam->height - 1 - y))
        return; /* the ray meets no subcell that can hold an isovalue: it has no hit */
    int n_cand = 0;
    const int *cand = sc_hull_tiles_at(&j->tiles, cx, cy, &n_cand);
    if (n_cand == 0)
        return;
    sc_vec3 o, dir;
    sc_camera_ray(cam, cx, cy, &o, &dir);
    const double oo[3] = {o.x, o.y, o.z}, dd[3] = {dir.x, dir.y, dir.z};
    sc_ray_frame fr;
    sc_volume_ray_frame(oo, dd, &fr);
    const int n = sc_volume_ray_intervals_among(j->cells, j->faces, j->hulls, &fr, j->iso, d->n_layers, cand,
                                                n_cand, iv, SC_RAYCAST_MAX_INTERVALS, NULL);
    if (n == 0)
        return;
    const sc_raycast_desc rd = {.pixel = d->pixel,
                                .layers = d->layers,
                                .n_layers = d->n_layers,
                                .face_method = d->face_method,
                                .iso_method = d->iso_method,
                                .equidistant_step = d->equidistant_step,
                                .boundary = d->boundary};
    sc_raycast_result res;
    ++ro->rays;
    sc_volume_raycast_cpu(j->cells, j->faces, &fr, iv, n, &rd, &res);
    ro->point_evals += res.point_evals;
    const double cos_view = -dot3(fr.d, j->back); /* eye depth = t cos_view */
    if (res.hit) {
        px->depth = (float)(res.opaque.t * cos_view);
        px->kind = res.opaque_kind;
        px->id = res.opaque_kind == 2 ? res.opaque_face : res.opaque.cell;
        px->colour = colour_of(d, res.opaque.value);
        eye_normal(j, res.opaque.normal, px->normal);
        px->uv[0] = (float)res.opaque.uvw[0], px->uv[1] = (float)res.opaque.uvw[1];
    }
    for (int k = 0; k < res.n_transparent; ++k) {
        const sc_iso_hit *h = &res.transparent[k];
        sc_iso_cpu_record rec = {.depth = (float)(h->t * cos_view),
                                 .colour = colour_of(d, h->value),
                                 .uv = {(float)h->uvw[0], (float)h->uvw[1]},
                                 .layer = res.transparent_layer[k],
                                 .id = res.transparent_layer[k] >= 0 ? h->cell : res.transparent_face[k]};
        eye_normal(j, h->normal, rec.normal);
        if (!push_record(ro, &rec))
            return;
        ++px->count;
    }
}

/* Whether tile k's rays need face f: a face the frame needs (sc_volume_face_needed) and, with the
 * footprint, one that bounds a cell with an isosurface box in the tile. A face between two cells
 * without boxes there only separates segments that hold no hit of these rays: a hit is a point
 * of the isosurface inside its cell, hence in one of that cell's boxes; the faces of the cells
 * with boxes all stay, so their segments keep both ends. */
static int tile_needs(const job *j, int k, int f, int boundary)
{
    if (!sc_volume_face_needed(j->faces, j->cells, f, j->iso, j->desc->n_layers, boundary))
        return 0;
    if (!j->use_footprint)
        return 1;
    const sc_volume_face *face = &j->faces->faces[f];
    const int tx = k % j->tiles.nx, ty = k / j->tiles.nx;
    return sc_iso_footprint_tile_has(&j->footprint, tx, ty, face->cell) ||
           (face->neighbor >= 0 && sc_iso_footprint_tile_has(&j->footprint, tx, ty, face->neighbor));
}

/* Removes from every tile the faces its rays do not need (tile_needs). */
static void drop_unneeded(job *j)
{
    sc_hull_tiles *t = &j->tiles;
    const int boundary = j->desc->boundary != SC_RAYCAST_BOUNDARY_OFF;
    int at = 0;
    for (int k = 0; k < t->nx * t->ny; ++k) {
        const int begin = t->start[k], end = t->start[k + 1];
        t->start[k] = at;
        for (int i = begin; i < end; ++i)
            if (tile_needs(j, k, t->faces[i], boundary))
                t->faces[at++] = t->faces[i];
    }
    t->start[t->nx * t->ny] = at;
    t->n_entries = at;
}

static void *worker(void *arg)
{
    job *j = arg;
    const int w = j->desc->camera->width, h = j->desc->camera->height;
    sc_face_interval *iv = malloc(SC_RAYCAST_MAX_INTERVALS * sizeof *iv);
    for (int y; iv && (y = atomic_fetch_add(&j->next_row, 1)) < h;) {
        row_out *ro = &j->rows[y];
        for (int x = 0; x < w && !ro->failed; ++x)
            trace_pixel(j, x, y, iv, ro);
        atomic_fetch_add(&j->rows_done, 1);
        if (j->desc->progress) {
            /* The count is read under the lock: a count taken before it could reach the callback
             * after a larger one from another thread, and progress would run backwards. */
            pthread_mutex_lock(&j->progress_lock);
            j->desc->progress(j->desc->progress_user, (double)atomic_load(&j->rows_done) / h);
            pthread_mutex_unlock(&j->progress_lock);
        }
    }
    free(iv); /* without it the thread takes no row: the others take them */
    return NULL;
}

/* Joins the rows' records in row order and turns the row-local first indices into global ones. */
static sc_status join_rows(job *j, sc_error *err)
{
    sc_iso_cpu_image *im = j->im;
    size_t total = 0;
    for (int y = 0; y < im->height; ++y) {
        if (j->rows[y].failed)
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for transparent hits");
        total += j->rows[y].n;
        im->point_evals += j->rows[y].point_evals, im->rays += j->rows[y].rays;
    }
    im->records = sc_calloc(total + 1, sizeof *im->records);
    if (!im->records)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for transparent hits");
    for (int y = 0; y < im->height; ++y) {
        const row_out *ro = &j->rows[y];
        if (ro->n)
            memcpy(im->records + im->n_records, ro->rec, ro->n * sizeof *ro->rec);
        for (int x = 0; x < im->width; ++x)
            im->pixels[(size_t)y * (size_t)im->width + (size_t)x].first += (int)im->n_records;
        im->n_records += ro->n;
    }
    return SC_OK;
}

sc_status sc_iso_cpu_render(const sc_volume_cells *cells, const sc_volume_faces *faces,
                            const sc_volume_hull *hulls, const sc_iso_cpu_desc *desc, sc_iso_cpu_image *out,
                            sc_error *err)
{
    memset(out, 0, sizeof *out);
    if (!desc || !desc->camera || desc->camera->width < 1 || desc->camera->height < 1)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "iso cpu: a camera with a size is required");
    if (desc->n_layers < 1 || desc->n_layers > SC_RAYCAST_MAX_LAYERS || !desc->layers)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "iso cpu: 1..%d isovalues required",
                            SC_RAYCAST_MAX_LAYERS);
    const int w = desc->camera->width, h = desc->camera->height;
    job *j = sc_calloc(1, sizeof *j);
    if (!j)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    *j = (job){.cells = cells, .faces = faces, .hulls = hulls, .desc = desc, .im = out};
    atomic_init(&j->next_row, 0);
    atomic_init(&j->rows_done, 0);
    pthread_mutex_init(&j->progress_lock, NULL);
    double view[16];
    sc_camera_view_matrix(desc->camera, view); /* rows: right, up, back */
    for (int k = 0; k < 3; ++k)
        j->right[k] = view[k], j->up[k] = view[4 + k], j->back[k] = view[8 + k];
    for (int l = 0; l < desc->n_layers; ++l)
        j->iso[l] = desc->layers[l].value;
    out->width = w, out->height = h;
    out->pixels = sc_calloc((size_t)w * (size_t)h, sizeof *out->pixels);
    j->rows = sc_calloc((size_t)h, sizeof *j->rows);
    sc_status st =
        out->pixels && j->rows ? SC_OK : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        st = sc_hull_tiles_build(cells, faces, hulls, desc->camera, j->iso, desc->n_layers, TILE, &j->tiles,
                                 err);
    /* Without the boundary a ray's only hits are isosurfaces, so rays outside their footprint
     * need no work; with it, every ray into the volume has a hit. */
    j->use_footprint = desc->boundary == SC_RAYCAST_BOUNDARY_OFF && !desc->no_footprint;
    if (st == SC_OK && j->use_footprint)
        st = sc_iso_footprint_build(cells, desc->camera, j->iso, desc->n_layers, TILE, 0, &j->footprint, err);
    if (st == SC_OK)
        drop_unneeded(j);
    if (st == SC_OK) {
        int n_threads = desc->threads > 0 ? desc->threads : sc_iso_cpu_cores();
        if (n_threads > h)
            n_threads = h;
        pthread_t tid[256];
        int started = 0;
        for (; started < n_threads - 1 && started < 256; ++started)
            if (pthread_create(&tid[started], NULL, worker, j) != 0)
                break; /* fewer threads: the others take the rows */
        worker(j);
        for (int t = 0; t < started; ++t)
            pthread_join(tid[t], NULL);
        out->threads = started + 1;
        if (atomic_load(&j->rows_done) < h)
            st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the ray interval lists");
    }
    if (st == SC_OK)
        st = join_rows(j, err);
    for (int y = 0; j->rows && y < h; ++y)
        free(j->rows[y].rec);
    free(j->rows);
    sc_hull_tiles_free(&j->tiles);
    sc_iso_footprint_free(&j->footprint);
    pthread_mutex_destroy(&j->progress_lock);
    free(j);
    if (st != SC_OK)
        sc_iso_cpu_image_free(out);
    return st;
}

void sc_iso_cpu_image_free(sc_iso_cpu_image *im)
{
    if (!im)
        return;
    free(im->pixels);
    free(im->records);
    memset(im, 0, sizeof *im);
}
