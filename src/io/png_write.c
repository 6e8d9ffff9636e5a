/* PNG writer (libpng). libpng reports errors by longjmp; the jump lands here and becomes an
 * sc_error, so a full disk never aborts the process. */
#include "io/png_write.h"

#include "core/error.h"

#include <png.h>
#include <setjmp.h>
#include <stdio.h>

static sc_status check_size(const char *path, int width, int height, int channels, int c0, int c1,
                            sc_error *err)
{
    if (width <= 0 || height <= 0 || width > (1 << 16) || height > (1 << 16))
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "image size %d x %d outside 1..65536", width,
                            height);
    if (channels != c0 && channels != c1)
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "%d channels (want %d or %d)", channels, c0,
                            c1);
    return SC_OK;
}

/* Separate from sc_png_write so that no local modified after setjmp is read after the longjmp. */
static int write_rows(FILE *f, png_structp png, png_infop info, int width, int height, int channels,
                      const uint8_t *pixels, bool bottom_up)
{
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    size_t stride = (size_t)width * (size_t)channels;
    for (int y = 0; y < height; ++y) {
        int row = bottom_up ? height - 1 - y : y;
        png_write_row(png, pixels + (size_t)row * stride);
    }
    png_write_end(png, NULL);
    return 0;
}

sc_status sc_png_write(const char *path, int width, int height, int channels, const uint8_t *pixels,
                       bool bottom_up, sc_error *err)
{
    sc_status st = check_size(path, width, height, channels, 3, 4, err);
    if (st != SC_OK)
        return st;
    FILE *f = fopen(path, "wb");
    if (!f)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open for writing");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    int rc = info ? write_rows(f, png, info, width, height, channels, pixels, bottom_up) : -1;
    png_destroy_write_struct(&png, info ? &info : NULL);
    if (fclose(f) != 0 || rc != 0)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "writing the PNG failed");
    return SC_OK;
}
