/* bench oit's lights table (thesis §5.5.3–5.5.4): 1, 32, 256, 1024 point lights in the glass
 * gallery, shaded with the light grid (the probe's rasterisation) and without culling. */
#ifndef SC_BENCH_OIT_LIGHTS_H
#define SC_BENCH_OIT_LIGHTS_H

#include "splinecast/sc_bench.h"
#include "splinecast/sc_gpu.h"

#include <stdio.h>

/* Rows to out and log (sc_bench_emit); size and frames as bench oit's descriptor. */
sc_status sc_bench_oit_lights(sc_gpu_context *gpu, int size, int frames, FILE *out, FILE *log, sc_error *err);

#endif
