#include "iso_scene.h"

#include <stdlib.h>
#include <string.h>

sc_status iso_scene_init(iso_scene *s, sc_volume_cells *cells, sc_error *err)
{
    memset(s, 0, sizeof *s);
    s->cells = cells;
    sc_status st = sc_volume_faces_build(cells, NULL, &s->faces, err);
    if (st == SC_OK)
        st = sc_volume_hulls_build(s->faces, &s->hulls, err);
    s->diag = sc_box3_diag(cells->aabb);
    s->centre = sc_v3_scale(sc_v3_add(cells->aabb.min, cells->aabb.max), 0.5);
    return st;
}

void iso_scene_free(iso_scene *s)
{
    if (s->hulls)
        sc_volume_hulls_free(s->hulls, s->faces->n_faces);
    sc_volume_faces_destroy(s->faces);
    sc_volume_cells_destroy(s->cells);
    memset(s, 0, sizeof *s);
}

sc_camera iso_scene_camera(const iso_scene *s, const char *view, int w, int h)
{
    sc_camera c;
    sc_error err = {0};
    sc_camera_view(view, s->centre, 0.5 * s->diag, w, h, &c, &err);
    sc_camera_fit(&c, s->centre, 0.5 * s->diag);
    sc_camera_zoom(&c, 1.8); /* the bounding sphere leaves most of the image empty */
    return c;
}

sc_status iso_scene_render(sc_gpu_context *gpu, const iso_scene *s, const sc_iso_renderer_desc *desc,
                           const sc_camera *cam, iso_image *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    const int w = cam->width, h = cam->height;
    const sc_frame_desc fd = {.width = w, .height = h};
    sc_frame *frame = NULL;
    sc_iso_renderer *r = NULL;
    sc_status st = sc_frame_create(gpu, &fd, &frame, err);
    if (st == SC_OK)
        st = sc_iso_renderer_create(frame, s->cells, s->faces, s->hulls, desc, &r, err);
    if (st == SC_OK) {
        sc_frame_set_camera(frame, cam);
        st = sc_frame_add_geometry(frame, sc_iso_renderer_draw, r, err);
    }
    if (st == SC_OK)
        st = sc_frame_render(frame, err);
    if (st == SC_OK) {
        out->w = w, out->h = h;
        out->depth = malloc(sizeof(float) * (size_t)w * (size_t)h);
        out->ids = malloc(sizeof(int) * 2 * (size_t)w * (size_t)h);
        out->uv = malloc(sizeof(float) * 2 * (size_t)w * (size_t)h);
        const sc_gbuffer *gb = sc_frame_gbuffer(frame);
        st = sc_gbuffer_read(gb, SC_GBUFFER_DEPTH, out->depth, sizeof(float) * (size_t)w * (size_t)h, err);
        if (st == SC_OK)
            st = sc_gbuffer_read(gb, SC_GBUFFER_IDS, out->ids, sizeof(int) * 2 * (size_t)w * (size_t)h, err);
        if (st == SC_OK)
            st = sc_gbuffer_read(gb, SC_GBUFFER_UV, out->uv, sizeof(float) * 2 * (size_t)w * (size_t)h, err);
        sc_iso_renderer_get_stats(r, &out->stats);
        out->abuffer_nodes = sc_frame_abuffer(frame)->last_needed;
    }
    sc_iso_renderer_destroy(r);
    sc_frame_destroy(frame);
    return st;
}

void iso_image_free(iso_image *im)
{
    free(im->depth), free(im->ids), free(im->uv);
    memset(im, 0, sizeof *im);
}
