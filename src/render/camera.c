#include "render/camera.h"

#include "core/error.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

static const double k_pi = 3.14159265358979323846;

sc_status sc_camera_view(const char *name, sc_vec3 center, double radius, int width, int height,
                         sc_camera *out, sc_error *err)
{
    static const struct {
        const char *name;
        sc_vec3 dir, up; /* dir: from target towards the eye */
    } views[] = {
        {"iso", {1, -1, 1}, {0, 0, 1}},    {"front", {0, -1, 0}, {0, 0, 1}}, {"back", {0, 1, 0}, {0, 0, 1}},
        {"left", {-1, 0, 0}, {0, 0, 1}},   {"right", {1, 0, 0}, {0, 0, 1}},  {"top", {0, 0, 1}, {0, 1, 0}},
        {"bottom", {0, 0, -1}, {0, 1, 0}},
    };
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "image size %dx%d out of range (1..16384)",
                            width, height);
    for (size_t i = 0; i < sizeof views / sizeof views[0]; ++i)
        if (!strcmp(name, views[i].name)) {
            memset(out, 0, sizeof *out);
            out->target = center;
            out->eye = sc_v3_add(center, sc_v3_norm(views[i].dir));
            out->up = views[i].up;
            out->fov_y_deg = 30.0;
            out->width = width, out->height = height;
            sc_camera_fit(out, center, radius > 0 ? radius : 1.0);
            return SC_OK;
        }
    return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                        "unknown view '%s' (iso, front, back, left, right, top, bottom)", name);
}

void sc_camera_fit(sc_camera *c, sc_vec3 center, double radius)
{
    sc_vec3 dir = sc_v3_norm(sc_v3_sub(c->eye, c->target));
    double aspect = (double)c->width / (double)c->height;
    double half_y = 0.5 * c->fov_y_deg * k_pi / 180.0;
    double half = aspect < 1 ? atan(tan(half_y) * aspect) : half_y; /* the narrower half-angle */
    double dist = radius / sin(half);
    c->target = center;
    c->eye = sc_v3_add(center, sc_v3_scale(dir, dist));
    c->near_plane = fmax(dist - 1.5 * radius, dist * 1e-3);
    c->far_plane = dist + 1.5 * radius;
}

void sc_camera_zoom(sc_camera *c, double z)
{
    if (!(z > 0))
        return;
    sc_vec3 d = sc_v3_sub(c->eye, c->target);
    double dist = sc_v3_len(d), nd = dist / z;
    c->eye = sc_v3_add(c->target, sc_v3_scale(d, 1.0 / z));
    double back = c->far_plane - dist;
    c->near_plane = fmax(c->near_plane - (dist - nd), nd * 1e-3);
    c->far_plane = nd + back;
}

/* Orthonormal camera frame: right, true up, back (eye - target). */
static void frame(const sc_camera *c, sc_vec3 *r, sc_vec3 *u, sc_vec3 *b)
{
    *b = sc_v3_norm(sc_v3_sub(c->eye, c->target));
    *r = sc_v3_cross(c->up, *b);
    if (sc_v3_len(*r) < 1e-12) /* up parallel to the view: pick any perpendicular */
        *r = sc_v3_cross(fabs(b->x) < 0.9 ? sc_v3(1, 0, 0) : sc_v3(0, 1, 0), *b);
    *r = sc_v3_norm(*r);
    *u = sc_v3_cross(*b, *r);
}

void sc_camera_view_matrix(const sc_camera *c, double m[16])
{
    sc_vec3 r, u, b;
    frame(c, &r, &u, &b);
    const double v[16] = {r.x, r.y, r.z, -sc_v3_dot(r, c->eye), u.x, u.y, u.z, -sc_v3_dot(u, c->eye),
                          b.x, b.y, b.z, -sc_v3_dot(b, c->eye), 0,   0,   0,   1};
    memcpy(m, v, sizeof v);
}

void sc_camera_projection_matrix(const sc_camera *c, double m[16])
{
    double f = 1.0 / tan(0.5 * c->fov_y_deg * k_pi / 180.0);
    double aspect = (double)c->width / (double)c->height;
    double n = c->near_plane, fa = c->far_plane;
    memset(m, 0, 16 * sizeof(double));
    m[0] = f / aspect;
    m[5] = f;
    m[10] = (fa + n) / (n - fa);
    m[11] = 2 * fa * n / (n - fa);
    m[14] = -1;
}

static void mul4(const double a[16], const double b[16], double out[16])
{
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a[4 * i + k] * b[4 * k + j];
            out[4 * i + j] = s;
        }
}

void sc_camera_gl_matrices(const sc_camera *c, const double origin[3], float model_view[16], float mvp[16])
{
    double v[16], p[16], t[16] = {1, 0, 0, origin[0], 0, 1, 0, origin[1], 0, 0, 1, origin[2], 0, 0, 0, 1};
    double mv[16], pmv[16];
    sc_camera_view_matrix(c, v);
    sc_camera_projection_matrix(c, p);
    mul4(v, t, mv);
    mul4(p, mv, pmv);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) { /* row-major -> column-major */
            model_view[4 * j + i] = (float)mv[4 * i + j];
            mvp[4 * j + i] = (float)pmv[4 * i + j];
        }
}

int sc_camera_project(const sc_camera *c, sc_vec3 q, double *px, double *py, double *depth)
{
    sc_vec3 r, u, b;
    frame(c, &r, &u, &b);
    sc_vec3 d = sc_v3_sub(q, c->eye);
    double z = -sc_v3_dot(d, b);
    if (z <= 0)
        return 0;
    double f = 1.0 / tan(0.5 * c->fov_y_deg * k_pi / 180.0);
    double aspect = (double)c->width / (double)c->height;
    double nx = sc_v3_dot(d, r) / z * f / aspect, ny = sc_v3_dot(d, u) / z * f;
    *px = (nx * 0.5 + 0.5) * c->width;
    *py = (0.5 - ny * 0.5) * c->height;
    *depth = z;
    return 1;
}

void sc_camera_ray(const sc_camera *c, double px, double py, sc_vec3 *origin, sc_vec3 *dir)
{
    sc_vec3 r, u, b;
    frame(c, &r, &u, &b);
    double t = tan(0.5 * c->fov_y_deg * k_pi / 180.0);
    double aspect = (double)c->width / (double)c->height;
    double nx = (2.0 * px / c->width - 1.0) * t * aspect, ny = (1.0 - 2.0 * py / c->height) * t;
    *origin = c->eye;
    *dir = sc_v3_norm(sc_v3_add(sc_v3_add(sc_v3_scale(r, nx), sc_v3_scale(u, ny)), sc_v3_scale(b, -1.0)));
}

static cJSON *vec_json(sc_vec3 v)
{
    const double a[3] = {v.x, v.y, v.z};
    return cJSON_CreateDoubleArray(a, 3);
}

char *sc_camera_to_json(const sc_camera *c)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "eye", vec_json(c->eye));
    cJSON_AddItemToObject(o, "target", vec_json(c->target));
    cJSON_AddItemToObject(o, "up", vec_json(c->up));
    cJSON_AddNumberToObject(o, "fov_y_deg", c->fov_y_deg);
    cJSON_AddNumberToObject(o, "near", c->near_plane);
    cJSON_AddNumberToObject(o, "far", c->far_plane);
    cJSON_AddNumberToObject(o, "width", c->width);
    cJSON_AddNumberToObject(o, "height", c->height);
    char *s = cJSON_Print(o);
    cJSON_Delete(o);
    return s;
}

static sc_status read_vec(const cJSON *o, const char *key, sc_vec3 *v, const char *path, sc_error *err)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!a)
        return SC_OK;
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3)
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera '%s' must be an array of 3 numbers", key);
    double x[3];
    for (int i = 0; i < 3; ++i) {
        const cJSON *e = cJSON_GetArrayItem(a, i);
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera '%s'[%d] is not a finite number", key,
                                i);
        x[i] = e->valuedouble;
    }
    *v = sc_v3(x[0], x[1], x[2]);
    return SC_OK;
}

static sc_status read_num(const cJSON *o, const char *key, double *v, const char *path, sc_error *err)
{
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!e)
        return SC_OK;
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera '%s' is not a finite number", key);
    *v = e->valuedouble;
    return SC_OK;
}

sc_status sc_camera_from_json(const char *text, const char *path, sc_camera *c, sc_error *err)
{
    cJSON *o = cJSON_Parse(text);
    if (!o || !cJSON_IsObject(o)) {
        cJSON_Delete(o);
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera file is not a JSON object");
    }
    sc_camera t = *c;
    double w = t.width, h = t.height;
    sc_status st = SC_OK;
    if (st == SC_OK)
        st = read_vec(o, "eye", &t.eye, path, err);
    if (st == SC_OK)
        st = read_vec(o, "target", &t.target, path, err);
    if (st == SC_OK)
        st = read_vec(o, "up", &t.up, path, err);
    if (st == SC_OK)
        st = read_num(o, "fov_y_deg", &t.fov_y_deg, path, err);
    if (st == SC_OK)
        st = read_num(o, "near", &t.near_plane, path, err);
    if (st == SC_OK)
        st = read_num(o, "far", &t.far_plane, path, err);
    if (st == SC_OK)
        st = read_num(o, "width", &w, path, err);
    if (st == SC_OK)
        st = read_num(o, "height", &h, path, err);
    cJSON_Delete(o);
    if (st != SC_OK)
        return st;
    if (!(t.fov_y_deg > 0 && t.fov_y_deg < 180) || !(t.near_plane > 0) || !(t.far_plane > t.near_plane) ||
        !(w >= 1 && w <= 16384) || !(h >= 1 && h <= 16384) || sc_v3_len(sc_v3_sub(t.eye, t.target)) <= 0)
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1,
                            "camera out of range (need 0<fov_y_deg<180, 0<near<far, 1<=width,height<=16384, "
                            "eye != target)");
    t.width = (int)w, t.height = (int)h;
    *c = t;
    return SC_OK;
}
