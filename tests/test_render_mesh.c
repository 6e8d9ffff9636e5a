/* The frame framework end to end with the triangle-mesh renderer (src/render), at 128 x 128 or
 * smaller on llvmpipe:
 *  - G-buffer linear depth and normal of a tilted plane equal the ray/plane intersection at
 *    every covered pixel centre;
 *  - face ids equal the triangle that contains the pixel centre (C point-in-triangle test);
 *  - transparent layers over an opaque one composite to the closed-form front-to-back blend, in
 *    any draw order and with both insertion variants;
 *  - a tiny A-buffer budget grows and re-renders to the image of a large budget, byte-exact;
 *  - FXAA changes only pixels next to a geometric edge;
 *  - imported vertex normals are interpolated across a triangle (not the face normal);
 *  - an opaque material compiles without the A-buffer (no A-buffer SSBO among the program's
 *    active resources, thesis §5.6), a transparent one with it, for every strategy;
 *  - a real STL model (imported through assimp) renders without GL errors at depths inside its bounding
 * sphere. */
#include "support/eye_camera.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "io/mesh_import.h"
#include "render/frame.h"
#include "render/gbuffer_save.h"
#include "render/mesh/mesh_renderer.h"
#include "render/shading.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 128, H = 128 };

static void quad(sc_mesh *m, const float corners[12])
{
    assert_int_equal(sc_mesh_init(m, 4, 2, NULL), SC_OK);
    memcpy(m->positions, corners, 12 * sizeof(float));
    const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    memcpy(m->indices, idx, sizeof idx);
}

typedef struct scene {
    sc_frame *frame;
    sc_mesh meshes[4];
    sc_mesh_renderer *renderers[4];
    int count;
} scene;

static void scene_begin(scene *s, sc_gpu_context *gpu, const sc_frame_desc *desc)
{
    memset(s, 0, sizeof *s);
    sc_error err = {0};
    if (sc_frame_create(gpu, desc, &s->frame, &err) != SC_OK)
        fail_msg("frame: %s", err.message);
    sc_camera cam = sc_test_eye_camera(desc->width, desc->height);
    sc_frame_set_camera(s->frame, &cam);
}

static void scene_add(scene *s, const float corners[12], sc_constant_material mat, int object_id)
{
    sc_error err = {0};
    quad(&s->meshes[s->count], corners);
    if (sc_mesh_renderer_create(s->frame, &s->meshes[s->count],
                                &(sc_mesh_renderer_desc){.material = mat, .object_id = object_id},
                                &s->renderers[s->count], &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_int_equal(sc_frame_add_geometry(s->frame, sc_mesh_renderer_draw, s->renderers[s->count], &err),
                     SC_OK);
    s->count++;
}

static void scene_render(scene *s, uint8_t *rgba, int w, int h)
{
    sc_error err = {0};
    if (sc_frame_render(s->frame, &err) != SC_OK)
        fail_msg("render: %s", err.message);
    if (rgba)
        assert_int_equal(sc_frame_read_color(s->frame, rgba, (size_t)w * h * 4, &err), SC_OK);
}

static void scene_end(scene *s)
{
    for (int i = 0; i < s->count; ++i) {
        sc_mesh_renderer_destroy(s->renderers[i]);
        sc_mesh_free(&s->meshes[i]);
    }
    sc_frame_destroy(s->frame);
}

static sc_constant_material flat(float r, float g, float b, float a)
{
    return (sc_constant_material){{r, g, b}, a, 0.5f, 0.0f};
}

/* Plane z = -2.5 + 0.5 x (a tilted quad): every covered pixel's depth is the ray parameter
 * 2.5 / (1 + 0.5 d.x) (ray d with d.z = -1), its normal (-0.5, 0, 1)/|.|. Float interpolation of
 * the eye position is good to ~1e-6 relative (measured: 5e-7 absolute); 1e-5 leaves margin, and
 * a depth that was window-space z, or evaluated half a pixel off (~5e-3 here), fails. The normal
 * is stored as RGBA16F (11-bit mantissa, measured error 6e-4): 2e-3. */
static void test_gbuffer_depth_and_normal(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    scene s;
    scene_begin(&s, gpu, &(sc_frame_desc){.width = W, .height = H});
    const float tilted[12] = {-1, -1, -3, 1, -1, -2, 1, 1, -2, -1, 1, -3};
    scene_add(&s, tilted, flat(0.6f, 0.6f, 0.6f, 1), 3);
    scene_render(&s, NULL, W, H);
    /* The first frame of the context: its pass times are intervals, not clock readings (a unit
     * check, not a performance bound; GL_TIME_ELAPSED on llvmpipe returned 2.6e12 ns here). */
    sc_pipeline *pipe = sc_frame_pipeline(s.frame);
    for (int i = 0; i < sc_pipeline_pass_count(pipe); ++i)
        if (sc_pipeline_pass_enabled(pipe, i))
            assert_true(sc_pipeline_pass_ms(pipe, i) >= 0 && sc_pipeline_pass_ms(pipe, i) < 60e3);
    const sc_gbuffer *gb = sc_frame_gbuffer(s.frame);
    float *depth = malloc(W * H * sizeof(float));
    float *normal = malloc(W * H * 3 * sizeof(float));
    int *ids = malloc(W * H * 2 * sizeof(int));
    sc_error err = {0};
    assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_DEPTH, depth, W * H * sizeof(float), &err), SC_OK);
    assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_NORMAL, normal, W * H * 3 * sizeof(float), &err), SC_OK);
    assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, W * H * 2 * sizeof(int), &err), SC_OK);
    const double nl = sqrt(1.25);
    int covered = 0;
    double worst_depth = 0, worst_normal = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int i = y * W + x;
            if (ids[2 * i] != 3)
                continue;
            ++covered;
            sc_vec3 d = sc_test_pixel_ray(x, y, W, H);
            double t = 2.5 / (1.0 + 0.5 * d.x);
            worst_depth = fmax(worst_depth, fabs(depth[i] - t));
            worst_normal =
                fmax(worst_normal, fabs(normal[3 * i] + 0.5 / nl) + fabs(normal[3 * i + 2] - 1.0 / nl));
            if (fabs(depth[i] - t) > 1e-5)
                fail_msg("pixel (%d, %d): depth %.7f, ray/plane %.7f", x, y, depth[i], t);
            sc_assert_near(normal[3 * i], -0.5 / nl, 2e-3);
            sc_assert_near(normal[3 * i + 1], 0.0, 2e-3);
            sc_assert_near(normal[3 * i + 2], 1.0 / nl, 2e-3);
        }
    print_message("depth: %d pixels, largest error %.2g; normal: largest error %.2g\n", covered, worst_depth,
                  worst_normal);
    /* The quad spans about half the 60-degree view: a large part of the image. */
    assert_true(covered > W * H / 8);
    /* --buffers: the saved PFM holds exactly the read-back depth, rows bottom-up as PFM wants. */
    const char *pfm = "build/test_render_mesh_depth.pfm";
    assert_int_equal(sc_gbuffer_save(gb, SC_GBUFFER_DEPTH, pfm, &err), SC_OK);
    FILE *f = fopen(pfm, "rb");
    assert_non_null(f);
    int fw = 0, fh = 0;
    float scale = 0;
    assert_int_equal(fscanf(f, "Pf %d %d %f", &fw, &fh, &scale), 3);
    fgetc(f);
    float *back = malloc(W * H * sizeof(float));
    assert_int_equal(fread(back, sizeof(float), W * H, f), W * H);
    fclose(f);
    assert_memory_equal(back, depth, W * H * sizeof(float));
    remove(pfm);
    free(back);
    assert_int_equal(sc_gbuffer_save(gb, SC_GBUFFER_IDS, "build/test_render_mesh_ids.png", &err), SC_OK);
    remove("build/test_render_mesh_ids.png");
    free(depth), free(normal), free(ids);
    scene_end(&s);
    sc_test_gpu_assert_clean(gpu);
}

static double edge(double ax, double ay, double bx, double by, double px, double py)
{
    return ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / hypot(bx - ax, by - ay);
}

/* Signed distance (pixels) of p from triangle abc: > 0 inside. */
static double inside_distance(const double *a, const double *b, const double *c, double px, double py)
{
    double s = edge(a[0], a[1], b[0], b[1], c[0], c[1]) > 0 ? 1 : -1;
    double e0 = s * edge(a[0], a[1], b[0], b[1], px, py), e1 = s * edge(b[0], b[1], c[0], c[1], px, py),
           e2 = s * edge(c[0], c[1], a[0], a[1], px, py);
    return fmin(e0, fmin(e1, e2));
}

/* Face id = gl_PrimitiveID = the triangle containing the pixel centre; pixels outside both
 * carry (-1, -1) and depth 0. Pixels within 0.01 px of an edge are skipped: which triangle owns
 * them is the rasteriser's tie rule, not ours. */
static void test_face_ids(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    scene s;
    scene_begin(&s, gpu, &(sc_frame_desc){.width = W, .height = H});
    const float q[12] = {-0.9f, -0.7f, -2.2f, 0.8f, -0.8f, -2.0f, 0.7f, 0.9f, -1.8f, -0.8f, 0.6f, -2.1f};
    scene_add(&s, q, flat(0.6f, 0.6f, 0.6f, 1), 7);
    scene_render(&s, NULL, W, H);
    int *ids = malloc(W * H * 2 * sizeof(int));
    float *depth = malloc(W * H * sizeof(float));
    sc_error err = {0};
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(s.frame), SC_GBUFFER_IDS, ids, W * H * 8, &err), SC_OK);
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(s.frame), SC_GBUFFER_DEPTH, depth, W * H * 4, &err),
                     SC_OK);
    /* Pinhole projection of the corners (eye space = world space), in GL pixel rows. */
    double px[4][2];
    for (int k = 0; k < 4; ++k) {
        double z = -q[3 * k + 2];
        px[k][0] = (q[3 * k] / (z * SC_TEST_TAN_HALF_FOV) + 1) * 0.5 * W;
        px[k][1] = (q[3 * k + 1] / (z * SC_TEST_TAN_HALF_FOV) + 1) * 0.5 * H;
    }
    int counted[2] = {0, 0};
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double d0 = inside_distance(px[0], px[1], px[2], x + 0.5, y + 0.5);
            double d1 = inside_distance(px[0], px[2], px[3], x + 0.5, y + 0.5);
            int i = y * W + x;
            if (d0 > 0.01 || d1 > 0.01) {
                int want = d0 > 0.01 ? 0 : 1;
                if (ids[2 * i] != 7 || ids[2 * i + 1] != want)
                    fail_msg("pixel (%d, %d): ids (%d, %d), want (7, %d)", x, y, ids[2 * i], ids[2 * i + 1],
                             want);
                counted[want]++;
            } else if (d0 < -0.01 && d1 < -0.01) {
                assert_int_equal(ids[2 * i], -1);
                assert_int_equal(ids[2 * i + 1], -1);
                assert_true(depth[i] == 0.0f);
            }
        }
    assert_true(counted[0] > 500 && counted[1] > 500);
    free(ids), free(depth);
    scene_end(&s);
    sc_test_gpu_assert_clean(gpu);
}

static double srgb(double c)
{
    c = fmin(fmax(c, 0.0), 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

/* Expected 8-bit value of a linear colour channel. */
static int byte_of(double linear)
{
    return (int)lround(srgb(linear) * 255.0);
}

static void expect_pixel(const uint8_t *img, int x, int y, const double rgb[3], const char *what)
{
    const uint8_t *p = img + 4 * (y * W + x);
    for (int c = 0; c < 3; ++c)
        if (abs(p[c] - byte_of(rgb[c])) > 1)
            fail_msg("%s at (%d, %d): got %d %d %d, want %d %d %d", what, x, y, p[0], p[1], p[2],
                     byte_of(rgb[0]), byte_of(rgb[1]), byte_of(rgb[2]));
}

/* Three layers, unlit: opaque Co at z=-3 (large), T2 (alpha 0.6) at z=-2.5 over the left and
 * centre, T1 (alpha 0.4) at z=-2 over the centre and right. All colours and alphas are k/255 so
 * the A-buffer's 8-bit packing is exact. Front to back (eq. 5.1):
 *   centre = a1 C1 + (1-a1) (a2 C2 + (1-a2) Co).
 * Tolerance 1 in 8 bits (the final rounding). A back-to-front or unsorted blend differs by tens. */
static void render_layers(sc_gpu_context *gpu, sc_abuffer_insert insert, bool reversed, uint8_t *img)
{
    scene s;
    scene_begin(&s, gpu,
                &(sc_frame_desc){.width = W,
                                 .height = H,
                                 .insert = insert,
                                 .no_fxaa = true,
                                 .shading = SC_SHADING_UNLIT,
                                 .background = {0.0f, 0.0f, 0.2f}});
    const float opaque[12] = {-1.5f, -1.5f, -3, 1.5f, -1.5f, -3, 1.5f, 1.5f, -3, -1.5f, 1.5f, -3};
    const float t2[12] = {-1.2f, -0.5f, -2.5f, 0.3f, -0.5f, -2.5f, 0.3f, 0.5f, -2.5f, -1.2f, 0.5f, -2.5f};
    const float t1[12] = {-0.2f, -0.3f, -2, 1.0f, -0.3f, -2, 1.0f, 0.3f, -2, -0.2f, 0.3f, -2};
    if (!reversed) {
        scene_add(&s, opaque, flat(0.2f, 0.4f, 0.6f, 1), 1);
        scene_add(&s, t2, flat(0.0f, 0.8f, 0.2f, 0.6f), 2);
        scene_add(&s, t1, flat(1.0f, 0.2f, 0.0f, 0.4f), 3);
    } else {
        scene_add(&s, t1, flat(1.0f, 0.2f, 0.0f, 0.4f), 3);
        scene_add(&s, t2, flat(0.0f, 0.8f, 0.2f, 0.6f), 2);
        scene_add(&s, opaque, flat(0.2f, 0.4f, 0.6f, 1), 1);
    }
    scene_render(&s, img, W, H);
    scene_end(&s);
}

static void test_transparency_blend(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    uint8_t *a = malloc(W * H * 4), *b = malloc(W * H * 4), *c = malloc(W * H * 4);
    render_layers(gpu, SC_ABUFFER_INSERT_CRITICAL_SECTION, false, a);
    const double co[3] = {0.2, 0.4, 0.6}, c1[3] = {1.0, 0.2, 0.0}, c2[3] = {0.0, 0.8, 0.2};
    const double a1 = 0.4, a2 = 0.6;
    double centre[3], left[3], right[3], bg[3] = {0, 0, 0.2};
    for (int k = 0; k < 3; ++k) {
        centre[k] = a1 * c1[k] + (1 - a1) * (a2 * c2[k] + (1 - a2) * co[k]);
        left[k] = a2 * c2[k] + (1 - a2) * co[k];
        right[k] = a1 * c1[k] + (1 - a1) * co[k];
    }
    /* Pixel centres: x = 64 is at ndc 0.0078 (eye x = 0.0078 * 0.577 * depth), inside T1 and
     * T2; x = 20 inside T2 only; x = 110 inside T1 only; corner (2, 2) outside all. */
    expect_pixel(a, 64, 64, centre, "T1 over T2 over opaque");
    expect_pixel(a, 20, 64, left, "T2 over opaque");
    expect_pixel(a, 110, 64, right, "T1 over opaque");
    expect_pixel(a, 64, 110, co, "opaque");
    expect_pixel(a, 1, 1, bg, "background");
    /* Order independence: drawing front to back gives the same bytes; so does post-sort. */
    render_layers(gpu, SC_ABUFFER_INSERT_CRITICAL_SECTION, true, b);
    assert_memory_equal(a, b, W * H * 4);
    render_layers(gpu, SC_ABUFFER_INSERT_POST_SORT, true, c);
    assert_memory_equal(a, c, W * H * 4);
    free(a), free(b), free(c);
    sc_test_gpu_assert_clean(gpu);
}

/* Three transparent full-view layers need exactly 3 fragments per pixel (each pixel centre lies
 * in exactly one triangle of each quad). With a budget of 100 the first pass overflows; the
 * frame must grow the pool to exactly what was needed, re-render once, and produce the same bytes
 * as with a budget that never overflowed. A budget limit below the need is SC_ERR_BUDGET. */
static void render_overflow(sc_gpu_context *gpu, sc_abuffer_insert insert, size_t budget, size_t max_budget,
                            uint8_t *img, sc_status expect, int *grows, unsigned *needed)
{
    enum { S = 64 };
    scene s;
    scene_begin(&s, gpu,
                &(sc_frame_desc){.width = S,
                                 .height = S,
                                 .insert = insert,
                                 .abuffer_budget = budget,
                                 .abuffer_max_budget = max_budget,
                                 .shading = SC_SHADING_PBR});
    for (int k = 0; k < 3; ++k) {
        float z = -2.0f - 0.5f * (float)k, e = 3.0f;
        const float q[12] = {-e, -e, z, e, -e, z + 0.3f, e, e, z + 0.3f, -e, e, z};
        scene_add(&s, q, flat(0.3f * (float)k, 0.5f, 1.0f - 0.3f * (float)k, 0.5f), 10 + k);
    }
    sc_error err = {0};
    sc_status st = sc_frame_render(s.frame, &err);
    assert_int_equal(st, expect);
    if (st == SC_OK) {
        assert_int_equal(sc_frame_read_color(s.frame, img, S * S * 4, &err), SC_OK);
        *grows = sc_frame_abuffer(s.frame)->grow_count;
        *needed = sc_frame_abuffer(s.frame)->last_needed;
        assert_int_equal(sc_pipeline_restarts(sc_frame_pipeline(s.frame)), *grows);
        assert_true(sc_frame_abuffer(s.frame)->capacity >= *needed);
    } else {
        assert_non_null(strstr(err.message, "budget"));
    }
    scene_end(&s);
}

static void test_abuffer_overflow_regrows(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    uint8_t small[64 * 64 * 4], large[64 * 64 * 4];
    for (int v = 0; v < 2; ++v) {
        sc_abuffer_insert insert = v ? SC_ABUFFER_INSERT_POST_SORT : SC_ABUFFER_INSERT_CRITICAL_SECTION;
        int grows = -1;
        unsigned needed = 0;
        render_overflow(gpu, insert, 100, 0, small, SC_OK, &grows, &needed);
        assert_int_equal(grows, 1);
        assert_int_equal(needed, 3 * 64 * 64);
        render_overflow(gpu, insert, 1 << 16, 0, large, SC_OK, &grows, &needed);
        assert_int_equal(grows, 0);
        assert_int_equal(needed, 3 * 64 * 64);
        assert_memory_equal(small, large, sizeof small);
        render_overflow(gpu, insert, 100, 5000, small, SC_ERR_BUDGET, &grows, &needed);
    }
    sc_test_gpu_assert_clean(gpu);
}

/* A flat quad facing the eye whose vertex normals lean left on the left edge and right on the
 * right: the G-buffer normal's x must follow the interpolation (linear in the pixel's x for a
 * plane parallel to the image, then normalised), not the face normal (0, 0, 1). */
static void test_vertex_normals_interpolated(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    scene s;
    scene_begin(&s, gpu, &(sc_frame_desc){.width = W, .height = H});
    const float q[12] = {-1, -1, -2, 1, -1, -2, 1, 1, -2, -1, 1, -2};
    quad(&s.meshes[0], q);
    s.meshes[0].normals = malloc(12 * sizeof(float));
    const float n[12] = {-0.6f, 0, 0.8f, 0.6f, 0, 0.8f, 0.6f, 0, 0.8f, -0.6f, 0, 0.8f};
    memcpy(s.meshes[0].normals, n, sizeof n);
    sc_error err = {0};
    if (sc_mesh_renderer_create(s.frame, &s.meshes[0], &(sc_mesh_renderer_desc){.object_id = 4},
                                &s.renderers[0], &err) != SC_OK)
        fail_msg("%s", err.message);
    s.count = 1;
    assert_int_equal(sc_frame_add_geometry(s.frame, sc_mesh_renderer_draw, s.renderers[0], &err), SC_OK);
    scene_render(&s, NULL, W, H);
    float *normal = malloc(W * H * 3 * sizeof(float));
    int *ids = malloc(W * H * 2 * sizeof(int));
    const sc_gbuffer *gb = sc_frame_gbuffer(s.frame);
    assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_NORMAL, normal, W * H * 3 * sizeof(float), &err), SC_OK);
    assert_int_equal(sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, W * H * 2 * sizeof(int), &err), SC_OK);
    int checked = 0;
    for (int x = 0; x < W; ++x) {
        int i = (H / 2) * W + x;
        if (ids[2 * i] != 4)
            continue;
        /* Eye x of the pixel centre on the plane z = -2, and the interpolated normal there. */
        double ex = (2.0 * (x + 0.5) / W - 1.0) * SC_TEST_TAN_HALF_FOV * 2.0, nx = 0.6 * ex, nz = 0.8;
        sc_assert_near(normal[3 * i], nx / sqrt(nx * nx + nz * nz), 3e-3);
        ++checked;
    }
    assert_true(checked > W / 2);
    free(normal), free(ids);
    scene_end(&s);
    sc_test_gpu_assert_clean(gpu);
}

/* Whether the program has an active shader-storage block of that name. */
static void test_opaque_material_compiles_without_abuffer(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    const float q[12] = {-1, -1, -2, 1, -1, -2, 1, 1, -2, -1, 1, -2};
    for (int v = 0; v < SC_ABUFFER_INSERT_COUNT; ++v) {
        if (!sc_abuffer_insert_available(caps, (sc_abuffer_insert)v))
            continue;
        scene s;
        scene_begin(&s, gpu, &(sc_frame_desc){.width = 16, .height = 16, .insert = (sc_abuffer_insert)v});
        scene_add(&s, q, flat(0.5f, 0.5f, 0.5f, 1.0f), 1);
        scene_add(&s, q, flat(0.5f, 0.5f, 0.5f, 0.5f), 2);
        GLuint opaque = sc_mesh_renderer_program(s.renderers[0]),
               glass = sc_mesh_renderer_program(s.renderers[1]);
        /* The vertex-pulling buffers are there in both: the query itself works. */
        assert_true(sc_test_program_has_ssbo(opaque, "sc_mesh_indices") &&
                    sc_test_program_has_ssbo(glass, "sc_mesh_indices"));
        const char *blocks[] = {"sc_abuffer_pixels", "sc_abuffer_nodes", "sc_abuffer_counters"};
        for (int b = 0; b < 3; ++b)
            assert_false(sc_test_program_has_ssbo(opaque, blocks[b]));
        assert_true(sc_test_program_has_ssbo(glass, "sc_abuffer_nodes"));
        scene_render(&s, NULL, 16, 16);
        scene_end(&s);
    }
    sc_test_gpu_assert_clean(gpu);
}

/* FXAA leaves a pixel alone unless its 4-neighbourhood has contrast. In this lit scene the colour
 * varies smoothly inside the tilted triangle (view-dependent specular, a few 1/255 steps between
 * neighbours, below the contrast threshold) and jumps only across its boundary. So every pixel
 * FXAA changed must have a 4-neighbour with different ids, and it must change some (the slanted
 * edges). A filter without the threshold would also move the interior pixels of the gradient. */
static void test_fxaa_touches_only_edges(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    scene s;
    scene_begin(
        &s, gpu,
        &(sc_frame_desc){.width = W, .height = H, .no_fxaa = true, .background = {0.05f, 0.05f, 0.05f}});
    const float tri[12] = {-0.9f, -0.8f, -2.4f, 0.85f, -0.3f, -1.8f, 0.1f, 0.9f, -2.1f, 0.1f, 0.9f, -2.1f};
    scene_add(&s, tri, (sc_constant_material){{1.0f, 0.9f, 0.7f}, 1.0f, 0.3f, 0.5f}, 5);
    uint8_t *plain = malloc(W * H * 4), *aa = malloc(W * H * 4);
    int *ids = malloc(W * H * 8);
    scene_render(&s, plain, W, H);
    sc_error err = {0};
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(s.frame), SC_GBUFFER_IDS, ids, W * H * 8, &err), SC_OK);
    assert_int_equal(sc_pipeline_set_enabled(sc_frame_pipeline(s.frame), "fxaa", true, &err), SC_OK);
    scene_render(&s, aa, W, H);
    int changed = 0, gradient = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int i = y * W + x;
            if (ids[2 * i] == 5 && x > 0 && memcmp(plain + 4 * i, plain + 4 * (i - 1), 4))
                ++gradient; /* interior variation exists, so the threshold is exercised */
            if (!memcmp(plain + 4 * i, aa + 4 * i, 4))
                continue;
            ++changed;
            bool edge = false;
            const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
            for (int k = 0; k < 4; ++k) {
                int nx = x + dx[k], ny = y + dy[k];
                if (nx >= 0 && nx < W && ny >= 0 && ny < H && ids[2 * (ny * W + nx)] != ids[2 * i])
                    edge = true;
            }
            if (!edge)
                fail_msg("FXAA changed pixel (%d, %d) away from any edge", x, y);
        }
    assert_true(changed > 50);
    assert_true(gradient > 200);
    /* Timings were collected for every enabled pass. */
    sc_pipeline *p = sc_frame_pipeline(s.frame);
    for (int i = 0; i < sc_pipeline_pass_count(p); ++i)
        if (sc_pipeline_pass_enabled(p, i))
            assert_true(sc_pipeline_pass_ms(p, i) >= 0.0);
    free(plain), free(aa), free(ids);
    scene_end(&s);
    sc_test_gpu_assert_clean(gpu);
}

/* Lit shading against the C reference (src/render/shading.c) evaluated at the analytic point and
 * normal of the tilted plane z = -2.5 + 0.5 x: checks the GLSL BRDF, the uploaded light rig
 * (halving only the ambient term already fails) and the per-pixel view direction. (The distance
 * along the ray does not enter: all lights are directional.) Material values are k/255, exact in
 * the 8-bit G-buffer channels; the 16-bit float normal and float arithmetic move the result by
 * < 1 in 8 bits, so 2 is the tolerance. */
static void test_lit_shading_matches_reference(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    scene s;
    scene_begin(&s, gpu, &(sc_frame_desc){.width = W, .height = H, .no_fxaa = true});
    const float tilted[12] = {-1, -1, -3, 1, -1, -2, 1, 1, -2, -1, 1, -3};
    scene_add(&s, tilted, (sc_constant_material){{0.8f, 0.6f, 0.2f}, 1.0f, 0.4f, 0.2f}, 4);
    uint8_t *img = malloc(W * H * 4);
    int *ids = malloc(W * H * 8);
    scene_render(&s, img, W, H);
    sc_error err = {0};
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(s.frame), SC_GBUFFER_IDS, ids, W * H * 8, &err), SC_OK);
    const sc_light_rig rig = sc_light_rig_default();
    const sc_vec3 n = sc_v3_norm(sc_v3(-0.5, 0, 1));
    int checked = 0, worst = 0;
    for (int y = 1; y < H - 1; ++y)
        for (int x = 1; x < W - 1; ++x) {
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior = interior && ids[2 * ((y + dy) * W + x + dx)] == 4;
            if (!interior)
                continue;
            sc_vec3 d = sc_test_pixel_ray(x, y, W, H);
            sc_vec3 p = sc_v3_scale(d, 2.5 / (1.0 + 0.5 * d.x));
            sc_vec3 c = sc_shade(&rig, p, n, sc_v3(0.8, 0.6, 0.2), 0.4, 0.2);
            const double want[3] = {c.x, c.y, c.z};
            for (int k = 0; k < 3; ++k) {
                int diff = abs(img[4 * (y * W + x) + k] - (int)lround(sc_srgb_encode(want[k]) * 255.0));
                worst = diff > worst ? diff : worst;
                if (diff > 2)
                    fail_msg("pixel (%d, %d) channel %d: %d, reference %.2f", x, y, k,
                             img[4 * (y * W + x) + k], sc_srgb_encode(want[k]) * 255.0);
            }
            ++checked;
        }
    print_message("lit shading: %d pixels, largest difference %d / 255\n", checked, worst);
    assert_true(checked > W * H / 8);
    free(img), free(ids);
    scene_end(&s);
    sc_test_gpu_assert_clean(gpu);
}

/* A real mesh (shape.stl from the corpus), framed by its bounding sphere: it covers a good part
 * of the image and every covered depth lies within the sphere's depth range. */
static void test_real_mesh(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    if (!sc_test_data_dir())
        sc_test_skip_no_data();
    char path[1100];
    snprintf(path, sizeof path, "%s/meshes/shape.stl", sc_test_data_dir());
    sc_mesh_import im;
    sc_mesh mesh;
    sc_error err = {0};
    if (sc_mesh_import_file(path, &im, &err) != SC_OK || sc_mesh_import_merge(&im, &mesh, &err) != SC_OK)
        fail_msg("%s: %s", path, err.message);
    sc_mesh_import_free(&im);
    sc_box3 box = sc_box3_empty();
    for (size_t i = 0; i < mesh.vertex_count; ++i)
        sc_box3_add(&box, sc_v3(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]));
    sc_vec3 centre = sc_v3_scale(sc_v3_add(box.min, box.max), 0.5);
    double r = 0.5 * sc_box3_diag(box), dist = 3 * r;
    sc_frame *frame = NULL;
    assert_int_equal(sc_frame_create(gpu, &(sc_frame_desc){.width = W, .height = H}, &frame, &err), SC_OK);
    sc_camera cam = {.eye = sc_v3_add(centre, sc_v3(0.3 * dist, 0.5 * dist, dist)),
                     .target = centre,
                     .up = sc_v3(0, 1, 0),
                     .fov_y_deg = 40,
                     .near_plane = 0.1 * r,
                     .far_plane = 10 * r,
                     .width = W,
                     .height = H};
    sc_frame_set_camera(frame, &cam);
    sc_mesh_renderer *mr = NULL;
    if (sc_mesh_renderer_create(frame, &mesh, &(sc_mesh_renderer_desc){.object_id = 1}, &mr, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_int_equal(sc_frame_add_geometry(frame, sc_mesh_renderer_draw, mr, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame, &err), SC_OK);
    float *depth = malloc(W * H * 4);
    int *ids = malloc(W * H * 8);
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(frame), SC_GBUFFER_DEPTH, depth, W * H * 4, &err),
                     SC_OK);
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(frame), SC_GBUFFER_IDS, ids, W * H * 8, &err), SC_OK);
    double eye_dist = sc_v3_len(sc_v3(0.3 * dist, 0.5 * dist, dist));
    int covered = 0;
    for (int i = 0; i < W * H; ++i)
        if (ids[2 * i] == 1) {
            ++covered;
            assert_true(ids[2 * i + 1] >= 0 && (size_t)ids[2 * i + 1] < mesh.triangle_count);
            /* linear depth <= distance along the ray <= eye_dist + r, and >= eye_dist - r */
            assert_true(depth[i] >= eye_dist - r - 1e-3 * r && depth[i] <= eye_dist + r);
        }
    assert_true(covered > W * H / 20);
    free(depth), free(ids);
    sc_mesh_renderer_destroy(mr);
    sc_frame_destroy(frame);
    sc_mesh_free(&mesh);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gbuffer_depth_and_normal),
        cmocka_unit_test(test_face_ids),
        cmocka_unit_test(test_transparency_blend),
        cmocka_unit_test(test_abuffer_overflow_regrows),
        cmocka_unit_test(test_fxaa_touches_only_edges),
        cmocka_unit_test(test_opaque_material_compiles_without_abuffer),
        cmocka_unit_test(test_vertex_normals_interpolated),
        cmocka_unit_test(test_lit_shading_matches_reference),
        cmocka_unit_test(test_real_mesh),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
