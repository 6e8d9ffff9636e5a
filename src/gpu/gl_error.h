/* glGetError as an sc_status, for the places where a GL call can fail on valid-looking input
 * (allocation of big buffers, framebuffer completeness). */
#ifndef SC_GPU_GL_ERROR_H
#define SC_GPU_GL_ERROR_H

#include "splinecast/sc_status.h"

/* Drains the GL error queue; SC_ERR_GPU ("what: GL_OUT_OF_MEMORY") if it held an error
 * (SC_ERR_NOMEM for GL_OUT_OF_MEMORY). */
sc_status sc_gl_check(const char *what, sc_error *err);

#endif
