// Distance to a surface's true contour (issue #12 §1) — GLSL mirror of src/render/surface/contour.c;
// same names, same formulas; the header there has the argument. Needs surface/patch.glsl (the
// patch points) and common/bezier.glsl included before it.
#ifndef SC_SURFACE_CONTOUR_GLSL
#define SC_SURFACE_CONTOUR_GLSL

#define SC_CONTOUR_NEWTON_STEPS 3
#define SC_CONTOUR_STEP 2e-3
#define SC_CONTOUR_TOLERANCE 1e-3
#define SC_CONTOUR_MARGIN 0.5
#define SC_CONTOUR_MIN_NORMAL 0.1
#define SC_CONTOUR_SIDE_STEP 0.02
#define SC_CONTOUR_MIN_FOLD 1e-4

// The view the search projects with: eye space from the patch points' space, the GL projection
// and the viewport in pixels.
struct sc_contour_view {
    mat4 model_view;
    mat4 projection;
    vec2 viewport;
};

void sc_contour_eye_point(uint base, int du, int dv, sc_contour_view view, vec2 st, out vec3 p, out vec3 n)
{
    vec3 ds_du, ds_dv;
    vec3 x = sc_bezier_surface_eval(base, du, dv, st, ds_du, ds_dv);
    p = (view.model_view * vec4(x, 1.0)).xyz;
    n = mat3(view.model_view) * cross(ds_du, ds_dv);
}

float sc_contour_cosine_at(sc_contour_view view, vec3 p, vec3 n)
{
    vec3 v = view.projection[2][3] != 0.0 ? -p : vec3(0.0, 0.0, 1.0);
    float l = length(n) * length(v);
    return l > 0.0 ? dot(n, v) / l : 1.0;
}

float sc_contour_cosine(uint base, int du, int dv, sc_contour_view view, vec2 st)
{
    vec3 p, n;
    sc_contour_eye_point(base, du, dv, view, st, p, n);
    return sc_contour_cosine_at(view, p, n);
}

// The cosine, window position w (pixels, y up), unit pixel-space normal m of the screen trace
// of the tangent plane and the normal's length nl at st; false behind the eye or where the normal
// degenerates.
bool sc_contour_sample(uint base, int du, int dv, sc_contour_view view, vec2 st, out float c, out vec2 w, out vec2 m,
                       out float nl)
{
    vec3 p, n;
    sc_contour_eye_point(base, du, dv, view, st, p, n);
    c = sc_contour_cosine_at(view, p, n);
    nl = length(n);
    vec4 clip = view.projection * vec4(p, 1.0);
    vec2 mm = n.xy / (vec2(view.projection[0][0], view.projection[1][1]) * view.viewport);
    float ml = length(mm);
    w = vec2(0.0), m = vec2(0.0);
    if (!(clip.w > 0.0) || !(ml > 0.0) || isinf(ml))
        return false;
    w = (clip.xy / clip.w * 0.5 + 0.5) * view.viewport;
    m = mm / ml;
    return true;
}

// Newton from st to the contour point whose screen position is the foot of the pixel centre q;
// true with `line` = the contour's screen tangent there in silhouette.glsl's form (n, -n.w), n
// the unit normal towards the covered side, and fold_rate the rate c^2 / delta (per pixel) inside;
// false (line untouched) when the search fails.
bool sc_contour_line(uint base, int du, int dv, sc_contour_view view, vec2 st, vec2 q, inout vec3 line,
                     out float fold_rate)
{
    const float h = SC_CONTOUR_STEP;
    float c0, n0, n_start = 0.0, a = 0.0, b = 0.0;
    fold_rate = 0.0;
    vec2 w0, m0;
    for (int it = 0; it < SC_CONTOUR_NEWTON_STEPS; ++it) {
        float c1, c2, n1, n2;
        vec2 w1, w2, m1, m2;
        if (!sc_contour_sample(base, du, dv, view, st, c0, w0, m0, n0) ||
            !sc_contour_sample(base, du, dv, view, st + vec2(h, 0.0), c1, w1, m1, n1) ||
            !sc_contour_sample(base, du, dv, view, st + vec2(0.0, h), c2, w2, m2, n2))
            return false;
        n_start = it == 0 ? n0 : n_start;
        vec2 tau = vec2(-m0.y, m0.x);
        a = (c1 - c0) / h, b = (c2 - c0) / h;
        float e = dot(tau, w1 - w0) / h, f = dot(tau, w2 - w0) / h;
        float g = dot(tau, w0 - q);
        float det = a * f - b * e;
        if (!(abs(det) > 0.0) || isinf(det))
            return false;
        st -= vec2(f * c0 - b * g, a * g - e * c0) / det;
        if (!(all(greaterThanEqual(st, vec2(-SC_CONTOUR_MARGIN))) && all(lessThanEqual(st, vec2(1.0 + SC_CONTOUR_MARGIN)))))
            return false;
    }
    if (!sc_contour_sample(base, du, dv, view, st, c0, w0, m0, n0) || !(abs(c0) <= SC_CONTOUR_TOLERANCE) ||
        !(n0 >= SC_CONTOUR_MIN_NORMAL * n_start))
        return false;
    // the covered side: the fold maps both sides of the contour across it onto the same side
    vec2 g = SC_CONTOUR_SIDE_STEP * normalize(vec2(a, b));
    float cp, cm, np, nm;
    vec2 wp, wm, mp, mm;
    if (!sc_contour_sample(base, du, dv, view, st + g, cp, wp, mp, np) ||
        !sc_contour_sample(base, du, dv, view, st - g, cm, wm, mm, nm))
        return false;
    float fold = dot(m0, wp + wm - 2.0 * w0);
    if (!(abs(fold) >= SC_CONTOUR_MIN_FOLD))
        return false;
    vec2 m = fold < 0.0 ? -m0 : m0;
    line = vec3(m, -dot(m, w0));
    // c^2 / delta on both sheets, averaged: both side samples lie inside by their offset along m
    float dp = dot(m, wp - w0), dm = dot(m, wm - w0);
    fold_rate = dp > 0.0 && dm > 0.0 ? 0.5 * (cp * cp / dp + cm * cm / dm) : 0.0;
    return true;
}

#endif
