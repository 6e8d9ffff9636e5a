/* The simplified API (png_image) converts every PNG colour type and bit depth to RGBA8 and
 * reports errors in image.message instead of a longjmp. */
#include "io/png_read.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/text_file.h"

#include <png.h>
#include <stdlib.h>
#include <string.h>

sc_status sc_png_read(const char *path, int *width, int *height, uint8_t **rgba, sc_error *err)
{
    *rgba = NULL;
    *width = *height = 0;
    sc_status st = sc_file_check_readable(path, err);
    if (st != SC_OK)
        return st;
    png_image image;
    memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path))
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "not a readable PNG: %s", image.message);
    if (image.width == 0 || image.height == 0 || image.width > SC_PNG_READ_MAX_SIDE ||
        image.height > SC_PNG_READ_MAX_SIDE) {
        png_image_free(&image);
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "PNG of %u x %u pixels (1..%d a side)",
                            image.width, image.height, SC_PNG_READ_MAX_SIDE);
    }
    image.format = PNG_FORMAT_RGBA;
    uint8_t *pixels = sc_calloc(PNG_IMAGE_SIZE(image), 1);
    if (!pixels) {
        png_image_free(&image);
        return sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory for a %u x %u PNG", image.width,
                            image.height);
    }
    /* A negative row stride stores the last PNG row first: bottom-up. */
    const png_int_32 stride = -(png_int_32)PNG_IMAGE_ROW_STRIDE(image);
    if (!png_image_finish_read(&image, NULL, pixels, stride, NULL)) {
        free(pixels);
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "corrupt PNG: %s", image.message);
    }
    *width = (int)image.width, *height = (int)image.height;
    *rgba = pixels;
    return SC_OK;
}
