/* The statistic every bench reports for frame times: the median, robust to the odd frame a
 * shared machine slows down; quantiles for its spread. */
#ifndef SC_BENCH_BENCH_MEDIAN_H
#define SC_BENCH_BENCH_MEDIAN_H

/* Median of v[0..n) (n >= 1); sorts v in place. */
double sc_bench_median(double *v, int n);
/* The q-quantile (0 <= q <= 1) of v[0..n) (n >= 1), linearly interpolated between ranks, as the
 * spread beside a median; sorts v in place. */
double sc_bench_quantile(double *v, int n, double q);

#endif
