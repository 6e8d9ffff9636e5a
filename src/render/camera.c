#include "render/camera.h"

#include "core/error.h"
#include "io/json_exact.h"
#include "io/text_file.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

static const double k_pi = 3.14159265358979323846;

/* Named views: the direction from the target towards the eye and the up vector, by index. */
static const char *const k_view_names[] = {"iso", "front", "back", "left", "right", "top", "bottom", NULL};
static const struct {
    sc_vec3 dir, up;
} k_views[] = {
    {{1, -1, 1}, {0, 0, 1}}, {{0, -1, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}},
    {{1, 0, 0}, {0, 0, 1}},  {{0, 0, 1}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}},
};
enum { N_VIEWS = sizeof k_views / sizeof k_views[0] };

const char *const *sc_camera_view_names(void)
{
    return k_view_names;
}

static sc_status check_size(int width, int height, sc_error *err)
{
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "image size %dx%d out of range (1..16384)",
                            width, height);
    return SC_OK;
}

sc_status sc_camera_look_at(sc_vec3 eye, sc_vec3 target, sc_vec3 up, int width, int height, sc_camera *out,
                            sc_error *err)
{
    sc_status st = check_size(width, height, err);
    if (st != SC_OK)
        return st;
    const double dist = sc_v3_len(sc_v3_sub(eye, target));
    if (!(dist > 0) || !isfinite(dist) || !(sc_v3_len(up) > 0))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "look-at needs eye != target and a non-zero up");
    memset(out, 0, sizeof *out);
    out->eye = eye, out->target = target, out->up = up;
    out->fov_y_deg = 30.0;
    out->width = width, out->height = height;
    out->near_plane = dist * 1e-3, out->far_plane = dist * 10;
    return SC_OK;
}

sc_status sc_camera_view(const char *name, sc_vec3 center, double radius, int width, int height,
                         sc_camera *out, sc_error *err)
{
    sc_status st = check_size(width, height, err);
    if (st != SC_OK)
        return st;
    for (int i = 0; name && i < N_VIEWS; ++i)
        if (!strcmp(name, k_view_names[i])) {
            st = sc_camera_look_at(sc_v3_add(center, sc_v3_norm(k_views[i].dir)), center, k_views[i].up,
                                   width, height, out, err);
            if (st == SC_OK)
                sc_camera_fit(out, center, radius > 0 ? radius : 1.0);
            return st;
        }
    return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                        "unknown view '%s' (iso, front, back, left, right, top, bottom)",
                        name ? name : "(null)");
}

/* Half of the narrower field-of-view angle (perspective). */
static double narrow_half_angle(const sc_camera *c)
{
    const double aspect = (double)c->width / (double)c->height, half_y = 0.5 * c->fov_y_deg * k_pi / 180.0;
    return aspect < 1 ? atan(tan(half_y) * aspect) : half_y;
}

void sc_camera_fit(sc_camera *c, sc_vec3 center, double radius)
{
    sc_vec3 dir = sc_v3_norm(sc_v3_sub(c->eye, c->target));
    double dist = radius / sin(narrow_half_angle(c));
    c->target = center;
    c->eye = sc_v3_add(center, sc_v3_scale(dir, dist));
    c->near_plane = fmax(dist - 1.5 * radius, dist * 1e-3);
    c->far_plane = dist + 1.5 * radius;
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC) { /* the sphere spans the narrower extent */
        const double aspect = (double)c->width / (double)c->height;
        c->ortho_height = 2 * radius * (aspect < 1 ? 1 / aspect : 1);
    }
}

void sc_camera_fit_bounds(sc_camera *c, sc_box3 b)
{
    if (b.min.x > b.max.x || b.min.y > b.max.y || b.min.z > b.max.z)
        sc_camera_fit(c, sc_v3(0, 0, 0), 1.0);
    else {
        const double r = 0.5 * sc_v3_len(sc_v3_sub(b.max, b.min));
        sc_camera_fit(c, sc_v3_scale(sc_v3_add(b.min, b.max), 0.5), r > 0 ? r : 1.0);
    }
}

void sc_camera_zoom(sc_camera *c, double z)
{
    if (!(z > 0) || !isfinite(z))
        return;
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC) {
        c->ortho_height /= z;
        return;
    }
    sc_vec3 d = sc_v3_sub(c->eye, c->target);
    double dist = sc_v3_len(d), nd = dist / z;
    c->eye = sc_v3_add(c->target, sc_v3_scale(d, 1.0 / z));
    double back = c->far_plane - dist;
    c->near_plane = fmax(c->near_plane - (dist - nd), nd * 1e-3);
    c->far_plane = nd + back;
}

sc_status sc_camera_set_perspective(sc_camera *c, double fov_y_deg, sc_error *err)
{
    if (!(fov_y_deg > 0 && fov_y_deg < 180))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "fov_y_deg %g outside (0, 180)", fov_y_deg);
    c->projection = SC_PROJECTION_PERSPECTIVE;
    c->fov_y_deg = fov_y_deg;
    return SC_OK;
}

sc_status sc_camera_set_orthographic(sc_camera *c, double height, sc_error *err)
{
    if (height == 0) /* the perspective view's extent in the target plane */
        height = 2 * sc_v3_len(sc_v3_sub(c->eye, c->target)) * tan(0.5 * c->fov_y_deg * k_pi / 180.0);
    if (!(height > 0) || !isfinite(height))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "orthographic height %g is not positive",
                            height);
    c->projection = SC_PROJECTION_ORTHOGRAPHIC;
    c->ortho_height = height;
    return SC_OK;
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

/* Rotates v about the unit axis k by angle a (Rodrigues). */
static sc_vec3 rotate(sc_vec3 v, sc_vec3 k, double a)
{
    const double c = cos(a), s = sin(a);
    return sc_v3_add(sc_v3_add(sc_v3_scale(v, c), sc_v3_scale(sc_v3_cross(k, v), s)),
                     sc_v3_scale(k, sc_v3_dot(k, v) * (1 - c)));
}

void sc_camera_orbit(sc_camera *c, double yaw_deg, double pitch_deg)
{
    const sc_vec3 up = sc_v3_norm(c->up);
    sc_vec3 d = sc_v3_sub(c->eye, c->target);
    const double dist = sc_v3_len(d);
    d = rotate(d, up, yaw_deg * k_pi / 180.0);
    /* pitch about the right axis, clamped 1 degree short of either pole */
    const double elev = asin(fmax(-1.0, fmin(1.0, sc_v3_dot(sc_v3_norm(d), up))));
    const double lim = 89.0 * k_pi / 180.0;
    const double next = fmax(-lim, fmin(lim, elev + pitch_deg * k_pi / 180.0));
    sc_vec3 right = sc_v3_cross(up, d);
    if (sc_v3_len(right) > 1e-12 * dist)
        d = rotate(d, sc_v3_norm(right), -(next - elev));
    c->eye = sc_v3_add(c->target, d);
}

void sc_camera_pan(sc_camera *c, double dx_px, double dy_px)
{
    sc_vec3 r, u, b;
    frame(c, &r, &u, &b);
    const double height =
        c->projection == SC_PROJECTION_ORTHOGRAPHIC
            ? c->ortho_height
            : 2 * sc_v3_len(sc_v3_sub(c->eye, c->target)) * tan(0.5 * c->fov_y_deg * k_pi / 180.0);
    const double per_px = height / c->height;
    /* the scene follows the mouse: the camera moves the other way */
    const sc_vec3 shift = sc_v3_add(sc_v3_scale(r, -dx_px * per_px), sc_v3_scale(u, dy_px * per_px));
    c->eye = sc_v3_add(c->eye, shift);
    c->target = sc_v3_add(c->target, shift);
}

unsigned sc_camera_check(const sc_camera *c)
{
    const sc_vec3 b = sc_v3_norm(sc_v3_sub(c->eye, c->target));
    const double ul = sc_v3_len(c->up);
    return ul > 0 && sc_v3_len(sc_v3_cross(sc_v3_scale(c->up, 1 / ul), b)) > 1e-6
               ? 0u
               : SC_CAMERA_WARN_UP_PARALLEL;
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
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC) {
        m[0] = 2 / (c->ortho_height * aspect);
        m[5] = 2 / c->ortho_height;
        m[10] = -2 / (fa - n);
        m[11] = -(fa + n) / (fa - n);
        m[15] = 1;
        return;
    }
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

void sc_camera_gl_projection(const sc_camera *c, float projection[16])
{
    double p[16];
    sc_camera_projection_matrix(c, p);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            projection[4 * j + i] = (float)p[4 * i + j];
}

int sc_camera_project(const sc_camera *c, sc_vec3 q, double *px, double *py, double *depth)
{
    sc_vec3 r, u, b;
    frame(c, &r, &u, &b);
    sc_vec3 d = sc_v3_sub(q, c->eye);
    double z = -sc_v3_dot(d, b);
    if (z <= 0)
        return 0;
    double aspect = (double)c->width / (double)c->height, nx, ny;
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC) {
        nx = 2 * sc_v3_dot(d, r) / (c->ortho_height * aspect), ny = 2 * sc_v3_dot(d, u) / c->ortho_height;
    } else {
        double f = 1.0 / tan(0.5 * c->fov_y_deg * k_pi / 180.0);
        nx = sc_v3_dot(d, r) / z * f / aspect, ny = sc_v3_dot(d, u) / z * f;
    }
    *px = (nx * 0.5 + 0.5) * c->width;
    *py = (0.5 - ny * 0.5) * c->height;
    *depth = z;
    return 1;
}

void sc_camera_ray(const sc_camera *c, double px, double py, sc_vec3 *origin, sc_vec3 *dir)
{
    sc_vec3 r, u, b;
    frame(c, &r, &u, &b);
    double aspect = (double)c->width / (double)c->height;
    double sx = 2.0 * px / c->width - 1.0, sy = 1.0 - 2.0 * py / c->height;
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC) { /* parallel rays from the eye plane */
        const double hh = 0.5 * c->ortho_height;
        *origin = sc_v3_add(c->eye, sc_v3_add(sc_v3_scale(r, sx * hh * aspect), sc_v3_scale(u, sy * hh)));
        *dir = sc_v3_scale(b, -1.0);
        return;
    }
    double t = tan(0.5 * c->fov_y_deg * k_pi / 180.0);
    double nx = sx * t * aspect, ny = sy * t;
    *origin = c->eye;
    *dir = sc_v3_norm(sc_v3_add(sc_v3_add(sc_v3_scale(r, nx), sc_v3_scale(u, ny)), sc_v3_scale(b, -1.0)));
}

static cJSON *vec_json(sc_vec3 v)
{
    const double a[3] = {v.x, v.y, v.z};
    return sc_json_exact_array(a, 3);
}

char *sc_camera_to_json(const sc_camera *c)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "eye", vec_json(c->eye));
    cJSON_AddItemToObject(o, "target", vec_json(c->target));
    cJSON_AddItemToObject(o, "up", vec_json(c->up));
    cJSON_AddItemToObject(o, "fov_y_deg", sc_json_exact_number(c->fov_y_deg));
    cJSON_AddItemToObject(o, "near", sc_json_exact_number(c->near_plane));
    cJSON_AddItemToObject(o, "far", sc_json_exact_number(c->far_plane));
    cJSON_AddNumberToObject(o, "width", c->width);
    cJSON_AddNumberToObject(o, "height", c->height);
    cJSON_AddStringToObject(o, "projection",
                            c->projection == SC_PROJECTION_ORTHOGRAPHIC ? "orthographic" : "perspective");
    if (c->projection == SC_PROJECTION_ORTHOGRAPHIC)
        cJSON_AddItemToObject(o, "ortho_height", sc_json_exact_number(c->ortho_height));
    char *s = cJSON_Print(o);
    cJSON_Delete(o);
    return s;
}

static sc_status read_vec(const cJSON *a, sc_vec3 *v, const char *path, sc_error *err)
{
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3)
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera '%s' must be an array of 3 numbers",
                            a->string);
    double x[3];
    for (int i = 0; i < 3; ++i) {
        const cJSON *e = cJSON_GetArrayItem(a, i);
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera '%s'[%d] is not a finite number",
                                a->string, i);
        x[i] = e->valuedouble;
    }
    *v = sc_v3(x[0], x[1], x[2]);
    return SC_OK;
}

static sc_status read_num(const cJSON *e, double *v, const char *path, sc_error *err)
{
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera '%s' is not a finite number", e->string);
    *v = e->valuedouble;
    return SC_OK;
}

/* One key of the camera object into t (w, h: the size before the integer check). */
static sc_status read_key(const cJSON *e, sc_camera *t, double *w, double *h, const char *path, sc_error *err)
{
    const char *k = e->string;
    if (!strcmp(k, "eye"))
        return read_vec(e, &t->eye, path, err);
    if (!strcmp(k, "target"))
        return read_vec(e, &t->target, path, err);
    if (!strcmp(k, "up"))
        return read_vec(e, &t->up, path, err);
    if (!strcmp(k, "fov_y_deg"))
        return read_num(e, &t->fov_y_deg, path, err);
    if (!strcmp(k, "near"))
        return read_num(e, &t->near_plane, path, err);
    if (!strcmp(k, "far"))
        return read_num(e, &t->far_plane, path, err);
    if (!strcmp(k, "width"))
        return read_num(e, w, path, err);
    if (!strcmp(k, "height"))
        return read_num(e, h, path, err);
    if (!strcmp(k, "ortho_height"))
        return read_num(e, &t->ortho_height, path, err);
    if (!strcmp(k, "projection")) {
        const char *v = cJSON_IsString(e) ? e->valuestring : "";
        if (!strcmp(v, "perspective") || !strcmp(v, "orthographic")) {
            t->projection = v[0] == 'o' ? SC_PROJECTION_ORTHOGRAPHIC : SC_PROJECTION_PERSPECTIVE;
            return SC_OK;
        }
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1,
                            "camera 'projection' must be \"perspective\" or \"orthographic\"");
    }
    return sc_error_set(err, SC_ERR_PARSE, path, 0, -1,
                        "unknown camera key '%s' (eye, target, up, fov_y_deg, near, far, width, height, "
                        "projection, ortho_height)",
                        k);
}

sc_status sc_camera_from_json(const char *text, const char *path, sc_camera *c, sc_error *err)
{
    cJSON *root = cJSON_Parse(text);
    if (!root || !cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "camera file is not a JSON object");
    }
    /* A sidecar (or scene file) holds the camera under "camera"; its other keys are its own. */
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(root, "camera");
    if (o && !cJSON_IsObject(o)) {
        cJSON_Delete(root);
        return sc_error_set(err, SC_ERR_PARSE, path, 0, -1, "'camera' is not a JSON object");
    }
    if (!o)
        o = root;
    sc_camera t = *c;
    double w = t.width, h = t.height;
    sc_status st = SC_OK;
    for (const cJSON *e = o->child; e && st == SC_OK; e = e->next)
        st = read_key(e, &t, &w, &h, path, err);
    cJSON_Delete(root);
    if (st != SC_OK)
        return st;
    if (!(t.fov_y_deg > 0 && t.fov_y_deg < 180) || !(t.near_plane > 0) || !(t.far_plane > t.near_plane) ||
        !(w >= 1 && w <= 16384) || !(h >= 1 && h <= 16384) || w != floor(w) || h != floor(h) ||
        sc_v3_len(sc_v3_sub(t.eye, t.target)) <= 0 ||
        (t.projection == SC_PROJECTION_ORTHOGRAPHIC && !(t.ortho_height > 0)))
        return sc_error_set(
            err, SC_ERR_INVALID, path, 0, -1,
            "camera out of range (need 0<fov_y_deg<180, 0<near<far, integer 1<=width,height<=16384, "
            "eye != target, ortho_height > 0 when orthographic)");
    t.width = (int)w, t.height = (int)h;
    *c = t;
    return SC_OK;
}

sc_status sc_camera_load(const char *path, sc_camera *c, sc_error *err)
{
    char *text = NULL;
    sc_status st = sc_text_file_read(path, 1 << 24, &text, err);
    if (st == SC_OK)
        st = sc_camera_from_json(text, path, c, err);
    free(text);
    return st;
}
