/* Pass pipeline (src/render/pass.c): passes run in the order added, disabled ones are skipped
 * until enabled, a restart request starts over from the first pass, a pass that keeps asking
 * fails the frame with SC_ERR_BUDGET after max_restarts, errors are prefixed with the pass name,
 * and every pass that ran has a GPU time. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "core/error.h"
#include "render/pass.h"

#include <string.h>

typedef struct trace {
    char log[64];
    int restarts_wanted; /* how many times pass "b" asks for a restart */
    bool fail;
} trace;

typedef struct step {
    trace *t;
    char name;
} step;

static sc_status run_step(void *user, bool *restart, sc_error *err)
{
    step *s = user;
    size_t n = strlen(s->t->log);
    s->t->log[n] = s->name, s->t->log[n + 1] = '\0';
    if (s->name == 'b' && s->t->restarts_wanted > 0) {
        s->t->restarts_wanted--;
        *restart = true;
    }
    if (s->name == 'c' && s->t->fail)
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "boom");
    return SC_OK;
}

static void test_pipeline_order_restart_errors(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    trace t = {"", 0, false};
    step a = {&t, 'a'}, b = {&t, 'b'}, c = {&t, 'c'};
    sc_pipeline *p = NULL;
    sc_error err = {0};
    assert_int_equal(sc_pipeline_create(2, &p, &err), SC_OK);
    assert_int_equal(sc_pipeline_add(p, &(sc_pass_desc){"a", run_step, &a}, &err), SC_OK);
    assert_int_equal(sc_pipeline_add(p, &(sc_pass_desc){"b", run_step, &b}, &err), SC_OK);
    assert_int_equal(sc_pipeline_add(p, &(sc_pass_desc){"c", run_step, &c, .disabled = true}, &err), SC_OK);
    assert_int_equal(sc_pipeline_add(p, &(sc_pass_desc){"a", run_step, &a}, &err), SC_ERR_INVALID);
    assert_int_equal(sc_pipeline_add(p, &(sc_pass_desc){"", run_step, &a}, &err), SC_ERR_INVALID);

    assert_int_equal(sc_pipeline_run(p, &err), SC_OK);
    assert_string_equal(t.log, "ab");
    /* Intervals, not timestamps: not a performance bound, a unit check (an absolute GPU clock
     * read as an interval is ~1e6 ms and more). */
    for (int i = 0; i < 2; ++i)
        assert_true(sc_pipeline_pass_ms(p, i) >= 0 && sc_pipeline_pass_ms(p, i) < 60e3);
    assert_true(sc_pipeline_pass_ms(p, 2) < 0); /* disabled: not measured */

    assert_int_equal(sc_pipeline_set_enabled(p, "c", true, &err), SC_OK);
    assert_int_equal(sc_pipeline_set_enabled(p, "zz", true, &err), SC_ERR_INVALID);
    t.log[0] = '\0', t.restarts_wanted = 2;
    assert_int_equal(sc_pipeline_run(p, &err), SC_OK);
    assert_string_equal(t.log, "abababc"); /* c never runs in an iteration that restarts */
    assert_int_equal(sc_pipeline_restarts(p), 2);

    t.log[0] = '\0', t.restarts_wanted = 3;
    assert_int_equal(sc_pipeline_run(p, &err), SC_ERR_BUDGET);
    assert_non_null(strstr(err.message, "'b'"));

    t.log[0] = '\0', t.restarts_wanted = 0, t.fail = true;
    assert_int_equal(sc_pipeline_run(p, &err), SC_ERR_GPU);
    assert_string_equal(err.message, "pass 'c': boom");
    assert_string_equal(sc_pipeline_pass_name(p, 2), "c");
    assert_true(sc_pipeline_pass_enabled(p, 2));
    assert_null(sc_pipeline_pass_name(p, 3));
    sc_pipeline_destroy(p);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pipeline_order_restart_errors),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
