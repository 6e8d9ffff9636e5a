/* The public scene / renderer / frame API through public headers only, on llvmpipe:
 *  - a trimmed NURBS part (samples/bracket.igs) and a NURBS volume (samples/beam_stress.xml,
 *    von Mises isosurface) in one frame: both object ids appear in the object channel;
 *  - sc_frame_pick against the read-back face-id, object-id, uv and depth channels at every
 *    covered pixel of a grid, and the picked world position projects back onto its pixel
 *    (sc_camera_project, an independent path); on the opaque isosurface the picked field value
 *    equals the isovalue (the closed-form oracle of an isosurface);
 *  - changing one object's transform re-prepares only it; isovalue, visibility and removal
 *    re-prepare nothing else; a translation moves the bounds by exactly its offset;
 *  - a new isovalue is not even re-uploaded: the renderer's sidecar counts one GPU build of the
 *    volume (the part, moved, is built again), and the field under the beam's pixels is the new
 *    isovalue;
 *  - a scene created after the renderer's last scene was destroyed gets its own GPU objects,
 *    although its first object has the id of the old scene's volume (the renderer recognised
 *    scenes by address, so an allocator that hands the old address back showed the old volume;
 *    glibc's calloc does not here, the test prints which case it ran). */
#include "support/test_util.h"

#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_output.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <cjson/cJSON.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 96, H = 72 };

typedef struct fixture {
    sc_gpu_context *gpu;
    sc_renderer *renderer;
    sc_scene *scene;
    sc_object_id part, beam;
} fixture;

static int setup(void **state)
{
    static fixture fx;
    sc_error err = {0};
    if (sc_gpu_context_create(&(sc_gpu_desc){.volumes = true}, &fx.gpu, &err) != SC_OK) {
        print_message("no GPU context: %s\n", err.message);
        return -1;
    }
    if (sc_renderer_create(fx.gpu, &(sc_renderer_desc){.width = W, .height = H}, &fx.renderer, &err) !=
            SC_OK ||
        sc_scene_create(NULL, &fx.scene, &err) != SC_OK) {
        print_message("%s\n", err.message);
        return -1;
    }
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    sc_scene_destroy(fx->scene);
    sc_renderer_destroy(fx->renderer);
    sc_gpu_context_destroy(fx->gpu);
    return 0;
}

/* The part on top of the beam, scaled to its length. */
static void add_objects(fixture *fx)
{
    sc_error err = {0};
    sc_object_desc beam = {.file = "samples/beam_stress.xml", .field = "von_mises", .n_isovalues = 1};
    sc_test_ok(sc_scene_add(fx->scene, &beam, &fx->beam, &err), &err);
    sc_object_info bi;
    sc_test_ok(sc_scene_object_info(fx->scene, fx->beam, &bi, &err), &err);
    beam.isovalues[0] = bi.field_min + 0.5 * (bi.field_max - bi.field_min);
    sc_test_ok(sc_scene_update(fx->scene, fx->beam, &beam, &err), &err);
    sc_test_ok(sc_scene_add(fx->scene, &(sc_object_desc){.file = "samples/bracket.igs"}, &fx->part, &err),
               &err);
    sc_object_info pi;
    sc_test_ok(sc_scene_object_info(fx->scene, fx->part, &pi, &err), &err);
    /* scale the part to the beam's length and stand it on top of the beam */
    const double s = (bi.bounds.max.x - bi.bounds.min.x) / (pi.bounds.max.x - pi.bounds.min.x);
    sc_object_desc pd = {.file = "samples/bracket.igs"};
    const double cy =
        0.5 * (bi.bounds.min.y + bi.bounds.max.y) - s * 0.5 * (pi.bounds.min.y + pi.bounds.max.y);
    const double m[16] = {s, 0, 0, bi.bounds.min.x - s * pi.bounds.min.x,       0, s, 0, cy,
                          0, 0, s, bi.bounds.max.z + 0.2 - s * pi.bounds.min.z, 0, 0, 0, 1};
    memcpy(pd.transform, m, sizeof m);
    sc_test_ok(sc_scene_update(fx->scene, fx->part, &pd, &err), &err);
}

static void camera_for(fixture *fx, sc_camera *cam)
{
    sc_error err = {0};
    sc_box3 box;
    sc_test_ok(sc_scene_bounds(fx->scene, &box, &err), &err);
    sc_test_ok(sc_camera_view("front", (sc_vec3){0, 0, 0}, 1, W, H, cam, &err), &err);
    sc_camera_orbit(cam, 10, 10);
    sc_camera_fit_bounds(cam, box);
    sc_camera_zoom(cam, 1.4);
}

static void test_part_and_volume_in_one_frame(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    add_objects(fx);
    sc_camera cam;
    camera_for(fx, &cam);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &cam, &frame, &err), &err);
    static float obj[W * H], face[W * H], depth[W * H], uv[2 * W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_OBJECT, obj, W * H, &err), &err);
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_FACE, face, W * H, &err), &err);
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_DEPTH, depth, W * H, &err), &err);
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_UV, uv, 2 * W * H, &err), &err);
    int n_part = 0, n_beam = 0;
    for (int i = 0; i < W * H; ++i)
        n_part += obj[i] == (float)fx->part, n_beam += obj[i] == (float)fx->beam;
    print_message("pixels: part %d, beam %d of %d\n", n_part, n_beam, W * H);
    sc_frame_stats fs;
    sc_frame_get_stats(frame, &fs);
    assert_int_equal(fs.covered_pixels, n_part + n_beam);
    assert_true(sc_frame_pass_count(frame) >= 4);
    assert_string_equal(sc_frame_pass_name(frame, 0), "clear");

    /* picking = the channels at that pixel; the position projects back onto the pixel */
    int picked = 0, fields = 0;
    for (int y = 0; y < H; y += 2)
        for (int x = 1; x < W; x += 2) {
            const int i = y * W + x;
            sc_pick p;
            sc_test_ok(sc_frame_pick(frame, x, y, &p, &err), &err);
            assert_int_equal(p.hit, depth[i] > 0);
            if (!p.hit)
                continue;
            ++picked;
            assert_int_equal((float)p.object, obj[i]);
            assert_int_equal((float)p.face, face[i]);
            assert_true(p.u == uv[2 * i] && p.v == uv[2 * i + 1]);
            assert_true(p.depth == depth[i]);
            double px, py, z;
            assert_true(sc_camera_project(&cam, p.position, &px, &py, &z));
            sc_assert_near(px, x + 0.5, 1e-3);
            sc_assert_near(py, y + 0.5, 1e-3);
            sc_assert_near(z, depth[i], 1e-6 * depth[i]);
            assert_int_equal(p.has_field, p.object == fx->beam);
            if (p.has_field) {
                sc_object_desc bd;
                sc_test_ok(sc_scene_object_desc(fx->scene, fx->beam, &bd, &err), &err);
                /* depth is a float: the located point is off the surface by ~1e-7 relative */
                sc_object_info bi;
                sc_test_ok(sc_scene_object_info(fx->scene, fx->beam, &bi, &err), &err);
                sc_assert_near(p.field, bd.isovalues[0], 1e-3 * (bi.field_max - bi.field_min));
                ++fields;
            }
        }
    print_message("picked %d pixels, %d on the isosurface\n", picked, fields);
    assert_true(fields > 3);
    static float field[W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_FIELD, field, W * H, &err), &err);
    /* a value exactly on the volume's pixels; a silhouette pixel whose float depth puts the point
     * just outside every cell may have none */
    int located = 0;
    for (int i = 0; i < W * H; ++i) {
        if (!isnan(field[i]))
            assert_true(obj[i] == (float)fx->beam);
        located += !isnan(field[i]);
    }
    print_message("field located at %d of %d volume pixels\n", located, n_beam);
    assert_true(located >= 0.9 * n_beam);
}

/* How many times the renderer built the GPU data of object id (the sidecar's objects[].uploads). */
static int uploads_of(const sc_frame *frame, sc_object_id id)
{
    char *text = sc_frame_sidecar(frame, NULL);
    cJSON *root = cJSON_Parse(text);
    free(text);
    int n = -1;
    const cJSON *objects = cJSON_GetObjectItem(root, "objects");
    for (const cJSON *o = objects ? objects->child : NULL; o; o = o->next)
        if (cJSON_GetObjectItem(o, "id")->valueint == (int)id)
            n = cJSON_GetObjectItem(o, "uploads")->valueint;
    cJSON_Delete(root);
    if (n < 0)
        fail_msg("object %u is not in the sidecar", id);
    return n;
}

static void test_updates_reprepare_only_what_changed(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_camera cam;
    camera_for(fx, &cam);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &cam, &frame, &err), &err);
    const int part_uploads = uploads_of(frame, fx->part), beam_uploads = uploads_of(frame, fx->beam);
    sc_object_info p0, b0, p1, b1;
    sc_test_ok(sc_scene_object_info(fx->scene, fx->part, &p0, &err), &err);
    sc_test_ok(sc_scene_object_info(fx->scene, fx->beam, &b0, &err), &err);
    /* a new isovalue alone: the beam's GPU data stay (the isovalue is a uniform), the image shows it */
    sc_object_desc bd;
    sc_test_ok(sc_scene_object_desc(fx->scene, fx->beam, &bd, &err), &err);
    bd.isovalues[0] = b0.field_min + 0.6 * (b0.field_max - b0.field_min);
    sc_test_ok(sc_scene_update(fx->scene, fx->beam, &bd, &err), &err);
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &cam, &frame, &err), &err);
    assert_int_equal(uploads_of(frame, fx->beam), beam_uploads);
    assert_int_equal(uploads_of(frame, fx->part), part_uploads);
    static float field[W * H], objs[W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_FIELD, field, W * H, &err), &err);
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_OBJECT, objs, W * H, &err), &err);
    int on_new = 0, beam_px = 0;
    for (int i = 0; i < W * H; ++i)
        if (objs[i] == (float)fx->beam && !isnan(field[i])) {
            ++beam_px;
            on_new += fabs(field[i] - bd.isovalues[0]) <= 1e-3 * (b0.field_max - b0.field_min);
        }
    print_message("new isovalue: %d of %d beam pixels show it\n", on_new, beam_px);
    assert_true(beam_px > 10 && on_new >= 0.9 * beam_px);
    /* move the part by (1, 2, 3) on top of its transform: only the part is prepared again */
    sc_object_desc pd;
    sc_test_ok(sc_scene_object_desc(fx->scene, fx->part, &pd, &err), &err);
    pd.transform[3] += 1, pd.transform[7] += 2, pd.transform[11] += 3;
    sc_test_ok(sc_scene_update(fx->scene, fx->part, &pd, &err), &err);
    sc_test_ok(sc_scene_prepare(fx->scene, &err), &err);
    sc_test_ok(sc_scene_object_info(fx->scene, fx->part, &p1, &err), &err);
    sc_test_ok(sc_scene_object_info(fx->scene, fx->beam, &b1, &err), &err);
    assert_int_equal(p1.prepare_count, p0.prepare_count + 1);
    assert_int_equal(b1.prepare_count, b0.prepare_count);
    assert_true(b1.revision > b0.revision);
    /* bounds of the trimmed faces move with the translation (up to the sampling of the trim
     * curves, which the translation does not change: 1e-9 of the size) */
    const double size = p0.bounds.max.x - p0.bounds.min.x;
    sc_assert_near(p1.bounds.min.x, p0.bounds.min.x + 1, 1e-9 * size);
    sc_assert_near(p1.bounds.max.y, p0.bounds.max.y + 2, 1e-9 * size);
    sc_assert_near(p1.bounds.min.z, p0.bounds.min.z + 3, 1e-9 * size);
    /* render: the moved part is built again */
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &cam, &frame, &err), &err);
    assert_true(uploads_of(frame, fx->part) > part_uploads);
    /* remove the part, render: the beam is not prepared again */
    sc_test_ok(sc_scene_remove(fx->scene, fx->part, &err), &err);
    assert_int_equal(sc_scene_object_info(fx->scene, fx->part, &p1, &err), SC_ERR_INVALID);
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &cam, &frame, &err), &err);
    sc_test_ok(sc_scene_object_info(fx->scene, fx->beam, &b1, &err), &err);
    assert_int_equal(b1.prepare_count, b0.prepare_count);
    static float obj[W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_OBJECT, obj, W * H, &err), &err);
    int n_beam = 0;
    for (int i = 0; i < W * H; ++i) {
        assert_true(obj[i] == 0 || obj[i] == (float)fx->beam);
        n_beam += obj[i] == (float)fx->beam;
    }
    assert_true(n_beam > 10);
    /* a bad transform is rejected, naming why */
    bd.transform[15] = 2, bd.transform[0] = 1;
    assert_int_equal(sc_scene_update(fx->scene, fx->beam, &bd, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "last row"));
    assert_int_equal(sc_scene_add(fx->scene,
                                  &(sc_object_desc){.file = "samples/beam_stress.xml", .field = "nope"}, NULL,
                                  &err),
                     SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "von_mises"));
}

/* The kind the sidecar gives object id ("model", "mesh" or "volume"), copied into kind. */
static void kind_of(const sc_frame *frame, sc_object_id id, char kind[16])
{
    char *text = sc_frame_sidecar(frame, NULL);
    cJSON *root = cJSON_Parse(text);
    free(text);
    kind[0] = 0;
    const cJSON *objects = cJSON_GetObjectItem(root, "objects");
    for (const cJSON *o = objects ? objects->child : NULL; o; o = o->next)
        if (cJSON_GetObjectItem(o, "id")->valueint == (int)id)
            snprintf(kind, 16, "%s", cJSON_GetObjectItem(o, "kind")->valuestring);
    cJSON_Delete(root);
}

static void test_new_scene_after_destroy(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_scene_destroy(fx->scene);
    const void *old = fx->scene;
    sc_test_ok(sc_scene_create(NULL, &fx->scene, &err), &err);
    print_message("new scene %s the old one's address\n",
                  (void *)fx->scene == old ? "reuses" : "does not reuse");
    sc_object_id id;
    sc_test_ok(sc_scene_add(fx->scene, &(sc_object_desc){.file = "samples/bracket.igs"}, &id, &err), &err);
    assert_int_equal(id, fx->beam); /* the same id the destroyed scene's volume had */
    sc_camera cam;
    camera_for(fx, &cam);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, fx->scene, &cam, &frame, &err), &err);
    char kind[16];
    kind_of(frame, id, kind);
    assert_string_equal(kind, "model");
    static float obj[W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_OBJECT, obj, W * H, &err), &err);
    int n = 0;
    for (int i = 0; i < W * H; ++i)
        n += obj[i] == (float)id;
    assert_true(n > 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_part_and_volume_in_one_frame),
        cmocka_unit_test(test_updates_reprepare_only_what_changed),
        cmocka_unit_test(test_new_scene_after_destroy),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
