#include "render/warp/warp_fragments_view.h"

#include <math.h>
#include <string.h>

typedef struct view_map {
    const sc_stereo_view *from;
    double E[16]; /* from's eye space -> to's */
    const sc_light_rig *rig;
} view_map;

static sc_vec3 apply(const double E[16], sc_vec3 v, double h)
{
    return sc_v3(E[0] * v.x + E[1] * v.y + E[2] * v.z + h * E[3],
                 E[4] * v.x + E[5] * v.y + E[6] * v.z + h * E[7],
                 E[8] * v.x + E[9] * v.y + E[10] * v.z + h * E[11]);
}

/* s's shading seen from the target minus its shading in the source (linear). */
static void view_delta(const view_map *m, const sc_warp_surface *s, int x, int y, float d[3])
{
    const sc_vec3 p = apply(m->E, sc_stereo_eye_point(m->from, x + 0.5, y + 0.5, s->depth), 1.0);
    const sc_vec3 n = apply(m->E, sc_v3(s->normal[0], s->normal[1], s->normal[2]), 0.0);
    const sc_vec3 c =
        sc_shade(m->rig, p, n, sc_v3(s->albedo[0], s->albedo[1], s->albedo[2]), s->roughness, s->metalness);
    d[0] = (float)c.x - s->src_shade[0], d[1] = (float)c.y - s->src_shade[1],
    d[2] = (float)c.z - s->src_shade[2];
}

void sc_warp_fragments_view(sc_warp_fragments *f, const sc_stereo_view *from, const sc_stereo_view *to,
                            const sc_light_rig *rig, const uint8_t *layer, uint8_t *out)
{
    const size_t pixels = (size_t)f->width * (size_t)f->height;
    if (out != layer)
        memcpy(out, layer, 4 * pixels);
    if (!f->surface) {
        for (size_t i = 0; i < f->count; ++i)
            memcpy(f->frags[i].rgb, f->frags[i].src_rgb, sizeof f->frags[i].rgb);
        return;
    }
    view_map m = {from, {0}, rig ? rig : &f->rig};
    sc_stereo_eye_transform(from, to, m.E);
    for (int y = 0; y < f->height; ++y)
        for (int x = 0; x < f->width; ++x) {
            const size_t p = (size_t)y * (size_t)f->width + (size_t)x;
            float d[3];
            for (uint32_t i = f->first[p]; i < f->first[p + 1]; ++i) {
                sc_warp_fragment *g = &f->frags[i];
                view_delta(&m, &g->in, x, y, d);
                for (int c = 0; c < 3; ++c)
                    g->rgb[c] = g->src_rgb[c] + d[c];
            }
            if (!(f->surface[p].depth > 0))
                continue;
            view_delta(&m, &f->surface[p], x, y, d);
            for (int c = 0; c < 3; ++c)
                out[4 * p + (size_t)c] = (uint8_t)lrint(
                    255.0 * sc_srgb_encode(sc_warp_srgb_decode(out[4 * p + (size_t)c]) + d[c]));
        }
}
