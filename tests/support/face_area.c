/* Midpoint-rule area of a trimmed face (face_area.h). */
#include "face_area.h"

#include "test_util.h"

#include "math/nurbs_deriv.h"
#include "trim/reference.h"

#include <math.h>

double sc_test_face_area(const sc_face *f, int n, int *inside)
{
    sc_trim_reference ref = {0};
    if (f->n_loops > 0 && sc_trim_reference_build(f, &ref, NULL) != SC_OK)
        return -1;
    double u0, u1, v0, v1, area = 0;
    sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
    /* Only the loops' box (a curve lies in its control points' hull) meets the trimmed region:
     * sampling there resolves sliver faces a grid over the whole domain steps over. */
    if (f->n_loops > 0) {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (int l = 0; l < f->n_loops; ++l)
            for (int c = 0; c < f->loops[l].n_curves; ++c) {
                const sc_nurbs_curve *cv = &f->loops[l].curves[c];
                for (int k = 0; k < cv->n_ctrl; ++k)
                    for (int d = 0; d < 2; ++d)
                        lo[d] = fmin(lo[d], cv->ctrl[2 * k + d]), hi[d] = fmax(hi[d], cv->ctrl[2 * k + d]);
            }
        u0 = fmax(u0, lo[0]), u1 = fmin(u1, hi[0]), v0 = fmax(v0, lo[1]), v1 = fmin(v1, hi[1]);
        if (!(u1 > u0) || !(v1 > v0)) {
            sc_trim_reference_free(&ref);
            if (inside)
                *inside = 0;
            return 0;
        }
    }
    const double du = (u1 - u0) / n, dv = (v1 - v0) / n;
    int in = 0;
    sc_rng rng = {0x5eed0000u + (uint64_t)(f->entity > 0 ? f->entity : 0)};
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double u = u0 + (i + sc_rng_uniform(&rng)) * du, v = v0 + (j + sc_rng_uniform(&rng)) * dv;
            if (f->n_loops > 0 && !sc_trim_reference_classify(&ref, (sc_vec2){u, v}))
                continue;
            double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3];
            sc_nurbs_surface_derivs(&f->surface, u, v, 1, D);
            const double *a = D[1][0], *b = D[0][1];
            double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
            area += sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) * du * dv;
            in++;
        }
    if (f->n_loops > 0)
        sc_trim_reference_free(&ref);
    if (inside)
        *inside = in;
    return area;
}
