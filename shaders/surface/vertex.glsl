// What the tessellation evaluator hands on per vertex (surface.tese.glsl -> [surface.geom.glsl]
// -> surface.frag.glsl), as an interface block so that the optional geometry stage in between
// matches both sides by the block's name: position and normal in eye space (the normal
// unnormalised), uv in the face's (u,v) domain, the face index, the patch index and flags, and the
// silhouette edge line (silhouette.glsl) that only the geometry stage sets.
#ifndef SC_SURFACE_VERTEX_GLSL
#define SC_SURFACE_VERTEX_GLSL

#define sc_surface_vertex sc_surface_vertex_block { vec3 position; vec3 normal; vec2 uv; flat uint face; flat uint patch_index; flat uint flags; flat vec3 edge; }

#endif
