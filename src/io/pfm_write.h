/* PFM writer for float images (linear depth, G-buffer channels). Pixels are tightly packed rows;
 * `bottom_up` says the first row in memory is the image's bottom row (GL read-back order). */
#ifndef SC_IO_PFM_WRITE_H
#define SC_IO_PFM_WRITE_H

#include "splinecast/sc_status.h"

#include <stdbool.h>

/* channels: 1 ("Pf") or 3 ("PF"); written little-endian (scale -1), bottom row first as the
 * format requires. */
sc_status sc_pfm_write(const char *path, int width, int height, int channels, const float *pixels,
                       bool bottom_up, sc_error *err);

#endif
