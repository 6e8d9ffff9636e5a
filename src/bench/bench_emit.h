/* How the benches print a table row: once to the terminal, once to the log text that
 * sc_bench_append records, so both show the same figures. */
#ifndef SC_BENCH_BENCH_EMIT_H
#define SC_BENCH_BENCH_EMIT_H

#include <stdio.h>

/* printf-style text to out (flushed, so a long bench shows its rows as they come) and to log. */
void sc_bench_emit(FILE *out, FILE *log, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif
