// The face record header shared by all trimming methods — GLSL mirror of
// src/trim/face_header.c (same function names, same comments); layout in docs/trim-layout.md
// ("Face header"). The includer may define SC_TRIM_WORD(i) to read its own buffer; otherwise
// the words are one std430 uint SSBO at SC_TRIM_WORDS_BINDING.
#ifndef SC_TRIM_FACE_HEADER_GLSL
#define SC_TRIM_FACE_HEADER_GLSL

#ifndef SC_TRIM_WORD
#ifndef SC_TRIM_WORDS_BINDING
#define SC_TRIM_WORDS_BINDING 0
#endif
layout(std430, binding = SC_TRIM_WORDS_BINDING) readonly buffer sc_trim_words_block {
    uint sc_trim_words[];
};
#define SC_TRIM_WORD(i) sc_trim_words[i]
#endif

#define SC_TRIM_FACE_HEADER_WORDS 6u
// Face without loops: the whole domain is inside; no payload follows.
#define SC_TRIM_FACE_UNTRIMMED 1u

float sc_trim_bits_float(uint i) { return uintBitsToFloat(SC_TRIM_WORD(i)); }

// [0] method | flags << 8, [1..4] scale_u, offset_u, scale_v, offset_v, [5] payload offset.
struct sc_trim_face_header {
    uint method;
    uint flags;
    vec2 scale, offset; // normalised = p * scale + offset
    uint root;          // payload offset relative to the header
};

sc_trim_face_header sc_trim_face_header_read(uint face_offset)
{
    sc_trim_face_header h;
    h.method = SC_TRIM_WORD(face_offset) & 0xffu;
    h.flags = (SC_TRIM_WORD(face_offset) >> 8) & 0xffu;
    h.scale = vec2(sc_trim_bits_float(face_offset + 1u), sc_trim_bits_float(face_offset + 3u));
    h.offset = vec2(sc_trim_bits_float(face_offset + 2u), sc_trim_bits_float(face_offset + 4u));
    h.root = SC_TRIM_WORD(face_offset + 5u);
    return h;
}

// A fragment holds (u,v) in float already, so the map is applied in float (the C classifier
// maps its double point in double and rounds once).
vec2 sc_trim_face_map_apply(sc_trim_face_header h, vec2 p) { return p * h.scale + h.offset; }
vec2 sc_trim_face_map_inverse(sc_trim_face_header h, vec2 n) { return (n - h.offset) / h.scale; }

#endif
