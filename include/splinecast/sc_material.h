/* Programmable materials (thesis §5.5.1.1, Fig. 5.4): a JSON file of typed uniforms with
 * defaults and GLSL for two stages, spliced at compile time into every renderer's programs
 * through the shared shader interface (§5.5.1.2). docs/materials.md describes the file:
 *
 *   {
 *     "name": "xray",
 *     "uniforms": [ { "name": "edge", "type": "float", "value": 0.9 } ],
 *     "visibility": [ "float c = abs(dot(normalize(sc_normal), sc_view_dir()));",
 *                     "sc_alpha *= mix(edge, 0.05, c);" ]
 *   }
 *
 *   sc_material *xray = NULL;
 *   sc_material_load("materials/xray.json", &xray, &err);
 *   sc_material_set(xray, "edge", (const float[]){0.7f}, 1, &err);   // no recompilation
 *   sc_scene_add_material(scene, &(sc_material_desc){ .program = xray }, &id, &err);
 *   ...
 *   sc_material_destroy(xray);  // after every scene that references it
 *
 * The visibility stage runs per fragment (or per ray-cast hit) and may set every shared-interface
 * variable — sc_position, sc_normal (eye space), sc_albedo, sc_roughness, sc_metalness, sc_alpha —
 * or `discard`; the displacement stage runs per vertex where the renderer has vertices (meshes,
 * NURBS tessellation) and may move sc_position and sc_normal. A material whose visibility stage
 * never assigns sc_alpha compiles without the A-buffer path. GLSL errors are reported against the
 * JSON file's line. A material is not thread-safe; the caller owns it. */
#ifndef SPLINECAST_SC_MATERIAL_H
#define SPLINECAST_SC_MATERIAL_H

#include "splinecast/sc_export.h"
#include "splinecast/sc_status.h"

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sc_material sc_material;

typedef enum sc_uniform_type {
    SC_UNIFORM_FLOAT = 0,
    SC_UNIFORM_VEC2,
    SC_UNIFORM_VEC3,
    SC_UNIFORM_VEC4,
    SC_UNIFORM_INT,
    SC_UNIFORM_BOOL,
    SC_UNIFORM_SAMPLER2D /* an RGBA texture from a PNG file */
} sc_uniform_type;

/* Reads a material file; PNG paths of sampler2D uniforms are relative to its folder. Errors name
 * the file and line (SC_ERR_PARSE for JSON and schema errors, SC_ERR_IO for a missing PNG). */
SC_API sc_status sc_material_load(const char *path, sc_material **out, sc_error *err);
/* The same from a string; `name` stands for the file in error messages and `dir` is the folder
 * PNG paths are relative to (NULL = the working directory). */
SC_API sc_status sc_material_parse(const char *json, const char *name, const char *dir, sc_material **out,
                                   sc_error *err);
/* Accepts NULL. */
SC_API void sc_material_destroy(sc_material *material);

SC_API const char *sc_material_name(const sc_material *material);
/* Whether the visibility stage can change opacity (if not, no A-buffer path is compiled). */
SC_API bool sc_material_writes_alpha(const sc_material *material);

/* Sets a float/vecN uniform (n = its component count), an int or a bool (n = 1, value
 * truncated / non-zero). Takes effect in the next frame without recompiling. */
SC_API sc_status sc_material_set(sc_material *material, const char *uniform, const float *value, int n,
                                 sc_error *err);
/* Replaces a sampler2D uniform's image by a PNG file. */
SC_API sc_status sc_material_set_texture(sc_material *material, const char *uniform, const char *png_path,
                                         sc_error *err);
/* Replaces a sampler2D uniform's image by RGBA8 pixels (rows bottom-up, as GL reads them). */
SC_API sc_status sc_material_set_pixels(sc_material *material, const char *uniform, int width, int height,
                                        const unsigned char *rgba, sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
