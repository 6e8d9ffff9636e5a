#include "render/abuffer_reference.h"

#include <stdlib.h>

sc_abuffer_blend_rule sc_abuffer_blend_rule_of(sc_abuffer_insert insert, float saturation)
{
    return (sc_abuffer_blend_rule){sc_abuffer_insert_early_termination(insert),
                                   saturation != 0.0f ? saturation : SC_ABUFFER_SATURATION_DEFAULT};
}

/* sc_fragment_before of shaders/common/abuffer.glsl. */
static int compare(const void *pa, const void *pb)
{
    const sc_abuffer_fragment *a = pa, *b = pb;
    if (a->depth != b->depth)
        return a->depth < b->depth ? -1 : 1;
    if (a->object_id != b->object_id)
        return a->object_id < b->object_id ? -1 : 1;
    return (a->face_id > b->face_id) - (a->face_id < b->face_id);
}

void sc_abuffer_reference_pixel(sc_abuffer_fragment *frags, size_t n, float opaque_depth, const float back[3],
                                sc_abuffer_blend_rule rule, float out[3])
{
    qsort(frags, n, sizeof *frags, compare);
    float acc[3] = {0, 0, 0}, transmittance = 1.0f;
    bool saturated = false;
    /* The compositor's surface grouping: consecutive partial fragments of one surface
     * (sc_abuffer_same_surface) cover max(a1, a2) together. */
    int group_object = -1, group_face = -1;
    bool group_contour = false;
    float group_depth = 0.0f, group_alpha = 0.0f;
    for (size_t i = 0; i < n && frags[i].depth < opaque_depth; ++i) {
        const sc_abuffer_fragment *f = &frags[i];
        float alpha = f->alpha;
        if (sc_abuffer_same_surface(group_object, group_face, group_contour, group_depth, f->object_id,
                                    f->face_id, f->contour, f->depth)) {
            float merged = alpha > group_alpha ? alpha : group_alpha;
            alpha = group_alpha < 1.0f ? (merged - group_alpha) / (1.0f - group_alpha) : 0.0f;
            group_alpha = merged;
        } else {
            group_object = f->object_id, group_face = f->face_id, group_alpha = alpha;
        }
        group_depth = f->depth, group_contour = f->contour;
        if (saturated)
            alpha = 1.0f;
        for (int c = 0; c < 3; ++c)
            acc[c] += transmittance * alpha * frags[i].rgb[c];
        transmittance *= 1.0f - alpha;
        if (rule.early_termination) {
            saturated = 1.0f - transmittance >= rule.saturation;
            if (!(transmittance > 0.0f))
                break;
        } else if (!(transmittance > SC_ABUFFER_MIN_TRANSMITTANCE)) {
            break;
        }
    }
    for (int c = 0; c < 3; ++c)
        out[c] = acc[c] + transmittance * back[c];
}

sc_abuffer_fragment sc_abuffer_fragment_of(const sc_abuffer_record *r)
{
    sc_abuffer_fragment f = {.depth = r->depth, .object_id = r->object_id, .face_id = r->face_id};
    for (int c = 0; c < 3; ++c)
        f.rgb[c] = (float)((r->albedo_alpha >> (8 * c)) & 0xffu) / 255.0f;
    f.alpha = (float)(r->albedo_alpha >> 24) / 255.0f;
    f.contour = sc_abuffer_record_contour(r);
    return f;
}
