#include "trim/coverage.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define QUARTER_PI 0.78539816339744830962

/* The line normal (a, b) with a >= b >= 0 spreads the pixel's area over n.q in
 * [-(a+b)/2, (a+b)/2] as a trapezoid (a sum of two uniform variables of widths a and b): the
 * half-plane area is its CDF, quadratic over the two ramps of width b and linear between. */
double sc_coverage_exact(double d, double alpha)
{
    double ca = fabs(cos(alpha)), sa = fabs(sin(alpha));
    double a = fmax(ca, sa), b = fmin(ca, sa);
    double s = d + 0.5 * (a + b);
    if (s <= 0)
        return 0;
    if (s >= a + b)
        return 1;
    if (b < 1e-9) /* axis-aligned: the ramps vanish (and 1/(2ab) would overflow) */
        return fmin(fmax(d + 0.5, 0), 1);
    if (s < b)
        return s * s / (2 * a * b);
    if (s <= a)
        return (s - 0.5 * b) / a;
    double r = a + b - s;
    return 1 - r * r / (2 * a * b);
}

sc_status sc_coverage_table_init(sc_coverage_table *t, const sc_coverage_table_desc *desc, sc_error *err)
{
    memset(t, 0, sizeof *t);
    int na = desc && desc->n_angles ? desc->n_angles : SC_COVERAGE_DEFAULT_ANGLES;
    int nd = desc && desc->n_dist ? desc->n_dist : SC_COVERAGE_DEFAULT_DISTANCES;
    if (na < 2 || nd < 2 || na > 4096 || nd > 4096)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "coverage table size %d x %d outside [2, 4096]",
                            na, nd);
    t->data = sc_calloc((size_t)na * (size_t)nd, sizeof *t->data);
    if (!t->data)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "coverage table %d x %d", na, nd);
    t->n_angles = na, t->n_dist = nd, t->d_max = SC_COVERAGE_D_MAX;
    for (int ia = 0; ia < na; ++ia)
        for (int id = 0; id < nd; ++id) {
            double alpha = ia * QUARTER_PI / (na - 1);
            double d = -t->d_max + id * 2.0 * t->d_max / (nd - 1);
            t->data[(size_t)ia * nd + id] = (float)sc_coverage_exact(d, alpha);
        }
    return SC_OK;
}

void sc_coverage_table_free(sc_coverage_table *t)
{
    if (!t)
        return;
    free(t->data);
    memset(t, 0, sizeof *t);
}

/* Continuous node coordinate of x in [0, n-1], clamped, split into cell index and fraction. */
static void node_coord(double x, int n, int *i, double *f)
{
    x = fmin(fmax(x, 0.0), (double)(n - 1));
    int k = (int)x;
    if (k > n - 2)
        k = n - 2;
    *i = k;
    *f = x - k;
}

double sc_coverage_table_lookup(const sc_coverage_table *t, double d, double alpha)
{
    int ia, id;
    double fa, fd;
    node_coord((d + t->d_max) / (2.0 * t->d_max) * (t->n_dist - 1), t->n_dist, &id, &fd);
    node_coord(alpha / QUARTER_PI * (t->n_angles - 1), t->n_angles, &ia, &fa);
    const float *r0 = t->data + (size_t)ia * t->n_dist + id, *r1 = r0 + t->n_dist;
    double c0 = r0[0] + fd * (r0[1] - r0[0]);
    double c1 = r1[0] + fd * (r1[1] - r1[0]);
    return c0 + fa * (c1 - c0);
}

double sc_trim_coverage(const sc_trim_hit *hit, sc_vec2 p, const double J[4], const sc_coverage_table *t)
{
    double binary = hit->inside ? 1.0 : 0.0;
    if (!hit->has_boundary)
        return binary;
    /* J^-1 by the adjugate; a (near-)singular J means the face is seen edge-on or the derivatives
     * are broken, and no pixel-space line exists (eq. 3.4–3.5 need the inverse). */
    double det = J[0] * J[3] - J[1] * J[2];
    double scale = fabs(J[0]) + fabs(J[1]) + fabs(J[2]) + fabs(J[3]);
    if (!isfinite(det) || !(fabs(det) > 1e-12 * scale * scale))
        return binary;
    double inv[4] = {J[3] / det, -J[1] / det, -J[2] / det, J[0] / det};
    sc_vec2 c = sc_v2_sub(hit->closest, p);
    sc_vec2 s = sc_v2_sub(hit->seg_end, hit->seg_start);
    sc_vec2 cp = {inv[0] * c.x + inv[1] * c.y, inv[2] * c.x + inv[3] * c.y}; /* eq. 3.4 */
    sc_vec2 sp = {inv[0] * s.x + inv[1] * s.y, inv[2] * s.x + inv[3] * s.y}; /* eq. 3.5 */
    /* Normalising s before or after the map only rescales s', so it is normalised once here. */
    double ls = sc_v2_len(sp), lc = sc_v2_len(cp);
    sc_vec2 n; /* unit normal of the pixel-space line */
    if (ls > 0 && isfinite(ls))
        n = sc_v2(-sp.y / ls, sp.x / ls);
    else if (lc > 0 && isfinite(lc)) /* no direction left: the line through c' facing the centre */
        n = sc_v2_scale(cp, 1.0 / lc);
    else
        return binary;
    /* The line stands for the boundary only near the known piece: a pixel centre far beyond the
     * piece's ends (e.g. beyond a corner whose other side the hit did not keep) is at least its
     * distance to the piece [a', b'] from the boundary, less one pixel of slack, which leaves
     * the narrowed pieces' small overshoot (len <= d/2, curve_words.c) to the line. */
    sc_vec2 a = sc_v2_sub(hit->seg_start, p);
    sc_vec2 ap = {inv[0] * a.x + inv[1] * a.y, inv[2] * a.x + inv[3] * a.y};
    double foot = ls > 0 ? fmin(fmax(-sc_v2_dot(ap, sp) / (ls * ls), 0.0), 1.0) : 0.0;
    double dist = fmax(fabs(sc_v2_dot(n, cp)), sc_v2_len(sc_v2_add(ap, sc_v2_scale(sp, foot))) - 1.0);
    if (!isfinite(dist))
        return binary;
    double alpha = atan2(fmin(fabs(n.x), fabs(n.y)), fmax(fabs(n.x), fabs(n.y)));
    return sc_coverage_table_lookup(t, hit->inside ? dist : -dist, alpha);
}

double sc_trim_coverage_radius(const double J[4])
{
    double f = sqrt(J[0] * J[0] + J[1] * J[1] + J[2] * J[2] + J[3] * J[3]);
    return isfinite(f) ? (SC_COVERAGE_D_MAX + 1.0) * f : 0.0;
}
