#include "trim_faces.h"

#include <math.h>
#include <stdlib.h>

#define TWO_PI 6.283185307179586
#include <string.h>

void sc_test_random_curve(sc_rng *rng, sc_vec2 a, sc_vec2 b, double jitter, sc_nurbs_curve *out)
{
    int d = 1 + (int)(sc_rng_next(rng) % 5), n = d + 1 + (int)(sc_rng_next(rng) % 4);
    assert_int_equal(sc_nurbs_curve_init(out, d, n, 2), SC_OK);
    int nk = n + d + 1;
    for (int i = 0; i <= d; ++i)
        out->knots[i] = 0, out->knots[nk - 1 - i] = 1;
    for (int i = d + 1; i < n; ++i)
        out->knots[i] = sc_rng_range(rng, 0.05, 0.95);
    /* Sort the interior knots, then repeat some (multiplicity stays <= d: the curve stays C0). */
    for (int i = d + 1; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (out->knots[j] < out->knots[i]) {
                double t = out->knots[i];
                out->knots[i] = out->knots[j], out->knots[j] = t;
            }
    for (int i = d + 2; i < n; ++i) {
        int mult = 1;
        while (i - mult > d && out->knots[i - mult] == out->knots[i - 1])
            ++mult;
        if (mult < d && sc_rng_uniform(rng) < 0.2)
            out->knots[i] = out->knots[i - 1];
    }
    sc_vec2 ab = sc_v2_sub(b, a), perp = sc_v2(-ab.y, ab.x);
    for (int i = 0; i < n; ++i) {
        double s = (double)i / (n - 1);
        sc_vec2 q = sc_v2_add(a, sc_v2_scale(ab, s));
        if (i > 0 && i < n - 1) {
            q = sc_v2_add(q, sc_v2_scale(perp, sc_rng_range(rng, -jitter, jitter)));
            q = sc_v2_add(q, sc_v2_scale(ab, sc_rng_range(rng, -0.3, 0.3) / n));
        }
        out->ctrl[2 * i] = q.x, out->ctrl[2 * i + 1] = q.y;
        out->weights[i] = sc_rng_range(rng, 0.3, 3.0);
    }
    if (n == d + 1 && d == 1)
        out->weights[0] = out->weights[1] = 1;
}

static void add_loop(sc_face *face, sc_nurbs_curve *curves, int n)
{
    sc_trim_loop loop = {.n_curves = n, .curves = curves, .outer = face->n_loops == 0};
    assert_int_equal(sc_face_add_loop(face, &loop), SC_OK);
}

static void star_vertices(sc_rng *rng, sc_vec2 c, double r, int n, int reversed, sc_vec2 *v)
{
    double *ang = calloc((size_t)n, sizeof(double));
    for (int i = 0; i < n; ++i)
        ang[i] = TWO_PI * (i + sc_rng_range(rng, 0.1, 0.9)) / n;
    for (int i = 0; i < n; ++i) {
        double rr = r * sc_rng_range(rng, 0.7, 1.0), t = ang[reversed ? n - 1 - i : i];
        v[i] = sc_v2(c.x + rr * cos(t), c.y + rr * sin(t));
    }
    free(ang);
}

void sc_test_star_loop(sc_rng *rng, sc_vec2 c, double r, int n, int reversed, sc_face *face)
{
    sc_vec2 *v = calloc((size_t)n, sizeof(sc_vec2));
    sc_nurbs_curve *curves = calloc((size_t)n, sizeof(sc_nurbs_curve));
    star_vertices(rng, c, r, n, reversed, v);
    for (int i = 0; i < n; ++i)
        sc_test_random_curve(rng, v[i], v[(i + 1) % n], 0.25, &curves[i]);
    free(v);
    add_loop(face, curves, n);
}

void sc_test_many_curves_loop(sc_rng *rng, sc_vec2 c, double r, int n, double noise, sc_face *face)
{
    sc_vec2 *v = calloc((size_t)n, sizeof(sc_vec2));
    sc_nurbs_curve *curves = calloc((size_t)n, sizeof(sc_nurbs_curve));
    for (int i = 0; i < n; ++i) {
        double t = TWO_PI * i / n, rr = r * (1 + sc_rng_range(rng, -noise, noise));
        v[i] = sc_v2(c.x + rr * cos(t), c.y + rr * sin(t));
    }
    for (int i = 0; i < n; ++i) {
        sc_nurbs_curve *k = &curves[i];
        assert_int_equal(sc_nurbs_curve_init(k, 3, 4, 2), SC_OK);
        const double kn[8] = {0, 0, 0, 0, 1, 1, 1, 1};
        memcpy(k->knots, kn, sizeof kn);
        sc_vec2 a = v[i], b = v[(i + 1) % n];
        for (int j = 0; j < 4; ++j) {
            sc_vec2 q = sc_v2_add(a, sc_v2_scale(sc_v2_sub(b, a), j / 3.0));
            if (j == 1 || j == 2)
                q = sc_v2_add(
                    q, sc_v2_scale(sc_v2(b.y - a.y, a.x - b.x), sc_rng_range(rng, -10 * noise, 10 * noise)));
            k->ctrl[2 * j] = q.x, k->ctrl[2 * j + 1] = q.y;
            k->weights[j] = (j == 1 || j == 2) ? sc_rng_range(rng, 0.5, 2.0) : 1.0;
        }
    }
    free(v);
    add_loop(face, curves, n);
}

void sc_test_circle_loop(sc_vec2 c, double r, int quarters, int reversed, sc_face *face)
{
    const double px[9] = {1, 1, 0, -1, -1, -1, 0, 1, 1}, py[9] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
    const double h = sqrt(0.5);
    int nc = quarters ? 4 : 1;
    sc_nurbs_curve *curves = calloc((size_t)nc, sizeof(sc_nurbs_curve));
    for (int q = 0; q < nc; ++q) {
        int np = quarters ? 3 : 9;
        sc_nurbs_curve *k = &curves[q];
        assert_int_equal(sc_nurbs_curve_init(k, 2, np, 2), SC_OK);
        if (quarters) {
            const double kn[6] = {0, 0, 0, 1, 1, 1};
            memcpy(k->knots, kn, sizeof kn);
        } else {
            const double kn[12] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};
            memcpy(k->knots, kn, sizeof kn);
        }
        for (int j = 0; j < np; ++j) {
            int idx = quarters ? 2 * q + j : j;
            if (reversed)
                idx = 8 - idx;
            k->ctrl[2 * j] = c.x + r * px[idx], k->ctrl[2 * j + 1] = c.y + r * py[idx];
            k->weights[j] = (idx % 2) ? h : 1.0;
        }
    }
    if (reversed && quarters) {
        /* Reversed quarters must also come in reverse order to stay head to tail. */
        for (int q = 0; q < 2; ++q) {
            sc_nurbs_curve t = curves[q];
            curves[q] = curves[3 - q], curves[3 - q] = t;
        }
    }
    add_loop(face, curves, nc);
}
