// The A-buffer record (common/abuffer.glsl) of the shared interface's current fragment
// (common/material_interface.glsl), with normal n already facing the eye: the one place that
// packs it, for fragment stages and the isosurface ray caster alike.
sc_fragment_record sc_interface_record(vec3 n)
{
    sc_fragment_record rec;
    rec.depth = -sc_position.z;
    rec.next = 0u;
    rec.albedo_alpha = packUnorm4x8(vec4(sc_albedo, sc_alpha));
    rec.normal = packSnorm2x16(sc_oct_encode(n));
    rec.material = packUnorm4x8(vec4(sc_roughness, sc_metalness, sc_contour_coverage ? 1.0 : 0.0, 0.0));
    rec.object_id = sc_object_id;
    rec.face_id = sc_face_id;
    rec.uv = packHalf2x16(sc_uv);
    return rec;
}
