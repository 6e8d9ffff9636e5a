/* The benches' frame-time statistics (src/bench/bench_median.c): the median and the quantiles
 * bench oit gives as the spread of its per-frame ratios, against values computed by hand —
 * odd and even counts, interpolation between ranks, the ends, one value, unsorted input — and
 * the process CPU clock (core/clock.c): over a busy loop it advances, by no more than the wall
 * time (one thread), and over a 100 ms sleep by almost nothing (a wall clock would not). */
#include "support/test_util.h"

#include "bench/bench_median.h"
#include "core/clock.h"

#include <time.h>

static void test_median_and_quantiles(void **state)
{
    (void)state;
    double odd[5] = {5, 1, 4, 2, 3};
    assert_float_equal(sc_bench_median(odd, 5), 3.0, 0.0);
    double even[4] = {30, 0, 20, 10};
    assert_float_equal(sc_bench_median(even, 4), 15.0, 0.0);
    static const struct {
        double q, want; /* over {0, 10, 20, 30}: rank q * 3 */
    } cases[] = {{0.0, 0.0}, {0.25, 7.5}, {0.5, 15.0}, {0.75, 22.5}, {1.0, 30.0}, {-1.0, 0.0}, {2.0, 30.0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        double v[4] = {20, 30, 0, 10};
        const double got = sc_bench_quantile(v, 4, cases[i].q);
        if (got != cases[i].want)
            fail_msg("quantile %g of {0, 10, 20, 30}: %g, want %g", cases[i].q, got, cases[i].want);
    }
    double q5[5] = {5, 1, 4, 2, 3};
    assert_float_equal(sc_bench_quantile(q5, 5, 0.25), 2.0, 0.0);
    assert_float_equal(sc_bench_quantile(q5, 5, 0.75), 4.0, 0.0);
    double one[1] = {7};
    assert_float_equal(sc_bench_quantile(one, 1, 0.25), 7.0, 0.0);
    assert_float_equal(sc_bench_quantile(one, 1, 1.0), 7.0, 0.0);
}

static void test_cpu_clock(void **state)
{
    (void)state;
    const double c0 = sc_clock_cpu(), t0 = sc_clock_now();
    volatile double x = 0;
    while (sc_clock_now() - t0 < 0.2)
        for (int i = 0; i < 10000; ++i)
            x += 1e-9 * i;
    const double cpu = sc_clock_cpu() - c0, wall = sc_clock_now() - t0;
    print_message("busy loop: %.3f s wall, %.3f s CPU\n", wall, cpu);
    /* A loaded machine gives the loop less than its wall time, but not nothing (the CPU clock
     * counts the process's own time only); more than wall would need another thread. */
    assert_true(cpu > 0.0 && cpu <= wall + 0.01);
    const double c1 = sc_clock_cpu();
    nanosleep(&(struct timespec){.tv_nsec = 100000000}, NULL);
    const double slept = sc_clock_cpu() - c1;
    print_message("100 ms sleep: %.4f s CPU\n", slept);
    assert_true(slept >= 0.0 && slept < 0.02);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_median_and_quantiles),
        cmocka_unit_test(test_cpu_clock),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
