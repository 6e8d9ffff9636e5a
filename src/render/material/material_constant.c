#include "render/material/material_constant.h"

sc_constant_material sc_constant_material_default(void)
{
    return (sc_constant_material){{0.6f, 0.6f, 0.6f}, 1.0f, 0.5f, 0.0f};
}

bool sc_constant_material_transparent(const sc_constant_material *m)
{
    return m->alpha < 1.0f;
}

const char sc_constant_material_uniforms[] = "uniform vec4 sc_material_albedo_alpha;\n"
                                             "uniform vec2 sc_material_roughness_metalness;";
const char sc_constant_material_method[] = "void sc_material_constant()\n"
                                           "{\n"
                                           "    sc_albedo = sc_material_albedo_alpha.rgb;\n"
                                           "    sc_alpha *= sc_material_albedo_alpha.a;\n"
                                           "    sc_roughness = sc_material_roughness_metalness.x;\n"
                                           "    sc_metalness = sc_material_roughness_metalness.y;\n"
                                           "}";

void sc_constant_material_apply(const sc_constant_material *m, GLuint program)
{
    glUniform4f(glGetUniformLocation(program, "sc_material_albedo_alpha"), m->albedo[0], m->albedo[1],
                m->albedo[2], m->alpha);
    glUniform2f(glGetUniformLocation(program, "sc_material_roughness_metalness"), m->roughness, m->metalness);
}
