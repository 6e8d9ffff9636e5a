/* The constant material: albedo, opacity, roughness and metalness as uniforms, the values a
 * scene's sc_material_desc gives an object. material_splice.c runs it before a programmable
 * material's visibility stage, so its values are that stage's defaults. */
#ifndef SC_RENDER_MATERIAL_CONSTANT_H
#define SC_RENDER_MATERIAL_CONSTANT_H

#include <epoxy/gl.h>

#include <stdbool.h>

typedef struct sc_constant_material {
    float albedo[3]; /* linear RGB */
    float alpha;     /* opacity; < 1 routes the object's fragments to the A-buffer */
    float roughness, metalness;
} sc_constant_material;

/* A mid-grey dielectric, opaque. */
sc_constant_material sc_constant_material_default(void);
/* Whether the material can produce non-opaque fragments. */
bool sc_constant_material_transparent(const sc_constant_material *m);
/* GLSL of the uniforms and of `void sc_material_constant()` (material_splice.c splices them). */
extern const char sc_constant_material_uniforms[];
extern const char sc_constant_material_method[];
/* Sets the material's uniforms on the program that is in use. */
void sc_constant_material_apply(const sc_constant_material *m, GLuint program);

#endif
