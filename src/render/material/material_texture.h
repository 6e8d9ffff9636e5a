/* The material of an imported mesh's base-colour texture (glTF baseColorTexture, OBJ/MTL map_Kd;
 * src/io/mesh_import.h): albedo = the part's base colour x the texture (sRGB-decoded), through
 * the same sampler2D path as any material file. Only a texture with transparent texels also
 * multiplies sc_alpha — an opaque texture keeps the object opaque (no A-buffer path). */
#ifndef SC_RENDER_MATERIAL_TEXTURE_H
#define SC_RENDER_MATERIAL_TEXTURE_H

#include "splinecast/sc_material.h"

/* png_path as resolved by the caller; base_color linear RGB + alpha. Errors name the texture. */
sc_status sc_material_texture_create(const char *png_path, const float base_color[4], sc_material **out,
                                     sc_error *err);

#endif
