/* STL reader (src/io/stl.c): binary and ASCII files built in memory read back to the exact
 * coordinates written; truncated, oversized, non-finite and malformed inputs are errors naming
 * the place; the corpus meshes load with the facet count their own headers / text declare. */
#include "support/test_util.h"

#include "io/stl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; ++i)
        p[i] = (unsigned char)(v >> (8 * i));
}

/* Binary STL with n facets of pseudo-random coordinates (seeded); the header starts with
 * "solid" on purpose: the size rule, not the keyword, must decide. */
static unsigned char *make_binary(uint32_t n, float *coords, size_t *size)
{
    *size = 84 + 50 * (size_t)n;
    unsigned char *b = calloc(1, *size);
    memcpy(b, "solid but binary", 16);
    put_u32(b + 80, n);
    for (uint32_t t = 0; t < n; ++t)
        for (int k = 0; k < 9; ++k) {
            uint32_t u;
            memcpy(&u, &coords[9 * t + (uint32_t)k], 4);
            put_u32(b + 84 + 50 * t + 12 + 4 * k, u);
        }
    return b;
}

static void test_binary_roundtrip(void **state)
{
    (void)state;
    const uint32_t n = 37;
    float coords[37 * 9];
    sc_rng rng = {0x5715};
    for (int i = 0; i < 37 * 9; ++i)
        coords[i] = (float)sc_rng_range(&rng, -100, 100);
    size_t size;
    unsigned char *b = make_binary(n, coords, &size);
    sc_mesh m;
    sc_error err = {0};
    assert_int_equal(sc_stl_parse((const char *)b, size, "mem.stl", &m, &err), SC_OK);
    assert_int_equal(m.triangle_count, n);
    assert_int_equal(m.vertex_count, 3 * n);
    assert_memory_equal(m.positions, coords, sizeof coords);
    for (uint32_t i = 0; i < 3 * n; ++i)
        assert_int_equal(m.indices[i], i);
    sc_mesh_free(&m);
    /* One byte short: the declared count no longer matches, and the text is no ASCII STL. */
    assert_int_equal(sc_stl_parse((const char *)b, size - 1, "mem.stl", &m, &err), SC_ERR_PARSE);
    /* A NaN coordinate is rejected with the triangle as entity. */
    coords[9 * 5 + 4] = NAN;
    free(b);
    b = make_binary(n, coords, &size);
    assert_int_equal(sc_stl_parse((const char *)b, size, "mem.stl", &m, &err), SC_ERR_INVALID);
    assert_int_equal(err.entity, 5 * 3 + 1);
    free(b);
    /* A header claiming 2^32-1 facets in a small file. */
    unsigned char hdr[84] = {0};
    put_u32(hdr + 80, 0xffffffffu);
    assert_int_equal(sc_stl_parse((const char *)hdr, sizeof hdr, "huge.stl", &m, &err), SC_ERR_PARSE);
    assert_non_null(strstr(err.message, "4294967295"));
}

static const char ascii[] = "solid two words\n"
                            "  facet normal 0 0 1\n"
                            "    outer loop\n"
                            "      vertex 0 0 0\n"
                            "      vertex 1.5 0 0\n"
                            "      vertex 0 2.25e1 -3\n"
                            "    endloop\n"
                            "  endfacet\n"
                            "  facet normal 0 0 1\n"
                            "    outer loop\n"
                            "      vertex 1 1 1\n"
                            "      vertex 2 1 1\n"
                            "      vertex 1 2 1\n"
                            "    endloop\n"
                            "  endfacet\n"
                            "endsolid two words\n";

static void test_ascii(void **state)
{
    (void)state;
    sc_mesh m;
    sc_error err = {0};
    assert_int_equal(sc_stl_parse(ascii, strlen(ascii), "a.stl", &m, &err), SC_OK);
    assert_int_equal(m.triangle_count, 2);
    const float want[18] = {0, 0, 0, 1.5f, 0, 0, 0, 22.5f, -3, 1, 1, 1, 2, 1, 1, 1, 2, 1};
    assert_memory_equal(m.positions, want, sizeof want);
    sc_mesh_free(&m);
    /* A malformed number on line 12 is reported there. */
    char bad[sizeof ascii];
    memcpy(bad, ascii, sizeof ascii);
    char *v = strstr(bad, "vertex 2 1 1");
    v[7] = 'x';
    assert_int_equal(sc_stl_parse(bad, strlen(bad), "bad.stl", &m, &err), SC_ERR_PARSE);
    assert_string_equal(err.file, "bad.stl");
    assert_int_equal(err.line, 12);
    /* Cut anywhere before the final "endsolid" keyword is complete, it never crashes and never
     * succeeds with a partial facet (the solid's name after endsolid is optional). */
    size_t full = (size_t)(strstr(ascii, "endsolid") - ascii) + 8;
    for (size_t len = 0; len < full; ++len) {
        sc_status st = sc_stl_parse(ascii, len, "cut.stl", &m, &err);
        assert_int_not_equal(st, SC_OK);
    }
    assert_int_equal(sc_stl_read("/nonexistent/x.stl", &m, &err), SC_ERR_IO);
}

/* Every corpus mesh loads; for ASCII files the facet count equals the number of "endfacet"
 * keywords counted independently, for binary files the header's count. */
static void test_corpus_meshes(void **state)
{
    (void)state;
    char **paths = NULL;
    int n = sc_test_list_files("meshes", ".stl", &paths);
    if (n == 0)
        sc_test_skip_no_data();
    for (int i = 0; i < n; ++i) {
        sc_mesh m;
        sc_error err = {0};
        if (sc_stl_read(paths[i], &m, &err) != SC_OK)
            fail_msg("%s: %s", paths[i], err.message);
        FILE *f = fopen(paths[i], "rb");
        assert_non_null(f);
        fseek(f, 0, SEEK_END);
        long size = ftell(f);
        fseek(f, 0, SEEK_SET);
        char *data = malloc((size_t)size + 1);
        assert_int_equal(fread(data, 1, (size_t)size, f), (size_t)size);
        fclose(f);
        data[size] = 0;
        size_t expect = 0;
        if (size >= 84 &&
            84 + 50 * (long)((unsigned char)data[80] | (unsigned char)data[81] << 8 |
                             (unsigned char)data[82] << 16 | (uint32_t)(unsigned char)data[83] << 24) ==
                size)
            expect = (size_t)(size - 84) / 50;
        else
            for (long k = 0; k + 8 <= size; ++k) /* not strstr: ASan makes each call O(size) */
                expect += !memcmp(data + k, "endfacet", 8);
        assert_int_equal(m.triangle_count, expect);
        assert_true(m.triangle_count > 0);
        free(data);
        sc_mesh_free(&m);
    }
    sc_test_free_list(paths, n);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_binary_roundtrip),
        cmocka_unit_test(test_ascii),
        cmocka_unit_test(test_corpus_meshes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
