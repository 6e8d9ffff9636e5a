/* The face record header shared by all three trimming methods (docs/trim-layout.md, "Face
 * header"). Every face record in an sc_trim_buffer starts with SC_TRIM_FACE_HEADER_WORDS words:
 *
 *   [0] method (bits 0-7) | flags (bits 8-15, SC_TRIM_FACE_*)
 *   [1] scale_u  [2] offset_u  [3] scale_v  [4] offset_v   (float bits)
 *   [5] root: word offset of the method's payload, relative to the header's first word
 *
 * The affine map n = p * scale + offset takes the face's trim bounding box to [0,1]^2, so that
 * floats keep ~6e-8 of the domain size wherever the domain sits (partition.h). The map is
 * computed in double and stored as float; C and GLSL classifiers both apply the float map, so
 * they see the same normalised point. */
#ifndef SC_TRIM_FACE_HEADER_H
#define SC_TRIM_FACE_HEADER_H

#include "trim/partition.h"

#include <stdint.h>

#define SC_TRIM_FACE_HEADER_WORDS 6u
/* Face without loops: the whole domain is inside; no payload follows. */
#define SC_TRIM_FACE_UNTRIMMED 1u

typedef struct sc_trim_face_map {
    float scale[2], offset[2]; /* normalised = p * scale + offset, per axis */
} sc_trim_face_map;

typedef struct sc_trim_face_header {
    sc_trim_method method;
    uint32_t flags;
    sc_trim_face_map map;
    uint32_t root; /* payload offset relative to the header */
} sc_trim_face_header;

static inline uint32_t sc_trim_float_bits(float f)
{
    union {
        float f;
        uint32_t u;
    } c = {.f = f};
    return c.u;
}
static inline float sc_trim_bits_float(uint32_t w)
{
    union {
        uint32_t u;
        float f;
    } c = {.u = w};
    return c.f;
}

/* Map taking box to [0,1]^2; an axis of zero (or non-finite) extent gets scale 1 so that a
 * degenerate box never divides by zero. */
sc_trim_face_map sc_trim_face_map_from_box(sc_box2 box);
/* The C classifiers' float input: the stored map applied in double to the double point, rounded
 * once (a GPU fragment already holds (u,v) in float and maps in float). The inverse reports
 * sc_trim_hit points in the face's own coordinates. */
void sc_trim_face_map_apply(const sc_trim_face_map *m, sc_vec2 p, float out[2]);
sc_vec2 sc_trim_face_map_inverse(const sc_trim_face_map *m, double nu, double nv);
/* Double-precision forward map with the stored float coefficients, used by the serialisers so
 * that stored data and classified points go through the same map. */
sc_vec2 sc_trim_face_map_apply_d(const sc_trim_face_map *m, sc_vec2 p);

/* Appends n zeroed words to b and returns a pointer to them (valid until the next growth), or
 * NULL with err filled (SC_ERR_NOMEM) when the buffer cannot grow or would pass 2^32 words. */
uint32_t *sc_trim_buffer_grow(sc_trim_buffer *b, size_t n, sc_error *err);
/* Appends a header at b->n_words with root = SC_TRIM_FACE_HEADER_WORDS (payload follows). */
sc_status sc_trim_face_header_write(sc_trim_buffer *b, sc_trim_method method, uint32_t flags,
                                    const sc_trim_face_map *map, sc_error *err);
sc_trim_face_header sc_trim_face_header_read(const uint32_t *words, uint32_t face_offset);

#endif
