/* C reference of the A-buffer's sort and front-to-back blend (thesis eq. 5.1, §5.5.4), with the
 * compositor's termination rules (shaders/render/composite.glsl, common/abuffer_traverse.glsl):
 * the tests feed it every fragment a pixel received and compare each GPU strategy's image with it.
 * Colours are what the compositor blends (unlit: the albedo), linear, in float like the GPU. */
#ifndef SC_RENDER_ABUFFER_REFERENCE_H
#define SC_RENDER_ABUFFER_REFERENCE_H

#include "render/abuffer.h"

#include <stdbool.h>
#include <stddef.h>

/* Blending stops below this transmittance (strategies without early termination). */
#define SC_ABUFFER_MIN_TRANSMITTANCE (1.0f / 1024.0f)
/* Relative depth within which consecutive fragments of one (object, face) count as one surface
 * (SC_COMPOSITE_SAME_SURFACE of composite.glsl). */
#define SC_ABUFFER_SAME_SURFACE 0.25f

typedef struct sc_abuffer_fragment {
    float depth; /* linear eye depth */
    int object_id, face_id;
    float rgb[3], alpha;
    bool contour; /* the alpha is contour coverage (byte 2 of the record's material word) */
} sc_abuffer_fragment;

/* Whether a fragment (object, face, contour flag, depth) continues the surface group whose last
 * fragment was (g_object, g_face, g_contour, g_depth), as composite.glsl groups them: the same
 * object, the same face — or both with contour coverage (sc_contour_coverage: where faces meet
 * along a contour, each face's fragment carries that contour's coverage of the pixel, so they
 * overlap rather than add; corpus hammer.iges in bench aa, 40.2 -> 42.1 dB) — and within
 * SC_ABUFFER_SAME_SURFACE relative depth. */
static inline bool sc_abuffer_same_surface(int g_object, int g_face, bool g_contour, float g_depth,
                                           int object, int face, bool contour, float depth)
{
    return object == g_object && (face == g_face || (contour && g_contour)) &&
           depth - g_depth <= SC_ABUFFER_SAME_SURFACE * depth;
}

typedef struct sc_abuffer_blend_rule {
    bool early_termination; /* the "*" strategies */
    float saturation;       /* their threshold (0 = SC_ABUFFER_SATURATION_DEFAULT) */
} sc_abuffer_blend_rule;

/* The rule a strategy's compositor applies. */
sc_abuffer_blend_rule sc_abuffer_blend_rule_of(sc_abuffer_insert insert, float saturation);

/* Sorts frags (in place) by (depth, object id, face id), blends those in front of opaque_depth
 * (INFINITY: none) front to back over back[] (the opaque surface's colour or the background):
 *   without early termination until the transmittance drops to SC_ABUFFER_MIN_TRANSMITTANCE;
 *   with it, once the accumulated opacity reaches the saturation, the next fragment (or back)
 *   counts as opaque and ends the pixel (Fig. 5.6).
 * Consecutive fragments of one surface (sc_abuffer_same_surface) merge their coverage to the
 * maximum, as the compositor does.
 * Writes the linear colour to out. */
void sc_abuffer_reference_pixel(sc_abuffer_fragment *frags, size_t n, float opaque_depth, const float back[3],
                                sc_abuffer_blend_rule rule, float out[3]);

/* A read-back record as the compositor sees it (unpackUnorm4x8 of albedo|alpha). */
sc_abuffer_fragment sc_abuffer_fragment_of(const sc_abuffer_record *r);

/* Whether a record's alpha is contour coverage: byte 2 of its material word, set by the surface
 * shader's sc_contour_coverage (composite.glsl reads it as unpackUnorm4x8(material).z > 0.5). */
static inline bool sc_abuffer_record_contour(const sc_abuffer_record *r)
{
    return ((r->material >> 16) & 0xffu) > 127u;
}

#endif
