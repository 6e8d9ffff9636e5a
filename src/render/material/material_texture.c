#include "render/material/material_texture.h"

#include "core/error.h"
#include "render/material/material.h"

#include <stdlib.h>

sc_status sc_material_texture_create(const char *png_path, const float base_color[4], sc_material **out,
                                     sc_error *err)
{
    static const char k_json[] =
        "{\"name\": \"base_color_texture\",\n"
        " \"uniforms\": [{\"name\": \"base_color\", \"type\": \"sampler2D\"},\n"
        "              {\"name\": \"tint\", \"type\": \"vec4\", \"value\": [1, 1, 1, 1]}],\n"
        " \"visibility\": [\n"
        "  \"vec4 t = texture(base_color, sc_uv);\",\n"
        "  \"sc_albedo = tint.rgb * sc_srgb_to_linear(t.rgb);\",\n"
        "  \"sc_alpha *= tint.a * t.a;\"\n"
        " ]}\n";
    *out = NULL;
    sc_material *m = NULL;
    sc_status st = sc_material_parse(k_json, "(mesh base-colour texture)", NULL, &m, err);
    if (st == SC_OK)
        st = sc_material_set_texture(m, "base_color", png_path, err);
    if (st == SC_OK)
        st = sc_material_set(m, "tint", base_color, 4, err);
    if (st != SC_OK) {
        sc_error_prefix(err, "base-colour texture: ");
        sc_material_destroy(m);
        return st;
    }
    /* Opaque specialisation: alpha is written only where something can be transparent. */
    const sc_material_uniform *t = sc_material_find_uniform(m, "base_color");
    bool see_through = base_color[3] < 1.0f;
    for (long i = 0; !see_through && i < (long)t->width * t->height; ++i)
        see_through = t->pixels[4 * i + 3] < 255;
    m->writes_alpha = see_through;
    *out = m;
    return SC_OK;
}
