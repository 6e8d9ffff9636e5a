/* PNG and PFM writers (src/io): what is written reads back identically — PNG through libpng's
 * reader, PFM by parsing the header and the bottom-up float rows by hand — and bad arguments are
 * errors, not crashes. */
#include "support/test_util.h"

#include "io/pfm_write.h"
#include "io/png_write.h"

#include <png.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A gradient with distinct rows, so a flipped or shifted image differs; written bottom-up (GL
 * order) it must come back flipped. */
static void test_png_roundtrip(void **state)
{
    (void)state;
    const int w = 13, h = 7;
    uint8_t px[13 * 7 * 4];
    for (int i = 0; i < w * h * 4; ++i)
        px[i] = (uint8_t)(i * 7 + i / (w * 4) * 31);
    const char *path = "build/test_image_write.png";
    for (int bottom_up = 0; bottom_up < 2; ++bottom_up) {
        sc_error err = {0};
        assert_int_equal(sc_png_write(path, w, h, 4, px, bottom_up, &err), SC_OK);
        png_image img = {.version = PNG_IMAGE_VERSION};
        assert_true(png_image_begin_read_from_file(&img, path));
        assert_int_equal(img.width, w);
        assert_int_equal(img.height, h);
        img.format = PNG_FORMAT_RGBA;
        uint8_t back[13 * 7 * 4];
        assert_true(png_image_finish_read(&img, NULL, back, 0, NULL));
        for (int y = 0; y < h; ++y) {
            int src = bottom_up ? h - 1 - y : y;
            assert_memory_equal(back + y * w * 4, px + src * w * 4, (size_t)w * 4);
        }
    }
    remove(path);
}

static void test_pfm_roundtrip(void **state)
{
    (void)state;
    const int w = 5, h = 3;
    float px[5 * 3 * 3];
    for (int i = 0; i < w * h * 3; ++i)
        px[i] = (float)i * 0.25f - 2.0f;
    const char *path = "build/test_image_write.pfm";
    sc_error err = {0};
    /* Top-down in memory: the file's first row is our last. */
    assert_int_equal(sc_pfm_write(path, w, h, 3, px, false, &err), SC_OK);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char magic[3];
    int fw, fh;
    float scale;
    assert_int_equal(fscanf(f, "%2s %d %d %f", magic, &fw, &fh, &scale), 4);
    assert_string_equal(magic, "PF");
    assert_int_equal(fw, w);
    assert_int_equal(fh, h);
    assert_true(scale < 0); /* little-endian */
    fgetc(f);
    float back[5 * 3 * 3];
    assert_int_equal(fread(back, sizeof(float), (size_t)(w * h * 3), f), (size_t)(w * h * 3));
    fclose(f);
    for (int y = 0; y < h; ++y)
        assert_memory_equal(back + y * w * 3, px + (h - 1 - y) * w * 3, (size_t)w * 3 * sizeof(float));
    remove(path);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    uint8_t px[16] = {0};
    float fl[4] = {0};
    sc_error err = {0};
    assert_int_equal(sc_png_write("build/x.png", 0, 1, 4, px, false, &err), SC_ERR_INVALID);
    assert_int_equal(sc_png_write("build/x.png", 1, 1, 2, px, false, &err), SC_ERR_INVALID);
    assert_int_equal(sc_png_write("/nonexistent-dir/x.png", 1, 1, 4, px, false, &err), SC_ERR_IO);
    assert_string_equal(err.file, "/nonexistent-dir/x.png");
    assert_int_equal(sc_pfm_write("build/x.pfm", 1, 1, 2, fl, false, &err), SC_ERR_INVALID);
    assert_int_equal(sc_pfm_write("/nonexistent-dir/x.pfm", 1, 1, 1, fl, false, &err), SC_ERR_IO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_png_roundtrip),
        cmocka_unit_test(test_pfm_roundtrip),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
