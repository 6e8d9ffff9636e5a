/* sc_frame's public read side (sc_frame.h): the image and G-buffer channels top row first,
 * picking, per-pass GPU times. The field channel is not a G-buffer target: it is evaluated on
 * the CPU at each volume pixel's world position by the independent point location of
 * volume/iso_reference.h (Newton inversion per cell), starting in the cell the G-buffer names. */
#include "api/renderer_state.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"
#include "render/frame.h"
#include "volume/iso_reference.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const k_names[SC_CHANNEL_COUNT] = {"depth",  "normal", "albedo", "objectid",
                                                      "faceid", "uv",     "field"};
static const int k_components[SC_CHANNEL_COUNT] = {1, 3, 3, 1, 1, 2, 1};

const char *sc_channel_name(sc_channel c)
{
    return c >= 0 && c < SC_CHANNEL_COUNT ? k_names[c] : "unknown";
}

sc_channel sc_channel_from_name(const char *name)
{
    for (int c = 0; name && c < SC_CHANNEL_COUNT; ++c)
        if (!strcmp(name, k_names[c]))
            return (sc_channel)c;
    return SC_CHANNEL_COUNT;
}

int sc_channel_components(sc_channel c)
{
    return c >= 0 && c < SC_CHANNEL_COUNT ? k_components[c] : 0;
}

void sc_frame_size(const sc_frame *f, int *w, int *h)
{
    sc_frame_image_size(f, w, h);
}

/* Reverses the row order of an image of `row` bytes per row in place. */
static void flip_rows(void *data, int height, size_t row)
{
    unsigned char *p = data, tmp[4096];
    for (int y = 0; y < height / 2; ++y) {
        unsigned char *a = p + (size_t)y * row, *b = p + (size_t)(height - 1 - y) * row;
        for (size_t at = 0; at < row; at += sizeof tmp) {
            const size_t n = row - at < sizeof tmp ? row - at : sizeof tmp;
            memcpy(tmp, a + at, n), memcpy(a + at, b + at, n), memcpy(b + at, tmp, n);
        }
    }
}

sc_status sc_frame_read_rgba8(const sc_frame *f, uint8_t *rgba, size_t size, sc_error *err)
{
    int w, h;
    sc_frame_size(f, &w, &h);
    if (!rgba || size < 4 * (size_t)w * (size_t)h)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "image buffer smaller than 4 x %d x %d bytes",
                            w, h);
    sc_status st = sc_frame_read_color(f, rgba, size, err);
    if (st == SC_OK)
        flip_rows(rgba, h, 4 * (size_t)w);
    return st;
}

/* The G-buffer's object and face ids (2 ints per pixel, bottom row first). */
static sc_status read_ids(const sc_gbuffer *gb, int **ids, sc_error *err)
{
    const size_t n = (size_t)gb->width * (size_t)gb->height;
    *ids = sc_calloc(n, 2 * sizeof(int));
    if (!*ids)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    return sc_gbuffer_read(gb, SC_GBUFFER_IDS, *ids, n * 2 * sizeof(int), err);
}

/* World position of the surface at pixel centre (x + 0.5, y + 0.5), eye depth `depth`. */
static sc_vec3 position_at(const sc_camera *cam, int x, int y, double depth)
{
    sc_vec3 o, d;
    sc_camera_ray(cam, x + 0.5, y + 0.5, &o, &d);
    const sc_vec3 fwd = sc_v3_norm(sc_v3_sub(cam->target, cam->eye));
    const double c = sc_v3_dot(d, fwd);
    return sc_v3_add(o, sc_v3_scale(d, c > 0 ? depth / c : depth));
}

/* The field of a volume object at p, cell hint from the G-buffer (a cell id for isosurfaces,
 * a face id for the boundary: both tried, then every cell). */
static int field_at(const sc_scene_object *o, int face, sc_vec3 p, double *value)
{
    if (!o || o->kind != SC_OBJECT_VOLUME || !o->cells)
        return 0;
    const double x[3] = {p.x, p.y, p.z}, mid[3] = {0.5, 0.5, 0.5};
    int cell;
    double uvw[3];
    const int hints[2] = {face >= 0 && face < o->cells->n_cells ? face : -1,
                          face >= 0 && face < o->faces->n_faces ? o->faces->faces[face].cell : -1};
    for (int k = 0; k < 2; ++k)
        if (hints[k] >= 0 && sc_volume_reference_locate(o->cells, x, hints[k], mid, &cell, uvw, value))
            return 1;
    return sc_volume_reference_locate(o->cells, x, -1, mid, &cell, uvw, value);
}

static sc_status read_field(const sc_frame *f, float *out, sc_error *err)
{
    const sc_gbuffer *gb = sc_frame_gbuffer(f);
    const size_t n = (size_t)gb->width * (size_t)gb->height;
    int *ids = NULL;
    float *depth = sc_calloc(n, sizeof *depth);
    sc_status st =
        depth ? read_ids(gb, &ids, err) : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    if (st == SC_OK)
        st = sc_gbuffer_read(gb, SC_GBUFFER_DEPTH, depth, n * sizeof *depth, err);
    sc_scene *scene = sc_renderer_scene(sc_frame_owner(f));
    for (size_t i = 0; st == SC_OK && i < n; ++i) {
        const int x = (int)(i % (size_t)gb->width), y = gb->height - 1 - (int)(i / (size_t)gb->width);
        const sc_scene_object *o =
            scene && ids[2 * i] > 0 ? sc_scene_object_find(scene, (sc_object_id)ids[2 * i]) : NULL;
        double v;
        const int ok =
            depth[i] > 0 && field_at(o, ids[2 * i + 1], position_at(sc_frame_camera(f), x, y, depth[i]), &v);
        out[i] = ok ? (float)v : NAN;
    }
    free(ids);
    free(depth);
    return st;
}

/* One channel at the G-buffer's size, bottom row first. */
static sc_status read_samples(const sc_frame *f, sc_channel ch, int comps, float *out, sc_error *err)
{
    const sc_gbuffer *gb = sc_frame_gbuffer(f);
    const size_t n = (size_t)gb->width * (size_t)gb->height;
    sc_status st = SC_OK;
    if (ch == SC_CHANNEL_OBJECT || ch == SC_CHANNEL_FACE) {
        int *ids = NULL;
        st = read_ids(gb, &ids, err);
        for (size_t i = 0; st == SC_OK && i < n; ++i)
            out[i] =
                ch == SC_CHANNEL_OBJECT ? (float)(ids[2 * i] > 0 ? ids[2 * i] : 0) : (float)ids[2 * i + 1];
        free(ids);
    } else if (ch == SC_CHANNEL_FIELD) {
        st = read_field(f, out, err);
    } else if (ch == SC_CHANNEL_ALBEDO) { /* RGBA8, read back normalised to float */
        float *tmp = sc_calloc(n, 4 * sizeof(float));
        st = tmp ? sc_gpu_texture_read(&gb->channels[SC_GBUFFER_ALBEDO], GL_RGBA, GL_FLOAT,
                                       n * 4 * sizeof(float), tmp, err)
                 : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
        for (size_t i = 0; st == SC_OK && i < n; ++i)
            for (int k = 0; k < 3; ++k)
                out[3 * i + k] = tmp[4 * i + k];
        free(tmp);
    } else {
        const sc_gbuffer_channel g = ch == SC_CHANNEL_DEPTH    ? SC_GBUFFER_DEPTH
                                     : ch == SC_CHANNEL_NORMAL ? SC_GBUFFER_NORMAL
                                                               : SC_GBUFFER_UV;
        st = sc_gbuffer_read(gb, g, out, n * (size_t)comps * sizeof(float), err);
    }
    return st;
}

sc_status sc_frame_read_channel(const sc_frame *f, sc_channel ch, float *out, size_t count, sc_error *err)
{
    const sc_gbuffer *gb = sc_frame_gbuffer(f);
    const int comps = sc_channel_components(ch), k = sc_frame_supersample(f);
    int w, h;
    sc_frame_size(f, &w, &h);
    if (!comps)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown channel %d", (int)ch);
    if (!out || count < (size_t)comps * (size_t)w * (size_t)h)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "buffer smaller than %d x %d x %d floats",
                            comps, w, h);
    /* Supersampled: each pixel's value is its middle sample (x k + k/2, y k + k/2): ids and
     * depths are not averaged, so they stay those of a real surface point. */
    float *samples = k == 1 ? out : sc_calloc((size_t)gb->width * (size_t)gb->height, comps * sizeof(float));
    sc_status st = samples ? read_samples(f, ch, comps, samples, err)
                           : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory");
    for (int y = 0; st == SC_OK && k > 1 && y < h; ++y)
        for (int x = 0; x < w; ++x)
            memcpy(out + (size_t)comps * ((size_t)y * (size_t)w + (size_t)x),
                   samples + (size_t)comps *
                                 ((size_t)(y * k + k / 2) * (size_t)gb->width + (size_t)(x * k + k / 2)),
                   (size_t)comps * sizeof(float));
    if (samples != out)
        free(samples);
    if (st == SC_OK)
        flip_rows(out, h, (size_t)comps * (size_t)w * sizeof(float));
    return st;
}

sc_status sc_frame_pick(const sc_frame *f, int x, int y, sc_pick *out, sc_error *err)
{
    const sc_gbuffer *gb = sc_frame_gbuffer(f);
    memset(out, 0, sizeof *out);
    out->face = -1;
    int w, h;
    sc_frame_size(f, &w, &h);
    if (x < 0 || y < 0 || x >= w || y >= h)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "pixel (%d, %d) outside the %dx%d frame", x, y,
                            w, h);
    /* One pixel of each channel: a 1x1 read of the G-buffer's textures (bottom-up rows); when
     * supersampled, of the pixel's middle sample (as sc_frame_read_channel). */
    const int k = sc_frame_supersample(f);
    x = x * k + k / 2, y = y * k + k / 2;
    const int gy = gb->height - 1 - y;
    int ids[2] = {0, -1};
    float depth = 0, uv[2] = {0, 0};
    glGetTextureSubImage(gb->channels[SC_GBUFFER_IDS].id, 0, x, gy, 0, 1, 1, 1, GL_RG_INTEGER, GL_INT,
                         sizeof ids, ids);
    glGetTextureSubImage(gb->channels[SC_GBUFFER_DEPTH].id, 0, x, gy, 0, 1, 1, 1, GL_RED, GL_FLOAT,
                         sizeof depth, &depth);
    glGetTextureSubImage(gb->channels[SC_GBUFFER_UV].id, 0, x, gy, 0, 1, 1, 1, GL_RG, GL_FLOAT, sizeof uv,
                         uv);
    sc_status st = sc_gl_check("pick", err);
    if (st != SC_OK || !(depth > 0) || ids[0] <= 0)
        return st;
    sc_scene *scene = sc_renderer_scene(sc_frame_owner(f));
    const sc_scene_object *o = scene ? sc_scene_object_find(scene, (sc_object_id)ids[0]) : NULL;
    out->hit = true;
    out->object = (sc_object_id)ids[0];
    out->kind = o ? o->kind : SC_OBJECT_MODEL;
    out->face = ids[1];
    out->u = uv[0], out->v = uv[1];
    out->depth = depth;
    out->position = position_at(sc_frame_camera(f), x, y, depth);
    out->has_field = field_at(o, ids[1], out->position, &out->field);
    return SC_OK;
}

void sc_frame_get_stats(const sc_frame *f, sc_frame_stats *out)
{
    memset(out, 0, sizeof *out);
    sc_frame_size(f, &out->width, &out->height);
    const sc_abuffer *ab = sc_frame_abuffer(f);
    out->partial_fragments = (long long)ab->last_needed;
    out->restarts = sc_pipeline_restarts(sc_frame_pipeline((sc_frame *)f));
    out->cracks_filled = sc_frame_cracks_filled(f);
    const size_t n = (size_t)out->width * (size_t)out->height;
    float *d = sc_calloc(n, sizeof *d);
    if (d && sc_frame_read_channel(f, SC_CHANNEL_DEPTH, d, n, NULL) == SC_OK)
        for (size_t i = 0; i < n; ++i)
            out->covered_pixels += d[i] > 0;
    free(d);
}

/* The enabled passes, in order: index i of the public API -> the pipeline's index. */
static int enabled_pass(const sc_frame *f, int i)
{
    sc_pipeline *pl = sc_frame_pipeline((sc_frame *)f);
    for (int k = 0, seen = 0; k < sc_pipeline_pass_count(pl); ++k)
        if (sc_pipeline_pass_enabled(pl, k) && seen++ == i)
            return k;
    return -1;
}

int sc_frame_pass_count(const sc_frame *f)
{
    int n = 0;
    while (enabled_pass(f, n) >= 0)
        ++n;
    return n;
}

const char *sc_frame_pass_name(const sc_frame *f, int i)
{
    const int k = enabled_pass(f, i);
    return k >= 0 ? sc_pipeline_pass_name(sc_frame_pipeline((sc_frame *)f), k) : "";
}

double sc_frame_pass_ms(const sc_frame *f, int i)
{
    const int k = enabled_pass(f, i);
    return k >= 0 ? sc_pipeline_pass_ms(sc_frame_pipeline((sc_frame *)f), k) : 0.0;
}
