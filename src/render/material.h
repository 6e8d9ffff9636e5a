/* The built-in constant material, spliced into a renderer's fragment stage through the shared
 * shader interface's placeholders (thesis §5.5.1.1–5.5.1.2): @material_uniforms@,
 * @material_methods@ and @invoke_material@. JSON material descriptions (ch. 5) will provide the
 * same three placeholders. */
#ifndef SC_RENDER_MATERIAL_H
#define SC_RENDER_MATERIAL_H

#include "gpu/shader_lib.h"

#include <stdbool.h>

enum { SC_MATERIAL_PLACEHOLDER_COUNT = 3 };

typedef struct sc_material {
    float albedo[3]; /* linear RGB */
    float alpha;     /* opacity; < 1 routes the object's fragments to the A-buffer */
    float roughness, metalness;
} sc_material;

/* A mid-grey dielectric, opaque. */
sc_material sc_material_default(void);
/* Whether the material can produce non-opaque fragments (selects SC_MATERIAL_TRANSPARENT). */
bool sc_material_transparent(const sc_material *m);
void sc_material_placeholders(sc_shader_define out[SC_MATERIAL_PLACEHOLDER_COUNT]);
/* Sets the material's uniforms on the program that is in use. */
void sc_material_apply(const sc_material *m, GLuint program);

#endif
