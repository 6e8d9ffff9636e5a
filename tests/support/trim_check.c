#include "trim_check.h"

#include "trim/reference.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define PI        3.14159265358979323846
#define MAX_PRINT 5 /* disagreements printed per model */

static double cpu_s(void)
{
    return (double)clock() / CLOCKS_PER_SEC;
}

/* A point near a random trim curve of the face (see trim_check.h). */
static sc_vec2 near_curve_point(const sc_face *f, double size, sc_rng *rng)
{
    const sc_trim_loop *lp = &f->loops[sc_rng_next(rng) % (uint64_t)f->n_loops];
    if (lp->n_curves == 0)
        return sc_v2(0, 0);
    const sc_nurbs_curve *c = &lp->curves[sc_rng_next(rng) % (uint64_t)lp->n_curves];
    double t0, t1, q[2];
    sc_nurbs_curve_domain(c, &t0, &t1);
    sc_nurbs_curve_eval(c, sc_rng_range(rng, t0, t1), q);
    double d = size * pow(10.0, sc_rng_range(rng, -7.0, -2.0)), a = sc_rng_range(rng, 0, 2 * PI);
    return sc_v2(q[0] + d * cos(a), q[1] + d * sin(a));
}

void sc_test_trim_check_model(const char *name, const sc_model *m, int points, uint64_t seed,
                              sc_test_trim_result *r)
{
    sc_trim_buffer buf[SC_TRIM_METHOD_COUNT];
    int *index[SC_TRIM_METHOD_COUNT];
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
        assert_int_equal(sc_trim_buffer_init(&buf[k], (sc_trim_method)k), SC_OK);
        index[k] = malloc(sizeof(int) * (size_t)(m->n_faces + 1));
        assert_non_null(index[k]);
        for (int f = 0; f < m->n_faces; ++f) {
            sc_error err = {0};
            if (sc_trim_buffer_add_face(&buf[k], &m->faces[f], NULL, &index[k][f], &err) != SC_OK) {
                print_message("%s face %d (entity %d): %s cannot preprocess: %s\n", name, f,
                              m->faces[f].entity, sc_trim_method_name((sc_trim_method)k), err.message);
                index[k][f] = -1;
                r->build_failures[k]++;
            }
        }
    }
    sc_rng rng = {seed};
    int printed = 0;
    sc_vec2 *pts = malloc(sizeof(sc_vec2) * (size_t)points);
    unsigned char *expect = malloc((size_t)points), *got[SC_TRIM_METHOD_COUNT];
    assert_non_null(pts);
    assert_non_null(expect);
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k)
        assert_non_null(got[k] = malloc((size_t)points));
    for (int f = 0; f < m->n_faces; ++f) {
        const sc_face *face = &m->faces[f];
        sc_trim_reference ref;
        sc_error err = {0};
        assert_int_equal(sc_trim_reference_build(face, &ref, &err), SC_OK);
        r->faces++;
        r->trimmed_faces += face->n_loops > 0;
        double u0, u1, v0, v1;
        sc_nurbs_surface_domain(&face->surface, &u0, &u1, &v0, &v1);
        for (int i = 0; i < points; ++i)
            pts[i] = (face->n_loops > 0 && (i & 1))
                         ? near_curve_point(face, ref.size, &rng)
                         : sc_v2(sc_rng_range(&rng, u0, u1), sc_rng_range(&rng, v0, v1));
        /* Timed per pass, not per point: the process clock is a system call. */
        double t0 = cpu_s();
        for (int i = 0; i < points; ++i) /* the model's rule: a face without loops is inside everywhere */
            expect[i] = (unsigned char)(face->n_loops == 0 ? 1 : sc_trim_reference_classify(&ref, pts[i]));
        double t1 = cpu_s();
        /* The answer must not depend on the boundary search (partition.h): point pairs take
         * turns with the unlimited search, none (radius 0) and a radius of 1e-3 of the domain. */
        const double radius[3] = {INFINITY, 0.0, 1e-3 * ref.size};
        for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k)
            for (int i = 0; i < points; ++i)
                got[k][i] = index[k][f] < 0 ? expect[i]
                                            : (unsigned char)sc_trim_classify_within(
                                                  &buf[k], index[k][f], pts[i], radius[(i >> 1) % 3])
                                                  .inside;
        r->reference_s += t1 - t0;
        r->methods_s += cpu_s() - t1;
        r->points += points;
        for (int i = 0; i < points; ++i) {
            int any = 0;
            for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k)
                any |= got[k][i] != expect[i];
            if (!any)
                continue;
            /* Only a disagreement needs the distance: it is the expensive query. */
            double dist = face->n_loops == 0 ? INFINITY : sc_trim_reference_distance(&ref, pts[i]);
            if (dist <= SC_TEST_TRIM_BAND * ref.size) {
                r->band++;
                continue;
            }
            for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k)
                if (got[k][i] != expect[i]) {
                    r->disagree[k]++;
                    if (printed++ < MAX_PRINT)
                        print_message("%s face %d (entity %d): %s says %d, reference %d at (%.17g, %.17g), "
                                      "%.2e of the domain from a curve (seed 0x%llx)\n",
                                      name, f, face->entity, sc_trim_method_name((sc_trim_method)k),
                                      got[k][i], expect[i], pts[i].x, pts[i].y, dist / ref.size,
                                      (unsigned long long)seed);
                }
        }
        sc_trim_reference_free(&ref);
    }
    free(pts);
    free(expect);
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
        sc_trim_buffer_free(&buf[k]);
        free(index[k]);
        free(got[k]);
    }
}
