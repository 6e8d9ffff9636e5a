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

// A fragment holds (u,v) in float already, so the map is applied in float, but with the
// product p * scale made exact (Dekker's product by Veltkamp splitting: hi + lo == p * scale):
// then hi + offset is exact wherever the result is small against hi (Sterbenz), and one
// rounding is left, as in the C classifier, which maps the float point in double and rounds
// once. A plain p * scale + offset rounds at |p * scale|, which for a domain far from the
// origin (u in [100, 100.02]: ~5000) costs 2e-4 of the domain size (test_trim_gpu.c caught
// it); fma() need not be fused on every driver. `precise` keeps the compiler from
// reassociating or fusing the steps.
vec2 sc_trim_two_product_lo(vec2 a, vec2 b, vec2 hi)
{
    precise vec2 ca = a * 4097.0, cb = b * 4097.0; // 4097 = 2^12 + 1 splits 24 bits in 12 + 12
    precise vec2 ah = ca - (ca - a), bh = cb - (cb - b);
    precise vec2 al = a - ah, bl = b - bh;
    precise vec2 lo = ((ah * bh - hi) + ah * bl + al * bh) + al * bl;
    return lo;
}
vec2 sc_trim_face_map_apply(sc_trim_face_header h, vec2 p)
{
    precise vec2 hi = p * h.scale;
    precise vec2 n = (hi + h.offset) + sc_trim_two_product_lo(p, h.scale, hi);
    return n;
}
vec2 sc_trim_face_map_inverse(sc_trim_face_header h, vec2 n) { return (n - h.offset) / h.scale; }

#endif
