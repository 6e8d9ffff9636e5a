/* Programmable materials spliced into the renderers (thesis §5.5.1, src/render/material/), on
 * the mesh renderer at 96 x 96 with the camera at the origin looking down -z (eye = world):
 *  - a GLSL error in a material is reported against the material file's line;
 *  - clip plane (materials/clip.json): no covered pixel beyond the plane, and every pixel the
 *    plain quad covers on the kept side is still covered (closed form: the plane x = c);
 *  - displacement: a quad at z = -3 moved by `offset` towards the eye has depth 3 - offset and
 *    covers exactly the pixels whose rays meet it there; a new uniform value takes effect
 *    without recompiling;
 *  - x-ray, glass and fade (materials/) on a sphere: the front fragment's alpha in the A-buffer
 *    equals, with n, v, p of the exact ray/sphere hit (C, closed forms), x-ray's
 *    mix(edge, centre, |n.v|), glass's Schlick Fresnel term, fade's smoothstep of |p|, and the
 *    thesis's Fig. 5.4 material (materials/fig54.json) its lens term times the depth fade, with
 *    the roughness its (white) texture gives;
 *  - see-through lens (materials/lens.json): inside the screen circle the quad behind shows,
 *    outside the lens quad itself;
 *  - a JSON material that never assigns sc_alpha compiles without the A-buffer (no A-buffer
 *    SSBO among the program's active resources), one that does with it;
 *  - a frame of opaque geometry only skips the A-buffer's clear and traversal (stale lists of the
 *    previous frame do not show; the image equals the A-buffer path's byte for byte);
 *  - programs are cached per (renderer, material); uniform values stay per object;
 *  - sampler2D from a PNG: a 2 x 2 texture on a quad gives every covered pixel the C bilinear
 *    lookup at its uv, sRGB-decoded, in the albedo channel. */
#include "support/eye_camera.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "io/png_write.h"
#include "render/frame.h"
#include "render/material/material.h"
#include "render/mesh/mesh_renderer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { W = 96, H = 96 };
static const double k_pi = 3.14159265358979323846;

static sc_camera eye_camera(void)
{
    return sc_test_eye_camera(W, H);
}

static sc_vec3 pixel_ray(int x, int y)
{
    return sc_test_pixel_ray(x, y, W, H);
}

static sc_material *material(const char *json, const char *name)
{
    sc_error err = {0};
    sc_material *m = NULL;
    if (sc_material_parse(json, name, NULL, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    return m;
}

static sc_material *builtin(const char *path)
{
    sc_error err = {0};
    sc_material *m = NULL;
    if (sc_material_load(path, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    return m;
}

/* A UV sphere (centre c, radius r) with exact vertex normals. */
static void sphere(sc_mesh *m, sc_vec3 c, double r, int nu, int nv)
{
    assert_int_equal(sc_mesh_init(m, (size_t)(nu + 1) * (nv + 1), (size_t)2 * nu * nv, NULL), SC_OK);
    m->normals = calloc(3 * m->vertex_count, sizeof(float));
    size_t k = 0;
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i, ++k) {
            double th = k_pi * j / nv, ph = 2 * k_pi * i / nu;
            double n[3] = {sin(th) * cos(ph), cos(th), sin(th) * sin(ph)};
            for (int a = 0; a < 3; ++a)
                m->normals[3 * k + a] = (float)n[a];
            m->positions[3 * k] = (float)(c.x + r * n[0]);
            m->positions[3 * k + 1] = (float)(c.y + r * n[1]);
            m->positions[3 * k + 2] = (float)(c.z + r * n[2]);
        }
    uint32_t *t = m->indices;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            uint32_t a = (uint32_t)(j * (nu + 1) + i), b = a + 1, cc = a + (uint32_t)nu + 1, d = cc + 1;
            *t++ = a, *t++ = cc, *t++ = b, *t++ = b, *t++ = cc, *t++ = d;
        }
}

typedef struct rig {
    sc_frame *frame;
    sc_mesh mesh;
    sc_mesh_renderer *mr;
} rig;

static sc_status rig_begin(rig *g, sc_gpu_context *gpu, sc_mesh mesh, const sc_material *m,
                           sc_constant_material base, sc_error *err)
{
    memset(g, 0, sizeof *g);
    g->mesh = mesh;
    if (sc_frame_create(gpu, &(sc_frame_desc){.width = W, .height = H, .no_fxaa = true}, &g->frame, err) !=
        SC_OK)
        fail_msg("frame: %s", err->message);
    sc_camera cam = eye_camera();
    sc_frame_set_camera(g->frame, &cam);
    sc_status st = sc_mesh_renderer_create(
        g->frame, &g->mesh, &(sc_mesh_renderer_desc){.material = base, .program = m, .object_id = 1}, &g->mr,
        err);
    if (st == SC_OK)
        assert_int_equal(sc_frame_add_geometry(g->frame, sc_mesh_renderer_draw, g->mr, err), SC_OK);
    return st;
}

static void rig_render(rig *g, float *depth, int *ids)
{
    sc_error err = {0};
    if (sc_frame_render(g->frame, &err) != SC_OK)
        fail_msg("render: %s", err.message);
    const sc_gbuffer *gb = sc_frame_gbuffer(g->frame);
    if (depth)
        assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_DEPTH, depth, W * H * sizeof(float), &err), SC_OK);
    if (ids)
        assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, W * H * 2 * sizeof(int), &err), SC_OK);
}

static void rig_end(rig *g)
{
    sc_mesh_renderer_destroy(g->mr);
    sc_frame_destroy(g->frame);
    sc_mesh_free(&g->mesh);
}

static const sc_constant_material k_white = {{1, 1, 1}, 1, 0.5f, 0};

static void test_glsl_error_names_material_line(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    /* Line 5 uses an undeclared identifier; line 4 is fine. */
    sc_material *m = material("{\n"
                              "  \"name\": \"broken\",\n"
                              "  \"visibility\": [\n"
                              "    \"sc_roughness = 0.2;\",\n"
                              "    \"sc_albedo = vec3(no_such_variable);\"\n"
                              "  ]\n"
                              "}\n",
                              "materials/broken.json");
    sc_mesh mesh;
    sc_test_eye_quad(&mesh, -3, 1, true);
    rig g;
    sc_error err = {0};
    assert_int_equal(rig_begin(&g, gpu, mesh, m, k_white, &err), SC_ERR_GPU);
    if (strcmp(err.file, "materials/broken.json") || err.line != 5)
        fail_msg("error reported at %s:%d: %s", err.file, err.line, err.message);
    assert_non_null(strstr(err.message, "materials/broken.json:5:"));
    rig_end(&g);
    sc_material_destroy(m);
    /* The compile error also went to the context's debug log: drain it. */
    sc_error log = {0};
    assert_true(sc_gpu_context_take_errors(gpu, &log) > 0);
    sc_test_gpu_assert_clean(gpu);
}

/* The plane x = 0.3 cuts the quad z = -3 (|x| <= 1). A pixel centre's ray hits the quad at
 * x = 3 d.x; pixels within 1e-4 of the plane are left out (float interpolation of the eye
 * position, ~1e-6). */
static void test_clip_plane(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_material *clip = builtin("materials/clip.json");
    sc_error err = {0};
    assert_int_equal(sc_material_set(clip, "plane", (const float[]){1, 0, 0, 0.3f}, 4, &err), SC_OK);
    float *depth = malloc(W * H * sizeof(float));
    int *ids = malloc(W * H * 2 * sizeof(int)), *plain = malloc(W * H * 2 * sizeof(int));
    for (int pass = 0; pass < 2; ++pass) {
        sc_mesh mesh;
        sc_test_eye_quad(&mesh, -3, 1, true);
        rig g;
        assert_int_equal(rig_begin(&g, gpu, mesh, pass ? clip : NULL, k_white, &err), SC_OK);
        rig_render(&g, depth, pass ? ids : plain);
        rig_end(&g);
    }
    int kept = 0, cut = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int i = y * W + x;
            const double px = 3.0 * pixel_ray(x, y).x;
            if (fabs(px - 0.3) < 1e-4 || plain[2 * i] != 1)
                continue;
            if (px > 0.3) {
                if (ids[2 * i] == 1)
                    fail_msg("pixel (%d, %d) at x = %.4f beyond the plane is covered", x, y, px);
                ++cut;
            } else {
                if (ids[2 * i] != 1)
                    fail_msg("pixel (%d, %d) at x = %.4f on the kept side was dropped", x, y, px);
                ++kept;
            }
        }
    assert_true(kept > 100 && cut > 100);
    free(depth), free(ids), free(plain);
    sc_material_destroy(clip);
    sc_test_gpu_assert_clean(gpu);
}

static void test_displacement_and_uniform_update(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_material *m = material("{\"uniforms\": [{\"name\": \"offset\", \"type\": \"float\", \"value\": 0.5}],"
                              " \"displacement\": [\"sc_position.z += offset;\"]}",
                              "lift.json");
    sc_mesh mesh;
    sc_test_eye_quad(&mesh, -3, 0.5, true);
    rig g;
    sc_error err = {0};
    assert_int_equal(rig_begin(&g, gpu, mesh, m, k_white, &err), SC_OK);
    const GLuint program = sc_mesh_renderer_program(g.mr);
    float *depth = malloc(W * H * sizeof(float));
    int *ids = malloc(W * H * 2 * sizeof(int));
    const float offsets[2] = {0.5f, 0.25f};
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(sc_material_set(m, "offset", &offsets[k], 1, &err), SC_OK);
        rig_render(&g, depth, ids);
        const double want = 3.0 - offsets[k];
        int covered = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                /* The displaced quad |x|, |y| <= 0.5 at depth `want` covers the pixel centre iff
                 * its ray meets it there (closed form; 1e-4 band at the edges left out). */
                const sc_vec3 d = pixel_ray(x, y);
                const double ex = fabs(want * d.x) - 0.5, ey = fabs(want * d.y) - 0.5;
                const int i = y * W + x;
                if (fabs(ex) < 1e-4 || fabs(ey) < 1e-4)
                    continue;
                if ((ids[2 * i] == 1) != (ex < 0 && ey < 0))
                    fail_msg("offset %g: pixel (%d, %d) coverage %d, closed form %d", offsets[k], x, y,
                             ids[2 * i] == 1, ex < 0 && ey < 0);
                if (ids[2 * i] != 1)
                    continue;
                ++covered;
                if (fabs(depth[i] - want) > 1e-5)
                    fail_msg("offset %g: depth %.7f at pixel (%d, %d), want %.7f", offsets[k], depth[i], x, y,
                             want);
            }
        assert_true(covered > 500);
    }
    assert_int_equal(sc_mesh_renderer_program(g.mr), program); /* no recompilation */
    free(depth), free(ids);
    rig_end(&g);
    sc_material_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

/* Sphere of radius 1 at (0, 0, -4), 96 x 48 quads with exact vertex normals. Where |n.v| >= 0.2
 * the faceted surface's hit and interpolated normal differ from the exact sphere's by < 1e-3
 * in |n.v|, which moves alpha by < 1e-3; alpha is stored as 8 bits (0.5/255). 0.01 fails a
 * material using n.v squared or the normal of the wrong side by far (errors > 0.05). */
/* Renders a unit sphere at (0, 0, -4) with material m (A-buffer path) and checks the alpha of
 * each covered pixel's front fragment against want(p, |n.v|) of the exact ray/sphere hit p with
 * normal n and view direction v (closed forms in C). Pixels at grazing angles (|n.v| < 0.2,
 * where the tessellation's normals stray) and where want leaves (0.02, 0.98) (the fragment is
 * then discarded or opaque) are skipped. roughness >= 0: the fragment's roughness must be it too
 * (within the record's 8 bits). Returns the number checked. */
static int check_sphere_alpha(sc_gpu_context *gpu, const sc_material *m, double (*want)(sc_vec3 p, double nv),
                              double roughness, const char *name)
{
    sc_mesh mesh;
    const sc_vec3 c = sc_v3(0, 0, -4);
    sphere(&mesh, c, 1.0, 96, 48);
    rig g;
    sc_error err = {0};
    assert_int_equal(rig_begin(&g, gpu, mesh, m, k_white, &err), SC_OK);
    rig_render(&g, NULL, NULL);
    uint32_t *heads = NULL;
    sc_abuffer_record *nodes = NULL;
    size_t n_nodes = 0;
    assert_int_equal(sc_abuffer_read_lists(sc_frame_abuffer(g.frame), &heads, &nodes, &n_nodes, &err), SC_OK);
    int checked = 0;
    double worst = 0;
    for (int y = 0; y < H; ++y)
        for (int xx = 0; xx < W; ++xx) {
            sc_vec3 d = sc_v3_norm(pixel_ray(xx, y));
            /* |t d - c|^2 = 1 */
            const double b = sc_v3_dot(d, c), disc = b * b - (sc_v3_dot(c, c) - 1.0);
            if (disc <= 0)
                continue;
            const sc_vec3 p = sc_v3_scale(d, b - sqrt(disc));
            const double nv = fabs(sc_v3_dot(sc_v3_sub(p, c), d)), w = want(p, nv);
            if (nv < 0.2 || w <= 0.02 || w >= 0.98)
                continue;
            /* The front fragment: the smallest depth in the pixel's list. */
            float best = INFINITY;
            uint32_t rgba = 0, material = 0;
            for (uint32_t k = heads[y * W + xx]; k; k = nodes[k - 1].next)
                if (nodes[k - 1].depth < best)
                    best = nodes[k - 1].depth, rgba = nodes[k - 1].albedo_alpha,
                    material = nodes[k - 1].material;
            if (!(best < INFINITY))
                fail_msg("%s: pixel (%d, %d) on the sphere has no A-buffer fragment", name, xx, y);
            const double alpha = (rgba >> 24) / 255.0;
            worst = fmax(worst, fabs(alpha - w));
            if (fabs(alpha - w) > 0.01)
                fail_msg("%s: pixel (%d, %d): alpha %.4f, want %.4f (|n.v| = %.4f)", name, xx, y, alpha, w,
                         nv);
            if (roughness >= 0 && fabs((material & 0xffu) / 255.0 - roughness) > 1.0 / 255)
                fail_msg("%s: pixel (%d, %d): roughness %u / 255, want %.4f", name, xx, y, material & 0xffu,
                         roughness);
            ++checked;
        }
    print_message("%s: %d pixels, worst |alpha - closed form| %.4f\n", name, checked, worst);
    free(heads), free(nodes);
    rig_end(&g);
    return checked;
}

static double xray_alpha(sc_vec3 p, double nv)
{
    (void)p;
    const double edge = 0.9, centre = 0.05; /* materials/xray.json's defaults */
    return edge + (centre - edge) * nv;
}

/* Schlick's approximation with F0 from ior 1.5, base_alpha 0.08 (materials/glass.json). */
static double glass_alpha(sc_vec3 p, double nv)
{
    (void)p;
    const double ior = 1.5, base = 0.08, f0 = pow((ior - 1) / (ior + 1), 2);
    const double fresnel = f0 + (1 - f0) * pow(1 - nv, 5);
    return fmin(fmax(base + (1 - base) * fresnel, 0), 1);
}

/* smoothstep(3.2, 3.8, |p|), the uniforms the fade test sets. */
static double fade_alpha(sc_vec3 p, double nv)
{
    (void)nv;
    const double t = fmin(fmax((sc_v3_len(p) - 3.2) / (3.8 - 3.2), 0), 1);
    return t * t * (3 - 2 * t);
}

/* Thesis Fig. 5.4 (materials/fig54.json) with its textures left white (roughness and alpha 1),
 * the lens at (0.45, 0.55) of the viewport with radius 0.2 and fade_dst 5:
 *   alpha = clamp(|lens_pos - pixel / viewport| / lens_rad, 0, 1) * smoothstep(0, 1, -p.z / fade_dst),
 * the pixel being where the exact hit p projects (the eye camera: x / -z = tan(30°) at the edge). */
static double fig54_alpha(sc_vec3 p, double nv)
{
    (void)nv;
    const double sx = (p.x / -p.z / SC_TEST_TAN_HALF_FOV + 1) / 2,
                 sy = (p.y / -p.z / SC_TEST_TAN_HALF_FOV + 1) / 2;
    const double lens = fmin(hypot(sx - 0.45, sy - 0.55) / 0.2, 1);
    const double t = fmin(fmax(-p.z / 5, 0), 1);
    return lens * t * t * (3 - 2 * t);
}

/* See-through lens (materials/lens.json), centre moved to (0.3, 0.6) as the viewer does with the
 * mouse: over an opaque quad (object 2), a view-filling quad with the lens (object 1) leaves
 * every pixel whose centre lies inside the screen circle (radius - rim, in viewport heights)
 * showing the quad behind it, and keeps every pixel outside the radius itself (a one-pixel band
 * at the rim is not judged). */
static void test_lens(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_material *lens = builtin("materials/lens.json");
    const float centre[2] = {0.3f, 0.6f}, radius = 0.25f, rim = 0.02f;
    assert_int_equal(sc_material_set(lens, "centre", centre, 2, &err), SC_OK);
    sc_mesh front, back;
    sc_test_eye_quad(&front, -2, 1.5, true);
    sc_test_eye_quad(&back, -3, 2.5, true);
    rig g;
    assert_int_equal(rig_begin(&g, gpu, front, lens, k_white, &err), SC_OK);
    sc_mesh_renderer *behind = NULL;
    assert_int_equal(sc_mesh_renderer_create(g.frame, &back,
                                             &(sc_mesh_renderer_desc){.material = k_white, .object_id = 2},
                                             &behind, &err),
                     SC_OK);
    assert_int_equal(sc_frame_add_opaque_geometry(g.frame, sc_mesh_renderer_draw, behind, &err), SC_OK);
    int *ids = malloc(W * H * 2 * sizeof(int));
    rig_render(&g, NULL, ids);
    int inside = 0, outside = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double dx = (x + 0.5 - centre[0] * W) / H, dy = (y + 0.5 - centre[1] * H) / H;
            const double r = sqrt(dx * dx + dy * dy);
            const int id = ids[2 * (y * W + x)];
            if (r < radius - rim - 1.0 / H) {
                if (id != 2)
                    fail_msg("pixel (%d, %d) inside the lens (r = %.3f) shows object %d, not the one behind",
                             x, y, r, id);
                ++inside;
            } else if (r > radius + 1.0 / H) {
                if (id != 1)
                    fail_msg("pixel (%d, %d) outside the lens (r = %.3f) shows object %d", x, y, r, id);
                ++outside;
            }
        }
    print_message("lens: %d pixels inside, %d outside\n", inside, outside);
    assert_true(inside > 1000 && outside > 3000);
    free(ids);
    sc_mesh_renderer_destroy(behind);
    sc_mesh_free(&back);
    rig_end(&g);
    sc_material_destroy(lens);
    sc_test_gpu_assert_clean(gpu);
}

static void test_alpha_on_sphere(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_material *x = builtin("materials/xray.json"), *glass = builtin("materials/glass.json");
    sc_material *fade = builtin("materials/fade.json");
    assert_int_equal(sc_material_set(fade, "fade_start", (const float[]){3.2f}, 1, &err), SC_OK);
    assert_int_equal(sc_material_set(fade, "fade_end", (const float[]){3.8f}, 1, &err), SC_OK);
    sc_material *fig54 = builtin("materials/fig54.json");
    assert_int_equal(sc_material_set(fig54, "lens_pos", (const float[]){0.45f, 0.55f}, 2, &err), SC_OK);
    assert_int_equal(sc_material_set(fig54, "lens_rad", (const float[]){0.2f}, 1, &err), SC_OK);
    assert_int_equal(sc_material_set(fig54, "fade_dst", (const float[]){5.0f}, 1, &err), SC_OK);
    assert_true(check_sphere_alpha(gpu, x, xray_alpha, -1, "x-ray") > 500);
    assert_true(check_sphere_alpha(gpu, glass, glass_alpha, -1, "glass") > 500);
    assert_true(check_sphere_alpha(gpu, fade, fade_alpha, -1, "fade") > 200);
    /* roughness 1: the white roughness texture, not the constant material's 0.5 */
    assert_true(check_sphere_alpha(gpu, fig54, fig54_alpha, 1.0, "fig54") > 500);
    sc_material_destroy(x), sc_material_destroy(glass), sc_material_destroy(fade), sc_material_destroy(fig54);
    sc_test_gpu_assert_clean(gpu);
}

static void test_opaque_json_material_has_no_abuffer(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    static const struct {
        const char *file;
        bool abuffer;
    } cases[] = {{"materials/pbr.json", false},
                 {"materials/clip.json", false},
                 {"materials/xray.json", true},
                 {"materials/glass.json", true}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        sc_material *m = builtin(cases[i].file);
        sc_mesh mesh;
        sc_test_eye_quad(&mesh, -3, 1, true);
        rig g;
        sc_error err = {0};
        assert_int_equal(rig_begin(&g, gpu, mesh, m, k_white, &err), SC_OK);
        const GLuint p = sc_mesh_renderer_program(g.mr);
        assert_true(sc_test_program_has_ssbo(p, "sc_mesh_indices"));
        if (sc_test_program_has_ssbo(p, "sc_abuffer_nodes") != cases[i].abuffer)
            fail_msg("%s: A-buffer SSBO %s", cases[i].file, cases[i].abuffer ? "missing" : "present");
        rig_render(&g, NULL, NULL);
        rig_end(&g);
        sc_material_destroy(m);
    }
    sc_test_gpu_assert_clean(gpu);
}

/* A frame of opaque geometry only skips the A-buffer: the frame before it filled the A-buffer
 * with a transparent quad in front of everything, the opaque frame neither clears nor walks it,
 * and its image equals, byte for byte, that of a fresh frame which ran the A-buffer path with
 * empty lists. Had the compositor walked the stale lists, the transparent quad would show. */
static void test_opaque_frame_skips_abuffer(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_mesh glass_mesh, opaque_mesh, fresh_mesh;
    sc_test_eye_quad(&glass_mesh, -2, 1, true);
    sc_test_eye_quad(&opaque_mesh, -3, 0.5, true);
    sc_test_eye_quad(&fresh_mesh, -3, 0.5, true);
    sc_frame *frame = NULL, *fresh = NULL;
    const sc_frame_desc fd = {.width = W, .height = H, .no_fxaa = true};
    assert_int_equal(sc_frame_create(gpu, &fd, &frame, &err), SC_OK);
    assert_int_equal(sc_frame_create(gpu, &fd, &fresh, &err), SC_OK);
    const sc_camera cam = eye_camera();
    sc_frame_set_camera(frame, &cam);
    sc_frame_set_camera(fresh, &cam);
    sc_mesh_renderer *glass = NULL, *opaque = NULL, *fresh_opaque = NULL;
    const sc_constant_material half = {{0.9f, 0.2f, 0.1f}, 0.5f, 0.5f, 0};
    assert_int_equal(sc_mesh_renderer_create(frame, &glass_mesh,
                                             &(sc_mesh_renderer_desc){.material = half, .object_id = 1},
                                             &glass, &err),
                     SC_OK);
    assert_int_equal(sc_mesh_renderer_create(frame, &opaque_mesh,
                                             &(sc_mesh_renderer_desc){.material = k_white, .object_id = 2},
                                             &opaque, &err),
                     SC_OK);
    assert_int_equal(sc_mesh_renderer_create(fresh, &fresh_mesh,
                                             &(sc_mesh_renderer_desc){.material = k_white, .object_id = 2},
                                             &fresh_opaque, &err),
                     SC_OK);
    assert_true(sc_mesh_renderer_transparent(glass) && !sc_mesh_renderer_transparent(opaque));
    assert_int_equal(sc_frame_add_geometry(frame, sc_mesh_renderer_draw, glass, &err), SC_OK);
    assert_int_equal(sc_frame_add_opaque_geometry(frame, sc_mesh_renderer_draw, opaque, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame, &err), SC_OK);
    assert_true(sc_frame_abuffer_used(frame));
    assert_true(sc_frame_abuffer(frame)->last_needed > 100);

    sc_frame_clear_geometry(frame);
    assert_int_equal(sc_frame_add_opaque_geometry(frame, sc_mesh_renderer_draw, opaque, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame, &err), SC_OK);
    assert_false(sc_frame_abuffer_used(frame));
    assert_int_equal(sc_frame_abuffer(frame)->last_needed, 0);
    /* The fresh frame takes the A-buffer path (geometry added as possibly transparent). */
    assert_int_equal(sc_frame_add_geometry(fresh, sc_mesh_renderer_draw, fresh_opaque, &err), SC_OK);
    assert_int_equal(sc_frame_render(fresh, &err), SC_OK);
    assert_true(sc_frame_abuffer_used(fresh));
    uint8_t *a = malloc(W * H * 4), *b = malloc(W * H * 4);
    assert_int_equal(sc_frame_read_color(frame, a, W * H * 4, &err), SC_OK);
    assert_int_equal(sc_frame_read_color(fresh, b, W * H * 4, &err), SC_OK);
    assert_memory_equal(a, b, W * H * 4);
    free(a), free(b);
    sc_mesh_renderer_destroy(glass), sc_mesh_renderer_destroy(opaque), sc_mesh_renderer_destroy(fresh_opaque);
    sc_frame_destroy(frame), sc_frame_destroy(fresh);
    sc_mesh_free(&glass_mesh), sc_mesh_free(&opaque_mesh), sc_mesh_free(&fresh_mesh);
    sc_test_gpu_assert_clean(gpu);
}

/* Programs are cached per (renderer, material): two meshes with one material share a program
 * and compile once; a different material compiles anew; a renderer created again for the same
 * pair compiles nothing (the cache keeps the released program). Uniform values stay per object:
 * the two sharing meshes, given different tints, keep their own colours. */
static void test_program_cache(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_material *xray = builtin("materials/xray.json"), *other = builtin("materials/xray.json");
    sc_material *pbr = builtin("materials/pbr.json");
    assert_int_equal(sc_material_set(other, "tint", (const float[]){1, 0, 0}, 3, &err), SC_OK);
    sc_frame *frame = NULL;
    assert_int_equal(
        sc_frame_create(gpu, &(sc_frame_desc){.width = W, .height = H, .no_fxaa = true}, &frame, &err),
        SC_OK);
    const sc_camera cam = eye_camera();
    sc_frame_set_camera(frame, &cam);
    sc_program_cache *cache = sc_frame_program_cache(frame);
    const int before = sc_program_cache_compiles(cache);
    sc_mesh meshes[3];
    sc_mesh_renderer *r[3] = {NULL};
    const sc_material *mats[3] = {xray, other, pbr};
    for (int i = 0; i < 3; ++i) {
        sc_test_eye_quad(&meshes[i], -3 - i, 0.5, true);
        assert_int_equal(
            sc_mesh_renderer_create(
                frame, &meshes[i],
                &(sc_mesh_renderer_desc){.material = k_white, .program = mats[i], .object_id = i + 1}, &r[i],
                &err),
            SC_OK);
    }
    assert_int_equal(sc_mesh_renderer_program(r[0]), sc_mesh_renderer_program(r[1]));
    assert_int_not_equal(sc_mesh_renderer_program(r[0]), sc_mesh_renderer_program(r[2]));
    /* x-ray writes alpha: its program and its opaque-speculative twin (frame.c); pbr: one. */
    assert_int_equal(sc_program_cache_compiles(cache) - before, 3);
    const GLuint shared = sc_mesh_renderer_program(r[1]);
    sc_mesh_renderer_destroy(r[1]);
    assert_int_equal(sc_mesh_renderer_create(
                         frame, &meshes[1],
                         &(sc_mesh_renderer_desc){.material = k_white, .program = other, .object_id = 2},
                         &r[1], &err),
                     SC_OK);
    assert_int_equal(sc_mesh_renderer_program(r[1]), shared);
    assert_int_equal(sc_program_cache_compiles(cache) - before, 3);
    /* Side by side: the x-ray (default blue tint) and its red twin keep their own tints. */
    sc_mesh_free(&meshes[0]), sc_mesh_free(&meshes[1]);
    const float left[12] = {-1, -0.5f, -3, -0.1f, -0.5f, -3, -0.1f, 0.5f, -3, -1, 0.5f, -3};
    const float right[12] = {0.1f, -0.5f, -3, 1, -0.5f, -3, 1, 0.5f, -3, 0.1f, 0.5f, -3};
    for (int i = 0; i < 2; ++i) {
        sc_mesh_renderer_destroy(r[i]);
        sc_test_eye_quad(&meshes[i], -3, 0.5, true);
        memcpy(meshes[i].positions, i ? right : left, sizeof left);
        assert_int_equal(
            sc_mesh_renderer_create(
                frame, &meshes[i],
                &(sc_mesh_renderer_desc){.material = k_white, .program = mats[i], .object_id = i + 1}, &r[i],
                &err),
            SC_OK);
        assert_int_equal(sc_frame_add_geometry(frame, sc_mesh_renderer_draw, r[i], &err), SC_OK);
    }
    assert_int_equal(sc_frame_render(frame, &err), SC_OK);
    uint32_t *heads = NULL;
    sc_abuffer_record *nodes = NULL;
    size_t n = 0;
    assert_int_equal(sc_abuffer_read_lists(sc_frame_abuffer(frame), &heads, &nodes, &n, &err), SC_OK);
    const int y = H / 2, xl = W / 2 - W / 8, xr = W / 2 + W / 8;
    assert_true(heads[y * W + xl] && heads[y * W + xr]);
    const uint32_t cl = nodes[heads[y * W + xl] - 1].albedo_alpha,
                   cr = nodes[heads[y * W + xr] - 1].albedo_alpha;
    /* xray tint (0.25, 0.6, 1.0) vs (1, 0, 0), packUnorm4x8: red in the low byte. */
    assert_int_equal(cl & 0xff, 64);
    assert_int_equal((cl >> 16) & 0xff, 255);
    assert_int_equal(cr & 0xff, 255);
    assert_int_equal((cr >> 16) & 0xff, 0);
    free(heads), free(nodes);
    for (int i = 0; i < 3; ++i) {
        sc_mesh_renderer_destroy(r[i]);
        sc_mesh_free(&meshes[i]);
    }
    sc_frame_destroy(frame);
    sc_material_destroy(xray), sc_material_destroy(other), sc_material_destroy(pbr);
    sc_test_gpu_assert_clean(gpu);
}

static double srgb_to_linear(double c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* Bilinear lookup with GL_REPEAT in a 2 x 2 RGBA8 image (rows bottom-up), channel ch, 0..1. */
static double bilinear(const uint8_t *img, double u, double v, int ch)
{
    const double s = 2 * u - 0.5, t = 2 * v - 0.5, fs = s - floor(s), ft = t - floor(t);
    const int i0 = ((int)floor(s) % 2 + 2) % 2, j0 = ((int)floor(t) % 2 + 2) % 2, i1 = (i0 + 1) % 2,
              j1 = (j0 + 1) % 2;
#define T(i, j) (img[4 * (2 * (j) + (i)) + ch] / 255.0)
    return (1 - ft) * ((1 - fs) * T(i0, j0) + fs * T(i1, j0)) + ft * ((1 - fs) * T(i0, j1) + fs * T(i1, j1));
#undef T
}

/* A 2 x 2 PNG on the quad z = -3, |x|, |y| <= 1, uv = ((x, y) + 1) / 2: every covered pixel's
 * albedo is the C bilinear lookup at its centre's uv, sRGB-decoded. GL interpolates with 8-bit
 * weights (1/256 of a texel step) and stores albedo in 8 bits, and the decode's slope is at most
 * 2.4 near 1: 4/255. A flipped or transposed image, a missing decode or nearest filtering fail
 * by tens of levels. */
static void test_texture_from_png(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    /* PNG rows top-down: top row (v = 0.75) red, green; bottom row (v = 0.25) blue, white. */
    const uint8_t png[16] = {200, 0, 0, 255, 0, 150, 0, 255, 0, 0, 100, 255, 255, 255, 255, 255};
    const uint8_t *top = png, *bottom = png + 8;
    uint8_t up[16]; /* bottom-up, as the texture holds it */
    memcpy(up, bottom, 8), memcpy(up + 8, top, 8);
    char path[] = "/tmp/sc_material_png_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    sc_error err = {0};
    assert_int_equal(sc_png_write(path, 2, 2, 4, png, false, &err), SC_OK);
    sc_material *m = builtin("materials/pbr.json");
    assert_int_equal(sc_material_set_texture(m, "base_color", path, &err), SC_OK);
    assert_int_equal(sc_material_set(m, "use_texture", (const float[]){1}, 1, &err), SC_OK);
    remove(path);
    sc_mesh mesh;
    sc_test_eye_quad(&mesh, -3, 1, true);
    rig g;
    assert_int_equal(rig_begin(&g, gpu, mesh, m, k_white, &err), SC_OK);
    int *ids = malloc(W * H * 2 * sizeof(int));
    rig_render(&g, NULL, ids);
    uint8_t *albedo = malloc(W * H * 4);
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(g.frame), SC_GBUFFER_ALBEDO, albedo, W * H * 4, &err),
                     SC_OK);
    int checked = 0;
    double worst = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (ids[2 * (y * W + x)] != 1)
                continue;
            const sc_vec3 d = pixel_ray(x, y);
            const double u = (3 * d.x + 1) / 2, v = (3 * d.y + 1) / 2;
            for (int ch = 0; ch < 3; ++ch) {
                const double want = srgb_to_linear(bilinear(up, u, v, ch));
                const double got = albedo[4 * (y * W + x) + ch] / 255.0;
                worst = fmax(worst, fabs(got - want));
                if (fabs(got - want) > 4.0 / 255)
                    fail_msg("pixel (%d, %d) uv (%.3f, %.3f) channel %d: %.1f, want %.1f", x, y, u, v, ch,
                             255 * got, 255 * want);
            }
            ++checked;
        }
    print_message("texture: %d pixels, worst %.2f / 255\n", checked, 255 * worst);
    assert_true(checked > 1000);
    free(albedo), free(ids);
    rig_end(&g);
    sc_material_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glsl_error_names_material_line),
        cmocka_unit_test(test_clip_plane),
        cmocka_unit_test(test_displacement_and_uniform_update),
        cmocka_unit_test(test_alpha_on_sphere),
        cmocka_unit_test(test_lens),
        cmocka_unit_test(test_opaque_json_material_has_no_abuffer),
        cmocka_unit_test(test_opaque_frame_skips_abuffer),
        cmocka_unit_test(test_program_cache),
        cmocka_unit_test(test_texture_from_png),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
