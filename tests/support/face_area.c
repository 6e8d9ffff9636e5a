/* Midpoint-rule area of a trimmed face (face_area.h). */
#include "face_area.h"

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
    const double du = (u1 - u0) / n, dv = (v1 - v0) / n;
    int in = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double u = u0 + (i + 0.5) * du, v = v0 + (j + 0.5) * dv;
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
