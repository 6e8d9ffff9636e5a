/* PFM writer: "PF"/"Pf", size, scale -1 (little-endian floats), then rows from the bottom up. */
#include "io/pfm_write.h"

#include "core/error.h"

#include <stdio.h>
#include <string.h>

sc_status sc_pfm_write(const char *path, int width, int height, int channels, const float *pixels,
                       bool bottom_up, sc_error *err)
{
    if (width <= 0 || height <= 0 || width > (1 << 16) || height > (1 << 16))
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "image size %d x %d outside 1..65536", width,
                            height);
    if (channels != 1 && channels != 3)
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "%d channels (PFM has 1 or 3)", channels);
    const unsigned probe = 1;
    unsigned char first;
    memcpy(&first, &probe, 1);
    if (first != 1)
        return sc_error_set(err, SC_ERR_UNSUPPORTED, path, 0, -1, "big-endian hosts are not supported");
    FILE *f = fopen(path, "wb");
    if (!f)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open for writing");
    int ok = fprintf(f, "%s\n%d %d\n-1.0\n", channels == 3 ? "PF" : "Pf", width, height) > 0;
    size_t stride = (size_t)width * (size_t)channels;
    for (int y = 0; ok && y < height; ++y) {
        int row = bottom_up ? y : height - 1 - y;
        ok = fwrite(pixels + (size_t)row * stride, sizeof(float), stride, f) == stride;
    }
    if (fclose(f) != 0 || !ok)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "writing the PFM failed");
    return SC_OK;
}
