/* Volume generators for the tests (see volume_gen.h). */
#include "volume_gen.h"

#include <math.h>
#include <stddef.h>

static void uniform_knots(double *k, int deg, int spans)
{
    const int n = spans + 2 * deg + 1;
    for (int i = 0; i < n; ++i)
        k[i] = i <= deg ? 0 : i >= spans + deg ? 1 : (double)(i - deg) / spans;
}

int gen_box_volume(sc_nurbs_volume *v, const int deg[3], const int spans[3], const double lo[3],
                   const double hi[3], int flip_u, gen_warp_fn warp, void *ud)
{
    const int n[3] = {spans[0] + deg[0], spans[1] + deg[1], spans[2] + deg[2]};
    if (sc_nurbs_volume_init(v, deg, n, 3) != SC_OK)
        return 0;
    for (int d = 0; d < 3; ++d)
        uniform_knots(v->knots[d], deg[d], spans[d]);
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const int idx[3] = {i, j, k};
                double p[3];
                for (int d = 0; d < 3; ++d) {
                    double g = 0; /* Greville abscissa */
                    for (int m = 1; m <= deg[d]; ++m)
                        g += v->knots[d][idx[d] + m];
                    g /= deg[d];
                    if (d == 0 && flip_u)
                        g = 1 - g;
                    p[d] = lo[d] + g * (hi[d] - lo[d]);
                }
                double *c = v->ctrl + ((size_t)(k * n[1] + j) * n[0] + i) * 3;
                if (warp)
                    warp(p, c, ud);
                else
                    c[0] = p[0], c[1] = p[1], c[2] = p[2];
            }
    return 1;
}

int gen_field_at_ctrl(const sc_nurbs_volume *g, gen_field_fn f, void *ud, sc_nurbs_volume *out)
{
    if (sc_nurbs_volume_init(out, g->degree, g->n, 1) != SC_OK)
        return 0;
    for (int d = 0; d < 3; ++d)
        for (int i = 0; i < g->n[d] + g->degree[d] + 1; ++i)
            out->knots[d][i] = g->knots[d][i];
    const int np = g->n[0] * g->n[1] * g->n[2];
    for (int i = 0; i < np; ++i)
        out->ctrl[i] = f(g->ctrl + 3 * i, ud), out->weights[i] = g->weights[i];
    return 1;
}

int gen_curved_tricubic(sc_nurbs_volume *v, double A)
{
    const int deg[3] = {3, 3, 3}, n[3] = {4, 4, 4};
    if (sc_nurbs_volume_init(v, deg, n, 3) != SC_OK)
        return 0;
    for (int d = 0; d < 3; ++d)
        for (int i = 0; i < 8; ++i)
            v->knots[d][i] = i < 4 ? 0 : 1;
    const double c[4] = {0, 1, -1, 0};
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                double *p = v->ctrl + ((k * 4 + j) * 4 + i) * 3;
                p[0] = i / 3.0, p[1] = j / 3.0, p[2] = k / 3.0 + (k == 3 ? A * c[i] * c[j] : 0);
            }
    return 1;
}

double gen_curved_g(double s)
{
    return 3 * s * (1 - s) * (1 - 2 * s);
}

int gen_quarter_cylinder(sc_nurbs_volume *v, int q, double R, double H)
{
    const int deg[3] = {1, 2, 1}, n[3] = {2, 3, 2};
    if (sc_nurbs_volume_init(v, deg, n, 3) != SC_OK)
        return 0;
    const double ku[] = {0, 0, 1, 1}, kv[] = {0, 0, 0, 1, 1, 1};
    for (int i = 0; i < 4; ++i)
        v->knots[0][i] = ku[i], v->knots[2][i] = ku[i];
    for (int i = 0; i < 6; ++i)
        v->knots[1][i] = kv[i];
    const double arc[3][2] = {{1, 0}, {1, 1}, {0, 1}};
    const double ca = cos(q * 1.5707963267948966), sa = sin(q * 1.5707963267948966);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 2; ++i) {
                const int idx = (k * 3 + j) * 2 + i;
                double *p = v->ctrl + idx * 3;
                const double x = i * R * arc[j][0], y = i * R * arc[j][1];
                p[0] = ca * x - sa * y, p[1] = sa * x + ca * y, p[2] = k * H;
                v->weights[idx] = j == 1 ? sqrt(0.5) : 1;
            }
    return 1;
}
