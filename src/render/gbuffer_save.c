#include "render/gbuffer_save.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/pfm_write.h"
#include "io/png_write.h"

#include <stdlib.h>

/* Spreads consecutive ids over the colour cube so that neighbouring faces differ visibly. */
static void id_colour(int id, uint8_t rgb[3])
{
    uint32_t h = (uint32_t)id * 2654435761u;
    rgb[0] = (uint8_t)(64 + (h >> 24) % 192), rgb[1] = (uint8_t)(64 + (h >> 16) % 192);
    rgb[2] = (uint8_t)(64 + (h >> 8) % 192);
}

sc_status sc_gbuffer_save(const sc_gbuffer *gb, sc_gbuffer_channel channel, const char *path, sc_error *err)
{
    sc_gbuffer_channel_info info = sc_gbuffer_channel_describe(channel);
    if (!info.components)
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "no G-buffer channel %d", (int)channel);
    size_t n = (size_t)gb->width * (size_t)gb->height;
    size_t bytes = n * (size_t)info.components * (size_t)info.bytes_per_component;
    void *raw = sc_calloc(bytes, 1);
    /* Output: 3 floats or 3 bytes per pixel, whichever the format needs. */
    void *out = sc_calloc(n * 3, sizeof(float));
    sc_status st = raw && out
                       ? sc_gbuffer_read(gb, channel, raw, bytes, err)
                       : sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory saving %s", info.name);
    if (st == SC_OK) {
        float *f = out;
        uint8_t *b = out;
        const float *rf = raw;
        const uint8_t *rb = raw;
        const int *ri = raw;
        for (size_t i = 0; i < n; ++i)
            switch (channel) {
            case SC_GBUFFER_DEPTH: f[i] = rf[i]; break;
            case SC_GBUFFER_NORMAL:
                f[3 * i] = rf[3 * i], f[3 * i + 1] = rf[3 * i + 1], f[3 * i + 2] = rf[3 * i + 2];
                break;
            case SC_GBUFFER_UV: f[3 * i] = rf[2 * i], f[3 * i + 1] = rf[2 * i + 1], f[3 * i + 2] = 0; break;
            case SC_GBUFFER_ALBEDO:
                b[3 * i] = rb[4 * i], b[3 * i + 1] = rb[4 * i + 1], b[3 * i + 2] = rb[4 * i + 2];
                break;
            case SC_GBUFFER_MATERIAL:
                b[3 * i] = rb[2 * i], b[3 * i + 1] = rb[2 * i + 1], b[3 * i + 2] = 0;
                break;
            default:
                if (ri[2 * i + 1] >= 0)
                    id_colour(ri[2 * i + 1], b + 3 * i);
                else
                    b[3 * i] = b[3 * i + 1] = b[3 * i + 2] = 0;
            }
        if (info.read_type == GL_FLOAT)
            st = sc_pfm_write(path, gb->width, gb->height, channel == SC_GBUFFER_DEPTH ? 1 : 3, f, true, err);
        else
            st = sc_png_write(path, gb->width, gb->height, 3, b, true, err);
    }
    free(raw);
    free(out);
    return st;
}
