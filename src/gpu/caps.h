/* Capability probe of the current GL context (internal; the result is public in sc_gpu.h). */
#ifndef SC_GPU_CAPS_H
#define SC_GPU_CAPS_H

#include "splinecast/sc_gpu.h"

/* Fills caps from the current context; platform names how the context was made. */
void sc_gpu_caps_probe(sc_gpu_caps *caps, const char *platform);
/* Whether the current context advertises the GL extension `name`. */
bool sc_gl_has_extension(const char *name);

#endif
