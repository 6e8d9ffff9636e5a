/* The `splinecast volume` subcommand end to end on the committed sample: add-field writes a VTU
 * whose `info --json` reports the cells and both fields; a constant expression is reproduced
 * exactly (constants lie in every NURBS space, rational or not), so its sampled min and max are
 * the constant; bad expressions and usage errors give exit codes 1 and 2 with a message. */
#include "support/test_util.h"

#include <cjson/cJSON.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* The CLI with its output captured (tests/support/test_util.h). */
static int run(const char *args, char *out, size_t cap)
{
    return sc_test_run_cli(args, out, cap);
}

static const cJSON *field_named(const cJSON *root, const char *name)
{
    const cJSON *f;
    cJSON_ArrayForEach(f, cJSON_GetObjectItem(root, "fields"))
    {
        if (!strcmp(cJSON_GetObjectItem(f, "name")->valuestring, name))
            return f;
    }
    return NULL;
}

static void test_add_field_and_info(void **state)
{
    (void)state;
    static char out[1 << 16];
    char vtu[512], args[1200];
    snprintf(vtu, sizeof vtu, "%s/sc_cmdvol_%ld.vtu", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (long)getpid());
    snprintf(args, sizeof args,
             "volume add-field samples/beam_stress.xml %s --name one --expr \"1 + 0*x\" --binary", vtu);
    if (run(args, out, sizeof out) != 0)
        fail_msg("add-field failed: %s", out);
    snprintf(args, sizeof args, "volume info --json %s", vtu);
    assert_int_equal(run(args, out, sizeof out), 0);
    cJSON *root = cJSON_Parse(out);
    if (!root)
        fail_msg("not JSON: %s", out);
    assert_int_equal(cJSON_GetObjectItem(root, "cells")->valueint, 8);
    assert_int_equal(cJSON_GetObjectItem(root, "patches")->valueint, 8);
    const cJSON *one = field_named(root, "one"), *vm = field_named(root, "von_mises");
    assert_non_null(one);
    assert_non_null(vm);
    sc_assert_near(cJSON_GetObjectItem(one, "min")->valuedouble, 1.0, 1e-14);
    sc_assert_near(cJSON_GetObjectItem(one, "max")->valuedouble, 1.0, 1e-14);
    assert_int_equal(cJSON_GetObjectItem(vm, "patches")->valueint, 8);
    /* The load's lever arm is largest at x = 0: |12 * 6.5 * 0.5| = 39 at the section's edge. */
    sc_assert_near(cJSON_GetObjectItem(vm, "max")->valuedouble, 39.0, 1e-9);
    cJSON_Delete(root);
    unlink(vtu);
}

static void test_errors(void **state)
{
    (void)state;
    static char out[8192];
    assert_int_equal(
        run("volume add-field samples/beam_stress.xml /tmp/x.vtu --name n --expr \"2*(x+\"", out, sizeof out),
        1);
    assert_non_null(strstr(out, "column 6"));
    assert_int_equal(run("volume info /nonexistent/file.xml", out, sizeof out), 1);
    assert_non_null(strstr(out, "/nonexistent/file.xml"));
    assert_int_equal(run("volume frobnicate", out, sizeof out), 2);
    assert_non_null(strstr(out, "usage"));
    assert_int_equal(run("volume add-field samples/beam_stress.xml", out, sizeof out), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_add_field_and_info),
                                       cmocka_unit_test(test_errors)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
