#include "render/surface/estimate.h"

#include <math.h>

/* A convex solid projects onto its silhouette exactly twice (front faces once, back faces once),
 * so the silhouette area is half the sum of the absolute projected face areas — the quantity
 * Schmalstieg and Tobler's silhouette lookup [117] computes, here without sorting or a hull.
 * Corner c has bit a set for +axis a. Mirrored by box_area() in estimate.comp.glsl. */
static double box_area(double (*pt)[2])
{
    double sum = 0;
    for (int a = 0; a < 3; ++a) {
        int b = 1 << ((a + 1) % 3), c = 1 << ((a + 2) % 3);
        for (int side = 0; side < 2; ++side) {
            int o = side << a;
            double d0x = pt[o + b + c][0] - pt[o][0], d0y = pt[o + b + c][1] - pt[o][1];
            double d1x = pt[o + c][0] - pt[o + b][0], d1y = pt[o + c][1] - pt[o + b][1];
            sum += fabs(d0x * d1y - d0y * d1x);
        }
    }
    return 0.25 * sum; /* 0.5 per quad (diagonal cross product), 0.5 for the double cover */
}

double sc_obb_screen_area(const sc_gpu_patch *p, const float mvp[16], int width, int height, int *culled)
{
    double pts[8][2];
    int outside[6] = {0};
    int behind = 0;
    for (int c = 0; c < 8; ++c) {
        double x = p->obb_center[0], y = p->obb_center[1], z = p->obb_center[2];
        for (int a = 0; a < 3; ++a) {
            double s = (c >> a & 1) ? 1.0 : -1.0;
            x += s * p->obb_axis[a][0], y += s * p->obb_axis[a][1], z += s * p->obb_axis[a][2];
        }
        double clip[4];
        for (int r = 0; r < 4; ++r)
            clip[r] = mvp[r] * x + mvp[4 + r] * y + mvp[8 + r] * z + mvp[12 + r];
        for (int a = 0; a < 3; ++a) {
            outside[2 * a] += clip[a] < -clip[3];
            outside[2 * a + 1] += clip[a] > clip[3];
        }
        if (clip[3] <= 1e-6 * fabs(clip[2]) || clip[3] <= 0) {
            behind = 1;
            continue;
        }
        pts[c][0] = (clip[0] / clip[3] * 0.5 + 0.5) * width;
        pts[c][1] = (clip[1] / clip[3] * 0.5 + 0.5) * height;
    }
    *culled = 0;
    for (int i = 0; i < 6; ++i)
        if (outside[i] == 8)
            *culled = 1;
    if (behind)
        return (double)width * (double)height;
    return box_area(pts);
}

void sc_tess_factors(double area, double e_u, double e_v, double pixels_per_segment, double *tau_u,
                     double *tau_v)
{
    double segs = area / (pixels_per_segment * pixels_per_segment);
    double ratio = (e_u > 0 && e_v > 0) ? e_u / e_v : 1.0;
    ratio = fmin(fmax(ratio, 1e-3), 1e3);
    *tau_u = fmax(1.0, sqrt(segs * ratio));
    *tau_v = fmax(1.0, sqrt(segs / ratio));
}

int sc_estimate_patch(const sc_gpu_patch *p, uint32_t index, const float mvp[16], int width, int height,
                      const sc_tess_desc *d, sc_subpatch *out, int cap)
{
    int culled;
    double area = sc_obb_screen_area(p, mvp, width, height, &culled);
    if (culled)
        return 0;
    double tu, tv;
    double pps = d->pixels_per_segment > 0 ? d->pixels_per_segment : 4.0;
    sc_tess_factors(area, p->e_u, p->obb_axis[0][3], pps, &tu, &tv);
    double maxl = d->max_level > 0 ? d->max_level : 64;
    int ku = 1, kv = 1;
    if (d->pretessellate) {
        ku = (int)fmin(ceil(tu / maxl), 64.0);
        kv = (int)fmin(ceil(tv / maxl), 64.0);
    }
    int n = ku * kv;
    double fu = fmin(tu / ku, maxl), fv = fmin(tv / kv, maxl);
    for (int j = 0, k = 0; j < kv; ++j)
        for (int i = 0; i < ku; ++i, ++k) {
            if (k >= cap)
                continue;
            out[k] = (sc_subpatch){index,         (float)i / ku,       (float)(i + 1) / ku,
                                   (float)j / kv, (float)(j + 1) / kv, (float)fu,
                                   (float)fv};
        }
    return n;
}
