/* A material's state on the GPU for one renderer: its sampler2D images as textures (uploaded
 * again when sc_material_set_texture replaced one) and its uniform values, set on the renderer's
 * program before each draw — so changing a uniform never recompiles. Texture units
 * SC_MATERIAL_FIRST_UNIT.. stay clear of the G-buffer's (0..5) and the coverage table's (8). */
#ifndef SC_RENDER_MATERIAL_GPU_H
#define SC_RENDER_MATERIAL_GPU_H

#include "render/material/material.h"
#include "splinecast/sc_camera.h"

#include <epoxy/gl.h>

enum { SC_MATERIAL_FIRST_UNIT = 10 };

typedef struct sc_material_gpu {
    GLuint textures[SC_MATERIAL_MAX_UNIFORMS];
    unsigned revisions[SC_MATERIAL_MAX_UNIFORMS];
} sc_material_gpu;

/* Sets the program's (in use) material uniforms: what every material sees of the camera (the
 * viewport of width x height pixels, the projection kind, eye-to-world), then m's values (m may
 * be NULL), binding its textures. */
sc_status sc_material_gpu_bind(sc_material_gpu *g, const sc_material *m, GLuint program,
                               const sc_camera *camera, int width, int height, sc_error *err);
void sc_material_gpu_destroy(sc_material_gpu *g);

#endif
