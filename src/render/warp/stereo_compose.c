/* Stereo output layouts of include/splinecast/sc_stereo.h: side by side, top-bottom, red-cyan
 * anaglyph, or two files. */
#include "core/error.h"
#include "io/png_write.h"

#include "splinecast/sc_output.h"
#include "splinecast/sc_stereo.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

uint8_t *sc_stereo_compose(const sc_stereo_pair *pair, sc_stereo_layout layout, int *width, int *height)
{
    const int w = pair->width, h = pair->height;
    const size_t row = 4 * (size_t)w, n = (size_t)w * (size_t)h;
    *width = layout == SC_STEREO_SIDE_BY_SIDE ? 2 * w : w;
    *height = layout == SC_STEREO_TOP_BOTTOM ? 2 * h : h;
    uint8_t *out = malloc(4 * (size_t)*width * (size_t)*height);
    if (!out)
        return NULL;
    if (layout == SC_STEREO_SIDE_BY_SIDE)
        for (int y = 0; y < h; ++y) {
            memcpy(out + 2 * row * (size_t)y, pair->left + row * (size_t)y, row);
            memcpy(out + 2 * row * (size_t)y + row, pair->right + row * (size_t)y, row);
        }
    else if (layout == SC_STEREO_TOP_BOTTOM) {
        memcpy(out, pair->left, 4 * n);
        memcpy(out + 4 * n, pair->right, 4 * n);
    } else /* anaglyph: the red filter over the left eye passes the left image's red */
        for (size_t i = 0; i < n; ++i) {
            out[4 * i] = pair->left[4 * i];
            out[4 * i + 1] = pair->right[4 * i + 1];
            out[4 * i + 2] = pair->right[4 * i + 2];
            out[4 * i + 3] = 255;
        }
    return out;
}

sc_status sc_stereo_write(const sc_stereo_pair *pair, sc_stereo_layout layout, const char *png,
                          char paths[2][1024], sc_error *err)
{
    const size_t len = png ? strlen(png) : 0;
    if (len < 5 || strcasecmp(png + len - 4, ".png"))
        return sc_error_set(err, SC_ERR_INVALID, png, 0, -1,
                            "stereo output must be a file name ending in .png");
    char local[2][1024];
    char(*out)[1024] = paths ? paths : local;
    out[0][0] = out[1][0] = '\0';
    if (layout == SC_STEREO_PAIR) {
        sc_output_path(png, ".left.png", out[0], 1024);
        sc_output_path(png, ".right.png", out[1], 1024);
        sc_status st = sc_png_write(out[0], pair->width, pair->height, 4, pair->left, false, err);
        return st != SC_OK ? st : sc_png_write(out[1], pair->width, pair->height, 4, pair->right, false, err);
    }
    int w = 0, h = 0;
    uint8_t *img = sc_stereo_compose(pair, layout, &w, &h);
    if (!img)
        return sc_error_set(err, SC_ERR_NOMEM, png, 0, -1, "out of memory composing the stereo image");
    snprintf(out[0], 1024, "%s", png);
    const sc_status st = sc_png_write(png, w, h, 4, img, false, err);
    free(img);
    return st;
}
