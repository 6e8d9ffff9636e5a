/* Wall-clock and CPU time for the timings of preprocessing and benchmarks. */
#ifndef SC_CORE_CLOCK_H
#define SC_CORE_CLOCK_H

/* Monotonic seconds since an arbitrary origin. */
double sc_clock_now(void);
/* CPU seconds the process has used, all its threads (the driver's too: llvmpipe rasterises on
 * threads of its own). On a shared machine a frame's CPU time grows only with its own work, while
 * its wall time also holds the waits for a core. */
double sc_clock_cpu(void);

#endif
