#include "render/mesh/stress_scene.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static sc_status add_object(sc_stress_scene *s, size_t vertices, size_t triangles, sc_constant_material m,
                            sc_error *err)
{
    sc_stress_object *o = sc_realloc_array(s->objects, s->count + 1, sizeof *o);
    if (!o)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for scene %s", s->name);
    s->objects = o;
    o = &s->objects[s->count];
    memset(o, 0, sizeof *o);
    sc_status st = sc_mesh_init(&o->mesh, vertices, triangles, err);
    if (st != SC_OK)
        return st;
    snprintf(o->mesh.source, sizeof o->mesh.source, "stress:%s", s->name);
    o->material = m;
    o->object_id = (int)s->count + 1;
    s->count++;
    return SC_OK;
}

/* Quad (a, b, c, d) as vertices 4q.. and triangles 2q.. of mesh m. */
static void put_quad(sc_mesh *m, size_t q, const float corners[12])
{
    memcpy(m->positions + 12 * q, corners, 12 * sizeof(float));
    const uint32_t v = (uint32_t)(4 * q), idx[6] = {v, v + 1, v + 2, v, v + 2, v + 3};
    memcpy(m->indices + 6 * q, idx, sizeof idx);
}

static sc_camera camera_at(sc_vec3 eye, sc_vec3 target, double near_plane, double far_plane, int w, int h)
{
    return (sc_camera){.eye = eye,
                       .target = target,
                       .up = sc_v3(0, 1, 0),
                       .fov_y_deg = 60,
                       .near_plane = near_plane,
                       .far_plane = far_plane,
                       .width = w,
                       .height = h};
}

static sc_status begin(sc_stress_scene *s, const char *name, int width, int height, float alpha,
                       sc_error *err)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", name);
    if (width <= 0 || height <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "scene %s: size %d x %d", name, width, height);
    if (!(alpha > 0.0f && alpha <= 1.0f))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "scene %s: opacity %g not in (0, 1]", name,
                            (double)alpha);
    return SC_OK;
}

sc_status sc_stress_planes(sc_stress_scene *s, int n, float alpha, bool front_to_back, int width, int height,
                           sc_error *err)
{
    sc_status st = begin(s, front_to_back ? "planes-f2b" : "planes-b2f", width, height, alpha, err);
    if (st == SC_OK && (n < 1 || n > 4096))
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "scene planes: %d planes, 1..4096", n);
    /* Colours k/255 so that the A-buffer's 8-bit packing is exact (tests compare closed forms). */
    const float colours[2][3] = {{204 / 255.0f, 51 / 255.0f, 51 / 255.0f},
                                 {51 / 255.0f, 153 / 255.0f, 204 / 255.0f}};
    double aspect = (double)width / (height > 0 ? height : 1);
    for (int i = 0; st == SC_OK && i < n; ++i) {
        int k = front_to_back ? i : n - 1 - i; /* depth rank */
        float z = -(2.0f + 0.05f * (float)k);
        /* 10 % wider than the view at that depth (tan 30 deg = 0.577). */
        float ey = 1.1f * 0.57735f * -z, ex = (float)(ey * aspect);
        const float c[12] = {-ex, -ey, z, ex, -ey, z, ex, ey, z, -ex, ey, z};
        sc_constant_material m = {
            {colours[k & 1][0], colours[k & 1][1], colours[k & 1][2]}, alpha, 0.5f, 0.0f};
        st = add_object(s, 4, 2, m, err);
        if (st == SC_OK) {
            put_quad(&s->objects[s->count - 1].mesh, 0, c);
            s->objects[s->count - 1].object_id = k + 1;
        }
    }
    s->camera = camera_at(sc_v3(0, 0, 0), sc_v3(0, 0, -1), 0.1, 2.0 + 0.05 * n + 10.0, width, height);
    if (st != SC_OK)
        sc_stress_scene_free(s);
    return st;
}

/* xorshift64*: the scenes must not depend on the C library's rand. */
static double rnd(uint64_t *state)
{
    *state ^= *state >> 12, *state ^= *state << 25, *state ^= *state >> 27;
    return (double)((*state * 0x2545F4914F6CDD1DULL) >> 11) * 0x1.0p-53;
}

enum { TUBE_SEGMENTS = 24, TUBE_SIDES = 6 };

sc_status sc_stress_hairball(sc_stress_scene *s, int tubes, float alpha, unsigned seed, int width, int height,
                             sc_error *err)
{
    sc_status st = begin(s, "hairball", width, height, alpha, err);
    if (st == SC_OK && (tubes < 1 || tubes > 100000))
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "scene hairball: %d tubes, 1..100000", tubes);
    size_t rings = TUBE_SEGMENTS + 1;
    if (st == SC_OK)
        st = add_object(s, (size_t)tubes * rings * TUBE_SIDES, (size_t)tubes * TUBE_SEGMENTS * TUBE_SIDES * 2,
                        (sc_constant_material){{0.8f, 0.55f, 0.3f}, alpha, 0.4f, 0.0f}, err);
    if (st != SC_OK) {
        sc_stress_scene_free(s);
        return st;
    }
    sc_mesh *m = &s->objects[0].mesh;
    uint64_t state = 0x9E3779B97F4A7C15ULL ^ seed;
    const double radius = 0.02, step = 0.09;
    size_t v = 0, t = 0;
    for (int i = 0; i < tubes; ++i) {
        /* A walk with inertia from a random point in the ball, pulled back when it leaves it. */
        sc_vec3 p, d;
        do
            p = sc_v3(2 * rnd(&state) - 1, 2 * rnd(&state) - 1, 2 * rnd(&state) - 1);
        while (sc_v3_dot(p, p) > 1.0);
        do
            d = sc_v3(2 * rnd(&state) - 1, 2 * rnd(&state) - 1, 2 * rnd(&state) - 1);
        while (sc_v3_dot(d, d) > 1.0 || sc_v3_dot(d, d) < 1e-3);
        d = sc_v3_norm(d);
        size_t first = v;
        for (size_t r = 0; r < rings; ++r) {
            sc_vec3 jitter = sc_v3(rnd(&state) - 0.5, rnd(&state) - 0.5, rnd(&state) - 0.5);
            d = sc_v3_norm(sc_v3_add(d, sc_v3_scale(jitter, 0.6)));
            if (sc_v3_dot(p, p) > 0.8)
                d = sc_v3_norm(sc_v3_sub(d, sc_v3_scale(p, 0.5)));
            /* Frame perpendicular to d for the ring. */
            sc_vec3 a = fabs(d.x) < 0.9 ? sc_v3(1, 0, 0) : sc_v3(0, 1, 0);
            sc_vec3 u = sc_v3_norm(sc_v3_cross(d, a)), w = sc_v3_cross(d, u);
            for (int k = 0; k < TUBE_SIDES; ++k) {
                double phi = 6.283185307179586 * k / TUBE_SIDES;
                sc_vec3 q = sc_v3_add(
                    p, sc_v3_add(sc_v3_scale(u, radius * cos(phi)), sc_v3_scale(w, radius * sin(phi))));
                m->positions[3 * v] = (float)q.x, m->positions[3 * v + 1] = (float)q.y;
                m->positions[3 * v + 2] = (float)q.z - 3.0f; /* ball centred at (0, 0, -3) */
                ++v;
            }
            p = sc_v3_add(p, sc_v3_scale(d, step));
        }
        for (size_t r = 0; r < TUBE_SEGMENTS; ++r)
            for (uint32_t k = 0; k < TUBE_SIDES; ++k) {
                uint32_t a0 = (uint32_t)(first + r * TUBE_SIDES + k);
                uint32_t a1 = (uint32_t)(first + r * TUBE_SIDES + (k + 1) % TUBE_SIDES);
                uint32_t b0 = a0 + TUBE_SIDES, b1 = a1 + TUBE_SIDES;
                const uint32_t idx[6] = {a0, a1, b1, a0, b1, b0};
                memcpy(m->indices + 3 * t, idx, sizeof idx);
                t += 2;
            }
    }
    s->camera = camera_at(sc_v3(0, 0, 0), sc_v3(0, 0, -3), 0.5, 6.0, width, height);
    return SC_OK;
}

sc_status sc_stress_gallery(sc_stress_scene *s, int rows, float alpha, int width, int height, sc_error *err)
{
    sc_status st = begin(s, "gallery", width, height, alpha, err);
    if (st == SC_OK && (rows < 1 || rows > 64))
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "scene gallery: %d rows, 1..64", rows);
    /* Room x in [-2, 2], y in [0, 3], z in [-8, 0]: floor, ceiling, two side walls, far wall. */
    if (st == SC_OK)
        st = add_object(s, 20, 10, (sc_constant_material){{0.75f, 0.72f, 0.65f}, 1.0f, 0.8f, 0.0f}, err);
    if (st == SC_OK) {
        sc_mesh *m = &s->objects[0].mesh;
        const float walls[5][12] = {
            {-2, 0, 0, 2, 0, 0, 2, 0, -8, -2, 0, -8},   {-2, 3, 0, -2, 3, -8, 2, 3, -8, 2, 3, 0},
            {-2, 0, 0, -2, 0, -8, -2, 3, -8, -2, 3, 0}, {2, 0, 0, 2, 3, 0, 2, 3, -8, 2, 0, -8},
            {-2, 0, -8, 2, 0, -8, 2, 3, -8, -2, 3, -8},
        };
        for (size_t q = 0; q < 5; ++q)
            put_quad(m, q, walls[q]);
        st = add_object(s, (size_t)rows * 24, (size_t)rows * 12,
                        (sc_constant_material){{0.55f, 0.8f, 0.75f}, alpha, 0.1f, 0.0f}, err);
    }
    if (st != SC_OK) {
        sc_stress_scene_free(s);
        return st;
    }
    /* Windows 1.1 x 1.2, 3 across and 2 high per row, each row slightly rotated about y so that
     * panes of different rows cross in depth order across the image. */
    sc_mesh *m = &s->objects[1].mesh;
    size_t q = 0;
    for (int r = 0; r < rows; ++r) {
        float zc = -1.0f - 6.5f * (float)(r + 1) / (float)(rows + 1);
        float tilt = 0.12f * (float)((r % 3) - 1);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 2; ++j, ++q) {
                float x0 = -1.85f + 1.25f * (float)i, x1 = x0 + 1.1f, y0 = 0.2f + 1.35f * (float)j,
                      y1 = y0 + 1.2f;
                float z0 = zc + tilt * x0, z1 = zc + tilt * x1;
                const float c[12] = {x0, y0, z0, x1, y0, z1, x1, y1, z1, x0, y1, z0};
                put_quad(m, q, c);
            }
    }
    s->camera = camera_at(sc_v3(0, 1.5, -0.2), sc_v3(0, 1.4, -8), 0.1, 10.0, width, height);
    return SC_OK;
}

sc_status sc_stress_scene_add_box(sc_stress_scene *s, sc_vec3 lo, sc_vec3 hi, sc_constant_material m,
                                  sc_error *err)
{
    sc_status st = add_object(s, 24, 12, m, err);
    if (st != SC_OK)
        return st;
    const float x0 = (float)lo.x, y0 = (float)lo.y, z0 = (float)lo.z, x1 = (float)hi.x, y1 = (float)hi.y,
                z1 = (float)hi.z;
    /* counter-clockwise seen from outside */
    const float faces[6][12] = {
        {x0, y0, z1, x1, y0, z1, x1, y1, z1, x0, y1, z1}, {x1, y0, z0, x0, y0, z0, x0, y1, z0, x1, y1, z0},
        {x0, y0, z0, x0, y0, z1, x0, y1, z1, x0, y1, z0}, {x1, y0, z1, x1, y0, z0, x1, y1, z0, x1, y1, z1},
        {x0, y1, z1, x1, y1, z1, x1, y1, z0, x0, y1, z0}, {x0, y0, z0, x1, y0, z0, x1, y0, z1, x0, y0, z1},
    };
    for (size_t q = 0; q < 6; ++q)
        put_quad(&s->objects[s->count - 1].mesh, q, faces[q]);
    return SC_OK;
}

void sc_stress_scene_detach(sc_stress_scene *s)
{
    for (size_t i = 0; s->renderers && i < s->count; ++i)
        sc_mesh_renderer_destroy(s->renderers[i]);
    free(s->renderers);
    s->renderers = NULL;
}

void sc_stress_scene_free(sc_stress_scene *s)
{
    if (!s)
        return;
    sc_stress_scene_detach(s);
    for (size_t i = 0; i < s->count; ++i)
        sc_mesh_free(&s->objects[i].mesh);
    free(s->objects);
    memset(s, 0, sizeof *s);
}

sc_status sc_stress_scene_attach(sc_stress_scene *s, sc_frame *frame, sc_error *err)
{
    sc_stress_scene_detach(s);
    s->renderers = sc_calloc(s->count ? s->count : 1, sizeof *s->renderers);
    if (!s->renderers)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for scene %s", s->name);
    for (size_t i = 0; i < s->count; ++i) {
        sc_mesh_renderer_desc d = {
            .material = s->objects[i].material, .program = s->program, .object_id = s->objects[i].object_id};
        sc_status st = sc_mesh_renderer_create(frame, &s->objects[i].mesh, &d, &s->renderers[i], err);
        if (st == SC_OK)
            st = sc_mesh_renderer_add_to_frame(s->renderers[i], frame, err);
        if (st != SC_OK) {
            sc_error_prefix(err, "scene %s, object %zu", s->name, i);
            return st;
        }
    }
    sc_frame_set_camera(frame, &s->camera);
    return SC_OK;
}

size_t sc_stress_scene_triangles(const sc_stress_scene *s)
{
    size_t n = 0;
    for (size_t i = 0; i < s->count; ++i)
        n += s->objects[i].mesh.triangle_count;
    return n;
}
