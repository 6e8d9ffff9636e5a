/* sc_bench_trim_gpu (apps/splinecast/cmd_bench_trim_gpu.c) on a small argv: it draws the trimmed
 * faces of samples/trimtest.igs and bracket.igs over a 32 x 32 target with each method, prints
 * the table and appends it to a Markdown file. Checked: exit status 0, the appended section with
 * a row per method whose partition bytes equal those of sc_trim_buffer_bytes for the same faces
 * (an independent rebuild here) and whose relative size for double-binary is 1; a bad option is
 * a usage error (2), an unreadable model alone is a failure (1). No timing is asserted. The app
 * is not part of the library, so its source is compiled into this test. */
#include "support/test_util.h"

#include "../apps/splinecast/bench_report.c"
#include "../apps/splinecast/cmd_bench_trim_gpu.c"

#include <unistd.h>

static size_t bytes_of(sc_trim_method method, const char *const *paths, int n)
{
    sc_trim_buffer b;
    sc_error err = {0};
    assert_int_equal(sc_trim_buffer_init(&b, method), SC_OK);
    for (int i = 0; i < n; ++i) {
        sc_model *m = NULL;
        assert_int_equal(sc_model_load(paths[i], NULL, &m, &err), SC_OK);
        for (int k = 0; k < m->n_faces; ++k)
            if (m->faces[k].n_loops > 0)
                assert_int_equal(sc_trim_buffer_add_face(&b, &m->faces[k], NULL, NULL, &err), SC_OK);
        sc_model_destroy(m);
    }
    size_t bytes = sc_trim_buffer_bytes(&b);
    sc_trim_buffer_free(&b);
    return bytes;
}

static void test_bench_appends_table(void **state)
{
    (void)state;
    char md[] = "/tmp/sc_bench_trim_gpu_XXXXXX";
    int fd = mkstemp(md);
    assert_true(fd >= 0);
    close(fd);
    char *argv[] = {"bench",
                    "trim",
                    "--gpu",
                    "--size",
                    "32",
                    "--append",
                    md,
                    "samples/trimtest.igs",
                    "samples/bracket.igs"};
    assert_int_equal(sc_bench_trim_gpu(9, argv), 0);
    FILE *f = fopen(md, "r");
    assert_non_null(f);
    char text[8192];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = 0;
    fclose(f);
    unlink(md);
    print_message("%s", text);
    assert_non_null(strstr(text, "Table 3.3"));
    assert_non_null(strstr(text, "renderer: "));
    const char *const paths[] = {"samples/trimtest.igs", "samples/bracket.igs"};
    for (int m = 0; m < SC_TRIM_METHOD_COUNT; ++m) {
        char row[128];
        snprintf(row, sizeof row, "| %s | %zu | ", sc_trim_method_name(bench_methods[m]),
                 bytes_of(bench_methods[m], paths, 2));
        if (!strstr(text, row))
            fail_msg("row '%s' missing", row);
    }
    char ref_row[128];
    snprintf(ref_row, sizeof ref_row, "| double-binary | %zu | 1.000 |",
             bytes_of(SC_TRIM_DOUBLE_BINARY, paths, 2));
    assert_non_null(strstr(text, ref_row));
}

static void test_bench_bad_arguments(void **state)
{
    (void)state;
    char *bad_option[] = {"bench", "--gpu", "--frobnicate"};
    assert_int_equal(sc_bench_trim_gpu(3, bad_option), 2);
    char *bad_size[] = {"bench", "--gpu", "--size", "0", "samples/trimtest.igs"};
    assert_int_equal(sc_bench_trim_gpu(5, bad_size), 2);
    char *missing[] = {"bench", "--gpu", "samples/no_such_model.igs"};
    assert_int_equal(sc_bench_trim_gpu(3, missing), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bench_appends_table),
        cmocka_unit_test(test_bench_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
