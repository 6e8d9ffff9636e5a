/* Bézier extraction over the real-data corpus (../shared/data/iges): for every model that
 * imports, the Bézier form the renderer uses equals the NURBS it came from.
 *  - surfaces: at >= 1000 random (u,v) per face, the face's patch holding (u,v) (its own
 *    [0,1]^2 parameters) evaluates to sc_nurbs_surface_eval within 1e-9 of the model size;
 *  - trim curves: at >= 1000 random t per curve, the sc_nurbs_curve_to_bezier segment holding t
 *    evaluates (Horner) to sc_nurbs_curve_eval within 1e-9 of the face's domain size. Trim
 *    curves live in the (u,v) domain, so the domain, not the 3D model, is their scale; a
 *    parameter-space error of 1e-9 of the domain maps to about 1e-9 of the model on the surface.
 * Both sides are double-precision evaluations of the same function by different algorithms
 * (Cox–de Boor vs. knot insertion + Bernstein/Horner); their round-off is ~1e-14 relative, so
 * 1e-9 leaves five orders of margin and a wrong knot span or weight fails it by far.
 * The worst deviations are printed per file. */
#include "support/test_util.h"

#include "model/model.h"
#include "splinecast/sc_model.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define SAMPLES 1000
#define TOL     1e-9

typedef struct worst {
    double surface, curve; /* relative to model size / domain size */
    int surface_face, curve_face;
    long long surface_samples, curve_samples;
} worst;

/* The patch whose rectangle holds (u,v); patches tile the domain, so one always does. */
static const sc_bezier_surface *patch_at(const sc_face *f, double u, double v)
{
    for (int i = 0; i < f->n_patches; ++i) {
        const sc_bezier_surface *p = &f->patches[i];
        if (u >= p->u0 && u <= p->u1 && v >= p->v0 && v <= p->v1)
            return p;
    }
    return NULL;
}

static void check_surface(const sc_face *f, int fi, double size, sc_rng *rng, worst *w)
{
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
    assert_true(f->n_patches > 0);
    for (int s = 0; s < SAMPLES; ++s) {
        double u = sc_rng_range(rng, u0, u1), v = sc_rng_range(rng, v0, v1);
        const sc_bezier_surface *p = patch_at(f, u, v);
        if (!p)
            fail_msg("face %d: no patch holds (%.17g, %.17g)", fi, u, v);
        double a[3], b[3];
        sc_nurbs_surface_eval(&f->surface, u, v, a);
        double lu = p->u1 > p->u0 ? (u - p->u0) / (p->u1 - p->u0) : 0.0;
        double lv = p->v1 > p->v0 ? (v - p->v0) / (p->v1 - p->v0) : 0.0;
        sc_bezier_surface_eval(p, lu, lv, b, NULL, NULL);
        double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2])) /
                   size;
        if (!(d <= w->surface)) { /* NaN counts as worst */
            w->surface = isnan(d) ? INFINITY : d;
            w->surface_face = fi;
        }
    }
    w->surface_samples += SAMPLES;
}

static void check_curves(const sc_face *f, int fi, sc_rng *rng, worst *w)
{
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
    double dsize = hypot(u1 - u0, v1 - v0);
    for (int l = 0; l < f->n_loops; ++l)
        for (int c = 0; c < f->loops[l].n_curves; ++c) {
            const sc_nurbs_curve *nc = &f->loops[l].curves[c];
            sc_bezier_curve *bz = NULL;
            int nb = 0;
            assert_int_equal(sc_nurbs_curve_to_bezier(nc, &bz, &nb), SC_OK);
            assert_true(nb > 0);
            double t0, t1;
            sc_nurbs_curve_domain(nc, &t0, &t1);
            for (int s = 0; s < SAMPLES; ++s) {
                double t = sc_rng_range(rng, t0, t1);
                int k = 0;
                while (k + 1 < nb && t > bz[k].t1)
                    ++k;
                double a[2], b[2];
                sc_nurbs_curve_eval(nc, t, a);
                double lt = bz[k].t1 > bz[k].t0 ? (t - bz[k].t0) / (bz[k].t1 - bz[k].t0) : 0.0;
                sc_bezier_horner(bz[k].pw, bz[k].degree, 2, lt, b);
                double d = hypot(a[0] - b[0], a[1] - b[1]) / dsize;
                if (!(d <= w->curve)) {
                    w->curve = isnan(d) ? INFINITY : d;
                    w->curve_face = fi;
                }
            }
            w->curve_samples += SAMPLES;
            sc_bezier_curves_free(bz, nb);
        }
}

static void test_corpus_extraction(void **state)
{
    (void)state;
    clock_t c0 = clock();
    char **paths;
    int n = sc_test_list_files("iges", ".igs,.iges", &paths);
    if (n == 0)
        sc_test_skip_no_data();
    int imported = 0, failed_files = 0;
    for (int i = 0; i < n; ++i) {
        const char *name = strrchr(paths[i], '/') ? strrchr(paths[i], '/') + 1 : paths[i];
        sc_model *m = NULL;
        sc_error err = {0};
        if (sc_model_load(paths[i], NULL, &m, &err) != SC_OK) {
            print_message("%-32s does not import (%s), skipped\n", name, err.message);
            continue;
        }
        ++imported;
        const uint64_t seed = 0x5eed0000u + (uint64_t)i;
        sc_rng rng = {seed};
        worst w = {0};
        double size = sc_model_size(m);
        for (int f = 0; f < m->n_faces; ++f) {
            check_surface(&m->faces[f], f, size, &rng, &w);
            check_curves(&m->faces[f], f, &rng, &w);
        }
        int bad = !(w.surface <= TOL) || !(w.curve <= TOL);
        print_message("%-32s %4d faces  surface worst %.2e of size (face %d, %lld samples)  trim curve worst "
                      "%.2e of domain (face %d, %lld samples)%s\n",
                      name, m->n_faces, w.surface, w.surface_face, w.surface_samples, w.curve, w.curve_face,
                      w.curve_samples, bad ? "  FAIL" : "");
        if (bad) {
            print_message("seed 0x%llx\n", (unsigned long long)seed);
            ++failed_files;
        }
        sc_model_destroy(m);
    }
    sc_test_free_list(paths, n);
    print_message("%d files, %d imported, %d over 1e-9; %.1f s CPU\n", n, imported, failed_files,
                  (double)(clock() - c0) / CLOCKS_PER_SEC);
    assert_int_equal(failed_files, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus_extraction)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
