/* The trim acceptance check shared by tests/corpus_trim.c (real data) and
 * tests/test_trim_samples.c (samples/): every face of a model is classified at random points by
 * the three methods of sc_trim_buffer and by the brute-force reference (trim/reference.h); a
 * method that disagrees with the reference at a point farther than 1e-6 of the domain size from
 * every trim curve is wrong there. Points are half uniform over the surface's domain and half
 * near the trim curves: a random curve point moved by 10^-7..10^-2 of the domain size (log-
 * uniform) in a random direction, which is where a wrong crossing count or a missed bisection
 * shows. Disagreements inside the band are excused (the methods classify float data, the
 * reference double data) and counted in `band`. */
#ifndef SC_TEST_TRIM_CHECK_H
#define SC_TEST_TRIM_CHECK_H

#include "test_util.h"

#include "model/model.h"
#include "trim/partition.h"

#define SC_TEST_TRIM_BAND 1e-6 /* of the domain size */

typedef struct sc_test_trim_result {
    int faces, trimmed_faces;
    int build_failures[SC_TRIM_METHOD_COUNT]; /* faces a method could not preprocess */
    long long points;
    long long disagree[SC_TRIM_METHOD_COUNT]; /* outside the band */
    long long band;                /* points where some method disagreed, excused as within the band */
    double reference_s, methods_s; /* CPU seconds classifying */
} sc_test_trim_result;

/* Runs the check on every face of m with `points` points per face from `seed`; adds into *r.
 * `name` prefixes the printed disagreements (the first few per model, with face and point). */
void sc_test_trim_check_model(const char *name, const sc_model *m, int points, uint64_t seed,
                              sc_test_trim_result *r);

#endif
