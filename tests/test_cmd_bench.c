/* `splinecast bench trim` end to end on two samples: the table has one row per method, the
 * SF2009 (double-binary) row is the 100 % reference, every row's partition bytes equal the bytes
 * of that method's sc_trim_buffer built here over the same models (so the totals are the ones
 * named), and --append creates the log with its header once and adds one entry per run with
 * machine, date and command. Bad usage exits with 2, an unknown benchmark too. */
#include "support/test_util.h"

#include "model/model.h"
#include "splinecast/sc_model.h"
#include "trim/partition.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static const char *samples[] = {"samples/bracket.igs", "samples/trimtest.igs"};

/* The CLI with its output captured (tests/support/test_util.h). */
static int run(const char *args, char *out, size_t cap)
{
    return sc_test_run_cli(args, out, cap);
}

static int count(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *s = hay; (s = strstr(s, needle)); s += strlen(needle))
        ++n;
    return n;
}

static size_t method_bytes(sc_trim_method k)
{
    size_t total = 0;
    for (size_t i = 0; i < sizeof samples / sizeof samples[0]; ++i) {
        sc_model *m = NULL;
        sc_error err = {0};
        assert_int_equal(sc_model_load(samples[i], NULL, &m, &err), SC_OK);
        sc_trim_buffer b;
        sc_trim_buffer_init(&b, k);
        for (int f = 0; f < m->n_faces; ++f)
            assert_int_equal(sc_trim_buffer_add_face(&b, &m->faces[f], NULL, NULL, &err), SC_OK);
        total += sc_trim_buffer_bytes(&b);
        sc_trim_buffer_free(&b);
        sc_model_destroy(m);
    }
    return total;
}

static void test_table_and_append(void **state)
{
    (void)state;
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    static char out[1 << 16];
    char log[512], args[1400];
    snprintf(log, sizeof log, "%s/sc_cmdbench_%ld.md", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (long)getpid());
    unlink(log);
    snprintf(args, sizeof args, "bench trim --grid 16 --append %s %s %s", log, samples[0], samples[1]);
    for (int pass = 0; pass < 2; ++pass)
        if (run(args, out, sizeof out) != 0)
            fail_msg("bench trim failed: %s", out);
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
        char row[64];
        snprintf(row, sizeof row, "| %s | ", sc_trim_method_name((sc_trim_method)k));
        const char *at = strstr(out, row);
        if (!at)
            fail_msg("no row for %s in: %s", row, out);
        size_t bytes = strtoull(at + strlen(row), NULL, 10);
        assert_int_equal(bytes, method_bytes((sc_trim_method)k));
    }
    assert_non_null(strstr(out, "| double-binary | "));
    assert_non_null(strstr(strstr(out, "| double-binary | "), "| 100.0 % |"));
    assert_non_null(strstr(out, "2 models (0 not imported"));

    FILE *f = fopen(log, "r");
    assert_non_null(f);
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    assert_int_equal(count(text, "# Splinecast benchmark results"), 1);
    assert_int_equal(count(text, "## bench trim"), 2);
    assert_int_equal(count(text, "- machine: "), 2);
    assert_int_equal(count(text, " cores\n"), 2);
    assert_int_equal(count(text, "- date: "), 2);
    /* the command as it ran: the binary's path, then every argument */
    char command[1024];
    snprintf(command, sizeof command, "splinecast bench trim --grid 16 --append %s %s %s`", log, samples[0],
             samples[1]);
    assert_int_equal(count(text, "- command: `"), 2);
    assert_int_equal(count(text, command), 2);
    assert_int_equal(count(text, "| kd | "), 2);
    unlink(log);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    print_message("bench trim on 2 samples, twice: %.2f s wall\n",
                  (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
}

static void test_usage(void **state)
{
    (void)state;
    static char out[8192];
    assert_int_equal(run("bench", out, sizeof out), 2);
    assert_non_null(strstr(out, "usage"));
    assert_int_equal(run("bench frobnicate", out, sizeof out), 2);
    assert_int_equal(run("bench trim --grid 0 samples/bracket.igs", out, sizeof out), 2);
    assert_int_equal(run("bench trim --append", out, sizeof out), 2);
    assert_int_equal(run("bench trim /nonexistent/model.igs", out, sizeof out), 1);
    assert_non_null(strstr(out, "/nonexistent/model.igs"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_table_and_append), cmocka_unit_test(test_usage)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
