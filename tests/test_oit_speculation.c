/* Opaque speculation (src/render/frame.c, common/fragment_interface.glsl SC_MATERIAL_SPECULATIVE):
 * a material that may write alpha (here `sc_alpha *= opacity`, a uniform) is drawn with an
 * opaque twin of its program while the frames see no transparent fragment, and a frame that
 * meets one is drawn again with the A-buffer path. Checked on the mesh renderer at 64 x 64, unlit,
 * a quad with that material in front of an opaque one:
 *  - the first frame takes the A-buffer path, the second speculates (no A-buffer program drawn,
 *    no miss) and gives the same image byte for byte;
 *  - with opacity 0.5 the next frame misses, is drawn again and equals, within 1/255, a frame in
 *    which the quad has a constant 50 % material (no speculation anywhere), and differs from the
 *    opaque image where the quads overlap;
 *  - after a miss speculation waits 1, then 2 frames (misses counted per frame), and a frame
 *    without transparent fragments ends the wait;
 *  - no twin where speculation cannot pay: a constant alpha below 1, a material that never
 *    writes alpha; a material that discards has one (no early depth write is forced);
 *  - only visible transparency misses: a transparent quad hidden behind an opaque one does not;
 *  - the NURBS renderer: twins with AA off (trimming discards), and with coverage AA for an opaque
 *    material, whose frames speculate while no edge is in view. */
#include "support/eye_camera.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "model/model.h"
#include "render/frame.h"
#include "render/material/material.h"
#include "render/mesh/mesh_renderer.h"
#include "render/surface/estimate.h"
#include "render/surface/surface_renderer.h"
#include "splinecast/sc_model.h"

#include <stdlib.h>
#include <string.h>

enum { W = 64, H = 64, BYTES = W * H * 4 };

static const sc_constant_material k_red = {{0.9f, 0.2f, 0.1f}, 1.0f, 0.5f, 0.0f};
static const sc_constant_material k_white = {{1.0f, 1.0f, 1.0f}, 1.0f, 0.5f, 0.0f};

static sc_material *material(const char *json)
{
    sc_error err = {0};
    sc_material *m = NULL;
    if (sc_material_parse(json, "test-opacity", NULL, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    return m;
}

typedef struct scene {
    sc_frame *frame;
    sc_mesh front, back;
    sc_mesh_renderer *front_r, *back_r;
} scene;

/* The front quad (z = -2, half 0.6) with `front` material or constant `base`, over an opaque
 * white quad (z = -3, half 1.2). */
static void scene_begin(scene *s, sc_gpu_context *gpu, const sc_material *front, sc_constant_material base)
{
    sc_error err = {0};
    memset(s, 0, sizeof *s);
    const sc_frame_desc fd = {.width = W, .height = H, .no_fxaa = true, .shading = SC_SHADING_UNLIT};
    assert_int_equal(sc_frame_create(gpu, &fd, &s->frame, &err), SC_OK);
    const sc_camera cam = sc_test_eye_camera(W, H);
    sc_frame_set_camera(s->frame, &cam);
    sc_test_eye_quad(&s->front, -2, 0.6, false);
    sc_test_eye_quad(&s->back, -3, 1.2, false);
    assert_int_equal(
        sc_mesh_renderer_create(s->frame, &s->front,
                                &(sc_mesh_renderer_desc){.material = base, .program = front, .object_id = 1},
                                &s->front_r, &err),
        SC_OK);
    assert_int_equal(sc_mesh_renderer_create(s->frame, &s->back,
                                             &(sc_mesh_renderer_desc){.material = k_white, .object_id = 2},
                                             &s->back_r, &err),
                     SC_OK);
    /* Front first: the hidden quad's fragments meet the early depth test. */
    assert_int_equal(sc_mesh_renderer_add_to_frame(s->front_r, s->frame, &err), SC_OK);
    assert_int_equal(sc_mesh_renderer_add_to_frame(s->back_r, s->frame, &err), SC_OK);
}

static void scene_end(scene *s)
{
    sc_mesh_renderer_destroy(s->front_r), sc_mesh_renderer_destroy(s->back_r);
    sc_frame_destroy(s->frame);
    sc_mesh_free(&s->front), sc_mesh_free(&s->back);
}

static void render(scene *s, uint8_t *rgba)
{
    sc_error err = {0};
    if (sc_frame_render(s->frame, &err) != SC_OK)
        fail_msg("render: %s", err.message);
    assert_int_equal(sc_frame_read_color(s->frame, rgba, BYTES, &err), SC_OK);
}

static int max_diff(const uint8_t *a, const uint8_t *b)
{
    int worst = 0;
    for (int i = 0; i < BYTES; ++i)
        worst = abs(a[i] - b[i]) > worst ? abs(a[i] - b[i]) : worst;
    return worst;
}

static void test_speculation(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_material *m =
        material("{\"name\": \"opacity\", \"uniforms\": [{\"name\": \"opacity\", \"type\": \"float\", "
                 "\"value\": 1.0}], \"visibility\": [\"sc_alpha *= opacity;\"]}");
    scene s;
    scene_begin(&s, gpu, m, k_red);
    assert_true(sc_mesh_renderer_transparent(s.front_r) && sc_mesh_renderer_speculative(s.front_r));
    assert_false(sc_mesh_renderer_speculative(s.back_r));
    uint8_t *first = malloc(BYTES), *img = malloc(BYTES), *ref = malloc(BYTES);

    render(&s, first);
    assert_false(sc_frame_speculating(s.frame));
    assert_true(sc_frame_abuffer_used(s.frame));
    render(&s, img);
    assert_true(sc_frame_speculating(s.frame));
    assert_false(sc_frame_abuffer_used(s.frame));
    assert_int_equal(sc_frame_speculation_misses(s.frame), 0);
    assert_memory_equal(first, img, BYTES);

    /* Transparent now: the speculative frame misses and is drawn again. */
    assert_int_equal(sc_material_set(m, "opacity", (const float[]){0.5f}, 1, &err), SC_OK);
    render(&s, img);
    assert_int_equal(sc_frame_speculation_misses(s.frame), 1);
    assert_false(sc_frame_speculating(s.frame));
    assert_true(sc_frame_abuffer(s.frame)->last_needed > 100);

    scene r;
    scene_begin(&r, gpu, NULL, (sc_constant_material){{0.9f, 0.2f, 0.1f}, 0.5f, 0.5f, 0.0f});
    assert_false(sc_mesh_renderer_speculative(r.front_r));
    render(&r, ref);
    print_message("speculation miss vs constant 50 %%: max diff %d / 255; vs opaque %d / 255\n",
                  max_diff(img, ref), max_diff(img, first));
    assert_true(max_diff(img, ref) <= 1);
    assert_true(max_diff(img, first) > 40); /* red over white at 50 % vs opaque red */

    /* Waits 1 frame, misses, waits 2, misses; every image the A-buffer's. */
    const unsigned misses[5] = {1, 2, 2, 2, 3};
    for (int k = 0; k < 5; ++k) {
        render(&s, img);
        assert_int_equal(sc_frame_speculation_misses(s.frame), misses[k]);
        assert_false(sc_frame_speculating(s.frame)); /* a missed frame ends drawn properly */
        assert_true(max_diff(img, ref) <= 1);
    }
    /* Opaque again: the next frame sees no transparent fragment, which ends the wait. */
    assert_int_equal(sc_material_set(m, "opacity", (const float[]){1.0f}, 1, &err), SC_OK);
    render(&s, img);
    assert_false(sc_frame_speculating(s.frame));
    render(&s, img);
    assert_true(sc_frame_speculating(s.frame));
    assert_int_equal(sc_frame_speculation_misses(s.frame), 3);
    assert_memory_equal(first, img, BYTES);

    free(first), free(img), free(ref);
    scene_end(&s), scene_end(&r);
    sc_material_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

/* A material that discards (half the quad) and may write alpha gets a twin too: the twin has no
 * SSBO access, so the depth test stays early where legal and the discarded half writes no depth.
 * The speculative frame equals the A-buffer frame byte for byte (the back quad shows through the
 * cut half). No twin for a material that never writes alpha. */
static void test_discarding_twin(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_material *clip =
        material("{\"name\": \"cut\", \"uniforms\": [{\"name\": \"opacity\", \"type\": "
                 "\"float\", \"value\": 1.0}], \"visibility\": [\"if (sc_position.x > 0.0) discard;\", "
                 "\"sc_alpha *= opacity;\"]}");
    sc_material *opaque = material("{\"name\": \"tint\", \"visibility\": [\"sc_albedo *= 0.5;\"]}");
    uint8_t *first = malloc(BYTES), *img = malloc(BYTES);
    scene s;
    scene_begin(&s, gpu, clip, k_red);
    assert_true(sc_mesh_renderer_transparent(s.front_r) && sc_mesh_renderer_speculative(s.front_r));
    render(&s, first);
    assert_false(sc_frame_speculating(s.frame));
    render(&s, img);
    assert_true(sc_frame_speculating(s.frame));
    assert_int_equal(sc_frame_speculation_misses(s.frame), 0);
    assert_memory_equal(first, img, BYTES);
    /* the cut half shows the white quad: pixel (W/2 + 8, H/2) white, (W/2 - 8, H/2) red */
    assert_true(img[4 * (H / 2 * W + W / 2 + 8)] == 255 && img[4 * (H / 2 * W + W / 2 - 8) + 1] < 128);
    scene_end(&s);
    scene_begin(&s, gpu, opaque, k_red);
    assert_false(sc_mesh_renderer_transparent(s.front_r) || sc_mesh_renderer_speculative(s.front_r));
    scene_end(&s);
    free(first), free(img);
    sc_material_destroy(clip), sc_material_destroy(opaque);
    sc_test_gpu_assert_clean(gpu);
}

/* Only visible transparency misses: a 50 % quad entirely behind an opaque one (drawn first, so its
 * fragments pass the depth test and reach the G-buffer before the opaque quad covers them) keeps
 * the frame speculating, and the image is the opaque quad's, equal to a frame drawn with the
 * A-buffer path. The same quad moved in front misses. */
static void test_hidden_transparency(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_material *m =
        material("{\"name\": \"opacity\", \"uniforms\": [{\"name\": \"opacity\", \"type\": \"float\", "
                 "\"value\": 1.0}], \"visibility\": [\"sc_alpha *= opacity;\"]}");
    sc_frame *frame = NULL;
    const sc_frame_desc fd = {.width = W, .height = H, .no_fxaa = true, .shading = SC_SHADING_UNLIT};
    assert_int_equal(sc_frame_create(gpu, &fd, &frame, &err), SC_OK);
    const sc_camera cam = sc_test_eye_camera(W, H);
    sc_frame_set_camera(frame, &cam);
    sc_mesh hidden, cover;
    sc_test_eye_quad(&hidden, -3, 0.6, false);
    sc_test_eye_quad(&cover, -2, 1.2, false);
    sc_mesh_renderer *hr = NULL, *cr = NULL;
    assert_int_equal(
        sc_mesh_renderer_create(frame, &hidden,
                                &(sc_mesh_renderer_desc){.material = k_red, .program = m, .object_id = 1},
                                &hr, &err),
        SC_OK);
    assert_int_equal(sc_mesh_renderer_create(frame, &cover,
                                             &(sc_mesh_renderer_desc){.material = k_white, .object_id = 2},
                                             &cr, &err),
                     SC_OK);
    assert_int_equal(sc_mesh_renderer_add_to_frame(hr, frame, &err), SC_OK);
    assert_int_equal(sc_mesh_renderer_add_to_frame(cr, frame, &err), SC_OK);
    uint8_t *first = malloc(BYTES), *img = malloc(BYTES);
    assert_int_equal(sc_material_set(m, "opacity", (const float[]){0.5f}, 1, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame, &err), SC_OK); /* A-buffer path: learns there is none */
    assert_false(sc_frame_speculating(frame));
    assert_int_equal(sc_frame_read_color(frame, first, BYTES, &err), SC_OK);
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(sc_frame_render(frame, &err), SC_OK);
        assert_true(sc_frame_speculating(frame));
        assert_int_equal(sc_frame_read_color(frame, img, BYTES, &err), SC_OK);
        assert_memory_equal(first, img, BYTES);
    }
    assert_int_equal(sc_frame_speculation_misses(frame), 0);
    for (int i = 0; i < BYTES; ++i)
        assert_int_equal(img[i], 255); /* all white: the cover fills the view */
    /* In front of the cover (it moves 2 units towards the eye): visible, so the frame misses. */
    sc_mesh_free(&hidden);
    sc_test_eye_quad(&hidden, -1, 0.3, false);
    sc_mesh_renderer_destroy(hr);
    assert_int_equal(
        sc_mesh_renderer_create(frame, &hidden,
                                &(sc_mesh_renderer_desc){.material = k_red, .program = m, .object_id = 1},
                                &hr, &err),
        SC_OK);
    sc_frame_clear_geometry(frame);
    assert_int_equal(sc_mesh_renderer_add_to_frame(hr, frame, &err), SC_OK);
    assert_int_equal(sc_mesh_renderer_add_to_frame(cr, frame, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame, &err), SC_OK);
    assert_int_equal(sc_frame_speculation_misses(frame), 1);
    assert_false(sc_frame_speculating(frame));
    free(first), free(img);
    sc_mesh_renderer_destroy(hr), sc_mesh_renderer_destroy(cr);
    sc_frame_destroy(frame);
    sc_mesh_free(&hidden), sc_mesh_free(&cover);
    sc_material_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

/* The NURBS renderer's twins (trimming discards, so they keep the driver's own early depth test):
 * samples/trimtest.igs at 64 x 64, AA off, with the opacity material. The first frame takes the
 * A-buffer path, the next speculate and give the same image byte for byte; at opacity 0.5 the
 * frame misses, is drawn again and equals, within 1/255, the same part with a constant 50 %
 * face material and no speculation. */
static void test_nurbs_twin(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_material *m =
        material("{\"name\": \"opacity\", \"uniforms\": [{\"name\": \"opacity\", \"type\": \"float\", "
                 "\"value\": 1.0}], \"visibility\": [\"sc_alpha *= opacity;\"]}");
    sc_model *model = NULL;
    if (sc_model_load("samples/trimtest.igs", NULL, &model, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_model_stats ms;
    sc_model_compute_stats(model, &ms);
    sc_camera cam;
    assert_int_equal(sc_camera_view("iso", sc_v3_scale(sc_v3_add(ms.bounds.min, ms.bounds.max), 0.5),
                                    0.5 * sc_box3_diag(ms.bounds), W, H, &cam, &err),
                     SC_OK);
    sc_surface_face_material *half = calloc((size_t)model->n_faces, sizeof *half);
    for (int i = 0; i < model->n_faces; ++i)
        half[i] = (sc_surface_face_material){0.5f, 0.5f, 0.0f};
    sc_frame *frame[2] = {NULL, NULL};
    sc_surface_renderer *surface[2] = {NULL, NULL};
    const sc_frame_desc fd = {.width = W, .height = H, .no_fxaa = true, .shading = SC_SHADING_UNLIT};
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(sc_frame_create(gpu, &fd, &frame[k], &err), SC_OK);
        sc_frame_set_camera(frame[k], &cam);
        const sc_surface_renderer_desc d = {.trim = SC_TRIM_KD,
                                            .aa = SC_AA_NONE,
                                            .program = k == 0 ? m : NULL,
                                            .faces = k == 0 ? NULL : half};
        if (sc_surface_renderer_create(frame[k], model, &d, &surface[k], &err) != SC_OK)
            fail_msg("%s:%d: %s", err.file, err.line, err.message);
        assert_int_equal(sc_surface_renderer_add_to_frame(surface[k], frame[k], &err), SC_OK);
    }
    uint8_t *first = malloc(BYTES), *img = malloc(BYTES), *ref = malloc(BYTES);
    assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
    assert_false(sc_frame_speculating(frame[0]));
    assert_int_equal(sc_frame_read_color(frame[0], first, BYTES, &err), SC_OK);
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
        assert_true(sc_frame_speculating(frame[0]));
        assert_int_equal(sc_frame_read_color(frame[0], img, BYTES, &err), SC_OK);
        assert_memory_equal(first, img, BYTES);
    }
    assert_int_equal(sc_material_set(m, "opacity", (const float[]){0.5f}, 1, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
    assert_int_equal(sc_frame_speculation_misses(frame[0]), 1);
    assert_int_equal(sc_frame_read_color(frame[0], img, BYTES, &err), SC_OK);
    assert_int_equal(sc_frame_render(frame[1], &err), SC_OK);
    assert_int_equal(sc_frame_read_color(frame[1], ref, BYTES, &err), SC_OK);
    print_message("NURBS speculation miss vs constant 50 %%: max diff %d / 255; vs opaque %d / 255\n",
                  max_diff(img, ref), max_diff(img, first));
    assert_true(max_diff(img, ref) <= 1);
    assert_true(max_diff(img, first) > 40);
    free(first), free(img), free(ref), free(half);
    for (int k = 0; k < 2; ++k)
        sc_surface_renderer_destroy(surface[k]), sc_frame_destroy(frame[k]);
    sc_model_destroy(model);
    sc_material_destroy(m);
    sc_test_gpu_assert_clean(gpu);
}

/* Coverage AA (docs/abuffer.md "Opaque-only frames"): the NURBS renderer's coverage makes
 * partially covered fragments at silhouettes and trim edges only, so an opaque material there gets
 * twins too. samples/sphere.igs (one untrimmed face) at 64 x 64, no material program:
 *  - every compiled bin's program has the A-buffer SSBOs among its active resources, its twin none
 *    (and the supersampled-trimming AA mode has such twins too);
 *  - a close-up from 2 radii (the silhouette at 30 degrees, outside the 30-degree view) shows no
 *    edge: the first frame's A-buffer stays empty, the next frames speculate — no A-buffer program
 *    drawn, so the frame neither clears nor walks the lists — and equal it byte for byte;
 *  - the whole sphere in view: the speculative frame meets the silhouette's partial pixels (a
 *    miss), is drawn again, and equals byte for byte a fresh frame that never speculated, whose
 *    A-buffer holds the silhouette's fragments. Had the twin taken them for opaque, the image
 *    would have an aliased silhouette and differ;
 *  - while the silhouette stays in view no frame speculates (edge geometry has no countdown), and
 *    the first close-up frame with an empty A-buffer lets the next one speculate again. */
static void test_nurbs_coverage_twin(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_model *model = NULL;
    if (sc_model_load("samples/sphere.igs", NULL, &model, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    sc_model_stats ms;
    sc_model_compute_stats(model, &ms);
    const sc_vec3 c = sc_v3_scale(sc_v3_add(ms.bounds.min, ms.bounds.max), 0.5);
    const double radius = 0.5 * (ms.bounds.max.x - ms.bounds.min.x);
    sc_camera close, whole;
    assert_int_equal(sc_camera_look_at(sc_v3_add(c, sc_v3(0.3 * radius, 0.2 * radius, 2 * radius)), c,
                                       sc_v3(0, 1, 0), W, H, &close, &err),
                     SC_OK);
    assert_int_equal(sc_camera_view("iso", c, radius, W, H, &whole, &err), SC_OK);
    const sc_frame_desc fd = {.width = W, .height = H, .no_fxaa = true, .shading = SC_SHADING_UNLIT};
    const sc_surface_renderer_desc d = {.trim = SC_TRIM_KD, .aa = SC_AA_COVERAGE};
    sc_frame *frame[2] = {NULL, NULL};
    sc_surface_renderer *surface[2] = {NULL, NULL};
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(sc_frame_create(gpu, &fd, &frame[k], &err), SC_OK);
        if (sc_surface_renderer_create(frame[k], model, &d, &surface[k], &err) != SC_OK)
            fail_msg("%s:%d: %s", err.file, err.line, err.message);
        assert_int_equal(sc_surface_renderer_add_to_frame(surface[k], frame[k], &err), SC_OK);
    }
    assert_true(sc_surface_renderer_transparent(surface[0]) && sc_surface_renderer_speculative(surface[0]));
    static const char *const blocks[] = {"sc_abuffer_pixels", "sc_abuffer_nodes", "sc_abuffer_counters"};
    int bins = 0;
    for (int b = 0; b < SC_SURFACE_BINS; ++b) {
        const GLuint p = sc_surface_renderer_program(surface[0], b, false),
                     twin = sc_surface_renderer_program(surface[0], b, true);
        assert_true(!p == !twin); /* a twin for every compiled bin */
        if (!p)
            continue;
        bins++;
        assert_true(sc_test_program_has_ssbo(p, "sc_abuffer_nodes"));
        for (size_t i = 0; i < sizeof blocks / sizeof blocks[0]; ++i)
            if (sc_test_program_has_ssbo(twin, blocks[i]))
                fail_msg("bin %d: the coverage twin has the A-buffer block %s", b, blocks[i]);
    }
    assert_true(bins > 0);
    /* Supersampled trim classification makes partial fragments at trim edges only: twins too. */
    sc_surface_renderer *ss = NULL;
    if (sc_surface_renderer_create(
            frame[1], model,
            &(sc_surface_renderer_desc){.trim = SC_TRIM_KD, .aa = SC_AA_SUPERSAMPLE, .aa_samples = 2}, &ss,
            &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_true(sc_surface_renderer_speculative(ss));
    for (int b = 0; b < SC_SURFACE_BINS; ++b)
        if (sc_surface_renderer_program(ss, b, true))
            assert_false(
                sc_test_program_has_ssbo(sc_surface_renderer_program(ss, b, true), "sc_abuffer_nodes"));
    sc_surface_renderer_destroy(ss);
    uint8_t *first = malloc(BYTES), *img = malloc(BYTES), *ref = malloc(BYTES);
    sc_frame_set_camera(frame[0], &close);
    assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
    assert_false(sc_frame_speculating(frame[0]));
    assert_true(sc_frame_abuffer_used(frame[0]));
    assert_int_equal(sc_frame_abuffer(frame[0])->last_needed, 0); /* no edge in the close-up */
    assert_int_equal(sc_frame_read_color(frame[0], first, BYTES, &err), SC_OK);
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
        assert_true(sc_frame_speculating(frame[0]));
        assert_false(sc_frame_abuffer_used(frame[0]));
        assert_int_equal(sc_frame_read_color(frame[0], img, BYTES, &err), SC_OK);
        assert_memory_equal(first, img, BYTES);
    }
    assert_int_equal(sc_frame_speculation_misses(frame[0]), 0);
    static int ids[2 * W * H];
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(frame[0]), SC_GBUFFER_IDS, ids, sizeof ids, &err),
                     SC_OK);
    for (int i = 0; i < W * H; ++i) /* the sphere fills the close-up: no background pixel */
        assert_true(ids[2 * i] >= 0);
    sc_frame_set_camera(frame[0], &whole);
    assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
    assert_int_equal(sc_frame_speculation_misses(frame[0]), 1);
    assert_true(sc_frame_abuffer_used(frame[0]));
    assert_int_equal(sc_frame_read_color(frame[0], img, BYTES, &err), SC_OK);
    sc_frame_set_camera(frame[1], &whole);
    assert_int_equal(sc_frame_render(frame[1], &err), SC_OK);
    assert_false(sc_frame_speculating(frame[1]));
    const uint32_t edge_fragments = sc_frame_abuffer(frame[1])->last_needed;
    assert_int_equal(sc_frame_read_color(frame[1], ref, BYTES, &err), SC_OK);
    print_message("coverage twin: %d bins; whole view: %u silhouette fragments in the A-buffer, miss redraw "
                  "vs never speculated: max diff %d / 255\n",
                  bins, edge_fragments, max_diff(img, ref));
    assert_true(edge_fragments > 20);
    assert_memory_equal(img, ref, BYTES);
    /* Edges stay in view: no countdown retries (each would miss and draw the frame twice) ... */
    for (int k = 0; k < 6; ++k) {
        assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
        assert_false(sc_frame_speculating(frame[0]));
    }
    assert_int_equal(sc_frame_speculation_misses(frame[0]), 1);
    /* ... until a frame whose A-buffer stayed empty: the close-up again. */
    sc_frame_set_camera(frame[0], &close);
    assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
    assert_false(sc_frame_speculating(frame[0]));
    assert_int_equal(sc_frame_render(frame[0], &err), SC_OK);
    assert_true(sc_frame_speculating(frame[0]));
    assert_int_equal(sc_frame_read_color(frame[0], img, BYTES, &err), SC_OK);
    assert_memory_equal(first, img, BYTES);
    assert_int_equal(sc_frame_speculation_misses(frame[0]), 1);
    free(first), free(img), free(ref);
    for (int k = 0; k < 2; ++k)
        sc_surface_renderer_destroy(surface[k]), sc_frame_destroy(frame[k]);
    sc_model_destroy(model);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_speculation),         cmocka_unit_test(test_discarding_twin),
        cmocka_unit_test(test_hidden_transparency), cmocka_unit_test(test_nurbs_twin),
        cmocka_unit_test(test_nurbs_coverage_twin),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
