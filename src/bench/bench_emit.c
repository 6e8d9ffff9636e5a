/* sc_bench_emit (bench_emit.h). */
#include "bench/bench_emit.h"

#include <stdarg.h>

void sc_bench_emit(FILE *out, FILE *log, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(out, fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    vfprintf(log, fmt, ap);
    va_end(ap);
    fflush(out);
}
