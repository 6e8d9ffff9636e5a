/* VTK's own reader (Python bindings) loads the VTU files Splinecast writes: cell count, cell type
 * 79, point count, and — the independent check of the Bézier point order and of the rational
 * weights — VTK's evaluation of each cell at interior parametric points equals Splinecast's NURBS
 * evaluation of the source patch and field there. Skipped with a message when no python3 with
 * `import vtk` is found. */
#include "support/test_util.h"

#include "io/gismo_xml.h"
#include "io/vtu.h"
#include "math/bezier.h"
#include "model/volume.h"
#include "volume/field_fit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Debian installs the bindings for /usr/bin/python3, which need not be the first python3. */
static const char *find_python(void)
{
    static const char *candidates[] = {"python3", "/usr/bin/python3"};
    for (size_t i = 0; i < sizeof candidates / sizeof candidates[0]; ++i) {
        char cmd[256];
        snprintf(cmd, sizeof cmd, "%s -c \"import vtk\" >/dev/null 2>&1", candidates[i]);
        if (system(cmd) == 0)
            return candidates[i];
    }
    return NULL;
}

static const char script[] =
    "import sys, vtk\n"
    "r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()\n"
    "g = r.GetOutput()\n"
    "types = sorted(set(g.GetCellType(i) for i in range(g.GetNumberOfCells())))\n"
    "print('grid', g.GetNumberOfCells(), g.GetNumberOfPoints(), len(types), types[0] if types else -1)\n"
    "pc = [(0.21, 0.67, 0.38), (0.9, 0.1, 0.55), (0.5, 0.5, 0.5)]\n"
    "s = g.GetPointData().GetArray('s')\n"
    "for i in range(g.GetNumberOfCells()):\n"
    "    c = g.GetCell(i)\n"
    "    for p in pc:\n"
    "        x = [0.0, 0.0, 0.0]; w = [0.0] * c.GetNumberOfPoints(); sid = vtk.reference(0)\n"
    "        c.EvaluateLocation(sid, list(p), x, w)\n"
    "        f = sum(w[k] * s.GetValue(c.GetPointId(k)) for k in range(len(w)))\n"
    "        print('%.17g %.17g %.17g %.17g' % (x[0], x[1], x[2], f))\n";
static const double pcoords[3][3] = {{0.21, 0.67, 0.38}, {0.9, 0.1, 0.55}, {0.5, 0.5, 0.5}};

/* A patch with three different degrees, interior knots, non-trivial weights: every group of the
 * VTK point order (corners, edges, faces, body) is populated and distinguishable. */
static void add_synthetic_patch(sc_volume_model *m)
{
    const int deg[3] = {2, 3, 4}, n[3] = {4, 5, 5};
    sc_nurbs_volume v;
    assert_int_equal(sc_nurbs_volume_init(&v, deg, n, 3), SC_OK);
    for (int d = 0; d < 3; ++d) {
        int nk = n[d] + deg[d] + 1;
        for (int i = 0; i < nk; ++i)
            v.knots[d][i] = i <= deg[d] ? 0.0 : (i >= n[d] ? 1.0 : (double)(i - deg[d]) / (n[d] - deg[d]));
    }
    sc_rng rng = {31337};
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                size_t t = ((size_t)k * (size_t)n[1] + (size_t)j) * (size_t)n[0] + (size_t)i;
                v.ctrl[3 * t] = i + 0.2 * sc_rng_uniform(&rng);
                v.ctrl[3 * t + 1] = j + 0.3 * k + 0.2 * sc_rng_uniform(&rng);
                v.ctrl[3 * t + 2] = k + 0.1 * i * j;
                v.weights[t] = sc_rng_range(&rng, 0.5, 2.0);
            }
    assert_int_equal(sc_volume_model_add_patch(m, &v, 100, 1, NULL, NULL), SC_OK);
    sc_nurbs_volume_free(&v);
}

static void check_file(const char *python, const char *vtu, const sc_volume_model *m)
{
    char spath[512], cmd[1400];
    snprintf(spath, sizeof spath, "%s.py", vtu);
    FILE *f = fopen(spath, "w");
    assert_non_null(f);
    fputs(script, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s %s", python, spath, vtu);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    long cells = 0, points = 0, ntypes = 0, type = 0;
    assert_int_equal(fscanf(p, " grid %ld %ld %ld %ld", &cells, &points, &ntypes, &type), 4);
    long want_points = 0;
    for (int q = 0; q < m->n_patches; ++q) {
        const sc_nurbs_volume *g = &m->patches[q].geom;
        want_points += (long)sc_volume_span_count(g, 0) * sc_volume_span_count(g, 1) *
                       sc_volume_span_count(g, 2) * (g->degree[0] + 1) * (g->degree[1] + 1) *
                       (g->degree[2] + 1);
    }
    print_message("%s: VTK reads %ld cells, %ld points, cell type %ld\n", vtu, cells, points, type);
    assert_int_equal(cells, sc_volume_model_cell_count(m));
    assert_int_equal(points, want_points);
    assert_int_equal(ntypes, 1);
    assert_int_equal(type, SC_VTK_BEZIER_HEXAHEDRON);
    double worst = 0, worst_f = 0;
    for (int q = 0; q < m->n_patches; ++q) {
        sc_bezier_volume *bz;
        int count;
        assert_int_equal(sc_nurbs_volume_to_bezier(&m->patches[q].geom, &bz, &count), SC_OK);
        int fi = sc_volume_model_find_field(m, "s", q);
        assert_true(fi >= 0);
        for (int c = 0; c < count; ++c) {
            for (int s = 0; s < 3; ++s) {
                double x[4], uvw[3], ref[3], fref;
                assert_int_equal(fscanf(p, "%lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3]), 4);
                for (int d = 0; d < 3; ++d)
                    uvw[d] = bz[c].lo[d] + pcoords[s][d] * (bz[c].hi[d] - bz[c].lo[d]);
                sc_nurbs_volume_eval(&m->patches[q].geom, uvw, ref);
                sc_nurbs_volume_eval(&m->fields[fi].f, uvw, &fref);
                for (int d = 0; d < 3; ++d)
                    worst = fmax(worst, fabs(ref[d] - x[d]));
                worst_f = fmax(worst_f, fabs(fref - x[3]));
            }
            sc_bezier_volume_free(&bz[c]);
        }
        free(bz);
    }
    pclose(p);
    unlink(spath);
    print_message("  max |VTK - Splinecast|: position %.3g, field %.3g\n", worst, worst_f);
    /* Both sides evaluate the same rational polynomials in double precision on coordinates of
     * size <= 10: a permuted point order or ignored weights shows up as errors of order 0.1-1. */
    assert_true(worst < 1e-9);
    assert_true(worst_f < 1e-9);
}

static void test_vtk_reads_vtu(void **state)
{
    (void)state;
    const char *python = find_python();
    if (!python) {
        print_message(
            "SKIP: no python3 with the vtk module (Debian: python3-vtk9); VTK reader check skipped\n");
        skip();
    }
    sc_volume_model *m;
    assert_int_equal(sc_volume_model_create(&m, NULL), SC_OK);
    add_synthetic_patch(m);
    const char *dir = sc_test_data_dir();
    const char *corpus[] = {"camembert.xml", "tensorBSpline.xml"};
    for (size_t i = 0; dir && i < sizeof corpus / sizeof corpus[0]; ++i) {
        char path[1200];
        snprintf(path, sizeof path, "%s/volumes/%s", dir, corpus[i]);
        sc_volume_model *c;
        assert_int_equal(sc_gismo_xml_read(path, &c, NULL), SC_OK);
        assert_int_equal(
            sc_volume_model_add_patch(m, &c->patches[0].geom, (int)i, c->patches[0].rational, NULL, NULL),
            SC_OK);
        sc_volume_model_destroy(c);
    }
    sc_expr *e;
    assert_int_equal(sc_expr_parse("sin(x) + y*z - u^2*w", &e, NULL), SC_OK);
    for (int q = 0; q < m->n_patches; ++q) {
        sc_nurbs_volume f;
        assert_int_equal(sc_field_fit_expr(&m->patches[q].geom, e, &f, NULL), SC_OK);
        assert_int_equal(sc_volume_model_add_field(m, "s", q, &f, NULL), SC_OK);
        sc_nurbs_volume_free(&f);
    }
    sc_expr_destroy(e);
    for (int binary = 0; binary <= 1; ++binary) {
        char vtu[512];
        snprintf(vtu, sizeof vtu, "%s/sc_vtk_%ld_%d.vtu", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
                 (long)getpid(), binary);
        assert_int_equal(sc_vtu_write(vtu, m, &(sc_vtu_desc){.binary = binary}, NULL), SC_OK);
        check_file(python, vtu, m);
        unlink(vtu);
    }
    sc_volume_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_vtk_reads_vtu)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
