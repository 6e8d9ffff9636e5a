#version 450
// Tessellation pass, geometry stage (--aa coverage only; silhouette coverage, issue #12 §1):
// each triangle passes through unchanged, and along its contour edge (the first of its edges that
// lies within a pixel of the surface's contour, the one whose line its own fragments carry) a fin
// one pixel wide is added outwards. Rasterisation only creates
// fragments whose centre lies in a triangle, so without the fin the pixels just outside the
// silhouette — those the surface covers by less than half — would get no fragment and stay
// background (the tessellated silhouette is where coverage would have to start, not end). Fin
// vertices are the triangle's own plane and attributes extended to the offset screen position
// (perspective-correct barycentrics), so the fragment stage's cosine c continues past zero and
// silhouette.glsl's coverage falls to 0 across the fin; what lies beyond is discarded there.
// Fins of neighbouring contour triangles overlap near shared vertices; the composite merges
// partial fragments of one face at one depth as correlated coverage (composite.glsl).
// One fin per triangle, not one per contour edge: measured in bench aa (128², 16x16 supersampled
// reference, 2026-12-18) it gains PSNR on all three silhouette scenes (sphere 55.30 -> 56.26 dB,
// torus 45.80 -> 46.78, hammer 40.01 -> 40.18; why the second fin hurt was not analysed), and
// llvmpipe runs the emitting code of every fin for every triangle (masked), so fewer fins cost less.
layout(triangles) in;
layout(triangle_strip, max_vertices = 7) out;

#include "surface/vertex.glsl"
#include "surface/silhouette.glsl"

in sc_surface_vertex tri[];
out sc_surface_vertex vtx;

uniform vec2 u_viewport; // pixels

// Fin width in pixels: a pixel centre this far outside still has coverage > 0 only for
// |d| < sqrt(2)/2 (coverage.h), so one pixel reaches every partially covered centre.
#define SC_FIN_PIXELS 1.0

// The contour edge line the emitted vertices carry (silhouette.glsl). main sets it before every
// emit; the initialiser only keeps Mesa from warning that emit may read it uninitialised.
vec3 edge = vec3(0.0, 0.0, 1.0);
// SC_SILHOUETTE_FIN on the fins' vertices, 0 on the triangle's own (the fragment stage's fallback
// differs: silhouette.glsl).
uint fin = 0u;

// w: perspective-correct barycentric weights, summing to 1; w_uv those of the domain point (uv)
void emit_at(vec3 w, vec3 w_uv)
{
    vtx.edge = edge;
    vtx.position = w.x * tri[0].position + w.y * tri[1].position + w.z * tri[2].position;
    vtx.normal = w.x * tri[0].normal + w.y * tri[1].normal + w.z * tri[2].normal;
    vtx.uv = w_uv.x * tri[0].uv + w_uv.y * tri[1].uv + w_uv.z * tri[2].uv;
    vtx.face = tri[0].face;
    vtx.patch_index = tri[0].patch_index;
    vtx.flags = tri[0].flags | fin;
    gl_Position = w.x * gl_in[0].gl_Position + w.y * gl_in[1].gl_Position + w.z * gl_in[2].gl_Position;
    EmitVertex();
}

void emit(vec3 w)
{
    emit_at(w, w);
}

void main()
{
    vec4 clip[3] = vec4[3](gl_in[0].gl_Position, gl_in[1].gl_Position, gl_in[2].gl_Position);
    if (!(clip[0].w > 0.0 && clip[1].w > 0.0 && clip[2].w > 0.0)) {
        edge = vec3(0.0, 0.0, 1.0); // crosses the eye plane: no screen positions, no fins
        emit(vec3(1, 0, 0));
        emit(vec3(0, 1, 0));
        emit(vec3(0, 0, 1));
        return;
    }
    vec2 s[3];
    for (int k = 0; k < 3; ++k)
        s[k] = (clip[k].xy / clip[k].w * 0.5 + 0.5) * u_viewport;
    vec3 g = cross(tri[1].position - tri[0].position, tri[2].position - tri[0].position);
    // A vertex at a degenerate point of the patch (a pole: S_u = 0) has a normal of rounding noise
    // and so a random cosine; it counts as far from any contour (c = 1), or the triangles around a
    // pole would all look like contour triangles and run the fragment stage's contour search.
    float c[3], nmax = max(length(tri[0].normal), max(length(tri[1].normal), length(tri[2].normal)));
    for (int k = 0; k < 3; ++k)
        c[k] = length(tri[k].normal) > SC_SILHOUETTE_DEGENERATE * nmax
                   ? sc_silhouette_cosine(tri[k].position, sc_silhouette_orient(tri[k].normal, tri[k].position, g))
                   : 1.0;
    vec2 e1 = s[1] - s[0], e2 = s[2] - s[0];
    float det = e1.x * e2.y - e1.y * e2.x;
    vec3 lines[3];
    bool contour[3];
    for (int i = 0; i < 3; ++i)
        contour[i] = sc_silhouette_contour_edge(s, c, i, lines[i]);
    // the triangle itself: its fragments near the contour edge get their coverage from it
    edge = contour[0] ? lines[0] : contour[1] ? lines[1] : contour[2] ? lines[2] : vec3(0.0, 0.0, 1.0);
    emit(vec3(1, 0, 0));
    emit(vec3(0, 1, 0));
    emit(vec3(0, 0, 1));
    EndPrimitive();
    int i = contour[0] ? 0 : contour[1] ? 1 : contour[2] ? 2 : -1;
    if (i >= 0) {
        int j = (i + 1) % 3;
        edge = lines[i];
        fin = SC_SILHOUETTE_FIN;
        vec3 wi = vec3(0), wj = vec3(0);
        wi[i] = 1.0, wj[j] = 1.0;
        emit(wi);
        emit(wj);
        for (int v = 0; v < 2; ++v) {
            // screen barycentrics of the offset point, then perspective-correct (divide by w)
            vec2 q = s[v == 0 ? i : j] - SC_FIN_PIXELS * lines[i].xy - s[0];
            vec3 b = vec3(0.0, (q.x * e2.y - q.y * e2.x) / det, (e1.x * q.y - e1.y * q.x) / det);
            b.x = 1.0 - b.y - b.z;
            vec3 p = b / vec3(clip[0].w, clip[1].w, clip[2].w);
            emit_at(p / (p.x + p.y + p.z), v == 0 ? wi : wj);
        }
        EndPrimitive();
    }
}
