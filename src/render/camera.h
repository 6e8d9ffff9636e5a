/* The camera (public: splinecast/sc_camera.h) and what only the renderers need of it. */
#ifndef SC_RENDER_CAMERA_H
#define SC_RENDER_CAMERA_H

#include "math/vec.h"
#include "splinecast/sc_camera.h"

/* Column-major float MVP for GL, for positions recentred by `origin` (patch buffers subtract
 * the model centre before converting to float). */
void sc_camera_gl_matrices(const sc_camera *c, const double origin[3], float model_view[16], float mvp[16]);
/* The projection alone, column-major (for stages that move eye-space positions: displacement). */
void sc_camera_gl_projection(const sc_camera *c, float projection[16]);

#endif
