/* PNG reader for material textures (libpng's simplified API): any PNG as RGBA8. */
#ifndef SC_IO_PNG_READ_H
#define SC_IO_PNG_READ_H

#include "splinecast/sc_status.h"

#include <stdint.h>

enum { SC_PNG_READ_MAX_SIDE = 8192 };

/* Reads path into *rgba (malloc'ed, the caller frees), rows bottom-up as GL textures expect.
 * SC_ERR_IO for a missing or unreadable file, SC_ERR_PARSE for a corrupt one, SC_ERR_INVALID
 * above SC_PNG_READ_MAX_SIDE pixels a side. */
sc_status sc_png_read(const char *path, int *width, int *height, uint8_t **rgba, sc_error *err);

#endif
