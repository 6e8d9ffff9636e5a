/* GPU timers, one slot per pass: begin/end record GPU timestamps (see timer.c for why not
 * GL_TIME_ELAPSED). Results are read after the frame; a slot begun again before its result was
 * read measures the new interval. Slots may nest. */
#ifndef SC_GPU_TIMER_H
#define SC_GPU_TIMER_H

#include "splinecast/sc_status.h"

#include <stdbool.h>

typedef struct sc_gpu_timer sc_gpu_timer;

sc_status sc_gpu_timer_create(int slots, sc_gpu_timer **timer, sc_error *err);
void sc_gpu_timer_destroy(sc_gpu_timer *timer);
void sc_gpu_timer_begin(sc_gpu_timer *timer, int slot);
void sc_gpu_timer_end(sc_gpu_timer *timer, int slot);
/* Milliseconds the GPU spent between begin and end of slot (waits for the result); -1 if the slot
 * was not measured since the last read. */
double sc_gpu_timer_ms(sc_gpu_timer *timer, int slot);

#endif
