/* The corpus trim check (support/trim_check.h) on the committed samples (bracket, trimtest and vase .igs in
 * samples/): every face, 10^4 points each, kd / double-binary / curve-list against the brute-force reference;
 * zero disagreements farther than 1e-6 of the domain size from a trim curve, and every face
 * preprocesses with every method. Runs without ../shared/data. */
#include "support/test_util.h"
#include "support/trim_check.h"

#include "splinecast/sc_model.h"

#include <stdio.h>
#include <time.h>

/* trimmed: the sample has trimmed faces (the vase is one untrimmed surface of revolution). */
static void check_sample(const char *path, int trimmed, uint64_t seed)
{
    clock_t c0 = clock();
    sc_model *m = NULL;
    sc_error err = {0};
    if (sc_model_load(path, NULL, &m, &err) != SC_OK)
        fail_msg("%s: %s", path, err.message);
    sc_test_trim_result r = {0};
    sc_test_trim_check_model(path, m, 10000, seed, &r);
    print_message("%-20s %3d faces (%d trimmed) %7lld points  disagreements kd %lld double-binary %lld "
                  "curve-list %lld  band %lld  %.2f s\n",
                  path, r.faces, r.trimmed_faces, r.points, r.disagree[0], r.disagree[1], r.disagree[2],
                  r.band, (double)(clock() - c0) / CLOCKS_PER_SEC);
    assert_true(trimmed ? r.trimmed_faces > 0 : r.trimmed_faces == 0);
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
        assert_int_equal(r.build_failures[k], 0);
        assert_int_equal(r.disagree[k], 0);
    }
    sc_model_destroy(m);
}

static void test_bracket(void **state)
{
    (void)state;
    check_sample("samples/bracket.igs", 1, 0xb7ac4e7);
}

static void test_trimtest(void **state)
{
    (void)state;
    check_sample("samples/trimtest.igs", 1, 0x7717e57);
}

static void test_vase(void **state)
{
    (void)state;
    check_sample("samples/vase.igs", 0, 0x0a5e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_bracket), cmocka_unit_test(test_trimtest),
                                       cmocka_unit_test(test_vase)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
