/* PNG writer for rendered frames (8-bit RGB or RGBA, libpng). Pixels are tightly packed rows;
 * `bottom_up` says the first row in memory is the image's bottom row (GL read-back order). */
#ifndef SC_IO_PNG_WRITE_H
#define SC_IO_PNG_WRITE_H

#include "splinecast/sc_status.h"

#include <stdbool.h>
#include <stdint.h>

/* channels: 3 (RGB) or 4 (RGBA). */
sc_status sc_png_write(const char *path, int width, int height, int channels, const uint8_t *pixels,
                       bool bottom_up, sc_error *err);

#endif
