/* sc_bench_oit_run (src/bench/bench_oit.c, behind `splinecast bench oit`) at 32 x 32: it runs,
 * prints Table 5.1 with a row per strategy the driver has, appends it to --append FILE, writes
 * the Fig. 5.10 SVG (two panels, two curves each), and — the timing-independent claim of §5.6 —
 * early termination stores fewer fragments than PostSort for planes drawn front to back. */
#include "support/test_util.h"

#include "splinecast/sc_bench.h"
#include "splinecast/sc_gpu.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The planes-f2b "stored" column of the Table 5.1 row of strategy `name`. */
static unsigned stored_planes(const char *table, const char *name)
{
    char key[64];
    snprintf(key, sizeof key, "\n| %s |", name);
    const char *row = strstr(table, key);
    if (!row)
        fail_msg("no row '%s' in:\n%s", name, table);
    double first, second, total;
    unsigned stored;
    if (sscanf(row + strlen(key), " %lf | %lf | %lf | %u |", &first, &second, &total, &stored) != 4)
        fail_msg("bad row '%s'", name);
    assert_true(first >= 0 && second >= 0 && total >= first);
    return stored;
}

static void test_bench_oit_runs(void **state)
{
    (void)state;
    const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    char md[512], svg[512];
    snprintf(md, sizeof md, "%s/sc_bench_oit_%ld.md", tmp, (long)getpid());
    snprintf(svg, sizeof svg, "%s/sc_bench_oit_%ld.svg", tmp, (long)getpid());
    unlink(md), unlink(svg);
    char *argv[] = {"splinecast", "bench", "oit", "--size", "32"};
    FILE *out = tmpfile(), *log = tmpfile();
    const sc_bench_oit_desc d = {.size = 32,
                                 .frames = 1,
                                 .max_planes = 4,
                                 .tubes = 60,
                                 .svg = svg,
                                 .output = {.out = out, .log = log, .append = md, .argc = 5, .argv = argv}};
    sc_error err = {0};
    if (sc_bench_oit_run(&d, &err) != SC_OK)
        fail_msg("bench oit: %s", err.message);
    fclose(out), fclose(log);
    char *table = sc_test_read_file(md, NULL);
    assert_non_null(strstr(table, "bench oit (thesis Table 5.1, Fig. 5.10)"));
    assert_non_null(strstr(table, "splinecast bench oit --size 32"));
    /* 32 planes of opacity 0.5 front to back: 6 before saturation at 0.98 (1 - 0.5^6 = 0.984). */
    unsigned all = stored_planes(table, "PostSort");
    assert_int_equal(all, 32u * 32 * 32);
    assert_int_equal(stored_planes(table, "PreSortCS"), all);
    assert_true(stored_planes(table, "PreSortCS*") <= 7u * 32 * 32);
    assert_true(stored_planes(table, "PreSortLF32*") <= 7u * 32 * 32);
    assert_non_null(strstr(table, "| 4 |"));      /* the sweep's last row */
    assert_non_null(strstr(table, "\n| 1024 |")); /* the lights table's last row */
    free(table);
    char *plot = sc_test_read_file(svg, NULL);
    assert_non_null(strstr(plot, "<svg"));
    int lines = 0;
    for (const char *p = plot; (p = strstr(p, "<polyline")); ++p)
        ++lines;
    assert_int_equal(lines, 4);
    free(plot);
    unlink(md), unlink(svg);
}

static void test_bench_oit_rejects_bad_args(void **state)
{
    (void)state;
    sc_error err = {0};
    assert_int_equal(sc_bench_oit_run(&(sc_bench_oit_desc){.size = 8}, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "size"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bench_oit_runs),
        cmocka_unit_test(test_bench_oit_rejects_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
