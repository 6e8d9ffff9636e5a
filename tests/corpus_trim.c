/* Trim classification over the real-data corpus (../shared/data/iges): on every face of every
 * model that imports, 10^4 random points (half uniform over the surface domain, half near the
 * trim curves; support/trim_check.h) are classified by the kd, double-binary and curve-list
 * methods through sc_trim_buffer and by the independent brute-force reference. Property: zero
 * disagreements at points farther than 1e-6 of the domain size from a trim curve, and every
 * face preprocesses with every method. Printed per file: faces, points, disagreements per
 * method, excused band points, and the run time. */
#include "support/test_util.h"
#include "support/trim_check.h"

#include "splinecast/sc_model.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define POINTS_PER_FACE 10000

static void test_corpus_trim(void **state)
{
    (void)state;
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    char **paths;
    int n = sc_test_list_files("iges", ".igs,.iges", &paths);
    if (n == 0)
        sc_test_skip_no_data();
    sc_test_trim_result total = {0};
    int imported = 0;
    long long bad = 0;
    for (int i = 0; i < n; ++i) {
        const char *name = strrchr(paths[i], '/') ? strrchr(paths[i], '/') + 1 : paths[i];
        sc_model *m = NULL;
        sc_error err = {0};
        if (sc_model_load(paths[i], NULL, &m, &err) != SC_OK) {
            print_message("%-32s does not import (%s), skipped\n", name, err.message);
            continue;
        }
        ++imported;
        sc_test_trim_result r = {0};
        sc_test_trim_check_model(name, m, POINTS_PER_FACE, 0x7819000u + (uint64_t)i, &r);
        print_message(
            "%-32s %4d faces %9lld points  disagreements kd %lld double-binary %lld curve-list %lld  "
            "band %lld  build failures %d/%d/%d  (reference %.1f s, methods %.1f s)\n",
            name, r.faces, r.points, r.disagree[0], r.disagree[1], r.disagree[2], r.band, r.build_failures[0],
            r.build_failures[1], r.build_failures[2], r.reference_s, r.methods_s);
        for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
            bad += r.disagree[k] + r.build_failures[k];
            total.disagree[k] += r.disagree[k];
            total.build_failures[k] += r.build_failures[k];
        }
        total.faces += r.faces, total.points += r.points, total.band += r.band;
        total.reference_s += r.reference_s, total.methods_s += r.methods_s;
        sc_model_destroy(m);
    }
    sc_test_free_list(paths, n);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    print_message("%d files, %d imported: %d faces, %lld points, disagreements kd %lld double-binary %lld "
                  "curve-list %lld, band %lld; reference %.1f s, methods %.1f s CPU; %.1f s wall\n",
                  n, imported, total.faces, total.points, total.disagree[0], total.disagree[1],
                  total.disagree[2], total.band, total.reference_s, total.methods_s,
                  (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus_trim)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
