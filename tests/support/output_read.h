/* Readers for the files a frame is written to (sc_output.h: `render -o`, the viewer's screenshots), for tests
 * that compare them: PNG as RGBA8 and PFM (1 or 3 channels), both returned top row first like the pixel
 * coordinates of a pick, and the JSON sidecar. */
#ifndef SC_TEST_OUTPUT_READ_H
#define SC_TEST_OUTPUT_READ_H

#include <cjson/cJSON.h>

#include <stdint.h>

/* RGBA8, rows top-down; NULL if the file is not a readable PNG. Caller frees. */
uint8_t *sc_test_read_png(const char *path, int *w, int *h);
/* float pixels with *channels (1 for "Pf", 3 for "PF") each, rows top-down (PFM stores them
 * bottom-up); NULL if the file is not a little-endian PFM. Caller frees. */
float *sc_test_read_pfm(const char *path, int *w, int *h, int *channels);

/* The parsed JSON file; fails the test (naming the file) when it is missing or not JSON. */
cJSON *sc_test_read_json(const char *path);

#endif
