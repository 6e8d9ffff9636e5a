// The variables of the shared shader interface (thesis §5.5.1.2) that geometry and material code
// share, for fragment stages (common/fragment_interface.glsl) and the isosurface ray caster's
// compute stages (volume/iso_output.glsl) alike. A renderer fills them from its geometry, the
// material's visibility stage (src/render/material/material_splice.c) may change any of them,
// and the renderer's submit step routes the result.

vec3 sc_position = vec3(0.0, 0.0, -1.0); // eye space
vec3 sc_normal = vec3(0.0, 0.0, 1.0);    // eye space, any length and orientation (submit makes it face the eye)
vec3 sc_albedo = vec3(0.8);  // linear
float sc_roughness = 0.5;
float sc_metalness = 0.0;
float sc_alpha = 1.0;      // opacity times pixel coverage
int sc_object_id = 0;
int sc_face_id = 0;
vec2 sc_uv = vec2(0.0);    // surface parameters or texture coordinates
vec2 sc_pixel = vec2(0.0); // window coordinates of the pixel centre (gl_FragCoord.xy)
// The eye sees the surface's back (its own orientation: mesh winding, NURBS face normal) — for
// section caps; sc_normal itself may have been turned towards the eye.
bool sc_back_facing = false;
// The coverage in sc_alpha is that of the surface's own contour (render/surface's silhouette
// coverage): partial fragments of one object along one contour are correlated even where faces
// meet there, so the compositor merges them across faces (composite.glsl).
bool sc_contour_coverage = false;
// Set by a material's `discard` (spliced as "sc_material_discarded = true; return;", which compute
// stages can run too); the submit step then drops the fragment.
bool sc_material_discarded = false;

// Material textures are stored as they are; colour textures are sRGB-encoded.
vec3 sc_srgb_to_linear(vec3 c)
{
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}
