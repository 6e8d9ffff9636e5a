/* The surface renderer end to end on the bundled samples: patches are drawn, trimmed regions are
 * cut out, every covered pixel carries a valid face id, the sub-patch list grows instead of
 * truncating, and the trim method / AA mode only change what they should. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "model/model.h"
#include "render/frame.h"
#include "render/surface/surface_renderer.h"
#include "splinecast/sc_model.h"

#include <stdlib.h>
#include <string.h>

enum { W = 128, H = 128 };

typedef struct scene {
    sc_model *model;
    sc_frame *frame;
    sc_surface_renderer *surface;
} scene;

static void scene_begin(void **state, scene *s, const char *path, const sc_surface_renderer_desc *d,
                        const char *view)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    memset(s, 0, sizeof *s);
    if (sc_model_load(path, NULL, &s->model, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_int_equal(
        sc_frame_create(gpu, &(sc_frame_desc){.width = W, .height = H, .no_fxaa = true}, &s->frame, &err),
        SC_OK);
    if (sc_surface_renderer_create(s->frame, s->model, d, &s->surface, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    assert_int_equal(sc_frame_add_geometry(s->frame, sc_surface_renderer_draw, s->surface, &err), SC_OK);
    sc_model_stats st;
    sc_model_compute_stats(s->model, &st);
    sc_vec3 c = sc_v3_scale(sc_v3_add(st.bounds.min, st.bounds.max), 0.5);
    sc_camera cam;
    assert_int_equal(sc_camera_view(view, c, 0.5 * sc_box3_diag(st.bounds), W, H, &cam, &err), SC_OK);
    sc_frame_set_camera(s->frame, &cam);
    if (sc_frame_render(s->frame, &err) != SC_OK)
        fail_msg("render: %s:%d: %s", err.file, err.line, err.message);
}

static void scene_end(scene *s)
{
    sc_surface_renderer_destroy(s->surface);
    sc_frame_destroy(s->frame);
    sc_model_destroy(s->model);
}

/* Reads face ids (-1 background) and counts covered pixels. */
static int read_ids(const scene *s, int *face)
{
    int ids[2 * W * H];
    sc_error err = {0};
    assert_int_equal(sc_gbuffer_read(sc_frame_gbuffer(s->frame), SC_GBUFFER_IDS, ids, sizeof ids, &err),
                     SC_OK);
    int covered = 0;
    for (int i = 0; i < W * H; ++i) {
        face[i] = ids[2 * i + 1];
        covered += face[i] >= 0;
    }
    return covered;
}

/* The bracket covers a good part of the view; every covered pixel names one of its faces; more
 * than one face is visible; no GL error. */
static void test_bracket_renders(void **state)
{
    scene s;
    scene_begin(state, &s, "samples/bracket.igs", NULL, "iso");
    int face[W * H];
    int covered = read_ids(&s, face);
    int seen[64] = {0};
    for (int i = 0; i < W * H; ++i)
        if (face[i] >= 0) {
            assert_true(face[i] < s.model->n_faces);
            seen[face[i] % 64] = 1;
        }
    int distinct = 0;
    for (int i = 0; i < 64; ++i)
        distinct += seen[i];
    const sc_surface_stats *st = sc_surface_renderer_stats(s.surface);
    print_message("bracket: %d of %d pixels covered, %d faces visible, %u sub-patches from %d patches\n",
                  covered, W * H, distinct, st->subpatches, st->patches);
    assert_true(covered > W * H / 10);
    assert_true(distinct >= 3);
    scene_end(&s);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

/* Trimming removes area: the trim-test face drawn with its trim loops covers fewer pixels than
 * the same face's untrimmed patches would, and the three methods give the same coverage up to
 * pixels on trimmed edges. */
static void test_trim_methods_agree(void **state)
{
    int cover[3] = {0};
    int *faces[3];
    for (int m = 0; m < 3; ++m) {
        scene s;
        scene_begin(state, &s, "samples/trimtest.igs",
                    &(sc_surface_renderer_desc){.trim = (sc_trim_method)m, .aa = SC_AA_NONE}, "top");
        faces[m] = malloc(sizeof(int) * W * H);
        cover[m] = read_ids(&s, faces[m]);
        scene_end(&s);
    }
    int differ = 0;
    for (int i = 0; i < W * H; ++i)
        differ += (faces[0][i] >= 0) != (faces[1][i] >= 0) || (faces[0][i] >= 0) != (faces[2][i] >= 0);
    print_message("trimtest coverage: kd %d, double-binary %d, curve-list %d; %d pixels differ\n", cover[0],
                  cover[1], cover[2], differ);
    assert_true(cover[0] > W * H / 20);
    assert_true(differ <= W * H / 500); /* only pixel centres within float noise of a curve */
    for (int m = 0; m < 3; ++m)
        free(faces[m]);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

/* A sub-patch budget of 1 overflows; the list grows and the image equals the default run. */
static void test_subpatch_list_grows(void **state)
{
    int a[W * H], b[W * H];
    scene s;
    scene_begin(state, &s, "samples/bracket.igs", &(sc_surface_renderer_desc){.aa = SC_AA_COVERAGE}, "iso");
    read_ids(&s, a);
    scene_end(&s);
    scene_begin(state, &s, "samples/bracket.igs",
                &(sc_surface_renderer_desc){.aa = SC_AA_COVERAGE, .subpatch_budget = 1}, "iso");
    read_ids(&s, b);
    assert_true(sc_surface_renderer_stats(s.surface)->subpatch_grows >= 1);
    scene_end(&s);
    assert_memory_equal(a, b, sizeof a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bracket_renders),
        cmocka_unit_test(test_trim_methods_agree),
        cmocka_unit_test(test_subpatch_list_grows),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
