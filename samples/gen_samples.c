/* Builds the sample models in code and writes them with the project's IGES writer:
 *   gen_samples <dir>   writes <dir>/bracket.igs, <dir>/trimtest.igs, <dir>/vase.igs
 * Deterministic: fixed seeds, fixed timestamp, and circles from exact rational quadratics (no
 * trigonometry), so the committed files are exactly what this program writes (tests check it).
 * samples/README.md describes each model. */
#include "io/iges_write.h"
#include "model/model.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI              3.14159265358979323846
#define MAX_LOOP_CURVES 64

static void check(sc_status st, const char *what)
{
    if (st != SC_OK) {
        fprintf(stderr, "gen_samples: %s failed: %s\n", what, sc_status_name(st));
        exit(1);
    }
}

/* Deterministic uniform numbers in [0,1) (64-bit LCG, top 53 bits). */
typedef struct rng {
    uint64_t s;
} rng;
static double rng_uniform(rng *r)
{
    r->s = r->s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(r->s >> 11) * 0x1.0p-53;
}

/* ---- trim curves (dim 2) ------------------------------------------------------------------ */

/* Clamped uniform knots on [0,1]. */
static void clamped_knots(double *k, int degree, int n_ctrl)
{
    int m = n_ctrl + degree + 1, spans = n_ctrl - degree;
    for (int i = 0; i < m; ++i) {
        int j = i - degree;
        k[i] = j <= 0 ? 0.0 : (j >= spans ? 1.0 : (double)j / spans);
    }
}

/* A clamped B-spline through the given control polygon with uniform knots; weights 1. */
static sc_nurbs_curve bspline2(int degree, int n, const double (*pts)[2])
{
    sc_nurbs_curve c;
    check(sc_nurbs_curve_init(&c, degree, n, 2), "curve init");
    clamped_knots(c.knots, degree, n);
    memcpy(c.ctrl, pts, sizeof(double) * 2 * (size_t)n);
    return c;
}

static sc_nurbs_curve line2(double x0, double y0, double x1, double y1)
{
    const double p[2][2] = {{x0, y0}, {x1, y1}};
    return bspline2(1, 2, p);
}

/* Unit-circle control points of the 8 half-quarters, counter-clockwise from (1,0): the corner
 * points of the square carry weight sqrt(1/2) (exact rational quadratic circle). */
static const double CIRCLE[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

/* Quarters first..first+count-1 (counter-clockwise, quarter 0 starts at angle 0) of the ellipse
 * with centre c and semi-axes rx, ry: one rational quadratic with double interior knots. */
static sc_nurbs_curve arc2(double cx, double cy, double rx, double ry, int first, int count)
{
    sc_nurbs_curve c;
    check(sc_nurbs_curve_init(&c, 2, 2 * count + 1, 2), "arc init");
    for (int i = 0; i <= 2 * count; ++i) {
        const double *p = CIRCLE[(2 * first + i) % 8];
        c.ctrl[2 * i] = cx + rx * p[0];
        c.ctrl[2 * i + 1] = cy + ry * p[1];
        c.weights[i] = (i % 2) ? sqrt(0.5) : 1.0;
    }
    for (int i = 0; i < 3; ++i)
        c.knots[i] = 0.0, c.knots[2 * count + 1 + i] = 1.0;
    for (int q = 1; q < count; ++q)
        c.knots[2 * q + 1] = c.knots[2 * q + 2] = (double)q / count;
    return c;
}

/* Cubic Hermite segment as a Bezier curve: p0 -> p1 with end tangents d0, d1. */
static sc_nurbs_curve hermite2(const double p0[2], const double d0[2], const double p1[2], const double d1[2])
{
    const double p[4][2] = {{p0[0], p0[1]},
                            {p0[0] + d0[0] / 3, p0[1] + d0[1] / 3},
                            {p1[0] - d1[0] / 3, p1[1] - d1[1] / 3},
                            {p1[0], p1[1]}};
    return bspline2(3, 4, p);
}

/* The closed curve r(t) = r0 (1 + a sin(k t + phase)) around c, and its derivative. */
typedef struct wobble {
    double cx, cy, r0, a, phase;
    int k;
} wobble;
static void wobble_eval(const wobble *w, double t, double p[2], double d[2])
{
    double r = w->r0 * (1 + w->a * sin(w->k * t + w->phase)),
           dr = w->r0 * w->a * w->k * cos(w->k * t + w->phase);
    p[0] = w->cx + r * cos(t), p[1] = w->cy + r * sin(t);
    d[0] = dr * cos(t) - r * sin(t), d[1] = dr * sin(t) + r * cos(t);
}

/* n short cubic pieces along the wobble, as CAD exports of surface-surface intersections carry
 * (each piece interpolates the wobble and its tangent at both ends). Returns n. */
static int wobble_pieces(const wobble *w, int n, sc_nurbs_curve *out)
{
    double h = 2 * PI / n;
    for (int i = 0; i < n; ++i) {
        double p0[2], d0[2], p1[2], d1[2];
        wobble_eval(w, i * h, p0, d0);
        wobble_eval(w, (i + 1) * h, p1, d1);
        for (int k = 0; k < 2; ++k)
            d0[k] *= h, d1[k] *= h;
        out[i] = hermite2(p0, d0, p1, d1);
    }
    return n;
}

/* A closed clamped B-spline through points on a circle with random radii (a freeform hole):
 * the last control point repeats the first, so the loop is closed (C0 at the seam). */
static sc_nurbs_curve blob2(rng *r, double cx, double cy, double radius, int n, int degree)
{
    double pts[32][2];
    for (int i = 0; i < n; ++i) {
        double t = 2 * PI * i / n, rr = radius * (0.65 + 0.35 * rng_uniform(r));
        pts[i][0] = cx + rr * cos(t), pts[i][1] = cy + rr * sin(t);
    }
    pts[n][0] = pts[0][0], pts[n][1] = pts[0][1];
    return bspline2(degree, n + 1, (const double(*)[2])pts);
}

static void reverse_curve(sc_nurbs_curve *c)
{
    int n = c->n_ctrl, m = n + c->degree + 1;
    for (int i = 0; i < n / 2; ++i) {
        int j = n - 1 - i;
        for (int d = 0; d < 2; ++d) {
            double t = c->ctrl[2 * i + d];
            c->ctrl[2 * i + d] = c->ctrl[2 * j + d], c->ctrl[2 * j + d] = t;
        }
        double t = c->weights[i];
        c->weights[i] = c->weights[j], c->weights[j] = t;
    }
    double a = c->knots[0], b = c->knots[m - 1];
    for (int i = 0; i < m / 2; ++i) {
        double t = c->knots[i];
        c->knots[i] = a + b - c->knots[m - 1 - i], c->knots[m - 1 - i] = a + b - t;
    }
    if (m % 2)
        c->knots[m / 2] = a + b - c->knots[m / 2];
}

/* Adds the curves as one loop. Each curve starts where the previous one ends; the generator's
 * constructions meet to rounding error, and copying the end point onto the next start (exact for
 * clamped curves, which interpolate their end control points) makes the loop closed exactly.
 * `reverse` turns the loop around (holes are written clockwise, the outer loop counter-clockwise). */
static void add_loop(sc_face *f, sc_nurbs_curve *cs, int n, int outer, int reverse)
{
    if (reverse) {
        for (int i = 0; i < n / 2; ++i) {
            sc_nurbs_curve t = cs[i];
            cs[i] = cs[n - 1 - i], cs[n - 1 - i] = t;
        }
        for (int i = 0; i < n; ++i)
            reverse_curve(&cs[i]);
    }
    for (int i = 0; i < n; ++i) {
        const sc_nurbs_curve *a = &cs[i];
        sc_nurbs_curve *b = &cs[(i + 1) % n];
        const double *end = a->ctrl + 2 * (a->n_ctrl - 1);
        if (fabs(end[0] - b->ctrl[0]) + fabs(end[1] - b->ctrl[1]) > 1e-9) {
            fprintf(stderr, "gen_samples: loop not connected at curve %d\n", i);
            exit(1);
        }
        b->ctrl[0] = end[0], b->ctrl[1] = end[1];
    }
    sc_trim_loop loop = {.n_curves = n, .outer = outer};
    loop.curves = calloc((size_t)n, sizeof *loop.curves);
    if (!loop.curves)
        check(SC_ERR_NOMEM, "loop");
    memcpy(loop.curves, cs, sizeof *cs * (size_t)n);
    check(sc_face_add_loop(f, &loop), "add loop");
}

/* A closed curve that is a loop on its own. */
static void add_loop1(sc_face *f, sc_nurbs_curve c, int outer, int reverse)
{
    add_loop(f, &c, 1, outer, reverse);
}

/* Rounded rectangle [x0,x1]x[y0,y1] with corner radius r: 4 lines and 4 quarter arcs. */
static int rounded_rect(double x0, double y0, double x1, double y1, double r, sc_nurbs_curve *out)
{
    int n = 0;
    out[n++] = line2(x0 + r, y0, x1 - r, y0);
    out[n++] = arc2(x1 - r, y0 + r, r, r, 3, 1);
    out[n++] = line2(x1, y0 + r, x1, y1 - r);
    out[n++] = arc2(x1 - r, y1 - r, r, r, 0, 1);
    out[n++] = line2(x1 - r, y1, x0 + r, y1);
    out[n++] = arc2(x0 + r, y1 - r, r, r, 1, 1);
    out[n++] = line2(x0, y1 - r, x0, y0 + r);
    out[n++] = arc2(x0 + r, y0 + r, r, r, 2, 1);
    return n;
}

/* ---- surfaces ----------------------------------------------------------------------------- */

static sc_face new_face(void)
{
    sc_face f;
    memset(&f, 0, sizeof f);
    f.entity = -1;
    return f;
}

static void set_color(sc_face *f, float r, float g, float b)
{
    f->has_color = 1;
    f->color[0] = r, f->color[1] = g, f->color[2] = b;
}

/* The plane z = z0 as a bilinear patch whose parameters are x and y themselves, so that trim
 * curves are drawn in model coordinates. */
static void plane(sc_nurbs_surface *s, double x0, double x1, double y0, double y1, double z0)
{
    check(sc_nurbs_surface_init(s, 1, 1, 2, 2), "plane");
    const double ku[4] = {x0, x0, x1, x1}, kv[4] = {y0, y0, y1, y1};
    memcpy(s->knots_u, ku, sizeof ku), memcpy(s->knots_v, kv, sizeof kv);
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            double *p = s->ctrl + 3 * (2 * j + i);
            p[0] = i ? x1 : x0, p[1] = j ? y1 : y0, p[2] = z0;
        }
}

/* Surface of revolution about the z axis through (cx, cy): the profile (rho, z) is swept by
 * quarters first..first+count-1 of the exact rational circle (u), profile parameter is v. The
 * control net is the tensor product of the circle's and the profile's, weights multiply. */
static void revolve(sc_nurbs_surface *s, const sc_nurbs_curve *profile, double cx, double cy, int first,
                    int count)
{
    sc_nurbs_curve circle = arc2(0, 0, 1, 1, first, count);
    check(sc_nurbs_surface_init(s, 2, profile->degree, circle.n_ctrl, profile->n_ctrl), "revolve");
    memcpy(s->knots_u, circle.knots, sizeof(double) * (size_t)(circle.n_ctrl + 3));
    memcpy(s->knots_v, profile->knots, sizeof(double) * (size_t)(profile->n_ctrl + profile->degree + 1));
    for (int j = 0; j < profile->n_ctrl; ++j)
        for (int i = 0; i < circle.n_ctrl; ++i) {
            size_t k = (size_t)j * (size_t)circle.n_ctrl + (size_t)i;
            double rho = profile->ctrl[2 * j], z = profile->ctrl[2 * j + 1];
            s->ctrl[3 * k] = cx + rho * circle.ctrl[2 * i];
            s->ctrl[3 * k + 1] = cy + rho * circle.ctrl[2 * i + 1];
            s->ctrl[3 * k + 2] = z;
            s->weights[k] = circle.weights[i] * profile->weights[j];
        }
    sc_nurbs_curve_free(&circle);
}

/* Tensor-product freeform of degree `deg` on [0,1]^2: (x0 + sx u, y0 + sy v, z0 + random bumps
 * of amplitude `amp`) on an n x n control grid. */
static void freeform(sc_nurbs_surface *s, rng *r, int deg, int n, double x0, double y0, double sx, double sy,
                     double z0, double amp)
{
    check(sc_nurbs_surface_init(s, deg, deg, n, n), "freeform");
    clamped_knots(s->knots_u, deg, n);
    clamped_knots(s->knots_v, deg, n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double *p = s->ctrl + 3 * ((size_t)j * (size_t)n + (size_t)i);
            p[0] = x0 + sx * i / (n - 1), p[1] = y0 + sy * j / (n - 1);
            p[2] = z0 + amp * (2 * rng_uniform(r) - 1);
        }
}

static void add_face(sc_model *m, sc_face *f)
{
    check(sc_model_add_face(m, f), "add face");
}

/* ---- the models --------------------------------------------------------------------------- */

/* A small part: a plate with holes, a quarter-cylinder wall sharing the plate's arc edge, an
 * untrimmed torus patch, and a degree-5 freeform lid bounded by 48 short curves. Units mm. */
static void build_bracket(sc_model *m)
{
    rng r = {20261213};
    sc_nurbs_curve cs[MAX_LOOP_CURVES];
    int n;

    /* Plate z = 0 over [0,100]x[0,60]; its corner at (100,60) is cut by the arc of radius 20
     * about (100,60) from (100,40) to (80,60): quarter 2 of that circle, reversed. */
    sc_face plate = new_face();
    plane(&plate.surface, 0, 100, 0, 60, 0);
    n = 0;
    cs[n++] = line2(0, 0, 100, 0);
    cs[n++] = line2(100, 0, 100, 40);
    cs[n] = arc2(100, 60, 20, 20, 2, 1);
    reverse_curve(&cs[n++]);
    cs[n++] = line2(80, 60, 0, 60);
    cs[n++] = line2(0, 60, 0, 0);
    add_loop(&plate, cs, n, 1, 0);
    add_loop1(&plate, arc2(15, 15, 6, 6, 0, 4), 0, 1);                  /* circle, one curve */
    cs[0] = arc2(15, 45, 5, 5, 0, 2), cs[1] = arc2(15, 45, 5, 5, 2, 2); /* circle, two halves */
    add_loop(&plate, cs, 2, 0, 1);
    add_loop1(&plate, blob2(&r, 42, 30, 11, 9, 3), 0, 1); /* freeform hole */
    n = 0;                                                /* slot: two lines, two half circles */
    cs[n++] = line2(62, 10, 78, 10);
    cs[n++] = arc2(78, 14, 4, 4, 3, 2);
    cs[n++] = line2(78, 18, 62, 18);
    cs[n++] = arc2(62, 14, 4, 4, 1, 2);
    add_loop(&plate, cs, n, 0, 1);
    set_color(&plate, 0.70f, 0.72f, 0.75f);
    add_face(m, &plate);

    /* Quarter cylinder wall, axis (100,60), radius 20, height 30: u runs over quarter 2 from
     * (80,60) to (100,40), v is the height. Its edge v = 0 is the plate's arc (same 3D curve, own
     * pcurve); the top is cut by a wave. */
    sc_face wall = new_face();
    sc_nurbs_curve height = line2(20, 0, 20, 30);
    height.knots[2] = height.knots[3] = 30; /* v is the height in mm */
    revolve(&wall.surface, &height, 100, 60, 2, 1);
    sc_nurbs_curve_free(&height);
    n = 0;
    cs[n++] = line2(0, 0, 1, 0);
    cs[n++] = line2(1, 0, 1, 22);
    const double wave[5][2] = {{1, 22}, {0.75, 30}, {0.5, 18}, {0.25, 29}, {0, 24}};
    cs[n++] = bspline2(3, 5, wave);
    cs[n++] = line2(0, 24, 0, 0);
    add_loop(&wall, cs, n, 1, 0);
    set_color(&wall, 0.80f, 0.30f, 0.20f);
    add_face(m, &wall);

    /* Torus patch (major radius 25, tube 8) about the axis (50,-30): quarter 0 around the axis
     * times quarter 0 of the tube (from the outer equator up). Untrimmed, no colour. */
    sc_face torus = new_face();
    sc_nurbs_curve tube = arc2(25, 0, 8, 8, 0, 1);
    revolve(&torus.surface, &tube, 50, -30, 0, 1);
    sc_nurbs_curve_free(&tube);
    add_face(m, &torus);

    /* Degree-5 lid above the plate; outer loop of 48 short cubics, one inner circle. */
    sc_face lid = new_face();
    freeform(&lid.surface, &r, 5, 8, 0, 0, 60, 60, 45, 4);
    wobble w = {.cx = 0.5, .cy = 0.5, .r0 = 0.38, .a = 0.12, .k = 5, .phase = 0.3};
    n = wobble_pieces(&w, 48, cs);
    add_loop(&lid, cs, n, 1, 0);
    add_loop1(&lid, arc2(0.5, 0.5, 0.1, 0.1, 0, 4), 0, 1);
    set_color(&lid, 0.30f, 0.60f, 0.35f);
    add_face(m, &lid);
}

/* One degree-(5,5) face, nearly planar (100 x 100 mm, bumps of 2 mm), with a rounded outer
 * boundary and twelve holes of different kinds in a 4 x 3 grid, one holding an island. */
static void build_trimtest(sc_model *m)
{
    rng r = {42};
    sc_nurbs_curve cs[MAX_LOOP_CURVES];
    int n;
    sc_face f = new_face();
    freeform(&f.surface, &r, 5, 9, 0, 0, 100, 100, 0, 2);
    n = rounded_rect(0.02, 0.02, 0.98, 0.98, 0.08, cs);
    add_loop(&f, cs, n, 1, 0);
    for (int cell = 0; cell < 12; ++cell) {
        double cx = 0.17 + 0.22 * (cell % 4), cy = 0.2 + 0.3 * (cell / 4), h = 0.085;
        n = 0;
        switch (cell) {
        case 0: cs[n++] = arc2(cx, cy, h, h, 0, 4); break;       /* circle */
        case 1: cs[n++] = arc2(cx, cy, h, 0.5 * h, 1, 4); break; /* ellipse */
        case 2: {                                                /* star polyline */
            double p[11][2];
            for (int i = 0; i < 10; ++i) {
                double t = PI * i / 5, rr = (i % 2) ? 0.45 * h : h;
                p[i][0] = cx + rr * cos(t), p[i][1] = cy + rr * sin(t);
            }
            p[10][0] = p[0][0], p[10][1] = p[0][1];
            cs[n++] = bspline2(1, 11, (const double(*)[2])p);
            break;
        }
        case 3: cs[n++] = blob2(&r, cx, cy, h, 8, 3); break; /* freeform cubic */
        case 4: {                                            /* square hole with island */
            cs[n++] = line2(cx - h, cy - h, cx + h, cy - h), cs[n++] = line2(cx + h, cy - h, cx + h, cy + h);
            cs[n++] = line2(cx + h, cy + h, cx - h, cy + h), cs[n++] = line2(cx - h, cy + h, cx - h, cy - h);
            add_loop(&f, cs, n, 0, 1);
            n = 0;
            cs[n++] = arc2(cx, cy, 0.5 * h, 0.5 * h, 0, 4);
            add_loop(&f, cs, n, 0, 0); /* island: inside again by even-odd */
            continue;
        }
        case 5: { /* curved triangle */
            double p[3][2];
            for (int i = 0; i < 3; ++i)
                p[i][0] = cx + h * cos(PI / 2 + 2 * PI * i / 3),
                p[i][1] = cy + h * sin(PI / 2 + 2 * PI * i / 3);
            for (int i = 0; i < 3; ++i) { /* quadratic sides bulging outwards */
                const double *a = p[i], *b = p[(i + 1) % 3];
                double mx = 0.5 * (a[0] + b[0]), my = 0.5 * (a[1] + b[1]);
                const double seg[3][2] = {
                    {a[0], a[1]}, {mx + 0.4 * (mx - cx), my + 0.4 * (my - cy)}, {b[0], b[1]}};
                cs[n++] = bspline2(2, 3, seg);
            }
            break;
        }
        case 6: /* lens: upper and lower halves of two ellipses of different heights */
            cs[n++] = arc2(cx, cy, h, 0.3 * h, 0, 2);
            cs[n++] = arc2(cx, cy, h, 0.6 * h, 2, 2);
            break;
        case 7: { /* flower of 24 short cubics */
            wobble w = {.cx = cx, .cy = cy, .r0 = 0.75 * h, .a = 0.25, .k = 6};
            n = wobble_pieces(&w, 24, cs);
            break;
        }
        case 8: cs[n++] = blob2(&r, cx, cy, h, 10, 5); break; /* degree-5 closed curve */
        case 9:                                               /* rectangle of four lines */
            cs[n++] = line2(cx - h, cy - 0.5 * h, cx + h, cy - 0.5 * h);
            cs[n++] = line2(cx + h, cy - 0.5 * h, cx + h, cy + 0.5 * h);
            cs[n++] = line2(cx + h, cy + 0.5 * h, cx - h, cy + 0.5 * h);
            cs[n++] = line2(cx - h, cy + 0.5 * h, cx - h, cy - 0.5 * h);
            break;
        case 10: /* circle of four quarter arcs */
            for (int q = 0; q < 4; ++q)
                cs[n++] = arc2(cx, cy, h, h, q, 1);
            break;
        default: { /* concave "C" polyline */
            const double p[9][2] = {{cx + h, cy + h},
                                    {cx - h, cy + h},
                                    {cx - h, cy - h},
                                    {cx + h, cy - h},
                                    {cx + h, cy - 0.4 * h},
                                    {cx - 0.4 * h, cy - 0.4 * h},
                                    {cx - 0.4 * h, cy + 0.4 * h},
                                    {cx + h, cy + 0.4 * h},
                                    {cx + h, cy + h}};
            cs[n++] = bspline2(1, 9, p);
            break;
        }
        }
        add_loop(&f, cs, n, 0, 1);
    }
    set_color(&f, 0.85f, 0.65f, 0.25f);
    add_face(m, &f);
}

/* One untrimmed face: the profile revolved about the z axis through the full exact circle, with
 * a colour; takes the profile. */
static void add_revolved(sc_model *m, sc_nurbs_curve profile, float r, float g, float b)
{
    sc_face f = new_face();
    revolve(&f.surface, &profile, 0, 0, 0, 4);
    sc_nurbs_curve_free(&profile);
    set_color(&f, r, g, b);
    add_face(m, &f);
}

/* A vase: a cubic profile revolved through the full exact circle (closed in u, pole at the
 * bottom centre), untrimmed. */
static void build_vase(sc_model *m)
{
    const double profile_pts[8][2] = {{0, 0},   {28, 0},  {36, 12},  {30, 45},
                                      {14, 70}, {12, 88}, {20, 100}, {24, 104}};
    add_revolved(m, bspline2(3, 8, profile_pts), 0.20f, 0.40f, 0.80f);
}

/* A sphere of radius 40 (silhouette scene of bench aa): the exact half circle from the south to
 * the north pole (quarters 3 and 0) revolved through the full circle; poles at both ends of v. */
static void build_sphere(sc_model *m)
{
    add_revolved(m, arc2(0, 0, 40, 40, 3, 2), 0.75f, 0.55f, 0.35f);
}

/* A full torus, major radius 30, tube 12 (silhouette scene of bench aa: outer and inner
 * contours, the inner one over the torus's own far side). */
static void build_torus(sc_model *m)
{
    add_revolved(m, arc2(30, 0, 12, 12, 0, 4), 0.35f, 0.55f, 0.75f);
}

static void write_model(void (*build)(sc_model *), const char *dir, const char *name, const char *text)
{
    sc_model m;
    check(sc_model_init(&m), "model init");
    m.unit_mm = 1.0;
    build(&m);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    sc_iges_write_desc d = {.author = "Splinecast gen_samples",
                            .organization = "Splinecast",
                            .start_text = text,
                            .timestamp = "20260101.000000"};
    sc_error err = {0};
    if (sc_iges_write(&m, path, &d, &err) != SC_OK) {
        char msg[1024];
        sc_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "gen_samples: %s\n", msg);
        exit(1);
    }
    sc_model_free(&m);
}

/* A (2,3) torus knot swept by a circle: the triangle mesh of the materials scene (x-ray), as an
 * OBJ with exact vertex normals of the tube, written with fixed precision so that it is
 * reproducible. The frame follows the curve by its centre-relative normal, which never vanishes
 * on this knot. */
static void write_knot_obj(const char *dir)
{
    enum { NU = 96, NV = 10 };
    const double pi = 3.14159265358979323846, R = 20, r = 8, tube = 3.2;
    char path[1024];
    snprintf(path, sizeof path, "%s/knot.obj", dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "gen_samples: cannot write %s\n", path);
        exit(1);
    }
    fprintf(f, "# Splinecast sample knot: (2,3) torus knot tube, %d x %d quads (gen_samples.c)\n", NU, NV);
    for (int i = 0; i < NU; ++i) {
        const double t = 2 * pi * i / NU, h = 1e-4;
        double c[3], d[3];
        for (int k = 0; k < 2; ++k) {
            const double tt = t + k * h, rr = R + r * cos(3 * tt);
            const double p[3] = {rr * cos(2 * tt), rr * sin(2 * tt), r * sin(3 * tt)};
            for (int a = 0; a < 3; ++a) {
                if (k)
                    d[a] = (p[a] - c[a]) / h;
                else
                    c[a] = p[a];
            }
        }
        /* Frame: tangent T, N = the centre direction made orthogonal to T, B = T x N. */
        const double lt = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double T[3] = {d[0] / lt, d[1] / lt, d[2] / lt};
        double N[3] = {-c[0], -c[1], -c[2]};
        const double nt = N[0] * T[0] + N[1] * T[1] + N[2] * T[2];
        for (int a = 0; a < 3; ++a)
            N[a] -= nt * T[a];
        const double ln = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
        for (int a = 0; a < 3; ++a)
            N[a] /= ln;
        const double B[3] = {T[1] * N[2] - T[2] * N[1], T[2] * N[0] - T[0] * N[2], T[0] * N[1] - T[1] * N[0]};
        for (int j = 0; j < NV; ++j) {
            const double a = 2 * pi * j / NV;
            double n[3];
            for (int k = 0; k < 3; ++k)
                n[k] = cos(a) * N[k] + sin(a) * B[k];
            fprintf(f, "v %.4f %.4f %.4f\nvn %.4f %.4f %.4f\n", c[0] + tube * n[0], c[1] + tube * n[1],
                    c[2] + tube * n[2], n[0], n[1], n[2]);
        }
    }
    for (int i = 0; i < NU; ++i)
        for (int j = 0; j < NV; ++j) {
            const int a = i * NV + j + 1, b = i * NV + (j + 1) % NV + 1, c = ((i + 1) % NU) * NV + j + 1,
                      e = ((i + 1) % NU) * NV + (j + 1) % NV + 1;
            fprintf(f, "f %d//%d %d//%d %d//%d\nf %d//%d %d//%d %d//%d\n", a, a, c, c, e, e, a, a, e, e, b,
                    b);
        }
    fclose(f);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gen_samples <output directory>\n");
        return 2;
    }
    write_model(build_bracket, argv[1], "bracket.igs",
                "Splinecast sample bracket: plate with holes, quarter cylinder sharing\n"
                "an arc edge with it, torus patch, degree-5 lid with a 48-curve loop.");
    write_model(build_trimtest, argv[1], "trimtest.igs",
                "Splinecast sample trimtest: one degree-(5,5) face, rounded outer loop\n"
                "and twelve holes of different kinds (one with an island).");
    write_model(build_vase, argv[1], "vase.igs",
                "Splinecast sample vase: cubic profile revolved by an exact circle.");
    write_model(build_sphere, argv[1], "sphere.igs",
                "Splinecast sample sphere: exact half circle revolved by an exact circle.");
    write_model(build_torus, argv[1], "torus.igs",
                "Splinecast sample torus: exact circle revolved by an exact circle.");
    write_knot_obj(argv[1]);
    return 0;
}
