#include "trim/face_header.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <string.h>

static float axis_scale(double lo, double hi)
{
    double ext = hi - lo;
    /* A float scale must itself be finite and non-zero; 1 keeps degenerate axes usable. */
    if (!(ext > 0) || !isfinite(ext) || !isfinite(1.0 / ext))
        return 1.0f;
    return (float)(1.0 / ext);
}

sc_trim_face_map sc_trim_face_map_from_box(sc_box2 box)
{
    sc_trim_face_map m;
    m.scale[0] = axis_scale(box.min.x, box.max.x);
    m.scale[1] = axis_scale(box.min.y, box.max.y);
    /* The offset is computed from the rounded scale so that box.min maps to 0 as closely as
     * float allows. */
    m.offset[0] = isfinite(box.min.x) ? (float)(-box.min.x * (double)m.scale[0]) : 0.0f;
    m.offset[1] = isfinite(box.min.y) ? (float)(-box.min.y * (double)m.scale[1]) : 0.0f;
    return m;
}

void sc_trim_face_map_apply(const sc_trim_face_map *m, sc_vec2 p, float out[2])
{
    out[0] = (float)(p.x * m->scale[0] + m->offset[0]);
    out[1] = (float)(p.y * m->scale[1] + m->offset[1]);
}

sc_vec2 sc_trim_face_map_apply_d(const sc_trim_face_map *m, sc_vec2 p)
{
    return sc_v2(p.x * m->scale[0] + m->offset[0], p.y * m->scale[1] + m->offset[1]);
}

sc_vec2 sc_trim_face_map_inverse(const sc_trim_face_map *m, double nu, double nv)
{
    return sc_v2((nu - m->offset[0]) / m->scale[0], (nv - m->offset[1]) / m->scale[1]);
}

uint32_t *sc_trim_buffer_grow(sc_trim_buffer *b, size_t n, sc_error *err)
{
    size_t need = b->n_words + n;
    /* Offsets are 32-bit words on the GPU. */
    if (need < b->n_words || need > UINT32_MAX ||
        sc_grow((void **)&b->words, &b->cap_words, need, sizeof(uint32_t)) != 0) {
        sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "trim buffer cannot grow to %zu words", need);
        return NULL;
    }
    uint32_t *w = b->words + b->n_words;
    memset(w, 0, n * sizeof(uint32_t));
    b->n_words = need;
    return w;
}

sc_status sc_trim_face_header_write(sc_trim_buffer *b, sc_trim_method method, uint32_t flags,
                                    const sc_trim_face_map *map, sc_error *err)
{
    uint32_t *w = sc_trim_buffer_grow(b, SC_TRIM_FACE_HEADER_WORDS, err);
    if (!w)
        return SC_ERR_NOMEM;
    w[0] = ((uint32_t)method & 0xffu) | ((flags & 0xffu) << 8);
    w[1] = sc_trim_float_bits(map->scale[0]);
    w[2] = sc_trim_float_bits(map->offset[0]);
    w[3] = sc_trim_float_bits(map->scale[1]);
    w[4] = sc_trim_float_bits(map->offset[1]);
    w[5] = SC_TRIM_FACE_HEADER_WORDS;
    return SC_OK;
}

sc_trim_face_header sc_trim_face_header_read(const uint32_t *words, uint32_t face_offset)
{
    const uint32_t *w = words + face_offset;
    sc_trim_face_header h;
    h.method = (sc_trim_method)(w[0] & 0xffu);
    h.flags = (w[0] >> 8) & 0xffu;
    h.map.scale[0] = sc_trim_bits_float(w[1]);
    h.map.offset[0] = sc_trim_bits_float(w[2]);
    h.map.scale[1] = sc_trim_bits_float(w[3]);
    h.map.offset[1] = sc_trim_bits_float(w[4]);
    h.root = w[5];
    return h;
}
