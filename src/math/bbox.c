/* Bounding boxes of control nets. The OBB feeds the screen-space estimate of the surface renderer
 * (thesis §3.6.1, Schmalstieg–Tobler [117]): it must enclose the patch, which by the convex-hull
 * property (positive weights) means enclosing the Euclidean control points, and it should be
 * tight so that the projected size, and with it the tessellation level, is not overestimated. */
#include "math/bbox.h"

#include <math.h>
#include <string.h>

sc_box3 sc_aabb_homogeneous(const double *pw, int n, int dim)
{
    sc_box3 b = sc_box3_empty();
    if (!pw || n <= 0 || (dim != 2 && dim != 3))
        return b;
    const int nc = dim + 1;
    for (int i = 0; i < n; ++i) {
        const double *q = pw + (size_t)i * (size_t)nc;
        const double w = q[dim];
        sc_vec3 p = {q[0] / w, q[1] / w, dim == 3 ? q[2] / w : 0.0};
        if (isfinite(p.x) && isfinite(p.y) && isfinite(p.z))
            sc_box3_add(&b, p);
    }
    return b;
}

static int finite3(sc_vec3 p)
{
    return isfinite(p.x) && isfinite(p.y) && isfinite(p.z);
}

/* Eigenvectors of the symmetric 3x3 matrix a (destroyed) by cyclic Jacobi rotations: always
 * returns an orthonormal basis (the identity for a zero matrix), which is what makes flat,
 * collinear and coincident inputs harmless. Columns of v are the eigenvectors, ev the values. */
static void jacobi_eigen(double a[3][3], double v[3][3], double ev[3])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            v[i][j] = i == j;
    for (int sweep = 0; sweep < 64; ++sweep) {
        const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if (!(off > 1e-32 * diag))
            break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0.0)
                    continue;
                /* Rotation that zeroes a[p][q] (the smaller of the two angles, for stability). */
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; ++k) {
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq, v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    for (int i = 0; i < 3; ++i)
        ev[i] = a[i][i];
}

/* Unit vector perpendicular to a (a unit). */
static sc_vec3 any_perpendicular(sc_vec3 a)
{
    sc_vec3 e = fabs(a.x) <= fabs(a.y) && fabs(a.x) <= fabs(a.z) ? sc_v3(1, 0, 0)
                : fabs(a.y) <= fabs(a.z)                         ? sc_v3(0, 1, 0)
                                                                 : sc_v3(0, 0, 1);
    return sc_v3_norm(sc_v3_cross(a, e));
}

/* Box with the given orthonormal axes that encloses the points tightly. */
static sc_obb fit_extents(const sc_vec3 *pts, int n, sc_vec3 origin, const sc_vec3 axis[3])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < n; ++i) {
        if (!finite3(pts[i]))
            continue;
        const sc_vec3 d = sc_v3_sub(pts[i], origin);
        for (int k = 0; k < 3; ++k) {
            const double x = sc_v3_dot(d, axis[k]);
            lo[k] = fmin(lo[k], x), hi[k] = fmax(hi[k], x);
        }
    }
    sc_obb b;
    b.center = origin;
    for (int k = 0; k < 3; ++k) {
        b.axis[k] = axis[k];
        if (!(lo[k] <= hi[k]))
            lo[k] = hi[k] = 0.0; /* no finite point */
        b.half[k] = 0.5 * (hi[k] - lo[k]);
        b.center = sc_v3_add(b.center, sc_v3_scale(axis[k], 0.5 * (hi[k] + lo[k])));
    }
    return b;
}

/* Size measure to choose between boxes: volume, then surface area, then edge length, so that
 * flat boxes (both volumes ~0) are still compared sensibly. Relative tolerance for ties. */
static int smaller(const sc_obb *a, const sc_obb *b)
{
    const double ma[3] = {a->half[0] * a->half[1] * a->half[2],
                          a->half[0] * a->half[1] + a->half[1] * a->half[2] + a->half[0] * a->half[2],
                          a->half[0] + a->half[1] + a->half[2]};
    const double mb[3] = {b->half[0] * b->half[1] * b->half[2],
                          b->half[0] * b->half[1] + b->half[1] * b->half[2] + b->half[0] * b->half[2],
                          b->half[0] + b->half[1] + b->half[2]};
    for (int k = 0; k < 3; ++k) {
        const double tol = 1e-9 * fmax(ma[k], mb[k]);
        if (ma[k] < mb[k] - tol)
            return 1;
        if (ma[k] > mb[k] + tol)
            return 0;
    }
    return 0;
}

sc_obb sc_obb_fit(const sc_vec3 *pts, int n)
{
    const sc_vec3 id[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    sc_vec3 mean = {0, 0, 0};
    int count = 0;
    for (int i = 0; pts && i < n; ++i)
        if (finite3(pts[i]))
            mean = sc_v3_add(mean, pts[i]), ++count;
    if (count == 0) {
        sc_obb b = {.center = {0, 0, 0}, .axis = {id[0], id[1], id[2]}, .half = {0, 0, 0}};
        return b;
    }
    mean = sc_v3_scale(mean, 1.0 / count);
    double cov[3][3] = {{0}};
    for (int i = 0; i < n; ++i) {
        if (!finite3(pts[i]))
            continue;
        const sc_vec3 d = sc_v3_sub(pts[i], mean);
        const double x[3] = {d.x, d.y, d.z};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                cov[r][c] += x[r] * x[c];
    }
    double v[3][3], ev[3];
    jacobi_eigen(cov, v, ev);
    /* Largest variance first; axis 1 re-orthogonalised against axis 0, axis 2 their cross
     * product, so the basis is orthonormal and right-handed to rounding. */
    int order[3] = {0, 1, 2};
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (ev[order[j]] > ev[order[i]]) {
                int t = order[i];
                order[i] = order[j], order[j] = t;
            }
    sc_vec3 axis[3];
    axis[0] = sc_v3_norm(sc_v3(v[0][order[0]], v[1][order[0]], v[2][order[0]]));
    sc_vec3 a1 = sc_v3(v[0][order[1]], v[1][order[1]], v[2][order[1]]);
    a1 = sc_v3_sub(a1, sc_v3_scale(axis[0], sc_v3_dot(a1, axis[0])));
    axis[1] = sc_v3_len(a1) > 0.5 ? sc_v3_norm(a1) : any_perpendicular(axis[0]);
    axis[2] = sc_v3_norm(sc_v3_cross(axis[0], axis[1]));

    const sc_obb pca = fit_extents(pts, n, mean, axis);
    const sc_obb aabb = fit_extents(pts, n, mean, id);
    return smaller(&aabb, &pca) ? aabb : pca;
}

void sc_obb_corners(const sc_obb *b, sc_vec3 out[8])
{
    for (int i = 0; i < 8; ++i) {
        sc_vec3 p = b->center;
        for (int k = 0; k < 3; ++k)
            p = sc_v3_add(p, sc_v3_scale(b->axis[k], (i >> k & 1) ? b->half[k] : -b->half[k]));
        out[i] = p;
    }
}

int sc_obb_contains(const sc_obb *b, sc_vec3 p, double eps)
{
    const sc_vec3 d = sc_v3_sub(p, b->center);
    for (int k = 0; k < 3; ++k)
        if (!(fabs(sc_v3_dot(d, b->axis[k])) <= b->half[k] + eps))
            return 0;
    return 1;
}
