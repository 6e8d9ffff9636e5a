#include "render/warp/stereo_camera.h"

#include <math.h>
#include <string.h>

static const double k_pi = 3.14159265358979323846;

double sc_stereo_focal_px(const sc_camera *c)
{
    return 0.5 * c->height / tan(0.5 * c->fov_y_deg * k_pi / 180.0);
}

static void right_axis(const sc_camera *c, double r[3])
{
    double v[16];
    sc_camera_view_matrix(c, v); /* row 0 is the right axis */
    r[0] = v[0], r[1] = v[1], r[2] = v[2];
}

void sc_stereo_eye_view(const sc_camera *centre, double offset, double convergence, sc_stereo_view *out)
{
    double r[3];
    right_axis(centre, r);
    out->camera = *centre;
    out->camera.eye = (sc_vec3){centre->eye.x + offset * r[0], centre->eye.y + offset * r[1],
                                centre->eye.z + offset * r[2]};
    out->camera.target = (sc_vec3){centre->target.x + offset * r[0], centre->target.y + offset * r[1],
                                   centre->target.z + offset * r[2]};
    out->shift = (double)lrint(sc_stereo_focal_px(centre) * offset / convergence);
}

void sc_stereo_wide_camera(const sc_stereo_view *eye, sc_camera *wide, int *crop_x)
{
    const int m = (int)fabs(eye->shift);
    *wide = eye->camera;
    wide->width = eye->camera.width + 2 * m;
    *crop_x = m - (int)eye->shift;
}

static void mul(const double a[16], const double b[16], double out[16])
{
    double t[16];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a[4 * i + k] * b[4 * k + j];
            t[4 * i + j] = s;
        }
    memcpy(out, t, sizeof t);
}

void sc_stereo_eye_transform(const sc_stereo_view *from, const sc_stereo_view *to, double E[16])
{
    double vs[16], vt[16], inv[16] = {0};
    sc_camera_view_matrix(&from->camera, vs);
    sc_camera_view_matrix(&to->camera, vt);
    for (int i = 0; i < 3; ++i) { /* rigid inverse: R^T, -R^T t */
        for (int j = 0; j < 3; ++j)
            inv[4 * i + j] = vs[4 * j + i];
        inv[4 * i + 3] = -(vs[i] * vs[3] + vs[4 + i] * vs[7] + vs[8 + i] * vs[11]);
    }
    inv[15] = 1;
    mul(vt, inv, E);
}

sc_vec3 sc_stereo_eye_point(const sc_stereo_view *v, double px, double py, double depth)
{
    const double f = sc_stereo_focal_px(&v->camera);
    const double cx = 0.5 * v->camera.width + v->shift, cy = 0.5 * v->camera.height;
    return (sc_vec3){(px - cx) / f * depth, (cy - py) / f * depth, -depth};
}

void sc_stereo_warp_matrix(const sc_stereo_view *from, const sc_stereo_view *to, double M[16])
{
    const double fs = sc_stereo_focal_px(&from->camera), ft = sc_stereo_focal_px(&to->camera);
    const double cxs = 0.5 * from->camera.width + from->shift, cys = 0.5 * from->camera.height;
    const double cxt = 0.5 * to->camera.width + to->shift, cyt = 0.5 * to->camera.height;
    /* (px, py, 1, w) -> w (X, Y, Z, 1) in the source eye space (x right, y up, looking down -z):
     * sc_stereo_eye_point times w */
    const double unproject[16] = {1 / fs, 0, -cxs / fs, 0, 0, -1 / fs, cys / fs, 0, 0, 0, -1, 0, 0, 0, 0, 1};
    /* target eye space -> (px' z', py' z', z', 1) times the same w */
    const double project[16] = {ft, 0, -cxt, 0, 0, -ft, -cyt, 0, 0, 0, -1, 0, 0, 0, 0, 1};
    sc_stereo_eye_transform(from, to, M);
    mul(M, unproject, M);
    mul(project, M, M);
}

double sc_stereo_disparity_scale(const double M[16], double cx, double cy, double dir[2])
{
    const double o0 = M[0] * cx + M[1] * cy + M[2], o1 = M[4] * cx + M[5] * cy + M[6];
    const double o2 = M[8] * cx + M[9] * cy + M[10];
    /* d(o_i / o2) / dw at w = 0 */
    const double gx = (M[3] * o2 - o0 * M[11]) / (o2 * o2), gy = (M[7] * o2 - o1 * M[11]) / (o2 * o2);
    const double k = hypot(gx, gy);
    dir[0] = k > 0 ? gx / k : 1, dir[1] = k > 0 ? gy / k : 0;
    return k;
}
