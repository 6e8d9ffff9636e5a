#include "render/warp/warp_fragments.h"

#include "core/alloc.h"
#include "core/error.h"
#include "render/shading.h"
#include "render/warp/stereo_camera.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* sc_oct_decode(unpackSnorm2x16(v)) of shaders/common/abuffer.glsl. */
static sc_vec3 oct_decode(uint32_t v)
{
    double p[2];
    for (int k = 0; k < 2; ++k) {
        const int16_t s = (int16_t)(uint16_t)(v >> (16 * k));
        p[k] = fmax(-1.0, s / 32767.0);
    }
    sc_vec3 n = sc_v3(p[0], p[1], 1.0 - fabs(p[0]) - fabs(p[1]));
    if (n.z < 0) {
        const double x = n.x, y = n.y;
        n.x = (1.0 - fabs(y)) * (x >= 0 ? 1.0 : -1.0);
        n.y = (1.0 - fabs(x)) * (y >= 0 ? 1.0 : -1.0);
    }
    return sc_v3_norm(n);
}

static int by_depth(const void *pa, const void *pb)
{
    const sc_abuffer_record *a = pa, *b = pb;
    if (a->depth != b->depth)
        return a->depth < b->depth ? -1 : 1;
    if (a->object_id != b->object_id)
        return a->object_id < b->object_id ? -1 : 1;
    return (a->face_id > b->face_id) - (a->face_id < b->face_id);
}

static float unorm8(uint32_t v, int k)
{
    return (float)((v >> (8 * k)) & 0xffu) / 255.0f;
}

/* The colour the compositor gives a surface at depth d of the pixel (x, y_top) (linear). */
static void shade_at(const sc_frame *frame, int x, int y, double d, sc_vec3 n, sc_vec3 albedo,
                     double roughness, double metalness, float rgb[3])
{
    sc_vec3 c = albedo;
    if (sc_frame_shading(frame) != SC_SHADING_UNLIT) {
        const sc_camera *cam = sc_frame_camera(frame);
        const double f = sc_stereo_focal_px(cam);
        const sc_vec3 p =
            sc_v3((x + 0.5 - 0.5 * cam->width) / f * d, (0.5 * cam->height - (y + 0.5)) / f * d, -d);
        c = sc_shade(sc_frame_lights(frame), p, n, albedo, roughness, metalness);
    }
    rgb[0] = (float)c.x, rgb[1] = (float)c.y, rgb[2] = (float)c.z;
}

/* The record's shading inputs, shaded in the frame's view. */
static sc_warp_surface shade_record(const sc_frame *frame, const sc_abuffer_record *r, int x, int y)
{
    const sc_vec3 n = oct_decode(r->normal);
    sc_warp_surface s = {r->depth,
                         {(float)n.x, (float)n.y, (float)n.z},
                         unorm8(r->material, 0),
                         unorm8(r->material, 1),
                         {unorm8(r->albedo_alpha, 0), unorm8(r->albedo_alpha, 1), unorm8(r->albedo_alpha, 2)},
                         {0, 0, 0}};
    shade_at(frame, x, y, s.depth, n, sc_v3(s.albedo[0], s.albedo[1], s.albedo[2]), s.roughness, s.metalness,
             s.src_shade);
    return s;
}

/* f->surface of every pixel (when lit) and f->opaque of the pixels with fragments: the G-buffer
 * surface shaded as the compositor does, or the background. */
static sc_status shade_opaque(const sc_frame *frame, sc_warp_fragments *f, sc_error *err)
{
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    const size_t n = (size_t)f->width * (size_t)f->height;
    float *depth = malloc(4 * n), *normal = malloc(12 * n);
    uint8_t *albedo = malloc(4 * n), *material = malloc(2 * n);
    int32_t *ids = malloc(8 * n);
    sc_status st = depth && normal && albedo && material && ids
                       ? SC_OK
                       : sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading the G-buffer");
    if (st == SC_OK)
        st = sc_gbuffer_read(gb, SC_GBUFFER_DEPTH, depth, 4 * n, err);
    if (st == SC_OK)
        st = sc_gbuffer_read(gb, SC_GBUFFER_NORMAL, normal, 12 * n, err);
    if (st == SC_OK)
        st = sc_gbuffer_read(gb, SC_GBUFFER_ALBEDO, albedo, 4 * n, err);
    if (st == SC_OK)
        st = sc_gbuffer_read(gb, SC_GBUFFER_MATERIAL, material, 2 * n, err);
    if (st == SC_OK)
        st = sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, 8 * n, err);
    const float *bg = sc_frame_background(frame);
    for (int y = 0; st == SC_OK && y < f->height; ++y)
        for (int x = 0; x < f->width; ++x) {
            const size_t p = (size_t)y * (size_t)f->width + (size_t)x,
                         q = (size_t)(f->height - 1 - y) * (size_t)f->width + (size_t)x;
            const bool covered = f->first[p] < f->first[p + 1];
            if (ids[2 * q] < 0) {
                if (covered)
                    memcpy(f->opaque + 3 * p, bg, 3 * sizeof(float));
                continue;
            }
            if (!covered && !f->surface)
                continue;
            const float *nn = normal + 3 * q;
            const uint8_t *a = albedo + 4 * q, *m = material + 2 * q;
            sc_warp_surface s = {depth[q],
                                 {nn[0], nn[1], nn[2]},
                                 m[0] / 255.0f,
                                 m[1] / 255.0f,
                                 {a[0] / 255.0f, a[1] / 255.0f, a[2] / 255.0f},
                                 {0, 0, 0}};
            shade_at(frame, x, y, s.depth, sc_v3(nn[0], nn[1], nn[2]),
                     sc_v3(s.albedo[0], s.albedo[1], s.albedo[2]), s.roughness, s.metalness, s.src_shade);
            if (covered)
                memcpy(f->opaque + 3 * p, s.src_shade, sizeof s.src_shade);
            if (f->surface)
                f->surface[p] = s;
        }
    free(depth), free(normal), free(albedo), free(material), free(ids);
    return st;
}

/* Appends the pixel's records (sorted) to out, merging consecutive partial fragments of one
 * surface into one of coverage max(a1, a2) and colour (a1 c1 + (max - a1) c2) / max — what the
 * compositor blends for the pair (composite.glsl). */
static void add_pixel(const sc_frame *frame, sc_abuffer_record *recs, size_t n, int x, int y,
                      sc_warp_fragments *out)
{
    if (n > 1)
        qsort(recs, n, sizeof *recs, by_depth);
    sc_warp_fragment *g = NULL; /* the current surface group */
    float group_depth = 0;
    bool group_contour = false;
    for (size_t i = 0; i < n; ++i) {
        const sc_abuffer_record *r = &recs[i];
        if (!(r->depth > 0))
            continue;
        const sc_warp_surface in = shade_record(frame, r, x, y);
        const float *rgb = in.src_shade;
        const float a = unorm8(r->albedo_alpha, 3);
        const bool contour = sc_abuffer_record_contour(r);
        if (g && sc_abuffer_same_surface(g->object_id, g->face_id, group_contour, group_depth, r->object_id,
                                         r->face_id, contour, r->depth)) {
            const float merged = fmaxf(g->alpha, a);
            if (merged > 0)
                for (int c = 0; c < 3; ++c)
                    g->rgb[c] = (g->alpha * g->rgb[c] + (merged - g->alpha) * rgb[c]) / merged;
            g->alpha = merged;
        } else {
            g = &out->frags[out->count++];
            *g = (sc_warp_fragment){
                .w = 1.0f / r->depth, .alpha = a, .object_id = r->object_id, .face_id = r->face_id, .in = in};
            memcpy(g->rgb, rgb, sizeof g->rgb);
        }
        memcpy(g->src_rgb, g->rgb, sizeof g->rgb);
        group_depth = r->depth, group_contour = contour;
    }
}

sc_status sc_warp_fragments_read(const sc_frame *frame, sc_warp_fragments *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    const sc_camera *cam = sc_frame_camera(frame);
    const int W = cam->width, H = cam->height;
    const size_t pixels = (size_t)W * (size_t)H;
    const sc_abuffer *ab = sc_frame_abuffer(frame);
    out->width = W, out->height = H, out->rule = sc_abuffer_blend_rule_of(ab->insert, ab->saturation);
    out->first = sc_calloc(pixels + 1, sizeof(uint32_t));
    out->opaque = sc_calloc(3 * pixels, sizeof(float));
    if (!out->first || !out->opaque)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the warp's A-buffer");
    const sc_light_rig *rig = sc_frame_lights(frame);
    if (sc_frame_shading(frame) != SC_SHADING_UNLIT) {
        out->surface = sc_calloc(pixels, sizeof *out->surface);
        out->lights = sc_calloc(rig->count ? (size_t)rig->count : 1, sizeof *out->lights);
        if (!out->surface || !out->lights)
            return sc_warp_fragments_free(out),
                   sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the warp's G-buffer");
        memcpy(out->lights, rig->lights, sizeof *out->lights * (size_t)rig->count);
        out->rig = (sc_light_rig){out->lights, rig->count, rig->ambient};
    }
    sc_status st = SC_OK;
    if (!sc_frame_abuffer_used(frame)) {
        if (out->surface && (st = shade_opaque(frame, out, err)) != SC_OK)
            sc_warp_fragments_free(out);
        return st;
    }
    uint32_t *heads = NULL;
    sc_abuffer_record *nodes = NULL, *recs = NULL;
    size_t count = 0, cap = 0;
    st = sc_abuffer_read_lists(ab, &heads, &nodes, &count, err);
    if (st == SC_OK && !(out->frags = sc_calloc(count ? count : 1, sizeof *out->frags)))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %zu warp fragments", count);
    for (int y = 0; st == SC_OK && y < H; ++y)
        for (int x = 0; st == SC_OK && x < W; ++x) {
            /* A-buffer pixels are GL rows (bottom up); ours are top row first. */
            size_t n = 0;
            for (uint32_t k = heads[(size_t)(H - 1 - y) * (size_t)W + (size_t)x];
                 k && k <= count && n < count; k = nodes[k - 1].next) {
                if (n == cap) {
                    sc_abuffer_record *grown = sc_realloc_array(recs, cap ? 2 * cap : 16, sizeof *recs);
                    if (!grown) {
                        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory sorting fragments");
                        break;
                    }
                    recs = grown, cap = cap ? 2 * cap : 16;
                }
                recs[n++] = nodes[k - 1];
            }
            if (st == SC_OK)
                add_pixel(frame, recs, n, x, y, out);
            out->first[(size_t)y * (size_t)W + (size_t)x + 1] = (uint32_t)out->count;
        }
    free(heads), free(nodes), free(recs);
    if (st == SC_OK)
        st = shade_opaque(frame, out, err);
    if (st != SC_OK)
        return sc_warp_fragments_free(out), st;
    sc_warp_fragments_extrude(out);
    return SC_OK;
}

void sc_warp_fragments_extrude(sc_warp_fragments *f)
{
    static const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
    for (int y = 0; y < f->height; ++y)
        for (int x = 0; x < f->width; ++x) {
            const size_t p = (size_t)y * (size_t)f->width + (size_t)x;
            for (uint32_t i = f->first[p]; i < f->first[p + 1]; ++i) {
                sc_warp_fragment *a = &f->frags[i];
                float e = 0;
                for (int k = 0; k < 4; ++k) {
                    const int qx = x + dx[k], qy = y + dy[k];
                    if (qx < 0 || qy < 0 || qx >= f->width || qy >= f->height)
                        continue;
                    const size_t q = (size_t)qy * (size_t)f->width + (size_t)qx;
                    float best = INFINITY;
                    for (uint32_t j = f->first[q]; j < f->first[q + 1]; ++j) {
                        const sc_warp_fragment *b = &f->frags[j];
                        const float d = fabsf(b->w - a->w);
                        /* relative depth |1/wb - 1/wa| / (1/wb) = d / wa */
                        if (b->object_id == a->object_id && b->face_id == a->face_id &&
                            d <= SC_ABUFFER_SAME_SURFACE * a->w && d < best)
                            best = d;
                    }
                    if (best < INFINITY)
                        e = fmaxf(e, best);
                }
                /* a fronto-parallel surface still needs a box the ray's w step can land in */
                a->extent = fmaxf(e, 1e-4f * a->w);
            }
        }
}

int sc_warp_fragments_crop(sc_warp_fragments *f, int x0, int width)
{
    uint32_t *first = sc_calloc((size_t)width * (size_t)f->height + 1, sizeof(uint32_t));
    if (!first)
        return -1;
    for (int y = 0; y < f->height; ++y) { /* row y moves to an earlier or the same place */
        memmove(f->opaque + 3 * (size_t)y * (size_t)width,
                f->opaque + 3 * ((size_t)y * (size_t)f->width + (size_t)x0),
                3 * sizeof(float) * (size_t)width);
        if (f->surface)
            memmove(f->surface + (size_t)y * (size_t)width, f->surface + (size_t)y * (size_t)f->width + x0,
                    sizeof *f->surface * (size_t)width);
    }
    size_t n = 0;
    for (int y = 0; y < f->height; ++y)
        for (int x = 0; x < width; ++x) {
            const size_t p = (size_t)y * (size_t)f->width + (size_t)(x + x0);
            for (uint32_t i = f->first[p]; i < f->first[p + 1]; ++i)
                f->frags[n++] = f->frags[i]; /* n <= i: moves towards the front only */
            first[(size_t)y * (size_t)width + (size_t)x + 1] = (uint32_t)n;
        }
    free(f->first);
    f->first = first, f->width = width, f->count = n;
    return 0;
}

int sc_warp_fragments_copy(const sc_warp_fragments *a, sc_warp_fragments *b)
{
    const size_t n = (size_t)a->width * (size_t)a->height, lights = (size_t)a->rig.count;
    *b = *a;
    b->first = a->first ? sc_calloc(n + 1, sizeof(uint32_t)) : NULL;
    b->frags = a->frags ? sc_calloc(a->count ? a->count : 1, sizeof *a->frags) : NULL;
    b->opaque = a->opaque ? sc_calloc(3 * n, sizeof(float)) : NULL;
    b->surface = a->surface ? sc_calloc(n, sizeof *a->surface) : NULL;
    b->lights = a->lights ? sc_calloc(lights ? lights : 1, sizeof *a->lights) : NULL;
    if ((a->first && !b->first) || (a->frags && !b->frags) || (a->opaque && !b->opaque) ||
        (a->surface && !b->surface) || (a->lights && !b->lights))
        return sc_warp_fragments_free(b), -1;
    if (a->first)
        memcpy(b->first, a->first, sizeof(uint32_t) * (n + 1));
    if (a->frags)
        memcpy(b->frags, a->frags, sizeof *a->frags * a->count);
    if (a->opaque)
        memcpy(b->opaque, a->opaque, 3 * sizeof(float) * n);
    if (a->surface)
        memcpy(b->surface, a->surface, sizeof *a->surface * n);
    if (a->lights) {
        memcpy(b->lights, a->lights, sizeof *a->lights * lights);
        b->rig.lights = b->lights;
    }
    return 0;
}

void sc_warp_fragments_free(sc_warp_fragments *f)
{
    if (f)
        free(f->first), free(f->frags), free(f->opaque), free(f->surface), free(f->lights),
            memset(f, 0, sizeof *f);
}

void sc_warp_blend_add(sc_warp_blend *b, const float rgb[3], float alpha, sc_abuffer_blend_rule rule)
{
    if (b->done)
        return;
    const float a = b->saturated ? 1.0f : alpha;
    for (int c = 0; c < 3; ++c)
        b->acc[c] += b->transmittance * a * rgb[c];
    b->transmittance *= 1.0f - a;
    if (rule.early_termination) {
        b->saturated = 1.0f - b->transmittance >= rule.saturation;
        b->done = !(b->transmittance > 0.0f);
    } else {
        b->done = !(b->transmittance > SC_ABUFFER_MIN_TRANSMITTANCE);
    }
}

float sc_warp_srgb_decode(uint8_t v)
{
    const float c = v / 255.0f;
    return c <= 0.04045f ? c / 12.92f : powf((c + 0.055f) / 1.055f, 2.4f);
}

void sc_warp_blend_finish(const sc_warp_blend *b, const float back[3], uint8_t out[3])
{
    for (int c = 0; c < 3; ++c)
        out[c] = (uint8_t)lrint(255.0 * sc_srgb_encode(b->acc[c] + b->transmittance * back[c]));
}

void sc_warp_fragments_opaque_layer(const sc_warp_fragments *f, const float *depth, uint8_t *rgba)
{
    const size_t pixels = (size_t)f->width * (size_t)f->height;
    for (size_t p = 0; p < pixels; ++p) {
        const float wo = depth[p] > 0 ? 1.0f / depth[p] : 0.0f;
        if (f->first[p] < f->first[p + 1] && f->frags[f->first[p]].w > wo)
            for (int c = 0; c < 3; ++c)
                rgba[4 * p + (size_t)c] =
                    (uint8_t)lrint(255.0 * sc_srgb_encode(f->opaque[3 * p + (size_t)c]));
    }
}

void sc_warp_fragments_nearest_depth(const sc_warp_fragments *f, float *depth)
{
    const size_t pixels = (size_t)f->width * (size_t)f->height;
    for (size_t p = 0; p < pixels; ++p)
        if (f->first[p] < f->first[p + 1]) {
            const float z = 1.0f / f->frags[f->first[p]].w;
            if (!(depth[p] > 0) || z < depth[p])
                depth[p] = z;
        }
}
