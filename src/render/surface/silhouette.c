#include "render/surface/silhouette.h"

#include <math.h>

sc_vec3 sc_silhouette_orient(sc_vec3 n, sc_vec3 p, sc_vec3 g)
{
    sc_vec3 gv = sc_v3_dot(g, p) > 0 ? sc_v3_scale(g, -1) : g; /* the side facing the eye */
    return sc_v3_dot(n, gv) < 0 ? sc_v3_scale(n, -1) : n;
}

double sc_silhouette_cosine(sc_vec3 p, sc_vec3 n)
{
    double l = sc_v3_len(n) * sc_v3_len(p);
    return l > 0 ? -sc_v3_dot(n, p) / l : 1.0;
}

bool sc_silhouette_contour_edge(const double s[6], const double c[3], int i, double line[3])
{
    line[0] = 0, line[1] = 0, line[2] = 1;
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const double e1x = s[2] - s[0], e1y = s[3] - s[1], e2x = s[4] - s[0], e2y = s[5] - s[1];
    const double det = e1x * e2y - e1y * e2x;
    if (!(fabs(det) > 1e-6))
        return false; /* seen edge-on: no area, no screen gradient */
    const double gx = ((c[1] - c[0]) * e2y - (c[2] - c[0]) * e1y) / det;
    const double gy = ((c[2] - c[0]) * e1x - (c[1] - c[0]) * e2x) / det;
    const double gl = hypot(gx, gy), dx = s[2 * j] - s[2 * i], dy = s[2 * j + 1] - s[2 * i + 1];
    const double dl = hypot(dx, dy);
    if (!(gl > 0) || isinf(gl) || !(dl > 0))
        return false;
    double nx = -dy / dl, ny = dx / dl;
    if (nx * (s[2 * k] - s[2 * i]) + ny * (s[2 * k + 1] - s[2 * i + 1]) < 0)
        nx = -nx, ny = -ny;
    if (nx * gx + ny * gy <= 0 || fmax(0.5 * c[i] / gl, 0.5 * c[j] / gl) >= SC_SILHOUETTE_REACH)
        return false;
    line[0] = nx, line[1] = ny, line[2] = -(nx * s[2 * i] + ny * s[2 * i + 1]);
    return true;
}

double sc_silhouette_coverage(const double line[3], double qx, double qy, const sc_coverage_table *t)
{
    const double d = line[0] * qx + line[1] * qy + line[2];
    if (!(d < t->d_max))
        return 1.0;
    const double ax = fabs(line[0]), ay = fabs(line[1]);
    return sc_coverage_table_lookup(t, d, atan2(fmin(ax, ay), fmax(ax, ay)));
}

sc_vec3 sc_silhouette_outward(sc_vec3 n, const double line[3], const double pixel_scale[2])
{
    const double inward = n.x / pixel_scale[0] * line[0] + n.y / pixel_scale[1] * line[1];
    return inward > 0 ? sc_v3_scale(n, -1) : n;
}

double sc_silhouette_covered_cosine(double fold_rate, double coverage)
{
    const double c = 2.0 / 3.0 * sqrt(fmax(fold_rate * coverage, 0.0));
    return fmin(fmax(c, SC_SILHOUETTE_MIN_COSINE), SC_SILHOUETTE_MAX_SHADE_COSINE);
}

sc_vec3 sc_silhouette_shading_normal(sc_vec3 n, sc_vec3 p, double min_cosine)
{
    sc_vec3 nn = sc_v3_norm(n), v = sc_v3_norm(sc_v3_scale(p, -1));
    double nv = sc_v3_dot(nn, v);
    if (nv >= min_cosine)
        return nn;
    return sc_v3_norm(sc_v3_add(nn, sc_v3_scale(v, min_cosine - nv)));
}
