/* The per-method entry points behind sc_trim_buffer (partition.c dispatches to them).
 *
 * serialize: appends the face record (face header + payload, docs/trim-layout.md) at
 *   b->n_words; partition.c has already recorded b->n_words as the face's offset. segs are the
 *   face's bi-monotonic segments (segment.h) in the face's own coordinates; the method
 *   normalises them with sc_trim_face_map_from_box() of their bounding box (face_header.h).
 * classify: reads only `words` (what the GPU reads) and classifies p given in the face's own
 *   (u,v); hit points are returned in the face's own coordinates as well. Boundary pieces are
 *   searched within `radius` face units of p (float, >= 0: sc_trim_search_radius of
 *   curve_words.h; SC_TRIM_RADIUS_UNLIMITED for all, 0 for the parity alone).
 * Both are mirrored by the GLSL classifiers in shaders/trim/. */
#ifndef SC_TRIM_METHODS_H
#define SC_TRIM_METHODS_H

#include "trim/partition.h"

#include <stdint.h>

/* SC_TRIM_KD: curve sets + kd-tree (kd_serialize.c, classify_kd.c). */
sc_status sc_trim_kd_serialize(const sc_trim_segment *segs, int n, const sc_face *face,
                               const sc_trim_build_desc *d, sc_trim_buffer *b, sc_error *err);
sc_trim_hit sc_trim_kd_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 p, float radius);

/* SC_TRIM_DOUBLE_BINARY: SF2009 double-binary partition (double_binary.c, branch trimaux). */
sc_status sc_trim_double_binary_serialize(const sc_trim_segment *segs, int n, const sc_face *face,
                                          const sc_trim_build_desc *d, sc_trim_buffer *b, sc_error *err);
sc_trim_hit sc_trim_double_binary_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 p,
                                           float radius);

/* SC_TRIM_CURVE_LIST: plain segment list (curve_list.c, branch trimaux). */
sc_status sc_trim_curve_list_serialize(const sc_trim_segment *segs, int n, const sc_face *face,
                                       const sc_trim_build_desc *d, sc_trim_buffer *b, sc_error *err);
sc_trim_hit sc_trim_curve_list_classify(const uint32_t *words, uint32_t face_offset, sc_vec2 p, float radius);

#endif
