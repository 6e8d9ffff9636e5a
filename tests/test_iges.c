/* IGES import on small hand-written files: each test writes an IGES file (the sections are
 * generated from entity lists, so pointers and line counts are right unless a test breaks them
 * on purpose) and checks the imported geometry against closed forms, or checks that broken
 * input is rejected with the file, line and entity named. */
#include "support/iges_gen.h"
#include "support/test_util.h"

#include "io/iges.h"
#include "io/iges_file.h"
#include "model/model.h"
#include "splinecast/sc_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char tmp_path[64];

static const char *write_tmp(const char *s, size_t n)
{
    snprintf(tmp_path, sizeof tmp_path, "/tmp/sc_test_iges_XXXXXX");
    int fd = mkstemp(tmp_path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, s, n), (ssize_t)n);
    close(fd);
    return tmp_path;
}

static sc_status read_entities_opt(const sc_test_iges_ent *e, int n, const char *eol,
                                   const sc_iges_options *opt, sc_model *m, sc_error *err)
{
    char *s = sc_test_iges_text(e, n, sc_test_iges_global, eol);
    const char *path = write_tmp(s, strlen(s));
    free(s);
    sc_status r = sc_iges_read(path, opt, m, err);
    remove(path);
    return r;
}

/* Strict: most tests look at the error of the first bad entity, not at skips. */
static sc_status read_entities(const sc_test_iges_ent *e, int n, const char *eol, sc_model *m, sc_error *err,
                               sc_iges_stats *st)
{
    return read_entities_opt(e, n, eol, &(sc_iges_options){.stats = st, .strict = 1}, m, err);
}

/* --- geometry ------------------------------------------------------------------------------- */

/* The rational arc of iges_arc_nurbs evaluated at the mapped angle is exactly the point at
 * that angle (closed form cos, sin): a wrong map (e.g. linear in the angle) is off by up to
 * 3 % of the radius, a wrong weight leaves the circle. */
static void test_arc_parameter_map(void **state)
{
    (void)state;
    sc_rng rng = {7};
    const double c[3] = {1, 2, 3}, ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
    for (int k = 0; k < 20; ++k) {
        double a0 = sc_rng_range(&rng, -4, 4), a1 = a0 + sc_rng_range(&rng, 0.1, 2 * IGES_PI);
        sc_nurbs_curve arc;
        iges_param_map map;
        assert_int_equal(iges_arc_nurbs(c, ex, ey, 2.5, a0, a1, &arc, &map), SC_OK);
        for (int j = 0; j <= 50; ++j) {
            double a = a0 + (a1 - a0) * j / 50, p[3];
            sc_nurbs_curve_eval(&arc, iges_map_apply(&map, a), p);
            sc_assert_near(p[0], 1 + 2.5 * cos(a), 1e-12);
            sc_assert_near(p[1], 2 + 2.5 * sin(a), 1e-12);
            sc_assert_near(p[2], 3, 1e-15);
        }
        sc_nurbs_curve_free(&arc);
    }
}

/* A 120 cylinder (axis z, generatrix x = 2, z in [0,3]) trimmed by a 144 whose outer loop is
 * given in the IGES parameters (t, angle) with a diagonal edge: every point of the surface is
 * at radius 2, and every point S(pcurve) of the diagonal edge satisfies the IGES line
 * angle = 0.5 + 2 t (closed form through atan2), which fails if the angle were not mapped to the
 * rational parametrisation (error up to ~0.05 rad) or mapped without the fit. */
static void test_revolution_face(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {110, "110,0.,0.,0.,0.,0.,1.;"},        /* 1 axis */
        {110, "110,2.,0.,0.,2.,0.,3.;"},        /* 3 generatrix */
        {120, "120,1,3,0.,6.283185307179586;"}, /* 5 */
        {110, "110,0.2,0.9,0.,0.8,2.1,0.;"},    /* 7 diagonal: angle = 0.5 + 2 t */
        {110, "110,0.8,2.1,0.,0.8,3.0,0.;"},    /* 9 */
        {110, "110,0.8,3.0,0.,0.2,3.0,0.;"},    /* 11 */
        {110, "110,0.2,3.0,0.,0.2,0.9,0.;"},    /* 13 */
        {102, "102,4,7,9,11,13;"},              /* 15 */
        {142, "142,1,5,15,0,1;"},               /* 17 */
        {144, "144,5,1,0,17;"},                 /* 19 */
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities(e, 10, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 1);
    assert_int_equal(err.message[0], '\0'); /* untouched on success */
    const sc_face *f = &m.faces[0];
    assert_int_equal(f->entity, 19);
    assert_int_equal(f->n_loops, 1);
    assert_int_equal(f->loops[0].n_curves, 4);
    sc_rng rng = {11};
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
    sc_assert_near(v1 - v0, 2 * IGES_PI, 1e-12);
    for (int k = 0; k < 200; ++k) {
        double p[3];
        sc_nurbs_surface_eval(&f->surface, sc_rng_range(&rng, u0, u1), sc_rng_range(&rng, v0, v1), p);
        sc_assert_near(hypot(p[0], p[1]), 2.0, 1e-12);
        assert_true(p[2] >= -1e-12 && p[2] <= 3 + 1e-12);
    }
    /* The tolerance is 1e-6 of the model size (about 5.4): the fit meets it in the NURBS
     * parameters, which map to the angle with a derivative near 1. */
    double worst = 0;
    for (int c = 0; c < 4; ++c) {
        const sc_nurbs_curve *pc = &f->loops[0].curves[c];
        double t0, t1;
        sc_nurbs_curve_domain(pc, &t0, &t1);
        for (int k = 0; k <= 64; ++k) {
            double uv[2], p[3];
            sc_nurbs_curve_eval(pc, t0 + (t1 - t0) * k / 64, uv);
            sc_nurbs_surface_eval(&f->surface, uv[0], uv[1], p);
            double t = p[2] / 3, a = atan2(p[1], p[0]);
            a += a < 0 ? 2 * IGES_PI : 0;
            /* distance to the IGES loop: the nearest of its 4 edges in (t, angle) */
            double d = fabs(a - (0.5 + 2 * t)) / sqrt(5.0);
            d = fmin(d, fabs(t - 0.8));
            d = fmin(d, fabs(a - 3.0));
            d = fmin(d, fabs(t - 0.2));
            worst = fmax(worst, d);
        }
    }
    assert_true(worst < 1e-5);
    sc_model_free(&m);
}

/* A bilinear 128 patch trimmed by a 144 loop given both as parameter curves and model curves:
 * the pcurves arrive unchanged in the NURBS domain (same parametrisation), a 126 with
 * V0 = 0, V1 = 0.5 is cut to its first half (without the cut the loop would not close), and
 * S(pcurve) matches the model curves. */
static void test_bspline_trimmed_face(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
              "1.,0.,1.,0.,1.;"}, /* 1: S(u,v) = (4u, 2v, uv) */
        /* 3: pcurve (0.1,0.1)-(1.7,0.1) on [0,1], used only on [0,0.5]: (0.1,0.1)-(0.9,0.1) */
        {126, "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,0.1,0.1,0.,1.7,0.1,0.,0.,0.5,0.,0.,1.;"},
        {110, "110,0.9,0.1,0.,0.9,0.8,0.;"},     /* 5 */
        {110, "110,0.9,0.8,0.,0.1,0.8,0.;"},     /* 7 */
        {110, "110,0.1,0.8,0.,0.1,0.1,0.;"},     /* 9 */
        {102, "102,4,3,5,7,9;"},                 /* 11 */
        {110, "110,0.4,0.2,0.01,3.6,0.2,0.09;"}, /* 13: S(0.1..0.9, 0.1) */
        {110, "110,3.6,0.2,0.09,3.6,1.6,0.72;"}, /* 15 */
        {110, "110,3.6,1.6,0.72,0.4,1.6,0.08;"}, /* 17 */
        {110, "110,0.4,1.6,0.08,0.4,0.2,0.01;"}, /* 19 */
        {102, "102,4,13,15,17,19;"},             /* 21 */
        {142, "142,0,1,11,21,1;"},               /* 23 */
        {144, "144,1,1,0,23;"},                  /* 25 */
    };
    sc_model m;
    sc_error err = {0};
    sc_iges_stats st = {0};
    assert_int_equal(read_entities(e, 13, "\n", &m, &err, &st), SC_OK);
    assert_int_equal(m.n_faces, 1);
    const sc_face *f = &m.faces[0];
    assert_int_equal(f->n_loops, 1);
    assert_int_equal(f->loops[0].n_curves, 4);
    const sc_nurbs_curve *c0 = &f->loops[0].curves[0];
    double t0, t1, a[2], b[2];
    sc_nurbs_curve_domain(c0, &t0, &t1);
    sc_nurbs_curve_eval(c0, t0, a);
    sc_nurbs_curve_eval(c0, t1, b);
    sc_assert_near(a[0], 0.1, 1e-14);
    sc_assert_near(a[1], 0.1, 1e-14);
    sc_assert_near(b[0], 0.9, 1e-14);
    sc_assert_near(b[1], 0.1, 1e-14);
    sc_assert_near(t1, 0.5, 1e-14);
    /* The iso-lines of a bilinear patch are straight, so the model lines lie on S exactly and
     * the measured deviation is rounding only. */
    assert_int_equal(st.checked_curves, 4);
    assert_true(st.max_deviation < 1e-12);
    sc_model_free(&m);
}

/* A standalone 128 with U0..V1 = [0.25, 0.75] x [0, 0.5] is only that part of the spline: the
 * face's surface has the sub-range as its domain and the same parametrisation (S(u,v) =
 * (4u, 2v, uv) there). 44 of the corpus's 116 B-spline surfaces carry such a sub-range. */
static void test_bspline_surface_subrange(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
              "1.,0.25,0.75,0.,0.5;"},
    };
    sc_model m;
    sc_error err = {0};
    sc_iges_stats st = {0};
    assert_int_equal(read_entities(e, 1, "\n", &m, &err, &st), SC_OK);
    assert_int_equal(m.n_faces, 1);
    const sc_nurbs_surface *s = &m.faces[0].surface;
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    sc_assert_near(u0, 0.25, 1e-15);
    sc_assert_near(u1, 0.75, 1e-15);
    sc_assert_near(v0, 0.0, 1e-15);
    sc_assert_near(v1, 0.5, 1e-15);
    const double uv[3][2] = {{0.25, 0}, {0.75, 0.5}, {0.4, 0.3}};
    for (int k = 0; k < 3; ++k) {
        double x[3];
        sc_nurbs_surface_eval(s, uv[k][0], uv[k][1], x);
        sc_assert_near(x[0], 4 * uv[k][0], 1e-14);
        sc_assert_near(x[1], 2 * uv[k][1], 1e-14);
        sc_assert_near(x[2], uv[k][0] * uv[k][1], 1e-14);
    }
    sc_model_free(&m);
}

/* Curves and points only: a model with 0 faces, not an error. */
static void test_curves_only(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {100, "100,0.,0.,0.,1.,0.,0.,1.;"},
        {110, "110,0.,0.,0.,1.,1.,1.;"},
        {116, "116,1.,2.,3.;"},
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities(e, 3, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 0);
    sc_model_free(&m);
}

/* Opens a generated file for the internal curve converters. */
static void open_entities(const sc_test_iges_ent *e, int n, iges_file *f, sc_error *err)
{
    char *s = sc_test_iges_text(e, n, sc_test_iges_global, "\n");
    const char *path = write_tmp(s, strlen(s));
    free(s);
    if (iges_file_open(f, path, err) != SC_OK)
        fail_msg("%s:%d: %s", err->file, err->line, err->message);
    f->tol = 1e-9;
    remove(path);
}

/* 112 cubic segments become Bézier pieces with the IGES breakpoints as knots: the NURBS at t
 * equals the power form A + B s + C s^2 + D s^3 (s = t - T(i)) of the file, a closed form. A
 * 104 ellipse arc and a hyperbola arc lie on their conic (residual ~0) and end at the file's
 * end points. */
static void test_spline_and_conic_curves(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        /* two segments on [0,2] and [2,3]; x = 1 + t - s^2 ..., continuous at t = 2 */
        {112, "112,3,2,3,2,0.,2.,3.,1.,1.,-1.,0.5,0.,2.,0.,-1.,3.,0.,0.,1.,"
              "3.,-1.,2.,0.,-4.,2.,0.,0.,11.,0.,3.,0.;"},
        {104, "104,1.,0.,4.,0.,0.,-4.,2.5,2.,0.,0.,1.;"}, /* ellipse x^2 + 4y^2 = 4, z = 2.5 */
        {104, "104,1.,0.,-1.,0.,0.,-1.,0.,1.,0.,2.,1.7320508075688772;", 2}, /* x^2 - y^2 = 1 */
    };
    iges_file f;
    sc_error err = {0};
    open_entities(e, 3, &f, &err);
    sc_curve_list l = {0};
    assert_int_equal(iges_curve_build(&f, 0, 0, &l, NULL), SC_OK);
    assert_int_equal(l.n, 1);
    const double seg[2][12] = {{1, 1, -1, 0.5, 0, 2, 0, -1, 3, 0, 0, 1},
                               {3, -1, 2, 0, -4, 2, 0, 0, 11, 0, 3, 0}};
    const double brk[3] = {0, 2, 3};
    for (int k = 0; k <= 60; ++k) {
        double t = 3.0 * k / 60, p[3];
        int i = t < 2 ? 0 : 1;
        double sl = t - brk[i];
        sc_nurbs_curve_eval(&l.c[0], t, p);
        for (int d = 0; d < 3; ++d) {
            const double *a = seg[i] + 4 * d;
            sc_assert_near(p[d], a[0] + sl * (a[1] + sl * (a[2] + sl * a[3])), 1e-12);
        }
    }
    sc_curve_list_free(&l);
    for (int c = 1; c <= 2; ++c) {
        assert_int_equal(iges_curve_build(&f, c, 0, &l, NULL), SC_OK);
        const sc_nurbs_curve *cv = &l.c[l.n - 1];
        double t0, t1, p[3];
        sc_nurbs_curve_domain(cv, &t0, &t1);
        for (int k = 0; k <= 40; ++k) {
            sc_nurbs_curve_eval(cv, t0 + (t1 - t0) * k / 40, p);
            double r = c == 1 ? p[0] * p[0] + 4 * p[1] * p[1] - 4 : p[0] * p[0] - p[1] * p[1] - 1;
            sc_assert_near(r, 0.0, 1e-12);
            sc_assert_near(p[2], c == 1 ? 2.5 : 0.0, 1e-15);
        }
        sc_nurbs_curve_eval(cv, t1, p);
        sc_assert_near(p[0], c == 1 ? 0.0 : 2.0, 1e-12);
        sc_assert_near(p[1], c == 1 ? 1.0 : sqrt(3.0), 1e-12);
    }
    sc_curve_list_free(&l);
    iges_file_close(&f);
}

/* --- records -------------------------------------------------------------------------------- */

/* The same file with LF, CRLF and no line ends at all imports to identical control points. */
static void test_line_ends(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,"
              "0.,4.,2.,1.,0.,1.,0.,1.;"}};
    const char *eols[3] = {"\n", "\r\n", ""};
    double ref[12];
    for (int k = 0; k < 3; ++k) {
        sc_model m;
        sc_error err = {0};
        assert_int_equal(read_entities(e, 1, eols[k], &m, &err, NULL), SC_OK);
        assert_int_equal(m.n_faces, 1);
        if (k == 0)
            memcpy(ref, m.faces[0].surface.ctrl, sizeof ref);
        else
            assert_memory_equal(ref, m.faces[0].surface.ctrl, sizeof ref);
        sc_assert_near(ref[9], 4.0, 0);
        sc_assert_near(ref[10], 2.0, 0);
        sc_assert_near(ref[11], 1.0, 0);
        sc_model_free(&m);
    }
}

/* Hollerith strings holding the delimiters, non-default delimiters, D exponents, blanks inside
 * numbers and a comment after the record delimiter: the parameters after each are read right. */
static void test_hollerith_and_numbers(void **state)
{
    (void)state;
    /* Parameter delimiter '/', record delimiter '#'; the file name holds both and ','. */
    const char *global = "1H//1H#/4Htest/9Ha/b#c,d;e/3Hgen/3Hgen/32/38/6/308/15/4Htest/1.0/1/2HIN/1/1.0/"
                         "15H20261213.000000/1E-6/100.0/4Hauth/4Horgn/11/0/15H20261213.000000#";
    const sc_test_iges_ent e[] = {
        {406, "406/2/1/7Hx/y#z,w/3H a #comment with / and # and 4H"},
        {116, "116/1.5D0/ -2.5 d-1 /3.E+1# trailing words"},
    };
    char *s = sc_test_iges_text(e, 2, global, "\n");
    const char *path = write_tmp(s, strlen(s));
    free(s);
    iges_file f;
    sc_error err = {0};
    if (iges_file_open(&f, path, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_assert_near(f.unit_mm, 25.4, 0);
    assert_int_equal(f.n_ent, 2);
    assert_int_equal(iges_n_params(&f, 0), 4);
    int v;
    assert_int_equal(iges_int(&f, 0, 2, &v), SC_OK);
    assert_int_equal(v, 1);
    double p[3];
    assert_int_equal(iges_reals(&f, 1, 1, 3, p), SC_OK);
    sc_assert_near(p[0], 1.5, 0);
    sc_assert_near(p[1], -0.25, 0);
    sc_assert_near(p[2], 30.0, 0);
    /* A Hollerith string is not a number. */
    assert_int_equal(iges_real(&f, 0, 3, &p[0]), SC_ERR_PARSE);
    assert_non_null(strstr(err.message, "entity 1 (type 406)"));
    iges_file_close(&f);
    sc_model m;
    assert_int_equal(sc_iges_read(path, NULL, &m, &err), SC_OK);
    sc_assert_near(m.unit_mm, 25.4, 0);
    sc_model_free(&m);
    remove(path);
}

/* 124 on a surface and a 408 instance (scale 2, move (10,0,0)) of a 308 holding it: the
 * instance's face is 2 * T(p) + (10,0,0) for each control point p. */
static void test_transform_and_subfigure(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {124, "124,0.,-1.,0.,1.,1.,0.,0.,0.,0.,0.,1.,0.;"}, /* 1: rotate 90 deg about z, move x+1 */
        {128,
         "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
         "1.,0.,1.,0.,1.;",
         0, 1},                       /* 3 */
        {308, "308,0,4Hpart,1,3;"},   /* 5 */
        {408, "408,5,10.,0.,0.,2.;"}, /* 7 */
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities(e, 4, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 1); /* the 128 belongs to the subfigure: not imported alone */
    const double raw[4][3] = {{0, 0, 0}, {4, 0, 0}, {0, 2, 0}, {4, 2, 1}};
    for (int i = 0; i < 4; ++i) {
        double x = 1 - raw[i][1], y = raw[i][0], z = raw[i][2];
        sc_assert_near(m.faces[0].surface.ctrl[3 * i], 2 * x + 10, 1e-14);
        sc_assert_near(m.faces[0].surface.ctrl[3 * i + 1], 2 * y, 1e-14);
        sc_assert_near(m.faces[0].surface.ctrl[3 * i + 2], 2 * z, 1e-14);
    }
    sc_model_free(&m);
}

/* sc_model_load dispatches by extension and extracts Bézier patches: the bilinear patch is one
 * patch; STEP is refused as unsupported; destroy accepts NULL. */
static void test_model_load(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,"
              "0.,4.,2.,1.,0.,1.,0.,1.;"}};
    char *s = sc_test_iges_text(e, 1, sc_test_iges_global, "\n");
    char path[64];
    snprintf(path, sizeof path, "/tmp/sc_test_iges_%d.IGS", (int)getpid());
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(s, fp);
    fclose(fp);
    free(s);
    sc_model *m = NULL;
    sc_error err = {0};
    assert_int_equal(sc_model_load(path, &(sc_load_desc){.trim_tolerance = 1e-7}, &m, &err), SC_OK);
    assert_int_equal(m->n_faces, 1);
    assert_int_equal(m->faces[0].n_patches, 1);
    sc_model_destroy(m);
    remove(path);
    assert_int_equal(sc_model_load("part.step", NULL, &m, &err), SC_ERR_IO); /* the STEP reader's */
    assert_null(m);
    assert_string_equal(err.file, "part.step");
    assert_int_equal(sc_model_load("/nonexistent/x.igs", NULL, &m, &err), SC_ERR_IO);
    assert_string_equal(err.file, "/nonexistent/x.igs");
    sc_model_destroy(NULL);
}

/* Colour from a 314 (percentages) through a negative DE colour field, and from a colour
 * number (2 = red). */
static void test_colour(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {314, "314,50.,25.,100.;"},
        {128,
         "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
         "1.,0.,1.,0.,1.;",
         0, 0, -1},
        {128,
         "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
         "1.,0.,1.,0.,1.;",
         0, 0, 2},
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities(e, 3, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 2);
    assert_true(m.faces[0].has_color && m.faces[1].has_color);
    sc_assert_near(m.faces[0].color[0], 0.5, 1e-7);
    sc_assert_near(m.faces[0].color[1], 0.25, 1e-7);
    sc_assert_near(m.faces[0].color[2], 1.0, 1e-7);
    sc_assert_near(m.faces[1].color[0], 1.0, 0);
    sc_assert_near(m.faces[1].color[1], 0.0, 0);
    sc_model_free(&m);
}

/* --- bad input ------------------------------------------------------------------------------ */

static void expect_error(const sc_test_iges_ent *e, int n, int entity, const char *needle)
{
    sc_model m;
    sc_error err = {0};
    sc_status st = read_entities(e, n, "\n", &m, &err, NULL);
    sc_model_free(&m);
    if (st != SC_ERR_PARSE || err.entity != entity || err.line <= 0 || !strstr(err.message, needle) ||
        !strstr(err.file, "sc_test_iges_"))
        fail_msg("expected parse error at entity %d containing '%s', got %d: %s:%d: %s (entity %d)", entity,
                 needle, st, err.file, err.line, err.message, err.entity);
}

static void test_bad_pointers_and_cycles(void **state)
{
    (void)state;
    const sc_test_iges_ent dangling[] = {{144, "144,999,1,0,0;"}};
    expect_error(dangling, 1, 1, "pointer 999");
    const sc_test_iges_ent even[] = {
        {110, "110,0.,0.,0.,1.,0.,0.;"},
        {102, "102,1,2;"},
        {142, "142,0,0,0,3,2;"},
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,"
              "2.,0.,4.,2.,1.,0.,1.,0.,1.;"},
        {144, "144,7,1,0,5;"}};
    expect_error(even, 5, 3, "pointer 2");
    /* A composite curve containing itself, and a transform referring to itself. */
    const sc_test_iges_ent self_curve[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
              "1.,0.,1.,0.,1.;"},
        {102, "102,1,3;"},
        {142, "142,0,1,3,0,1;"},
        {144, "144,1,1,0,5;"}};
    expect_error(self_curve, 4, 3, "cycle");
    const sc_test_iges_ent self_transform[] = {
        {124, "124,1.,0.,0.,0.,0.,1.,0.,0.,0.,0.,1.,0.;", 0, 1},
        {128,
         "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,"
         "0.,0.,2.,0.,4.,2.,1.,0.,1.,0.,1.;",
         0, 1}};
    expect_error(self_transform, 2, 1, "cycle");
    /* Absurd counts must not allocate or read past the data. */
    const sc_test_iges_ent huge[] = {{126, "126,2000000000,3,0,0,1,0,0.,1.;"}};
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities(huge, 1, "\n", &m, &err, NULL), SC_OK); /* a lone curve is not read */
    sc_model_free(&m);
    const sc_test_iges_ent huge_face[] = {{128, "128,2000000000,3,3,3,0,0,1,0,0,0.,1.;"}};
    expect_error(huge_face, 1, 1, "do not fit");
    const sc_test_iges_ent knots[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,0.5,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,"
              "2.,0.,4.,2.,1.,0.,1.,0.,1.;"}};
    read_entities(knots, 1, "\n", &m, &err, NULL);
    sc_model_free(&m);
    assert_int_equal(err.status, SC_ERR_INVALID);
    assert_int_equal(err.entity, 1);
    assert_non_null(strstr(err.message, "decrease"));
}

/* Truncating the text anywhere and flipping bytes gives OK or an error with a message and a
 * place; the header-level errors name the line. */
static void test_truncated_and_flipped(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {110, "110,0.,0.,0.,0.,0.,1.;"},
        {110, "110,2.,0.,0.,2.,0.,3.;"},
        {120, "120,1,3,0.,3.14159265358979;"},
        {110, "110,0.2,0.5,0.,0.8,0.5,0.;"},
        {110, "110,0.8,0.5,0.,0.8,3.0,0.;"},
        {110, "110,0.8,3.0,0.,0.2,3.0,0.;"},
        {110, "110,0.2,3.0,0.,0.2,0.5,0.;"},
        {102, "102,4,7,9,11,13;"},
        {142, "142,1,5,15,0,1;"},
        {144, "144,5,1,0,17;"},
    };
    char *s = sc_test_iges_text(e, 10, sc_test_iges_global, "\n");
    size_t n = strlen(s);
    const uint64_t seed = 99;
    sc_rng rng = {seed};
    int errors = 0;
    for (int k = 0; k < 300; ++k) {
        char *b = malloc(n);
        memcpy(b, s, n);
        size_t len = n;
        if (k % 2)
            len = (size_t)(sc_rng_uniform(&rng) * (double)n);
        else
            b[sc_rng_next(&rng) % n] ^= (char)(1 << (sc_rng_next(&rng) % 7));
        const char *path = write_tmp(b, len);
        free(b);
        sc_model m;
        sc_error err = {0};
        sc_status st = sc_iges_read(path, &(sc_iges_options){.strict = 1}, &m, &err);
        sc_model_free(&m);
        if (st != SC_OK) {
            ++errors;
            if (!err.message[0] || (err.line <= 0 && err.entity < 0))
                fail_msg("case %d (seed %llu): error %d without place: '%s'", k, (unsigned long long)seed, st,
                         err.message);
        }
        /* Partial import of the same bytes: an error of the file as a whole, or skips that
         * each name their entity, line and reason. */
        sc_status partial = sc_iges_read(path, NULL, &m, &err);
        remove(path);
        if (st == SC_OK && partial != SC_OK)
            fail_msg("case %d (seed %llu): strict import succeeds, partial fails", k,
                     (unsigned long long)seed);
        for (int i = 0; partial == SC_OK && i < m.n_skipped; ++i) {
            const sc_model_skip *sk = &m.skipped[i];
            if (sk->entity <= 0 || sk->line <= 0 || !sk->why.message[0])
                fail_msg("case %d (seed %llu): skip %d without place or reason: '%s'", k,
                         (unsigned long long)seed, i, sk->why.message);
        }
        sc_model_free(&m);
    }
    assert_true(errors > 100); /* most truncations break the file */
    /* A cut inside the directory section: the D records come in pairs. */
    char *cut = strstr(s, "     120");
    assert_non_null(cut);
    const char *path = write_tmp(s, (size_t)(cut - s) + 81);
    sc_model m;
    sc_error err = {0};
    assert_int_equal(sc_iges_read(path, NULL, &m, &err), SC_ERR_PARSE);
    assert_true(err.line > 0);
    sc_model_free(&m);
    remove(path);
    free(s);
}

/* --- numeric hygiene ------------------------------------------------------------------------ */

/* The face of test_bspline_trimmed_face with model-space trims only (142 without pcurves, so
 * pcurve_from_3d fits them), entities 1..21; `extra` is appended as entity 23 and the face
 * (144) is entity 25 or, with extra == NULL, entity 23. */
static sc_status read_model_space_face(const char *extra, const char *loop, sc_model *m, sc_error *err)
{
    sc_test_iges_ent e[] = {
        {128, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,"
              "1.,0.,1.,0.,1.;"},
        {110, "110,0.4,0.2,0.01,3.6,0.2,0.09;"}, /* 3: S(0.1..0.9, 0.1) */
        {110, "110,3.6,0.2,0.09,3.6,1.6,0.72;"}, /* 5 */
        {110, "110,3.6,1.6,0.72,0.4,1.6,0.08;"}, /* 7 */
        {110, "110,0.4,1.6,0.08,0.4,0.2,0.01;"}, /* 9 */
        {102, loop ? loop : "102,4,3,5,7,9;"},   /* 11 */
        {142, "142,0,1,0,11,2;"},                /* 13 */
        {144, "144,1,1,0,13;"},                  /* 15 */
        {126, extra ? extra : ""},               /* 17 */
    };
    return read_entities(e, extra ? 9 : 8, "\n", m, err, NULL);
}

/* Bad numbers end in an error naming the entity, never in a hang or a slow path. alarm()
 * turns a hang into a failure instead of a stuck suite (not a timing assertion: the cases
 * take milliseconds; a regression takes forever). */
static void test_numeric_hygiene(void **state)
{
    (void)state;
    alarm(20);
    sc_model m;
    sc_error err = {0};
    /* A lone curve with a coordinate of 1e155 used to make the model size, hence the trim
     * tolerance, infinite, and the loosening loop of pcurve_from_3d never ended (inf <= inf).
     * The curve belongs to no face: the face loads with the finite size. */
    assert_int_equal(read_model_space_face("126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,1.D155,0.,0.,1.,0.,0.,0.,1.,0.,"
                                           "0.,1.;",
                                           NULL, &m, &err),
                     SC_OK);
    assert_int_equal(m.n_faces, 1);
    assert_int_equal(m.faces[0].n_loops, 1);
    sc_model_free(&m);
    /* The same curve as a member of the face's loop: an error for that curve. */
    static const struct {
        const char *curve, *needle;
    } bad[] = {
        {"126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,1.D155,0.,0.,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "beyond"},
        {"126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,1.D35,0.,0.,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "beyond"},
        /* decreasing knots, a zero and a negative weight (rational: PROP3 = 0), degree 40 */
        {"126,1,1,1,0,1,0,0.,1.,0.5,1.,1.,1.,0.4,0.2,0.01,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "decrease"},
        {"126,1,1,0,0,0,0,0.,0.,1.,1.,0.,1.,0.4,0.2,0.01,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "weight 0 is 0"},
        {"126,1,1,0,0,0,0,0.,0.,1.,1.,1.,-2.,0.4,0.2,0.01,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "weight 1 is -2"},
        {"126,1,40,1,0,1,0,0.,0.,1.,1.,1.,1.,0.4,0.2,0.01,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "degree 40"},
        {"126,1,1,1,0,1,0,0.,0.,1.D40,1.D40,1.,1.,0.4,0.2,0.01,0.4,0.2,0.01,0.,1.,0.,0.,1.;", "knot 2"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; ++k) {
        err = (sc_error){0};
        sc_status st = read_model_space_face(bad[k].curve, "102,5,3,5,7,9,17;", &m, &err);
        sc_model_free(&m);
        if (st == SC_OK || err.entity != 17 || err.line <= 0 || !strstr(err.message, bad[k].needle))
            fail_msg(
                "case %zu: expected an error at entity 17 containing '%s', got %d: %s:%d: %s (entity %d)", k,
                bad[k].needle, st, err.file, err.line, err.message, err.entity);
    }
    /* A transform scaling finite data beyond the bound is caught in model space. */
    const sc_test_iges_ent scaled[] = {
        {124, "124,1.D30,0.,0.,0.,0.,1.,0.,0.,0.,0.,1.,0.;"},
        {128,
         "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,"
         "0.,0.,2.,0.,4.,2.,1.,0.,1.,0.,1.;",
         0, 1}};
    err = (sc_error){0};
    assert_int_not_equal(read_entities(scaled, 2, "\n", &m, &err, NULL), SC_OK);
    sc_model_free(&m);
    assert_int_equal(err.entity, 3);
    assert_non_null(strstr(err.message, "beyond"));
    /* A caller's tolerance must be a finite length. */
    char *s = sc_test_iges_text(scaled + 1, 1, sc_test_iges_global, "\n");
    const char *path = write_tmp(s, strlen(s));
    free(s);
    const double bad_tol[] = {INFINITY, NAN, -1.0};
    for (int k = 0; k < 3; ++k) {
        err = (sc_error){0};
        assert_int_equal(sc_iges_read(path, &(sc_iges_options){.trim_tolerance = bad_tol[k]}, &m, &err),
                         SC_ERR_INVALID);
        sc_model_free(&m);
        assert_non_null(strstr(err.message, "tolerance"));
    }
    remove(path);
    alarm(0);
}

/* 196 sphere and 198 torus (form 1, rotated frame: axis (0,1,0), reference (0,0,1)) are exact:
 * the NURBS at the mapped IGES parameters is the closed form of IGES 5.3 §4.34/4.35 to 1e-13;
 * a wrong map or weight is off by percent of the radius. Form 0 spheres default the axis. */
static void test_sphere_and_torus(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {116, "116,1.,2.,3.;"},        /* 1 centre */
        {123, "123,0.,2.,0.;"},        /* 3 axis (not unit) */
        {123, "123,0.,0.,1.;"},        /* 5 reference */
        {196, "196,1,2.5,3,5;", 1},    /* 7 */
        {198, "198,1,3,4.,1.5,5;", 1}, /* 9 */
        {196, "196,1,2.;"},            /* 11 form 0 */
        {198, "198,1,3,1.,2.,5;", 1},  /* 13 spindle torus: R < r is still a surface */
        {196, "196,1,0.;"},            /* 15 zero radius */
    };
    iges_file f;
    sc_error err = {0};
    open_entities(e, 8, &f, &err);
    f.err = &err;
    const double x[3] = {0, 0, 1}, y[3] = {1, 0, 0}, z[3] = {0, 1, 0}, c[3] = {1, 2, 3};
    const int which[] = {3, 4, 5, 6};
    const double radii[4][2] = {{2.5, 0}, {4, 1.5}, {2, 0}, {1, 2}};
    for (int w = 0; w < 4; ++w) {
        iges_surface s;
        assert_int_equal(iges_surface_build(&f, which[w], 0, &s), SC_OK);
        int torus = f.ent[which[w]].type == 198;
        double big = radii[w][0], small = radii[w][1];
        double worst = 0;
        for (int i = 0; i <= 16; ++i)
            for (int j = 0; j <= 16; ++j) {
                double u = 2 * IGES_PI * i / 16;
                double v = torus ? 2 * IGES_PI * j / 16 : -0.5 * IGES_PI + IGES_PI * j / 16;
                double p[3], q[3];
                sc_nurbs_surface_eval(&s.s, iges_map_apply(&s.map_u, u), iges_map_apply(&s.map_v, v), p);
                for (int k = 0; k < 3; ++k) {
                    double ring = cos(u) * x[k] + sin(u) * y[k];
                    q[k] = torus ? c[k] + (big + small * cos(v)) * ring + small * sin(v) * z[k]
                                 : c[k] + big * (cos(v) * ring + sin(v) * z[k]);
                    if (w == 2) /* form 0: axis z = (0,0,1), x from plane_axes = (1,0,0) */
                        q[k] = c[k] +
                               big * (cos(v) * (cos(u) * (k == 0) + sin(u) * (k == 1)) + sin(v) * (k == 2));
                }
                worst = fmax(worst, hypot(hypot(p[0] - q[0], p[1] - q[1]), p[2] - q[2]));
            }
        if (worst > 1e-13)
            fail_msg("surface %d: off the closed form by %g", w, worst);
        iges_surface_free(&s);
    }
    iges_surface s;
    assert_int_equal(iges_surface_build(&f, 7, 0, &s), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "radius"));
    iges_file_close(&f);
    /* An untrimmed sphere and torus are faces of their own (with poles and seams). */
    sc_model m;
    assert_int_equal(read_entities(e, 7, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 4);
    sc_model_free(&m);
}

/* Local coefficients (index k + 4 l of s^k t^l) at (u0, v0) of the bicubic sum c[k + 4 l] u^k v^l:
 * a[m + 4 n] = sum_{k>=m, l>=n} c[k + 4 l] C(k,m) C(l,n) u0^(k-m) v0^(l-n). */
static void shift_bicubic(const double c[16], double u0, double v0, double a[16])
{
    static const double binom[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
    for (int m = 0; m < 4; ++m)
        for (int n = 0; n < 4; ++n) {
            a[m + 4 * n] = 0;
            for (int k = m; k < 4; ++k)
                for (int l = n; l < 4; ++l)
                    a[m + 4 * n] +=
                        c[k + 4 * l] * binom[k][m] * binom[l][n] * pow(u0, k - m) * pow(v0, l - n);
        }
}

static double bicubic(const double c[16], double u, double v)
{
    double r = 0;
    for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l)
            r += c[k + 4 * l] * pow(u, k) * pow(v, l);
    return r;
}

/* 114: a 2 x 2 grid of bicubic patches cut from one global polynomial surface, written as the
 * local power forms of the file (with the arbitrary blocks after each row and the last row),
 * becomes a B-spline equal to the polynomial everywhere (1e-12); a grid whose patches do not
 * join is an error naming the entity. */
static void test_parametric_spline_surface(void **state)
{
    (void)state;
    double cx[16] = {0}, cy[16] = {0}, cz[16] = {0};
    cx[1] = 1, cx[4] = 0.25;                             /* x = u + v / 4 */
    cy[4] = 1, cy[5] = 0.1;                              /* y = v + u v / 10 */
    cz[0] = 1, cz[2] = -0.5, cz[7] = 0.3, cz[15] = 0.05; /* z = 1 - u^2/2 + 0.3 u^3 v + 0.05 u^3 v^3 */
    const double tu[3] = {0, 1, 2.5}, tv[3] = {-1, 0.5, 1};
    char *p = malloc(64 * 1024), *q = p;
    q += sprintf(q, "114,3,1,2,2,%g,%g,%g,%g,%g,%g", tu[0], tu[1], tu[2], tv[0], tv[1], tv[2]);
    for (int i = 0; i <= 2; ++i)
        for (int j = 0; j <= 2; ++j) {
            const double *c[3] = {cx, cy, cz};
            for (int d = 0; d < 3; ++d) {
                double a[16];
                shift_bicubic(c[d], tu[i], tv[j], a);
                for (int k = 0; k < 16; ++k)
                    q += sprintf(q, ",%.17g", i < 2 && j < 2 ? a[k] : 0.0);
            }
        }
    sprintf(q, ";");
    const sc_test_iges_ent e[] = {{114, p}};
    iges_file f;
    sc_error err = {0};
    open_entities(e, 1, &f, &err);
    f.err = &err;
    iges_surface s;
    if (iges_surface_build(&f, 0, 0, &s) != SC_OK)
        fail_msg("%s", err.message);
    assert_int_equal(s.s.degree_u, 3);
    assert_int_equal(s.s.n_u, 7);
    double worst = 0;
    for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 20; ++j) {
            double u = tu[0] + (tu[2] - tu[0]) * i / 20, v = tv[0] + (tv[2] - tv[0]) * j / 20, x[3];
            sc_nurbs_surface_eval(&s.s, u, v, x);
            worst = fmax(worst, fmax(fabs(x[0] - bicubic(cx, u, v)),
                                     fmax(fabs(x[1] - bicubic(cy, u, v)), fabs(x[2] - bicubic(cz, u, v)))));
        }
    if (worst > 1e-12)
        fail_msg("114 off the polynomial by %g", worst);
    iges_surface_free(&s);
    iges_file_close(&f);
    /* The second patch of the first row moved by 0.01 in x: the patches no longer join. */
    double a[16];
    shift_bicubic(cx, tu[0], tv[1], a);
    char needle[64];
    snprintf(needle, sizeof needle, ",%.17g", a[0]);
    char *hit = strstr(p + 40, needle);
    assert_non_null(hit);
    char moved[64];
    snprintf(moved, sizeof moved, ",%.17g", a[0] + 0.01);
    size_t tail = strlen(hit + strlen(needle));
    memmove(hit + strlen(moved), hit + strlen(needle), tail + 1);
    memcpy(hit, moved, strlen(moved));
    sc_model m;
    assert_int_not_equal(read_entities(e, 1, "\n", &m, &err, NULL), SC_OK);
    assert_non_null(strstr(err.message, "apart"));
    assert_int_equal(err.entity, 1);
    sc_model_free(&m);
    free(p);
}

/* 106 copious data: form 12 (x,y,z triples) is the polyline through its points with repeated
 * points dropped, parametrised by chord length; form 63 (x,y pairs at ZT) is closed; forms 1-3
 * are point sets, not curves. As a model-space trim loop it bounds a face. */
static void test_copious_data(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {106, "106,2,4,0.,0.,0.,3.,4.,0.,3.,4.,0.,3.,4.,12.;", 12}, /* 1 */
        {106, "106,1,3,2.5,0.,0.,1.,0.,1.,1.;", 63},                /* 3 */
        {106, "106,1,2,0.,0.,0.,1.,1.;", 1},                        /* 5 */
        {106, "106,3,2,1.,2.,3.,0.,0.,1.,1.,2.,5.,0.,0.,1.;", 3},   /* 7 */
        {106, "106,1,2,0.,0.,0.,1.,1.;", 4},                        /* 9 */
    };
    iges_file f;
    sc_error err = {0};
    open_entities(e, 5, &f, &err);
    f.err = &err;
    sc_curve_list l = {0};
    assert_int_equal(iges_curve_build(&f, 0, 0, &l, NULL), SC_OK);
    assert_int_equal(l.n, 1);
    assert_int_equal(l.c[0].degree, 1);
    assert_int_equal(l.c[0].n_ctrl, 3);
    const double knots[5] = {0, 0, 5, 17, 17}, pts[9] = {0, 0, 0, 3, 4, 0, 3, 4, 12};
    for (int i = 0; i < 5; ++i)
        sc_assert_near(l.c[0].knots[i], knots[i], 0);
    for (int i = 0; i < 9; ++i)
        sc_assert_near(l.c[0].ctrl[i], pts[i], 0);
    assert_int_equal(iges_curve_build(&f, 1, 0, &l, NULL), SC_OK);
    assert_int_equal(l.c[1].n_ctrl, 4);
    sc_assert_near(l.c[1].ctrl[9], 0, 0);
    sc_assert_near(l.c[1].ctrl[11], 2.5, 0);
    /* Forms 1-3 (data points) are the polyline through the points, form 1 at z = ZT, form 3
     * without its vectors; form 4 (a point set with vectors) is no curve. */
    assert_int_equal(iges_curve_build(&f, 2, 0, &l, NULL), SC_OK);
    assert_int_equal(l.c[2].n_ctrl, 2);
    const double form1[6] = {0, 0, 0, 1, 1, 0};
    for (int i = 0; i < 6; ++i)
        sc_assert_near(l.c[2].ctrl[i], form1[i], 0);
    assert_int_equal(iges_curve_build(&f, 3, 0, &l, NULL), SC_OK);
    const double form3[6] = {1, 2, 3, 1, 2, 5};
    for (int i = 0; i < 6; ++i)
        sc_assert_near(l.c[3].ctrl[i], form3[i], 0);
    sc_assert_near(l.c[3].knots[3], 2, 0); /* chord length */
    assert_int_equal(iges_curve_build(&f, 4, 0, &l, NULL), SC_ERR_UNSUPPORTED);
    assert_non_null(strstr(err.message, "form 4"));
    sc_curve_list_free(&l);
    iges_file_close(&f);
    /* A closed polyline on S(u,v) = (4u, 2v, uv) as the model-space outer loop of a face. */
    const sc_test_iges_ent face[] = {
        {128, SC_TEST_IGES_BILINEAR},
        {106, "106,2,5,0.4,0.2,0.01,3.6,0.2,0.09,3.6,1.6,0.72,0.4,1.6,0.08,0.4,0.2,0.01;", 12},
        {142, "142,0,1,0,3,2;"},
        {144, "144,1,1,0,5;"},
    };
    sc_model m;
    assert_int_equal(read_entities(face, 4, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 1);
    assert_int_equal(m.faces[0].n_loops, 1);
    sc_model_free(&m);
}

/* --- 192/194 cylinder and cone, 118 ruled surface ------------------------------------------ */

static const sc_face *face_of(const sc_model *m, int entity)
{
    for (int i = 0; i < m->n_faces; ++i)
        if (m->faces[i].entity == entity)
            return &m->faces[i];
    fail_msg("no face from entity %d", entity);
    return NULL;
}

/* Every control point of the face's trim loops maps (through the surface) onto one of the
 * expected corners: the parameter-space rectangle was mapped into the NURBS domain exactly. */
static void check_corners(const sc_face *f, const double (*corner)[3], int n)
{
    for (int l = 0; l < f->n_loops; ++l)
        for (int c = 0; c < f->loops[l].n_curves; ++c)
            for (int k = 0; k < f->loops[l].curves[c].n_ctrl; ++k) {
                const double *uv = f->loops[l].curves[c].ctrl + 2 * k;
                double p[3], best = INFINITY;
                sc_nurbs_surface_eval(&f->surface, uv[0], uv[1], p);
                for (int i = 0; i < n; ++i)
                    best = fmin(best,
                                hypot(hypot(p[0] - corner[i][0], p[1] - corner[i][1]), p[2] - corner[i][2]));
                if (best > 1e-9)
                    fail_msg("loop point (%g, %g) -> (%g, %g, %g) is no corner", uv[0], uv[1], p[0], p[1],
                             p[2]);
            }
}

/* 192 and 194 are exact: over the whole (cut) domain the radius is R (cylinder) and 1 + z
 * (cone of semi-angle 45 degrees, R = 1 at z = 0), to rounding; the rectangles given in the
 * IGES parameters (u the angle, v along the axis) land on their closed-form corners; the
 * unbounded v range is cut to the loops' (1 % margin); a model-space loop (arcs and lines)
 * is fitted onto the cylinder; an untrimmed cylinder is skipped as unbounded. */
static void test_cylinder_and_cone(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {116, "116,0.,0.,0.;"},                                                             /* 1 */
        {123, "123,0.,0.,1.;"},                                                             /* 3 */
        {123, "123,1.,0.,0.;"},                                                             /* 5 */
        {192, "192,1,3,2.,5;", 1},                                                          /* 7 */
        {106, "106,1,5,0.,0.,1.,3.14159265358979,1.,3.14159265358979,3.,0.,3.,0.,1.;", 11}, /* 9 */
        {142, "142,1,7,9,0,1;"},                                                            /* 11 */
        {144, "144,7,1,0,11;"},                                                             /* 13 */
        {194, "194,1,3,1.,45.,5;", 1},                                                      /* 15 */
        {106,
         "106,1,5,0.,1.5707963267949,0.,3.14159265358979,0.,3.14159265358979,1.,1.5707963267949,"
         "1.,1.5707963267949,0.;",
         11},                                /* 17 */
        {142, "142,1,15,17,0,1;"},           /* 19 */
        {144, "144,15,1,0,19;"},             /* 21 */
        {192, "192,1,3,2.,5;", 1},           /* 23 */
        {100, "100,1.,0.,0.,2.,0.,-2.,0.;"}, /* 25 */
        {110, "110,-2.,0.,1.,-2.,0.,3.;"},   /* 27 */
        {100, "100,3.,0.,0.,2.,0.,-2.,0.;"}, /* 29 */
        {110, "110,2.,0.,3.,2.,0.,1.;"},     /* 31 */
        {102, "102,4,25,27,29,31;"},         /* 33 */
        {142, "142,0,23,0,33,2;"},           /* 35 */
        {144, "144,23,1,0,35;"},             /* 37 */
        {192, "192,1,3,2.,5;", 1},           /* 39 */
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities_opt(e, 20, "\n", NULL, &m, &err), SC_OK);
    assert_int_equal(m.n_faces, 3);
    assert_int_equal(m.n_skipped, 1);
    assert_int_equal(m.skipped[0].entity, 39);
    assert_non_null(strstr(m.skipped[0].why.message, "unbounded"));
    const sc_face *cyl = face_of(&m, 13), *cone = face_of(&m, 21), *fitted = face_of(&m, 37);
    const double cyl_c[4][3] = {{2, 0, 1}, {-2, 0, 1}, {-2, 0, 3}, {2, 0, 3}};
    const double cone_c[4][3] = {{0, 1, 0}, {-1, 0, 0}, {-2, 0, 1}, {0, 2, 1}};
    check_corners(cyl, cyl_c, 4);
    check_corners(cone, cone_c, 4);
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&cyl->surface, &u0, &u1, &v0, &v1);
    sc_assert_near(v0, 0.98, 1e-12);
    sc_assert_near(v1, 3.02, 1e-12);
    sc_assert_near(u1 - u0, 2 * IGES_PI, 1e-12);
    const sc_face *fs[2] = {cyl, cone};
    for (int k = 0; k < 2; ++k) {
        sc_nurbs_surface_domain(&fs[k]->surface, &u0, &u1, &v0, &v1);
        for (int i = 0; i <= 16; ++i)
            for (int j = 0; j <= 16; ++j) {
                double p[3];
                sc_nurbs_surface_eval(&fs[k]->surface, u0 + (u1 - u0) * i / 16, v0 + (v1 - v0) * j / 16, p);
                sc_assert_near(hypot(p[0], p[1]), k ? 1 + p[2] : 2.0, 1e-12);
                sc_assert_near(p[2], v0 + (v1 - v0) * j / 16, 1e-12); /* v is the axial coordinate */
            }
    }
    sc_nurbs_surface_domain(&cone->surface, &u0, &u1, &v0, &v1);
    sc_assert_near(v0, -0.01, 1e-12);
    /* The model-space half band: its loop lies on the cylinder between z = 1 and 3, y >= 0. */
    for (int c = 0; c < fitted->loops[0].n_curves; ++c) {
        const sc_nurbs_curve *pc = &fitted->loops[0].curves[c];
        double t0, t1;
        sc_nurbs_curve_domain(pc, &t0, &t1);
        for (int k = 0; k <= 32; ++k) {
            double uv[2], p[3];
            sc_nurbs_curve_eval(pc, t0 + (t1 - t0) * k / 32, uv);
            sc_nurbs_surface_eval(&fitted->surface, uv[0], uv[1], p);
            assert_true(p[2] > 1 - 1e-5 && p[2] < 3 + 1e-5 && p[1] > -1e-5);
        }
    }
    sc_model_free(&m);
}

/* 118 is exact where the curves' parameters correspond affinely: between two quarter arcs
 * (radius 1 at z = 0, 2 at z = 1) every point has z = v and radius 1 + v, a u line is one
 * ruling (same angle at v = 0 and 1) and the IGES u maps to the angle u pi/2; between two
 * lines with DIRFLG 1 (the second runs backwards), S(u, v) = (4u, 2v, v) exactly. Form 0 of a
 * B-spline and an arc ruled to a line are skipped as not exactly representable. */
static void test_ruled_surface(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {100, "100,0.,0.,0.,1.,0.,0.,1.;"},                                           /* 1 */
        {100, "100,1.,0.,0.,2.,0.,0.,2.;"},                                           /* 3 */
        {118, "118,1,3,0,0;", 1},                                                     /* 5 */
        {110, "110,0.,0.,0.,4.,0.,0.;"},                                              /* 7 */
        {110, "110,4.,2.,1.,0.,2.,1.;"},                                              /* 9 */
        {118, "118,7,9,1,0;", 0},                                                     /* 11 */
        {126, "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,1.,0.,0.,1.;"}, /* 13 */
        {118, "118,13,9,0,0;", 0},                                                    /* 15 */
        {118, "118,1,7,0,0;", 1},                                                     /* 17 */
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities_opt(e, 9, "\n", NULL, &m, &err), SC_OK);
    assert_int_equal(m.n_faces, 2);
    assert_int_equal(m.n_skipped, 2);
    assert_non_null(strstr(m.skipped[0].why.message, "form 0"));
    assert_non_null(strstr(m.skipped[1].why.message, "parametrised differently"));
    const sc_face *fr = face_of(&m, 5), *pl = face_of(&m, 11);
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&fr->surface, &u0, &u1, &v0, &v1);
    const iges_param_map map = {IGES_MAP_UNIT_ARC, 0, 0.5 * IGES_PI, 1};
    for (int i = 0; i <= 16; ++i) {
        double a[3], b[3], ui = i / 16.0;
        sc_nurbs_surface_eval(&fr->surface, iges_map_apply(&map, ui), 0, a);
        sc_nurbs_surface_eval(&fr->surface, iges_map_apply(&map, ui), 1, b);
        sc_assert_near(atan2(a[1], a[0]), ui * 0.5 * IGES_PI, 1e-12);
        sc_assert_near(atan2(b[1], b[0]), ui * 0.5 * IGES_PI, 1e-12);
        for (int j = 0; j <= 16; ++j) {
            double p[3], q[3], v = j / 16.0;
            sc_nurbs_surface_eval(&fr->surface, u0 + (u1 - u0) * ui, v, p);
            sc_assert_near(p[2], v, 1e-12);
            sc_assert_near(hypot(p[0], p[1]), 1 + v, 1e-12);
            sc_nurbs_surface_eval(&pl->surface, ui, v, q);
            sc_assert_near(q[0], 4 * ui, 1e-12);
            sc_assert_near(q[1], 2 * v, 1e-12);
            sc_assert_near(q[2], v, 1e-12);
        }
    }
    sc_model_free(&m);
}

/* An MSBO B-rep (186 solid, 514 shell, 510 faces, 508 loops, 504 edges, 502 vertices) of the
 * bilinear patch: the loop of its four boundary lines (model space only) becomes a trim loop
 * on the domain's boundary through its four corners; a second face whose edge names a vertex
 * outside its list is skipped alone, naming the edge list and the vertex. */
static void test_msbo_brep(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {128, SC_TEST_IGES_BILINEAR},                                       /* 1 */
        {110, "110,0.,0.,0.,4.,0.,0.;"},                                    /* 3 */
        {110, "110,4.,0.,0.,4.,2.,1.;"},                                    /* 5 */
        {110, "110,4.,2.,1.,0.,2.,0.;"},                                    /* 7 */
        {110, "110,0.,2.,0.,0.,0.,0.;"},                                    /* 9 */
        {502, "502,4,0.,0.,0.,4.,0.,0.,4.,2.,1.,0.,2.,0.;", 1},             /* 11 */
        {504, "504,4,3,11,1,11,2,5,11,2,11,3,7,11,3,11,4,9,11,4,11,1;", 1}, /* 13 */
        {508, "508,4,0,13,1,1,0,0,13,2,1,0,0,13,3,1,0,0,13,4,0,0;", 1},     /* 15 */
        {510, "510,1,1,1,15;", 1},                                          /* 17 */
        {504, "504,1,3,11,1,11,9;", 1},                                     /* 19 */
        {508, "508,1,0,19,1,1,0;", 1},                                      /* 21 */
        {510, "510,1,1,1,21;", 1},                                          /* 23 */
        {514, "514,2,17,1,23,1;", 1},                                       /* 25 */
        {186, "186,25,1,0;"},                                               /* 27 */
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities_opt(e, 14, "\n", NULL, &m, &err), SC_OK);
    assert_int_equal(m.n_faces, 1);
    assert_int_equal(m.faces[0].entity, 17);
    assert_int_equal(m.faces[0].n_loops, 1);
    assert_int_equal(m.n_skipped, 1);
    assert_int_equal(m.skipped[0].entity, 23);
    assert_int_equal(m.skipped[0].why.entity, 19);
    assert_non_null(strstr(m.skipped[0].why.message, "vertex 9 outside vertex list entity 11"));
    const sc_trim_loop *l = &m.faces[0].loops[0];
    int seen[4] = {0};
    for (int c = 0; c < l->n_curves; ++c) {
        double t0, t1;
        sc_nurbs_curve_domain(&l->curves[c], &t0, &t1);
        for (int k = 0; k <= 32; ++k) {
            double uv[2];
            sc_nurbs_curve_eval(&l->curves[c], t0 + (t1 - t0) * k / 32, uv);
            double edge = fmin(fmin(fabs(uv[0]), fabs(1 - uv[0])), fmin(fabs(uv[1]), fabs(1 - uv[1])));
            if (edge > 1e-6)
                fail_msg("loop point (%g, %g) is off the domain boundary", uv[0], uv[1]);
            for (int q = 0; q < 4; ++q)
                seen[q] |= hypot(uv[0] - (q & 1), uv[1] - (q >> 1)) < 1e-6;
        }
    }
    for (int q = 0; q < 4; ++q)
        assert_true(seen[q]);
    sc_model_free(&m);
}

/* A 402 group (form 7) becomes a named instance: its member faces come first, in member order,
 * as one range, named by the 406 form 15 name property the group points to; a group of
 * non-faces adds no instance; a face of two groups belongs to the first. */
static void test_group_names(void **state)
{
    (void)state;
    const sc_test_iges_ent e[] = {
        {128, SC_TEST_IGES_BILINEAR},  /* 1 */
        {128, SC_TEST_IGES_BILINEAR},  /* 3 */
        {128, SC_TEST_IGES_BILINEAR},  /* 5 */
        {406, "406,1,7HBracket;", 15}, /* 7 */
        {402, "402,2,3,1,0,1,7;", 7},  /* 9 */
        {116, "116,0.,0.,0.;"},        /* 11 */
        {402, "402,1,11;", 7},         /* 13 */
        {402, "402,2,5,3;", 7},        /* 15 */
    };
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities(e, 8, "\n", &m, &err, NULL), SC_OK);
    assert_int_equal(m.n_faces, 3);
    assert_int_equal(m.faces[0].entity, 3);
    assert_int_equal(m.faces[1].entity, 1);
    assert_int_equal(m.faces[2].entity, 5);
    assert_int_equal(m.n_instances, 2);
    assert_string_equal(m.instances[0].name, "Bracket");
    /* The second group keeps only the face the first did not take; no name property, no label. */
    assert_string_equal(m.instances[1].name, "");
    assert_int_equal(m.instances[1].first_face, 2);
    assert_int_equal(m.instances[1].n_faces, 1);
    assert_int_equal(m.instances[0].first_face, 0);
    assert_int_equal(m.instances[0].n_faces, 2);
    assert_int_equal(m.instances[0].parent, -1);
    sc_assert_near(m.instances[0].transform[0], 1, 0);
    sc_assert_near(m.instances[0].transform[3], 0, 0);
    sc_model_free(&m);
}

/* --- partial import ------------------------------------------------------------------------- */

/* A good untrimmed face (1), a face whose trim curve is absurd (11, culprit 5), a CSG block
 * (13, not supported) and an unbounded plane (15). */
static const sc_test_iges_ent partial_file[] = {
    {128, SC_TEST_IGES_BILINEAR},                                                         /* 1 */
    {128, SC_TEST_IGES_BILINEAR},                                                         /* 3 */
    {126, "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,1.D155,0.,0.,0.4,0.2,0.01,0.,1.,0.,0.,1.;"}, /* 5 */
    {102, "102,1,5;"},                                                                    /* 7 */
    {142, "142,0,3,0,7,2;"},                                                              /* 9 */
    {144, "144,3,1,0,9;"},                                                                /* 11 */
    {150, "150,1.,1.,1.,0.,0.,0.,1.,0.,0.,0.,0.,1.;"},                                    /* 13 */
    {190, "190,17,19;"},                                                                  /* 15 */
    {116, "116,0.,0.,0.;"},                                                               /* 17 */
    {123, "123,0.,0.,1.;"},                                                               /* 19 */
};

/* Without strict, what cannot be imported is skipped, each skip names the entity (type, DE
 * number, line) and the reason (with the entity that failed); the rest loads. Strict gives the
 * first failure as the error, as before partial import. */
static void test_partial_import(void **state)
{
    (void)state;
    sc_model m;
    sc_error err = {0};
    assert_int_equal(read_entities_opt(partial_file, 10, "\n", NULL, &m, &err), SC_OK);
    assert_int_equal(err.status, SC_OK); /* err is left as it was */
    assert_int_equal(m.n_faces, 1);
    assert_int_equal(m.faces[0].entity, 1);
    assert_int_equal(m.n_skipped, 3);
    const struct {
        int entity, type, faces, culprit;
        sc_status st;
        const char *needle;
    } want[] = {{11, 144, 1, 5, SC_ERR_INVALID, "beyond"},
                {13, 150, 0, 13, SC_ERR_UNSUPPORTED, "not supported"},
                {15, 190, 1, 15, SC_ERR_UNSUPPORTED, "unbounded plane"}};
    for (int i = 0; i < 3; ++i) {
        const sc_model_skip *k = &m.skipped[i];
        assert_int_equal(k->entity, want[i].entity);
        assert_int_equal(k->type, want[i].type);
        assert_int_equal(k->faces, want[i].faces);
        assert_int_equal(k->why.entity, want[i].culprit);
        assert_int_equal(k->why.status, want[i].st);
        assert_true(k->line > 0 && k->why.line > 0);
        if (!strstr(k->why.message, want[i].needle))
            fail_msg("skip %d: '%s' lacks '%s'", i, k->why.message, want[i].needle);
    }
    /* The P lines: entity 11's parameters start on the 9th P record (the two 128 and the 126
     * take two each), after 1 S, 3 G and 20 D records. */
    assert_int_equal(m.skipped[0].line, 1 + 3 + 20 + 9);
    sc_model_free(&m);
    err = (sc_error){0};
    assert_int_equal(read_entities(partial_file, 10, "\n", &m, &err, NULL), SC_ERR_INVALID);
    assert_int_equal(err.entity, 5);
    sc_model_free(&m);
    /* Inside a subfigure only the failing member is skipped. */
    sc_test_iges_ent sub[12];
    memcpy(sub, partial_file, sizeof partial_file);
    sub[10] = (sc_test_iges_ent){308, "308,0,4Hpart,2,1,11;"}; /* 21 */
    sub[11] = (sc_test_iges_ent){408, "408,21,10.,0.,0.,1.;"}; /* 23 */
    assert_int_equal(read_entities_opt(sub, 12, "\n", NULL, &m, &err), SC_OK);
    assert_int_equal(m.n_faces, 1);
    sc_assert_near(m.faces[0].surface.ctrl[0], 10.0, 0); /* the instance's move applies */
    assert_int_equal(m.n_skipped, 3);
    assert_int_equal(m.skipped[2].entity, 11); /* after 13 and 15: the instance comes last */
    assert_int_equal(m.skipped[2].why.entity, 5);
    sc_model_free(&m);
}

/* The public API: sc_load_desc.strict, the warning count and accessor, skipped faces. */
static void test_partial_import_public(void **state)
{
    (void)state;
    char *s = sc_test_iges_text(partial_file, 10, sc_test_iges_global, "\n");
    const char *tmp = write_tmp(s, strlen(s));
    free(s);
    char path[80];
    snprintf(path, sizeof path, "%s.igs", tmp);
    assert_int_equal(rename(tmp, path), 0);
    sc_model *m = NULL;
    sc_error err = {0};
    assert_int_equal(sc_model_load(path, &(sc_load_desc){0}, &m, &err), SC_OK);
    assert_int_equal(sc_model_warning_count(m), 3);
    assert_int_equal(sc_model_skipped_faces(m), 2);
    sc_error w;
    assert_int_equal(sc_model_warning(m, 0, &w), SC_OK);
    assert_int_equal(w.entity, 11);
    assert_int_equal(w.status, SC_ERR_INVALID);
    assert_true(w.line > 0);
    assert_non_null(strstr(w.file, path));
    assert_non_null(strstr(w.message, "skipped entity 11 (type 144): entity 5 (type 126)"));
    assert_int_equal(sc_model_warning(m, 3, &w), SC_ERR_INVALID);
    assert_int_equal(sc_model_warning(m, -1, &w), SC_ERR_INVALID);
    sc_model_destroy(m);
    assert_int_equal(sc_model_load(path, &(sc_load_desc){.strict = 1}, &m, &err), SC_ERR_INVALID);
    assert_null(m);
    assert_int_equal(err.entity, 5);
    assert_int_equal(sc_model_warning_count(NULL), 0);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arc_parameter_map),
        cmocka_unit_test(test_revolution_face),
        cmocka_unit_test(test_bspline_trimmed_face),
        cmocka_unit_test(test_bspline_surface_subrange),
        cmocka_unit_test(test_curves_only),
        cmocka_unit_test(test_spline_and_conic_curves),
        cmocka_unit_test(test_line_ends),
        cmocka_unit_test(test_hollerith_and_numbers),
        cmocka_unit_test(test_transform_and_subfigure),
        cmocka_unit_test(test_model_load),
        cmocka_unit_test(test_colour),
        cmocka_unit_test(test_bad_pointers_and_cycles),
        cmocka_unit_test(test_truncated_and_flipped),
        cmocka_unit_test(test_numeric_hygiene),
        cmocka_unit_test(test_sphere_and_torus),
        cmocka_unit_test(test_parametric_spline_surface),
        cmocka_unit_test(test_copious_data),
        cmocka_unit_test(test_cylinder_and_cone),
        cmocka_unit_test(test_ruled_surface),
        cmocka_unit_test(test_msbo_brep),
        cmocka_unit_test(test_group_names),
        cmocka_unit_test(test_partial_import),
        cmocka_unit_test(test_partial_import_public),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
