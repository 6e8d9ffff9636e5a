/* Volume data side: G+Smo XML import of the whole corpus, exact XML round trips, VTU round trips
 * through Bézier extraction, the expression language, Greville interpolation of fields, and
 * clear errors (file, line, patch, element) for malformed input. */
#include "support/test_util.h"

#include "io/base64.h"
#include "io/gismo_xml.h"
#include "io/vtu.h"
#include "math/bezier.h"
#include "model/volume.h"
#include "volume/expr.h"
#include "volume/field_fit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define SC_PI 3.14159265358979323846

static void tmp_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/sc_volio_%ld_%s", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", (long)getpid(),
             name);
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)len + 1);
    assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
    buf[len] = '\0';
    fclose(f);
    *n = (size_t)len;
    return buf;
}

static size_t count_substr(const char *s, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(s, needle); p; p = strstr(p + 1, needle))
        ++n;
    return n;
}

static sc_volume_model *load(const char *path)
{
    sc_volume_model *m = NULL;
    sc_error err = {0};
    sc_status st = sc_gismo_xml_read(path, &m, &err);
    if (st != SC_OK) {
        char buf[1024];
        sc_error_format(&err, buf, sizeof buf);
        fail_msg("%s", buf);
    }
    return m;
}

/* ../shared/data/volumes/NAME, or a skip with a message when the corpus is absent. */
static sc_volume_model *load_corpus(const char *name)
{
    const char *dir = sc_test_data_dir();
    if (!dir)
        sc_test_skip_no_data();
    char path[1200];
    snprintf(path, sizeof path, "%s/volumes/%s", dir, name);
    return load(path);
}

static double model_size(const sc_volume_model *m)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int p = 0; p < m->n_patches; ++p) {
        const sc_nurbs_volume *g = &m->patches[p].geom;
        for (int i = 0; i < g->n[0] * g->n[1] * g->n[2]; ++i)
            for (int d = 0; d < 3; ++d)
                lo[d] = fmin(lo[d], g->ctrl[3 * i + d]), hi[d] = fmax(hi[d], g->ctrl[3 * i + d]);
    }
    return fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
}

/* Every corpus file imports and validates; the patch count equals the number of <Geometry
 * elements in the raw text (all corpus geometries are volumes), counted independently of libxml2. */
static void test_corpus_import(void **state)
{
    (void)state;
    char **files;
    int n = sc_test_list_files("volumes", ".xml", &files);
    if (!n)
        sc_test_skip_no_data();
    for (int i = 0; i < n; ++i) {
        sc_volume_model *m = load(files[i]);
        size_t len;
        char *text = slurp(files[i], &len);
        assert_int_equal((size_t)m->n_patches, count_substr(text, "<Geometry"));
        free(text);
        sc_error err = {0};
        assert_int_equal(sc_volume_model_validate(m, &err), SC_OK);
        print_message("%-40s %3d patches %5ld cells %3d interfaces %3d boundary sides%s\n",
                      strrchr(files[i], '/') + 1, m->n_patches, sc_volume_model_cell_count(m),
                      m->n_interfaces, m->n_boundary, m->n_notes ? " (note: declaration after comment)" : "");
        sc_volume_model_destroy(m);
    }
    sc_test_free_list(files, n);
}

/* camembert.xml is a unit disc (rational quadratic in u) extruded by 1: the outer surface v = 0
 * has radius exactly 1 only if the nested TensorNurbsBasis3 weights were read and applied; with
 * weights 1 the radius would be off by up to 6 %. fichera_u56p's topology counts are known. */
static void test_known_geometry(void **state)
{
    (void)state;
    sc_volume_model *m = load_corpus("camembert.xml");
    assert_int_equal(m->n_patches, 1);
    assert_true(m->patches[0].rational);
    assert_int_equal(sc_volume_model_cell_count(m), 3);
    for (int k = 0; k <= 100; ++k) {
        double uvw[3] = {k / 100.0, 0.0, 0.3}, p[3];
        sc_nurbs_volume_eval(&m->patches[0].geom, uvw, p);
        sc_assert_near(hypot(p[0], p[1]), 1.0, 1e-9); /* weights are given to 10 digits */
        sc_assert_near(p[2], 0.3, 1e-15);
    }
    sc_volume_model_destroy(m);
    m = load_corpus("fichera_u56p.xml");
    assert_int_equal(m->n_patches, 56);
    assert_int_equal(m->n_interfaces, 120);
    assert_int_equal(m->n_boundary, 96);
    /* 56 unit cubes glued along 120 faces: each cube has 6 sides, each side is either an
     * interface side or a boundary side exactly once. */
    assert_int_equal(2 * m->n_interfaces + m->n_boundary, 6 * 56);
    sc_volume_model_destroy(m);
}

static void assert_same_volume(const sc_nurbs_volume *a, const sc_nurbs_volume *b)
{
    assert_int_equal(a->dim, b->dim);
    for (int d = 0; d < 3; ++d) {
        assert_int_equal(a->degree[d], b->degree[d]);
        assert_int_equal(a->n[d], b->n[d]);
        assert_memory_equal(a->knots[d], b->knots[d], sizeof(double) * (size_t)(a->n[d] + a->degree[d] + 1));
    }
    size_t n = (size_t)a->n[0] * (size_t)a->n[1] * (size_t)a->n[2];
    assert_memory_equal(a->ctrl, b->ctrl, sizeof(double) * n * (size_t)a->dim);
    assert_memory_equal(a->weights, b->weights, sizeof(double) * n);
}

static void assert_same_model(const sc_volume_model *a, const sc_volume_model *b)
{
    assert_int_equal(a->n_patches, b->n_patches);
    for (int p = 0; p < a->n_patches; ++p) {
        assert_int_equal(a->patches[p].id, b->patches[p].id);
        assert_int_equal(a->patches[p].rational, b->patches[p].rational);
        assert_same_volume(&a->patches[p].geom, &b->patches[p].geom);
    }
    assert_int_equal(a->n_fields, b->n_fields);
    for (int i = 0; i < a->n_fields; ++i) {
        assert_string_equal(a->fields[i].name, b->fields[i].name);
        assert_int_equal(a->fields[i].patch, b->fields[i].patch);
        assert_same_volume(&a->fields[i].f, &b->fields[i].f);
    }
    assert_int_equal(a->n_interfaces, b->n_interfaces);
    assert_memory_equal(a->interfaces, b->interfaces, sizeof *a->interfaces * (size_t)a->n_interfaces);
    assert_int_equal(a->n_boundary, b->n_boundary);
    assert_memory_equal(a->boundary, b->boundary, sizeof *a->boundary * (size_t)a->n_boundary);
}

/* Adds a scalar field "s" (smooth, non-polynomial) and a 3-vector "disp" to every patch. */
static void add_test_fields(sc_volume_model *m)
{
    sc_expr *e;
    assert_int_equal(sc_expr_parse("sin(2*x) + cos(y)*z + 0.5*u*v*w", &e, NULL), SC_OK);
    for (int p = 0; p < m->n_patches; ++p) {
        sc_nurbs_volume f, vec;
        sc_error err = {0};
        assert_int_equal(sc_field_fit_expr(&m->patches[p].geom, e, &f, &err), SC_OK);
        assert_int_equal(sc_volume_model_add_field(m, "s", p, &f, &err), SC_OK);
        int n[3] = {f.n[0], f.n[1], f.n[2]};
        assert_int_equal(sc_nurbs_volume_init(&vec, f.degree, n, 3), SC_OK);
        for (int d = 0; d < 3; ++d)
            memcpy(vec.knots[d], f.knots[d], sizeof(double) * (size_t)(n[d] + f.degree[d] + 1));
        size_t np = (size_t)n[0] * (size_t)n[1] * (size_t)n[2];
        memcpy(vec.weights, f.weights, sizeof(double) * np);
        for (size_t i = 0; i < np; ++i)
            for (int c = 0; c < 3; ++c)
                vec.ctrl[3 * i + (size_t)c] =
                    m->patches[p].geom.ctrl[3 * i + (size_t)c] * (c + 1) + f.ctrl[i];
        /* A name with every character XML attributes must escape. */
        assert_int_equal(sc_volume_model_add_field(m, "disp <\"&'> [mm]", p, &vec, &err), SC_OK);
        sc_nurbs_volume_free(&f), sc_nurbs_volume_free(&vec);
    }
    sc_expr_destroy(e);
}

/* read -> write -> read reproduces every double bit for bit (17 significant digits), ids,
 * interfaces and boundary, for the whole corpus and for a model with fields. */
static void test_gismo_roundtrip(void **state)
{
    (void)state;
    char **files;
    int n = sc_test_list_files("volumes", ".xml", &files);
    if (!n)
        print_message("SKIP: ../shared/data not found; only the committed sample is checked\n");
    char out[512];
    tmp_path(out, sizeof out, "rt.xml");
    for (int i = -1; i < n; ++i) { /* -1: the committed sample, available without data */
        sc_volume_model *a = load(i < 0 ? "samples/beam_stress.xml" : files[i]);
        if (i >= 0 && i % 4 == 0)
            add_test_fields(a);
        sc_error err = {0};
        assert_int_equal(sc_gismo_xml_write(out, a, &err), SC_OK);
        sc_volume_model *b = load(out);
        assert_same_model(a, b);
        sc_volume_model_destroy(a), sc_volume_model_destroy(b);
    }
    unlink(out);
    sc_test_free_list(files, n);
}

/* max(1, largest |control value|): fields are bounded by their control values (convex hull). */
static double field_scale(const sc_nurbs_volume *f)
{
    double s = 1.0;
    for (int i = 0; i < f->n[0] * f->n[1] * f->n[2] * f->dim; ++i)
        s = fmax(s, fabs(f->ctrl[i]));
    return s;
}

/* Writes m as VTU and reads it back; every Bézier cell of every patch must reproduce geometry and
 * fields at random points to 1e-12 relative to the model size (fields: to their control values) (extraction
 * and the writer's Euclidean/weight split each cost a few ulps; a wrong point order gives errors of order 1).
 */
static void check_vtu_roundtrip(const sc_volume_model *m, int binary, sc_rng *rng)
{
    char out[512];
    tmp_path(out, sizeof out, binary ? "rt_b.vtu" : "rt_a.vtu");
    sc_error err = {0};
    assert_int_equal(sc_vtu_write(out, m, &(sc_vtu_desc){.binary = binary}, &err), SC_OK);
    sc_volume_model *r = NULL;
    if (sc_vtu_read(out, &r, &err) != SC_OK) {
        char buf[1024];
        sc_error_format(&err, buf, sizeof buf);
        fail_msg("%s", buf);
    }
    assert_int_equal(r->n_patches, sc_volume_model_cell_count(m));
    double tol = 1e-12 * fmax(1.0, model_size(m));
    int cell = 0;
    for (int p = 0; p < m->n_patches; ++p) {
        sc_bezier_volume *cells;
        int count;
        assert_int_equal(sc_nurbs_volume_to_bezier(&m->patches[p].geom, &cells, &count), SC_OK);
        for (int c = 0; c < count; ++c, ++cell) {
            for (int s = 0; s < 4; ++s) {
                double t[3], uvw[3], a[SC_MAX_DIM], b[SC_MAX_DIM];
                for (int d = 0; d < 3; ++d) {
                    t[d] = sc_rng_uniform(rng);
                    uvw[d] = cells[c].lo[d] + t[d] * (cells[c].hi[d] - cells[c].lo[d]);
                }
                sc_nurbs_volume_eval(&m->patches[p].geom, uvw, a);
                sc_nurbs_volume_eval(&r->patches[cell].geom, t, b);
                for (int d = 0; d < 3; ++d)
                    sc_assert_near(a[d], b[d], tol);
                for (int f = 0; f < m->n_fields; ++f) {
                    if (m->fields[f].patch != p)
                        continue;
                    int rf = sc_volume_model_find_field(r, m->fields[f].name, cell);
                    assert_true(rf >= 0);
                    sc_nurbs_volume_eval(&m->fields[f].f, uvw, a);
                    sc_nurbs_volume_eval(&r->fields[rf].f, t, b);
                    for (int d = 0; d < m->fields[f].f.dim; ++d)
                        sc_assert_near(a[d], b[d], 1e-12 * field_scale(&m->fields[f].f));
                }
            }
            sc_bezier_volume_free(&cells[c]);
        }
        free(cells);
    }
    sc_volume_model_destroy(r);
    unlink(out);
}

static void test_vtu_roundtrip(void **state)
{
    (void)state;
    char **files;
    int n = sc_test_list_files("volumes", ".xml", &files);
    sc_rng rng = {20261213};
    /* The committed sample first (it has a field of its own), so the check runs without data. */
    sc_volume_model *sample = load("samples/beam_stress.xml");
    check_vtu_roundtrip(sample, 0, &rng);
    check_vtu_roundtrip(sample, 1, &rng);
    sc_volume_model_destroy(sample);
    if (!n)
        print_message("SKIP: ../shared/data not found; only the committed sample was checked\n");
    for (int i = 0; i < n; ++i) {
        sc_volume_model *m = load(files[i]);
        add_test_fields(m);
        print_message("VTU round trip %s (seed state %llu)\n", strrchr(files[i], '/') + 1,
                      (unsigned long long)rng.s);
        check_vtu_roundtrip(m, i % 2, &rng);
        sc_volume_model_destroy(m);
    }
    sc_test_free_list(files, n);
}

/* The VTK point order is a bijection onto 0..N-1 that lists corners, then edges, faces, body
 * (the counts of each group follow from the degrees). */
static void test_hex_order_bijection(void **state)
{
    (void)state;
    sc_rng rng = {77};
    for (int trial = 0; trial < 50; ++trial) {
        int deg[3] = {1 + (int)(sc_rng_next(&rng) % 5), 1 + (int)(sc_rng_next(&rng) % 5),
                      1 + (int)(sc_rng_next(&rng) % 5)};
        int n = (deg[0] + 1) * (deg[1] + 1) * (deg[2] + 1);
        int *seen = calloc((size_t)n, sizeof *seen);
        int edges_end = 8 + 4 * (deg[0] - 1 + deg[1] - 1 + deg[2] - 1);
        int faces_end = edges_end + 2 * ((deg[1] - 1) * (deg[2] - 1) + (deg[2] - 1) * (deg[0] - 1) +
                                         (deg[0] - 1) * (deg[1] - 1));
        for (int k = 0; k <= deg[2]; ++k)
            for (int j = 0; j <= deg[1]; ++j)
                for (int i = 0; i <= deg[0]; ++i) {
                    int idx = sc_vtu_bezier_hex_index(i, j, k, deg);
                    assert_true(idx >= 0 && idx < n);
                    assert_int_equal(seen[idx], 0);
                    seen[idx] = 1;
                    int bdy = (i == 0 || i == deg[0]) + (j == 0 || j == deg[1]) + (k == 0 || k == deg[2]);
                    if (bdy == 3)
                        assert_true(idx < 8);
                    else if (bdy == 2)
                        assert_true(idx >= 8 && idx < edges_end);
                    else if (bdy == 1)
                        assert_true(idx >= edges_end && idx < faces_end);
                    else
                        assert_true(idx >= faces_end);
                }
        free(seen);
    }
    /* Corners as in VTK_HEXAHEDRON: counter-clockwise at w = 0, then w = 1. */
    const int d2[3] = {2, 2, 2};
    assert_int_equal(sc_vtu_bezier_hex_index(0, 0, 0, d2), 0);
    assert_int_equal(sc_vtu_bezier_hex_index(2, 0, 0, d2), 1);
    assert_int_equal(sc_vtu_bezier_hex_index(2, 2, 0, d2), 2);
    assert_int_equal(sc_vtu_bezier_hex_index(0, 2, 0, d2), 3);
    assert_int_equal(sc_vtu_bezier_hex_index(0, 2, 2, d2), 7);
    assert_int_equal(sc_vtu_bezier_hex_index(1, 1, 1, d2), 26);
}

/* Values against the same formula written in C; precedence and associativity cases that a
 * wrong grammar gets wrong. */
static void test_expr_values(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        double value;
    } fixed[] = {{"-2^2", -4},
                 {"2^3^2", 512},
                 {"2^-1", 0.5},
                 {"1-2-3", -4},
                 {"8/2/2", 2},
                 {"-(1+2)*3", -9},
                 {"2*pi", 2 * SC_PI},
                 {"max(1, min(5, 3))", 3},
                 {"pow(2, 10)", 1024},
                 {"atan2(1, 1)", SC_PI / 4},
                 {"abs(-3) + sqrt(16)", 7},
                 {"1.5e2 + .5", 150.5},
                 {"+3 - -2", 5},
                 {"exp(log(7))", 7}};
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; ++i) {
        sc_expr *e;
        sc_error err = {0};
        assert_int_equal(sc_expr_parse(fixed[i].text, &e, &err), SC_OK);
        double vars[SC_EXPR_NVARS] = {0};
        sc_assert_near(sc_expr_eval(e, vars), fixed[i].value, 1e-13 * fmax(1, fabs(fixed[i].value)));
        sc_expr_destroy(e);
    }
    sc_expr *e;
    assert_int_equal(sc_expr_parse("sin(x)*cos(y) + tan(z/4) - exp(-u)*v^2 / (1 + w*w)", &e, NULL), SC_OK);
    assert_true(sc_expr_uses_position(e));
    sc_rng rng = {4242};
    for (int k = 0; k < 200; ++k) {
        double v[SC_EXPR_NVARS];
        for (int i = 0; i < SC_EXPR_NVARS; ++i)
            v[i] = sc_rng_range(&rng, -2, 2);
        double ref = sin(v[0]) * cos(v[1]) + tan(v[2] / 4) - exp(-v[3]) * v[4] * v[4] / (1 + v[5] * v[5]);
        sc_assert_near(sc_expr_eval(e, v), ref, 1e-14 * fmax(1, fabs(ref)));
    }
    sc_expr_destroy(e);
    assert_int_equal(sc_expr_parse("u*v + w", &e, NULL), SC_OK);
    assert_false(sc_expr_uses_position(e));
    sc_expr_destroy(e);
}

/* Bad syntax is reported with the 1-based column of the offending character. */
static void test_expr_errors(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        int column;
        const char *phrase;
    } bad[] = {
        {"1 +", 4, "ends too early"},  {"sin(1", 6, "expected ')'"},        {"foo(2)", 1, "unknown name"},
        {"(1))", 4, "unbalanced"},     {"2 ** 3", 4, "expected a number"},  {"1e+", 2, "exponent"},
        {"max(1)", 6, "expected ','"}, {"x y", 3, "expected an operator"},  {"", 1, "ends too early"},
        {"sin 1", 5, "expected '('"},  {"3 # 4", 3, "expected an operator"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        sc_expr *e = (sc_expr *)1;
        sc_error err = {0};
        assert_int_equal(sc_expr_parse(bad[i].text, &e, &err), SC_ERR_PARSE);
        assert_null(e);
        if (err.entity != bad[i].column || !strstr(err.message, bad[i].phrase))
            fail_msg("'%s': got column %d '%s', expected column %d '%s'", bad[i].text, err.entity,
                     err.message, bad[i].column, bad[i].phrase);
    }
    char deep[400];
    memset(deep, '(', 300);
    strcpy(deep + 300, "1");
    sc_expr *e;
    sc_error err = {0};
    assert_int_equal(sc_expr_parse(deep, &e, &err), SC_ERR_PARSE);
    assert_non_null(strstr(err.message, "nested too deeply"));
}

/* The fitted field equals the expression at every Greville point (the interpolation conditions)
 * on rational and non-rational patches; the residual is round-off of the n x n solves. */
static void test_fit_greville_exact(void **state)
{
    (void)state;
    const char *dir = sc_test_data_dir();
    if (!dir)
        sc_test_skip_no_data();
    const char *names[] = {"camembert.xml", "tensorBSpline.xml", "twisted_pipe.xml", "igloo.xml"};
    sc_expr *e;
    assert_int_equal(sc_expr_parse("sin(3*x)*exp(y) + z^2 + u - v*w", &e, NULL), SC_OK);
    for (size_t f = 0; f < sizeof names / sizeof names[0]; ++f) {
        sc_volume_model *m = load_corpus(names[f]);
        const sc_nurbs_volume *g = &m->patches[0].geom;
        sc_nurbs_volume fld;
        sc_error err = {0};
        assert_int_equal(sc_field_fit_expr(g, e, &fld, &err), SC_OK);
        assert_int_equal(sc_volume_basis_match(g, &fld, &err), SC_OK);
        double worst = 0;
        for (int k = 0; k < g->n[2]; ++k)
            for (int j = 0; j < g->n[1]; ++j)
                for (int i = 0; i < g->n[0]; ++i) {
                    double uvw[3] = {sc_field_greville(g, 0, i), sc_field_greville(g, 1, j),
                                     sc_field_greville(g, 2, k)};
                    double xyz[3], val;
                    sc_nurbs_volume_eval(g, uvw, xyz);
                    sc_nurbs_volume_eval(&fld, uvw, &val);
                    double vars[SC_EXPR_NVARS] = {xyz[0], xyz[1], xyz[2], uvw[0], uvw[1], uvw[2]};
                    worst = fmax(worst, fabs(val - sc_expr_eval(e, vars)));
                }
        print_message("%s: max |field - f| at Greville points = %.3g\n", names[f], worst);
        assert_true(worst < 1e-11);
        sc_nurbs_volume_free(&fld);
        sc_volume_model_destroy(m);
    }
    sc_expr_destroy(e);
}

/* A polynomial of degree <= the basis degree in each parameter lies in the spline space, so the
 * interpolant reproduces it everywhere (random points, 1e-10); one degree more must not be
 * reproduced, which shows the check can fail. */
static void test_fit_polynomial(void **state)
{
    (void)state;
    sc_volume_model *m = load_corpus("tensorBSpline.xml");
    const sc_nurbs_volume *g = &m->patches[0].geom;
    assert_false(m->patches[0].rational);
    char text[256];
    snprintf(text, sizeof text, "1 + 2*u^%d - 3*u*v^%d*w + 0.5*w^%d - v", g->degree[0], g->degree[1],
             g->degree[2]);
    sc_expr *good, *over;
    assert_int_equal(sc_expr_parse(text, &good, NULL), SC_OK);
    snprintf(text, sizeof text, "u^%d", g->degree[0] + 1);
    assert_int_equal(sc_expr_parse(text, &over, NULL), SC_OK);
    sc_nurbs_volume fg, fo;
    assert_int_equal(sc_field_fit_expr(g, good, &fg, NULL), SC_OK);
    assert_int_equal(sc_field_fit_expr(g, over, &fo, NULL), SC_OK);
    sc_rng rng = {99};
    double worst_good = 0, worst_over = 0;
    for (int s = 0; s < 2000; ++s) {
        double uvw[3], a, b;
        for (int d = 0; d < 3; ++d)
            uvw[d] = sc_rng_range(&rng, g->knots[d][g->degree[d]], g->knots[d][g->n[d]]);
        double vars[SC_EXPR_NVARS] = {0, 0, 0, uvw[0], uvw[1], uvw[2]};
        sc_nurbs_volume_eval(&fg, uvw, &a);
        sc_nurbs_volume_eval(&fo, uvw, &b);
        worst_good = fmax(worst_good, fabs(a - sc_expr_eval(good, vars)));
        worst_over = fmax(worst_over, fabs(b - sc_expr_eval(over, vars)));
    }
    print_message("polynomial reproduction error %.3g (degree+1: %.3g)\n", worst_good, worst_over);
    assert_true(worst_good < 1e-10);
    assert_true(worst_over > 1e-8);
    sc_nurbs_volume_free(&fg), sc_nurbs_volume_free(&fo);
    sc_expr_destroy(good), sc_expr_destroy(over);
    sc_volume_model_destroy(m);
}

/* Component and magnitude reductions of a vector field, against the control values. */
static void test_field_reduce(void **state)
{
    (void)state;
    int deg[3] = {1, 1, 1}, n[3] = {2, 2, 2};
    sc_nurbs_volume v, s;
    assert_int_equal(sc_nurbs_volume_init(&v, deg, n, 2), SC_OK);
    for (int i = 0; i < 8; ++i)
        v.ctrl[2 * i] = 3.0 * i, v.ctrl[2 * i + 1] = 4.0 * i;
    assert_int_equal(sc_volume_field_reduce(&v, 1, &s, NULL), SC_OK);
    for (int i = 0; i < 8; ++i)
        sc_assert_near(s.ctrl[i], 4.0 * i, 0);
    sc_nurbs_volume_free(&s);
    assert_int_equal(sc_volume_field_reduce(&v, SC_VOLUME_REDUCE_MAGNITUDE, &s, NULL), SC_OK);
    for (int i = 0; i < 8; ++i)
        sc_assert_near(s.ctrl[i], 5.0 * i, 1e-14 * i);
    sc_nurbs_volume_free(&s);
    assert_int_equal(sc_volume_field_reduce(&v, 2, &s, NULL), SC_ERR_INVALID);
    sc_nurbs_volume_free(&v);
}

static const char cube_xml[] =
    "<?xml version=\"1.0\"?>\n"
    "<xml>\n"
    " <Geometry type=\"TensorBSpline3\" id=\"7\">\n"
    "  <Basis type=\"TensorBSplineBasis3\">\n"
    "   <Basis type=\"BSplineBasis\" index=\"0\"><KnotVector degree=\"1\">0 0 1 1</KnotVector></Basis>\n"
    "   <Basis type=\"BSplineBasis\" index=\"1\"><KnotVector degree=\"1\">0 0 1 1</KnotVector></Basis>\n"
    "   <Basis type=\"BSplineBasis\" index=\"2\"><KnotVector degree=\"1\">0 0 1 1</KnotVector></Basis>\n"
    "  </Basis>\n"
    "  <coefs geoDim=\"3\">0 0 0 1 0 0 0 1 0 1 1 0\n"
    "0 0 1 1 0 1 0 1 1 1 1 1</coefs>\n"
    " </Geometry>\n"
    "%s"
    "</xml>\n";

/* Reads cube_xml with `edit` applied (replace `from` by `to`, and add `extra` before </xml>) and
 * expects failure with file name, line, and all phrases in the message. */
static void expect_xml_error(const char *from, const char *to, const char *extra, int line, const char *p1,
                             const char *p2)
{
    char text[4096], edited[4096];
    snprintf(text, sizeof text, cube_xml, extra ? extra : "");
    const char *at = from ? strstr(text, from) : NULL;
    if (from)
        assert_non_null(at);
    if (at)
        snprintf(edited, sizeof edited, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    else
        snprintf(edited, sizeof edited, "%s", text);
    sc_volume_model *m = (sc_volume_model *)1;
    sc_error err = {0};
    assert_int_not_equal(sc_gismo_xml_read_memory(edited, strlen(edited), "bad.xml", &m, &err), SC_OK);
    assert_null(m);
    char buf[1024];
    sc_error_format(&err, buf, sizeof buf);
    print_message("  rejected: %s\n", buf);
    assert_string_equal(err.file, "bad.xml");
    if (line)
        assert_int_equal(err.line, line);
    assert_non_null(strstr(err.message, p1));
    if (p2)
        assert_non_null(strstr(err.message, p2));
}

static const char field_ok[] =
    " <Geometry type=\"TensorBSpline3\" id=\"8\" field=\"T\" patch=\"7\">\n"
    "  <Basis type=\"TensorBSplineBasis3\">\n"
    "   <Basis type=\"BSplineBasis\" index=\"0\"><KnotVector degree=\"1\">0 0 1 1</KnotVector></Basis>\n"
    "   <Basis type=\"BSplineBasis\" index=\"1\"><KnotVector degree=\"1\">0 0 1 1</KnotVector></Basis>\n"
    "   <Basis type=\"BSplineBasis\" index=\"2\"><KnotVector degree=\"1\">0 0 1 1</KnotVector></Basis>\n"
    "  </Basis>\n"
    "  <coefs geoDim=\"1\">1 2 3 4 5 6 7 8</coefs>\n"
    " </Geometry>\n";

static void test_malformed_xml(void **state)
{
    (void)state;
    /* The unmodified text and the field are fine (so each failure below is due to its edit). */
    char text[4096];
    snprintf(text, sizeof text, cube_xml, field_ok);
    sc_volume_model *m;
    sc_error err = {0};
    assert_int_equal(sc_gismo_xml_read_memory(text, strlen(text), "ok.xml", &m, &err), SC_OK);
    assert_int_equal(m->n_fields, 1);
    sc_volume_model_destroy(m);

    expect_xml_error("</xml>", "", NULL, 0, "XML", NULL); /* truncated */
    expect_xml_error(" 1 1 1</coefs>", " 1 1</coefs>", NULL, 9, "patch id 7", "coefs has 23 values");
    expect_xml_error("0 1 1 1 1 1</coefs>", "0 1 nan 1 1 1</coefs>", NULL, 10, "patch id 7",
                     "value 20 (control point 6, component 2) is not finite");
    expect_xml_error("0 1 1 1 1 1</coefs>", "0 1 x1 1 1 1</coefs>", NULL, 10, "patch id 7",
                     "'x1' is not a number");
    expect_xml_error(
        "degree=\"1\">0 0 1 1</KnotVector></Basis>\n   <Basis type=\"BSplineBasis\" index=\"1\">",
        "degree=\"1\">0 1 0 1</KnotVector></Basis>\n   <Basis type=\"BSplineBasis\" index=\"1\">", NULL, 3,
        "patch id 7", "knots decrease");
    expect_xml_error("TensorBSpline3\" id=\"7\"", "TensorBSpline2\" id=\"7\"", NULL, 2,
                     "no trivariate geometry", "skipped <Geometry type=\"TensorBSpline2\">");
    /* Field whose knot vector differs from its patch: names patch, field and the knot. */
    char bad_field[2048];
    snprintf(bad_field, sizeof bad_field, "%s", field_ok);
    char *k = strstr(bad_field, "index=\"1\"><KnotVector degree=\"1\">0 0 1 1");
    memcpy(strstr(k, "0 0 1 1"), "0 0 2 2", 7);
    expect_xml_error(NULL, NULL, bad_field, 12, "patch 0 (id 7), field 'T'", "v knot 2 is 2");
    /* Field with the wrong number of coefficients, and on a patch that does not exist. */
    snprintf(bad_field, sizeof bad_field, "%s", field_ok);
    memcpy(strstr(bad_field, "7 8</coefs>"), "7  </coefs>", 11);
    expect_xml_error(NULL, NULL, bad_field, 18, "patch id 7, field 'T'", "coefs has 7 values");
    snprintf(bad_field, sizeof bad_field, "%s", field_ok);
    memcpy(strstr(bad_field, "patch=\"7\""), "patch=\"9\"", 9);
    expect_xml_error(NULL, NULL, bad_field, 12, "no patch with id 9", NULL);
    /* Topology naming a missing patch / a bad side. */
    expect_xml_error(NULL, NULL,
                     " <MultiPatch parDim=\"3\"><patches type=\"id_range\">7 7</patches>\n<boundary>7 "
                     "9</boundary>\n</MultiPatch>\n",
                     13, "boundary", "side 9");
    expect_xml_error(NULL, NULL,
                     " <MultiPatch parDim=\"3\">\n<interfaces>7 1 5 2 1 1\n</interfaces></MultiPatch>\n", 13,
                     "interfaces", "no patch with id 5");
}

static void write_text(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, n, f), n);
    fclose(f);
}

/* Writes the cube with field T as VTU, applies an edit, expects a clear error. */
static void expect_vtu_error(const char *good, const char *from, const char *to, size_t truncate,
                             const char *phrase)
{
    char path[512];
    tmp_path(path, sizeof path, "bad.vtu");
    size_t n = strlen(good);
    char *text = malloc(n + 64);
    if (from) {
        const char *at = strstr(good, from);
        assert_non_null(at);
        snprintf(text, n + 64, "%.*s%s%s", (int)(at - good), good, to, at + strlen(from));
    } else {
        snprintf(text, n + 64, "%s", good);
    }
    write_text(path, text, truncate ? truncate : strlen(text));
    free(text);
    sc_volume_model *m = (sc_volume_model *)1;
    sc_error err = {0};
    assert_int_not_equal(sc_vtu_read(path, &m, &err), SC_OK);
    assert_null(m);
    char buf[1024];
    sc_error_format(&err, buf, sizeof buf);
    print_message("  rejected: %s\n", buf);
    assert_string_equal(err.file, path);
    if (!strstr(err.message, phrase))
        fail_msg("message '%s' lacks '%s'", err.message, phrase);
    unlink(path);
}

static void test_malformed_vtu(void **state)
{
    (void)state;
    char text[4096];
    snprintf(text, sizeof text, cube_xml, field_ok);
    sc_volume_model *m;
    assert_int_equal(sc_gismo_xml_read_memory(text, strlen(text), "ok.xml", &m, NULL), SC_OK);
    char path[512];
    tmp_path(path, sizeof path, "good.vtu");
    assert_int_equal(sc_vtu_write(path, m, NULL, NULL), SC_OK);
    sc_volume_model_destroy(m);
    size_t n;
    char *good = slurp(path, &n);
    unlink(path);
    expect_vtu_error(good, NULL, NULL, n / 2, "XML");
    expect_vtu_error(good, "NumberOfPoints=\"8\"", "NumberOfPoints=\"9\"", 0, "values, expected");
    expect_vtu_error(good, "\n1 0 0\n", "\nnan 0 0\n", 0, "cell 0: control point 1 (point 1) is not finite");
    expect_vtu_error(good, "0 1 2 3 4 5 6 7", "0 1 2 3 4 5 6 17", 0,
                     "cell 0: point 7 refers to point index 17");
    expect_vtu_error(good, "HigherOrderDegrees\" NumberOfComponents=\"3\" format=\"ascii\">\n1 1 1",
                     "HigherOrderDegrees\" NumberOfComponents=\"3\" format=\"ascii\">\n1 2 1", 0,
                     "cell 0: 8 points in connectivity, degrees 1 2 1 need 12");
    expect_vtu_error(good, "format=\"ascii\">\n79", "format=\"ascii\">\n10", 0, "cell 0 has VTK type 10");
    expect_vtu_error(good, "Name=\"T\" NumberOfComponents=\"1\" format=\"ascii\">\n1 2",
                     "Name=\"T\" NumberOfComponents=\"1\" format=\"ascii\">\nnan 2", 0,
                     "cell 0, field 'T': 1 of 8 values are NaN");
    free(good);
}

/* Files older than VTK XML version 2.2 store the vertical edges at corners 2 and 3 swapped (VTK
 * 9.1 renumbered them); reading one must give those two edges' control points exchanged and
 * nothing else changed. */
static void test_vtu_legacy_edges(void **state)
{
    (void)state;
    const int deg[3] = {1, 1, 2}, n[3] = {2, 2, 3};
    sc_nurbs_volume v;
    assert_int_equal(sc_nurbs_volume_init(&v, deg, n, 3), SC_OK);
    for (int d = 0; d < 3; ++d)
        for (int i = 0; i < n[d] + deg[d] + 1; ++i)
            v.knots[d][i] = i < n[d] ? 0.0 : 1.0;
    for (int t = 0; t < 12; ++t)
        v.ctrl[3 * t] = t % 2, v.ctrl[3 * t + 1] = (t / 2) % 2, v.ctrl[3 * t + 2] = t / 4 + 0.01 * t;
    sc_volume_model *m, *a, *b;
    assert_int_equal(sc_volume_model_create(&m, NULL), SC_OK);
    assert_int_equal(sc_volume_model_add_patch(m, &v, 0, 0, NULL, NULL), SC_OK);
    sc_nurbs_volume_free(&v);
    char path[512];
    tmp_path(path, sizeof path, "legacy.vtu");
    assert_int_equal(sc_vtu_write(path, m, NULL, NULL), SC_OK);
    assert_int_equal(sc_vtu_read(path, &a, NULL), SC_OK);
    size_t len;
    char *text = slurp(path, &len);
    char *ver = strstr(text, "version=\"2.2\"");
    assert_non_null(ver);
    memcpy(ver, "version=\"1.0\"", 13);
    write_text(path, text, len);
    free(text);
    assert_int_equal(sc_vtu_read(path, &b, NULL), SC_OK);
    unlink(path);
    const double *pa = a->patches[0].geom.ctrl, *pb = b->patches[0].geom.ctrl;
    for (int t = 0; t < 12; ++t) {
        int swapped = t == 7 ? 6 : (t == 6 ? 7 : t); /* (i,j,k) = (1,1,1) <-> (0,1,1) */
        for (int d = 0; d < 3; ++d)
            sc_assert_near(pb[3 * t + d], pa[3 * swapped + d], 0);
    }
    sc_volume_model_destroy(m), sc_volume_model_destroy(a), sc_volume_model_destroy(b);
}

/* The committed sample samples/beam_stress.xml: two patches glued by one interface, the field on
 * both, equal to its defining expression at every Greville point, and continuous across the
 * interface (both sides interpolate the same face data on the same v,w basis). */
static void test_sample_beam(void **state)
{
    (void)state;
    sc_volume_model *m = load("samples/beam_stress.xml");
    assert_int_equal(m->n_patches, 2);
    assert_int_equal(m->n_interfaces, 1);
    assert_int_equal(m->n_boundary, 10);
    int f0 = sc_volume_model_find_field(m, "von_mises", 0),
        f1 = sc_volume_model_find_field(m, "von_mises", 1);
    assert_true(f0 >= 0 && f1 >= 0);
    sc_expr *e;
    assert_int_equal(sc_expr_parse("sqrt((12*(6.5-x)*(v-0.5))^2 + 3*(1.5*(1-4*(v-0.5)^2))^2)", &e, NULL),
                     SC_OK);
    for (int p = 0; p < 2; ++p) {
        const sc_nurbs_volume *g = &m->patches[p].geom;
        const sc_nurbs_volume *f = &m->fields[p == 0 ? f0 : f1].f;
        for (int k = 0; k < g->n[2]; ++k)
            for (int j = 0; j < g->n[1]; ++j)
                for (int i = 0; i < g->n[0]; ++i) {
                    double uvw[3] = {sc_field_greville(g, 0, i), sc_field_greville(g, 1, j),
                                     sc_field_greville(g, 2, k)};
                    double xyz[3], val;
                    sc_nurbs_volume_eval(g, uvw, xyz);
                    sc_nurbs_volume_eval(f, uvw, &val);
                    double vars[SC_EXPR_NVARS] = {xyz[0], xyz[1], xyz[2], uvw[0], uvw[1], uvw[2]};
                    sc_assert_near(val, sc_expr_eval(e, vars), 1e-12 * 40);
                }
    }
    sc_rng rng = {5150};
    for (int s = 0; s < 200; ++s) {
        double a[3] = {1.0, sc_rng_uniform(&rng), sc_rng_uniform(&rng)}, b[3] = {0.0, a[1], a[2]};
        double pa[3], pb[3], va, vb;
        sc_nurbs_volume_eval(&m->patches[0].geom, a, pa);
        sc_nurbs_volume_eval(&m->patches[1].geom, b, pb);
        for (int d = 0; d < 3; ++d)
            sc_assert_near(pa[d], pb[d], 1e-14);
        sc_nurbs_volume_eval(&m->fields[f0].f, a, &va);
        sc_nurbs_volume_eval(&m->fields[f1].f, b, &vb);
        sc_assert_near(va, vb, 1e-12 * 40);
    }
    sc_expr_destroy(e);
    sc_volume_model_destroy(m);
}

/* Random damage (truncation, byte substitution, deleted runs) to real XML and to written VTU
 * files never crashes, hangs or leaks (ASan runs this too): the reader either succeeds with a
 * model that validates or fails with a message. Seeded; the seed is printed on failure. */
static void mutate(char *buf, size_t *len, sc_rng *rng)
{
    static const char junk[] = "09-.<>\"=e n/\n";
    size_t pos = (size_t)(sc_rng_next(rng) % (*len ? *len : 1));
    switch (sc_rng_next(rng) % 3) {
    case 0: *len = pos; break;
    case 1: buf[pos] = junk[sc_rng_next(rng) % (sizeof junk - 1)]; break;
    default: {
        size_t run = 1 + (size_t)(sc_rng_next(rng) % 40);
        if (pos + run > *len)
            run = *len - pos;
        memmove(buf + pos, buf + pos + run, *len - pos - run);
        *len -= run;
    }
    }
    buf[*len] = '\0';
}

static void check_outcome(sc_status st, sc_volume_model *m, const sc_error *err, uint64_t seed)
{
    if (st == SC_OK) {
        if (!m)
            fail_msg("seed %llu: success without a model", (unsigned long long)seed);
        sc_error verr = {0};
        if (sc_volume_model_validate(m, &verr) != SC_OK)
            fail_msg("seed %llu: accepted an invalid model: %s", (unsigned long long)seed, verr.message);
        sc_volume_model_destroy(m);
    } else {
        if (m || !err->message[0])
            fail_msg("seed %llu: failure without a message", (unsigned long long)seed);
    }
}

static void test_mutations(void **state)
{
    (void)state;
    const char *dir = sc_test_data_dir();
    if (!dir)
        sc_test_skip_no_data();
    const char *names[] = {"cube.xml", "camembert.xml", "lshape3d_u2p.xml", "four_cubes_bspline.xml"};
    for (size_t f = 0; f < sizeof names / sizeof names[0]; ++f) {
        char path[1200];
        snprintf(path, sizeof path, "%s/volumes/%s", dir, names[f]);
        size_t n;
        char *orig = slurp(path, &n), *buf = malloc(n + 1);
        for (int t = 0; t < 150; ++t) {
            uint64_t seed = 1000 * f + (uint64_t)t + 1;
            sc_rng rng = {seed};
            memcpy(buf, orig, n + 1);
            size_t len = n;
            for (int k = 0; k < 1 + t % 3; ++k)
                mutate(buf, &len, &rng);
            sc_volume_model *m = NULL;
            sc_error err = {0};
            sc_status st = sc_gismo_xml_read_memory(buf, len, names[f], &m, &err);
            check_outcome(st, m, &err, seed);
        }
        free(orig), free(buf);
    }
    char text[4096], path[512];
    snprintf(text, sizeof text, cube_xml, field_ok);
    sc_volume_model *m;
    assert_int_equal(sc_gismo_xml_read_memory(text, strlen(text), "ok.xml", &m, NULL), SC_OK);
    tmp_path(path, sizeof path, "mut.vtu");
    for (int binary = 0; binary <= 1; ++binary) {
        assert_int_equal(sc_vtu_write(path, m, &(sc_vtu_desc){.binary = binary}, NULL), SC_OK);
        size_t n;
        char *orig = slurp(path, &n), *buf = malloc(n + 1);
        for (int t = 0; t < 150; ++t) {
            uint64_t seed = 90000 + 1000 * (uint64_t)binary + (uint64_t)t;
            sc_rng rng = {seed};
            memcpy(buf, orig, n + 1);
            size_t len = n;
            for (int k = 0; k < 1 + t % 3; ++k)
                mutate(buf, &len, &rng);
            write_text(path, buf, len);
            sc_volume_model *r = NULL;
            sc_error err = {0};
            sc_status st = sc_vtu_read(path, &r, &err);
            check_outcome(st, r, &err, seed);
        }
        free(orig), free(buf);
    }
    unlink(path);
    sc_volume_model_destroy(m);
}

/* Base64 against RFC 4648's test vectors, random round trips of every length 0..64, the
 * piecewise decoding of separately padded streams (VTK's header + data), and bad input. */
static void test_base64(void **state)
{
    (void)state;
    static const char *plain[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
    static const char *coded[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
    char enc[128];
    unsigned char dec[128];
    for (int i = 0; i < 7; ++i) {
        size_t n = strlen(plain[i]);
        assert_int_equal(sc_base64_encoded_size(n), strlen(coded[i]));
        sc_base64_encode((const unsigned char *)plain[i], n, enc);
        assert_memory_equal(enc, coded[i], strlen(coded[i]));
        assert_int_equal(sc_base64_decode(coded[i], strlen(coded[i]), dec, NULL), (long)n);
        assert_memory_equal(dec, plain[i], n);
    }
    sc_rng rng = {64};
    for (size_t n = 0; n <= 64; ++n) {
        unsigned char raw[64];
        for (size_t i = 0; i < n; ++i)
            raw[i] = (unsigned char)sc_rng_next(&rng);
        sc_base64_encode(raw, n, enc);
        assert_int_equal(sc_base64_decode(enc, sc_base64_encoded_size(n), dec, NULL), (long)n);
        assert_memory_equal(dec, raw, n);
    }
    size_t used = 0;
    assert_int_equal(sc_base64_decode("Zg==Zm9v", 8, dec, &used), 1);
    assert_int_equal(used, 4);
    assert_int_equal(sc_base64_decode("Zg==Zm9v" + used, 8 - used, dec, NULL), 3);
    assert_int_equal(sc_base64_decode("Zm9", 3, dec, NULL), -1);
    assert_int_equal(sc_base64_decode("Z===", 4, dec, NULL), -1);
    assert_int_equal(sc_base64_decode("Zm*v", 4, dec, NULL), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_corpus_import),       cmocka_unit_test(test_known_geometry),
        cmocka_unit_test(test_gismo_roundtrip),     cmocka_unit_test(test_vtu_roundtrip),
        cmocka_unit_test(test_hex_order_bijection), cmocka_unit_test(test_expr_values),
        cmocka_unit_test(test_expr_errors),         cmocka_unit_test(test_fit_greville_exact),
        cmocka_unit_test(test_fit_polynomial),      cmocka_unit_test(test_field_reduce),
        cmocka_unit_test(test_malformed_xml),       cmocka_unit_test(test_malformed_vtu),
        cmocka_unit_test(test_vtu_legacy_edges),    cmocka_unit_test(test_sample_beam),
        cmocka_unit_test(test_mutations),           cmocka_unit_test(test_base64),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
