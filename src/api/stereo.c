/* include/splinecast/sc_stereo.h: the stereo pipeline (src/render/warp/stereo_pipeline.c) on the
 * public renderer, and the stereo option names. */
#include "core/error.h"
#include "render/warp/stereo_pipeline.h"

#include "splinecast/sc_frame.h"
#include "splinecast/sc_stereo.h"

#include <stdlib.h>
#include <string.h>

/* The renderer resized to the camera (an eye renders wider than the output). */
sc_status sc_stereo_render_public(void *user, const sc_camera *camera, uint8_t *rgba, float *depth,
                                  sc_warp_fragments *frags, sc_error *err)
{
    const sc_stereo_public_renderer *p = user;
    sc_renderer_desc d = *p->desc;
    d.width = camera->width, d.height = camera->height;
    const sc_frame *frame = NULL;
    sc_status st = sc_renderer_configure(p->renderer, &d, err);
    if (st == SC_OK)
        st = sc_renderer_render(p->renderer, p->scene, camera, &frame, err);
    if (st == SC_OK)
        st = sc_stereo_read_frame(frame, rgba, depth, frags, err);
    return st;
}

sc_status sc_stereo_render(sc_renderer *renderer, const sc_renderer_desc *renderer_desc, sc_scene *scene,
                           const sc_camera *camera, const sc_stereo_desc *desc, sc_stereo_pair *out,
                           sc_error *err)
{
    sc_stereo_public_renderer p = {renderer, renderer_desc, scene};
    sc_status st = sc_stereo_run(camera, desc, sc_stereo_render_public, &p, out, err);
    sc_renderer_desc back = *renderer_desc;
    back.width = camera->width, back.height = camera->height;
    const sc_status st2 = sc_renderer_configure(renderer, &back, st == SC_OK ? err : NULL);
    if (st == SC_OK && st2 != SC_OK)
        sc_stereo_pair_free(out);
    return st == SC_OK ? st2 : st;
}

void sc_stereo_pair_free(sc_stereo_pair *pair)
{
    if (pair)
        free(pair->left), free(pair->right), memset(pair, 0, sizeof *pair);
}

static sc_status parse(const char *what, const char *name, const char *const *names, int *out, sc_error *err)
{
    for (int k = 0; names[k]; ++k)
        if (name && !strcmp(name, names[k]))
            return *out = k, SC_OK;
    char list[256] = "";
    for (int k = 0; names[k]; ++k)
        strncat(list, k ? ", " : "", sizeof list - strlen(list) - 1),
            strncat(list, names[k], sizeof list - strlen(list) - 1);
    return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown stereo %s '%s' (expected %s)", what,
                        name ? name : "", list);
}

sc_status sc_stereo_layout_parse(const char *name, sc_stereo_layout *out, sc_error *err)
{
    static const char *const names[] = {"sbs", "tb", "anaglyph", "pair", NULL};
    int k = 0;
    const sc_status st = parse("layout", name, names, &k, err);
    if (st == SC_OK)
        *out = (sc_stereo_layout)k;
    return st;
}

sc_status sc_stereo_warp_parse(const char *name, sc_stereo_warp *out, sc_error *err)
{
    static const char *const names[] = {"none", "cyclops", "alternate", NULL};
    int k = 0;
    const sc_status st = parse("warp", name, names, &k, err);
    if (st == SC_OK)
        *out = (sc_stereo_warp)k;
    return st;
}

sc_status sc_stereo_grid_parse(const char *name, sc_stereo_grid *out, sc_error *err)
{
    static const char *const names[] = {"irregular", "partial-cross", "cross", "didyk", NULL};
    int k = 0;
    const sc_status st = parse("grid", name, names, &k, err);
    if (st == SC_OK)
        *out = (sc_stereo_grid)k;
    return st;
}

sc_status sc_stereo_fill_parse(const char *name, sc_stereo_fill *out, sc_error *err)
{
    static const char *const names[] = {"pyramid", "stretch", "rubber-sheets", "none", NULL};
    int k = 0;
    const sc_status st = parse("fill", name, names, &k, err);
    if (st == SC_OK)
        *out = (sc_stereo_fill)k;
    return st;
}

sc_status sc_stereo_transparency_parse(const char *name, sc_stereo_transparency *out, sc_error *err)
{
    static const char *const names[] = {"raycast", "opaque-depth", "nearest-depth", NULL};
    int k = 0;
    const sc_status st = parse("transparency", name, names, &k, err);
    if (st == SC_OK)
        *out = (sc_stereo_transparency)k;
    return st;
}
