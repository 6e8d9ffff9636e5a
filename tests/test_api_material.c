/* Programmable materials through the public API (sc_material.h, sc_scene.h, docs/materials.md),
 * on the trimmed-NURBS and isosurface renderers:
 *  - a scene file's named material with a "file" and "uniforms" overrides: the section plane of
 *    materials/clip.json on samples/bracket.igs and on the von Mises isosurface of
 *    samples/beam_stress.xml leaves no picked world point beyond the plane (closed form), while
 *    the same scene without the material has points there;
 *  - a GLSL error in a material used by a NURBS model is reported against the material file and
 *    line, not the spliced shader;
 *  - a uniform changed on the scene's material takes effect in the next frame;
 *  - an OBJ's MTL base-colour texture (assimp) is sampled through the sampler2D path;
 *  - per-face materials (scene "faces"): on samples/bracket.igs the most visible face gets a red
 *    material — every pixel of it has that albedo, every other pixel the albedo it had without;
 *    with alpha 0.5 that face's fragments leave the G-buffer (A-buffer); a range past the model's
 *    faces or a face material with a program is refused with a message;
 *  - roughness exactly 0 is a value (sc_material_desc.roughness_set, a scene file's key), not the
 *    "unset" default 0.5, on the NURBS and mesh renderers. */
#include "support/test_util.h"

#include "io/png_write.h"
#include "render/frame.h"
#include "render/gbuffer.h"
#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_material.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { W = 80, H = 64 };

static double diag(sc_box3 b)
{
    const double dx = b.max.x - b.min.x, dy = b.max.y - b.min.y, dz = b.max.z - b.min.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}

typedef struct fixture {
    sc_gpu_context *gpu;
    sc_renderer *renderer;
    char root[PATH_MAX];
} fixture;

static int setup(void **state)
{
    static fixture fx;
    sc_error err = {0};
    if (!getcwd(fx.root, sizeof fx.root))
        return -1;
    if (sc_gpu_context_create(&(sc_gpu_desc){.volumes = true}, &fx.gpu, &err) != SC_OK ||
        sc_renderer_create(fx.gpu, &(sc_renderer_desc){.width = W, .height = H}, &fx.renderer, &err) !=
            SC_OK) {
        print_message("no renderer: %s\n", err.message);
        return -1;
    }
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    sc_renderer_destroy(fx->renderer);
    sc_gpu_context_destroy(fx->gpu);
    return 0;
}

/* A renderer per test: sc_renderer keeps an object's GPU data while the scene pointer, object id
 * and revision match, so a new scene allocated where a destroyed one was would be taken for it
 * (noted in the report; here each test's scenes stay alive while they are drawn). */
static int fresh_renderer(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_renderer_destroy(fx->renderer);
    fx->renderer = NULL;
    return sc_renderer_create(fx->gpu, &(sc_renderer_desc){.width = W, .height = H}, &fx->renderer, &err) ==
                   SC_OK
               ? 0
               : -1;
}

/* Writes text to a temporary file; returns its path (static buffer per slot). */
static const char *temp_file(int slot, const char *text)
{
    static char paths[3][64];
    snprintf(paths[slot], sizeof paths[slot], "/tmp/sc_api_material_%d_XXXXXX", slot);
    int fd = mkstemp(paths[slot]);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    return paths[slot];
}

/* Loads a scene of the part (scaled to the beam's length) over the beam, as
 * samples/scenes/part_and_volume.json, each with material `material` (NULL: none). */
static sc_scene *load_scene(const fixture *fx, const char *materials, const char *material, sc_error *err,
                            sc_status *st)
{
    char json[4096];
    char use[128] = "";
    if (material)
        snprintf(use, sizeof use, ", \"material\": \"%s\"", material);
    snprintf(
        json, sizeof json,
        "{\"materials\": {%s},\n"
        " \"objects\": [\n"
        "  {\"file\": \"%s/samples/beam_stress.xml\", \"field\": \"von_mises\", \"isovalues\": [12]%s},\n"
        "  {\"file\": \"%s/samples/bracket.igs\"%s,\n"
        "   \"transform\": [0.07, 0, 0, 0,  0, 0.07, 0, 0.25,  0, 0, 0.07, 3.2,  0, 0, 0, 1]}\n"
        " ]}\n",
        materials, fx->root, use, fx->root, use);
    const char *path = temp_file(0, json);
    sc_scene *scene = NULL;
    sc_test_ok(sc_scene_create(NULL, &scene, err), err);
    *st = sc_scene_load_json(scene, path, NULL, NULL, err);
    remove(path);
    return scene;
}

static void camera_for(sc_scene *scene, sc_camera *cam)
{
    sc_error err = {0};
    sc_box3 box;
    sc_test_ok(sc_scene_bounds(scene, &box, &err), &err);
    sc_test_ok(sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, W, H, cam, &err), &err);
    sc_camera_fit_bounds(cam, box);
}

/* Picked world points: how many lie beyond x = c (by more than tol), and how many were hit. */
static void count_beyond(const sc_frame *frame, double c, double tol, int *beyond, int *hits)
{
    sc_error err = {0};
    *beyond = *hits = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            sc_pick p;
            sc_test_ok(sc_frame_pick(frame, x, y, &p, &err), &err);
            if (!p.hit)
                continue;
            ++*hits;
            *beyond += p.position.x > c + tol;
        }
}

/* The plane through the middle of the scene's x range; picked positions come from float depth:
 * 1e-4 of the scene's size. Pixels on a cut that the section turns into a back-face view still
 * lie on the kept side. */
static void test_clip_plane_on_nurbs_and_isosurface(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_status st;
    sc_scene *plain = load_scene(fx, "", NULL, &err, &st);
    sc_test_ok(st, &err);
    sc_box3 box;
    sc_test_ok(sc_scene_bounds(plain, &box, &err), &err);
    const double c = 0.5 * (box.min.x + box.max.x), tol = 1e-4 * diag(box);
    sc_camera cam;
    camera_for(plain, &cam);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, plain, &cam, &frame, &err), &err);
    int beyond = 0, hits = 0;
    count_beyond(frame, c, tol, &beyond, &hits);
    print_message("without the material: %d of %d hits beyond x = %g\n", beyond, hits, c);
    assert_true(beyond > 50);

    char materials[1024];
    snprintf(materials, sizeof materials,
             "\"cut\": {\"file\": \"%s/materials/clip.json\", \"uniforms\": {\"plane\": [1, 0, 0, %.17g]}}",
             fx->root, c);
    sc_scene *cut = load_scene(fx, materials, "cut", &err, &st);
    sc_test_ok(st, &err);
    sc_test_ok(sc_renderer_render(fx->renderer, cut, &cam, &frame, &err), &err);
    int beyond_cut = 0, hits_cut = 0;
    count_beyond(frame, c, tol, &beyond_cut, &hits_cut);
    print_message("with the clip material: %d of %d hits beyond\n", beyond_cut, hits_cut);
    assert_int_equal(beyond_cut, 0);
    assert_true(hits_cut > 50);
    /* Both renderers ran the material: each object keeps pixels on the kept side. */
    static float obj[W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_OBJECT, obj, W * H, &err), &err);
    sc_object_id ids[2];
    assert_int_equal(sc_scene_objects(cut, ids, 2), 2);
    int pixels[2] = {0};
    for (int i = 0; i < W * H; ++i)
        for (int k = 0; k < 2; ++k)
            pixels[k] += obj[i] == (float)ids[k];
    print_message("kept pixels: beam %d, part %d\n", pixels[0], pixels[1]);
    assert_true(pixels[0] > 10 && pixels[1] > 10);
    sc_scene_destroy(plain); /* only now: a new scene must not take its address (above) */
    sc_scene_destroy(cut);
}

static void test_glsl_error_on_nurbs_names_material_line(void **state)
{
    fixture *fx = *state;
    const char *mat = temp_file(1, "{\n"
                                   "  \"name\": \"broken\",\n"
                                   "  \"visibility\": [\n"
                                   "    \"sc_alpha *= 0.5;\",\n"
                                   "    \"sc_albedo = undefined_colour;\"\n"
                                   "  ]\n"
                                   "}\n");
    char materials[512];
    snprintf(materials, sizeof materials, "\"broken\": {\"file\": \"%s\"}", mat);
    sc_error err = {0};
    sc_status st;
    sc_scene *scene = load_scene(fx, materials, "broken", &err, &st);
    sc_test_ok(st, &err);
    sc_camera cam;
    camera_for(scene, &cam);
    const sc_frame *frame = NULL;
    st = sc_renderer_render(fx->renderer, scene, &cam, &frame, &err);
    remove(mat);
    assert_int_equal(st, SC_ERR_GPU);
    if (strcmp(err.file, mat) || err.line != 5)
        fail_msg("reported at %s:%d: %s", err.file, err.line, err.message);
    sc_error log = {0};
    sc_gpu_context_take_errors(fx->gpu, &log); /* the compile error also went to the debug log */
    sc_scene_destroy(scene);
}

/* Moving the plane of the scene's own material (reached through sc_scene_material_desc): the
 * next frame cuts at the new place. */
static void test_uniform_change_next_frame(void **state)
{
    fixture *fx = *state;
    char materials[1024];
    snprintf(materials, sizeof materials, "\"cut\": {\"file\": \"%s/materials/clip.json\"}", fx->root);
    sc_error err = {0};
    sc_status st;
    sc_scene *scene = load_scene(fx, materials, "cut", &err, &st);
    sc_test_ok(st, &err);
    sc_box3 box;
    sc_test_ok(sc_scene_bounds(scene, &box, &err), &err);
    const double tol = 1e-4 * diag(box);
    sc_camera cam;
    camera_for(scene, &cam);
    sc_object_id ids[2];
    assert_int_equal(sc_scene_objects(scene, ids, 2), 2);
    sc_object_desc od;
    sc_test_ok(sc_scene_object_desc(scene, ids[1], &od, &err), &err);
    sc_material_desc md;
    sc_test_ok(sc_scene_material_desc(scene, od.material, &md, &err), &err);
    sc_material *m = md.program;
    assert_non_null(m);
    const double cuts[2] = {box.min.x + 0.3 * (box.max.x - box.min.x),
                            box.min.x + 0.7 * (box.max.x - box.min.x)};
    int hits[2] = {0};
    for (int k = 0; k < 2; ++k) {
        sc_test_ok(sc_material_set(m, "plane", (const float[]){1, 0, 0, (float)cuts[k]}, 4, &err), &err);
        const sc_frame *frame = NULL;
        sc_test_ok(sc_renderer_render(fx->renderer, scene, &cam, &frame, &err), &err);
        int beyond = 0;
        count_beyond(frame, cuts[k], tol + 1e-6 * fabs(cuts[k]), &beyond, &hits[k]);
        assert_int_equal(beyond, 0);
    }
    assert_true(hits[1] > hits[0]); /* the later plane keeps more */
    sc_scene_destroy(scene);
}

/* A mesh's own base-colour texture (OBJ + MTL map_Kd, imported through assimp) goes through the
 * sampler2D path: a 2 x 2 texture of one colour, Kd white, gives every covered pixel of the
 * quad that colour sRGB-decoded in the albedo channel (8-bit storage: 1/255 + the decode). A
 * texture that were ignored would leave the default grey (0.6). */
static void test_mesh_base_color_texture(void **state)
{
    fixture *fx = *state;
    char dir[] = "/tmp/sc_api_texture_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char obj[128], mtl[128], png[128];
    snprintf(obj, sizeof obj, "%s/quad.obj", dir);
    snprintf(mtl, sizeof mtl, "%s/quad.mtl", dir);
    snprintf(png, sizeof png, "%s/tex.png", dir);
    FILE *f = fopen(mtl, "w");
    fputs("newmtl textured\nKd 1 1 1\nd 1\nmap_Kd tex.png\n", f);
    fclose(f);
    f = fopen(obj, "w");
    fputs("mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
          "usemtl textured\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n",
          f);
    fclose(f);
    const unsigned char texel[4] = {200, 120, 40, 255};
    unsigned char pixels[16];
    for (int i = 0; i < 4; ++i)
        memcpy(pixels + 4 * i, texel, 4);
    sc_error err = {0};
    sc_test_ok(sc_png_write(png, 2, 2, 4, pixels, false, &err), &err); /* the library's writer (a test may) */
    sc_scene *scene = NULL;
    sc_test_ok(sc_scene_create(NULL, &scene, &err), &err);
    sc_object_id id = 0;
    sc_test_ok(sc_scene_add(scene, &(sc_object_desc){.file = obj}, &id, &err), &err);
    sc_camera cam;
    sc_test_ok(sc_camera_view("top", (sc_vec3){0, 0, 0}, 1, W, H, &cam, &err),
               &err); /* onto the quad z = 0 */
    sc_box3 box;
    sc_test_ok(sc_scene_bounds(scene, &box, &err), &err);
    sc_camera_fit_bounds(&cam, box);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, scene, &cam, &frame, &err), &err);
    static float albedo[3 * W * H], object[W * H];
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_ALBEDO, albedo, 3 * W * H, &err), &err);
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_OBJECT, object, W * H, &err), &err);
    int covered = 0;
    for (int i = 0; i < W * H; ++i) {
        if (object[i] != (float)id)
            continue;
        ++covered;
        for (int c = 0; c < 3; ++c) {
            const double s = texel[c] / 255.0;
            const double want = s <= 0.04045 ? s / 12.92 : pow((s + 0.055) / 1.055, 2.4);
            if (fabs(albedo[3 * i + c] - want) > 1.5 / 255)
                fail_msg("pixel %d channel %d: albedo %.4f, want %.4f", i, c, albedo[3 * i + c], want);
        }
    }
    assert_true(covered > 100);
    sc_scene_destroy(scene);
    remove(obj), remove(mtl), remove(png), rmdir(dir);
}

/* The bracket alone with `extra` inside its object (e.g. a "faces" entry); st gets the load's status. */
static sc_scene *bracket_scene(const fixture *fx, const char *extra, sc_error *err, sc_status *st)
{
    char json[2048];
    snprintf(json, sizeof json,
             "{\"materials\": {\"red\": {\"color\": [1, 0, 0]}, \"half\": {\"color\": [0, 0, 1], \"alpha\": "
             "0.5},\n"
             "  \"cut\": {\"file\": \"%s/materials/clip.json\"}},\n"
             " \"objects\": [{\"file\": \"%s/samples/bracket.igs\"%s}]}\n",
             fx->root, fx->root, extra);
    const char *path = temp_file(1, json);
    sc_scene *scene = NULL;
    sc_test_ok(sc_scene_create(NULL, &scene, err), err);
    *st = sc_scene_load_json(scene, path, NULL, NULL, err);
    remove(path);
    return scene;
}

static void render_faces(fixture *fx, sc_scene *scene, const sc_camera *cam, float *face, float *albedo)
{
    sc_error err = {0};
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, scene, cam, &frame, &err), &err);
    sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_FACE, face, W * H, &err), &err);
    if (albedo)
        sc_test_ok(sc_frame_read_channel(frame, SC_CHANNEL_ALBEDO, albedo, 3 * W * H, &err), &err);
}

static void test_per_face_material(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_status st;
    float face0[W * H], albedo0[3 * W * H], face[W * H], albedo[3 * W * H];
    sc_scene *plain = bracket_scene(fx, "", &err, &st);
    sc_test_ok(st, &err);
    sc_camera cam;
    camera_for(plain, &cam);
    render_faces(fx, plain, &cam, face0, albedo0);
    /* The face covering most pixels. */
    int count[4096] = {0}, best = -1;
    for (int i = 0; i < W * H; ++i)
        if (face0[i] >= 0 && face0[i] < 4096 && ++count[(int)face0[i]] > (best < 0 ? 0 : count[best]))
            best = (int)face0[i];
    assert_true(best >= 0 && count[best] > 50);
    char extra[128];
    snprintf(extra, sizeof extra, ", \"faces\": [{\"first\": %d, \"material\": \"red\"}]", best);
    sc_scene *red = bracket_scene(fx, extra, &err, &st);
    sc_test_ok(st, &err);
    render_faces(fx, red, &cam, face, albedo);
    int judged = 0;
    for (int i = 0; i < W * H; ++i) {
        if (face[i] != face0[i])
            continue; /* same geometry and camera: only where crack filling differs */
        const float want[3] = {1, 0, 0};
        for (int c = 0; c < 3; ++c) {
            const float w = (int)face[i] == best ? want[c] : albedo0[3 * i + c];
            if (fabsf(albedo[3 * i + c] - w) > 1.5f / 255)
                fail_msg("pixel %d (face %d) channel %d: albedo %.4f, want %.4f", i, (int)face[i], c,
                         (double)albedo[3 * i + c], (double)w);
        }
        judged += (int)face[i] == best;
    }
    assert_true(judged > 50);
    /* Half transparent: the face's fragments go to the A-buffer, the G-buffer shows what is behind. */
    snprintf(extra, sizeof extra, ", \"faces\": [{\"first\": %d, \"last\": %d, \"material\": \"half\"}]",
             best, best);
    sc_scene *half = bracket_scene(fx, extra, &err, &st);
    sc_test_ok(st, &err);
    render_faces(fx, half, &cam, face, NULL);
    int left = 0;
    for (int i = 0; i < W * H; ++i)
        left += (int)face[i] == best;
    print_message("per-face: face %d, %d pixels red; with alpha 0.5, %d still in the G-buffer\n", best,
                  judged, left);
    assert_int_equal(left, 0);
    /* Refused: faces past the model's, a program per face. */
    sc_scene *bad = bracket_scene(
        fx, ", \"faces\": [{\"first\": 0, \"last\": 100000, \"material\": \"red\"}]", &err, &st);
    assert_int_equal(st, SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "faces 0..100000"));
    sc_scene_destroy(bad);
    bad = bracket_scene(fx, ", \"faces\": [{\"first\": 0, \"material\": \"cut\"}]", &err, &st);
    assert_int_equal(st, SC_ERR_UNSUPPORTED);
    assert_non_null(strstr(err.message, "program"));
    sc_scene_destroy(bad);
    sc_scene_destroy(plain), sc_scene_destroy(red), sc_scene_destroy(half);
}

/* A scene material's roughness and metalness reach the NURBS renderer's G-buffer (the material
 * channel the composite shades with), for the object's material and for a face's: every covered
 * pixel of the bracket holds the object's (0.2, 0.7) — not the defaults 0.5 / 0 — and the pixels of
 * one face the face material's (0.9, 0.1), within the RG8 channel's 1/255. The image differs from
 * the default material's too (shading uses them). */
static void test_nurbs_roughness_metalness(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    sc_status st;
    char json[2048];
    snprintf(
        json, sizeof json,
        "{\"materials\": {\"metal\": {\"color\": [0.8, 0.6, 0.3], \"roughness\": 0.2, \"metalness\": 0.7},\n"
        "  \"rough\": {\"color\": [0.8, 0.6, 0.3], \"roughness\": 0.9, \"metalness\": 0.1}},\n"
        " \"objects\": [{\"file\": \"%s/samples/bracket.igs\", \"material\": \"metal\",\n"
        "   \"faces\": [{\"first\": 0, \"last\": 0, \"material\": \"rough\"}]}]}\n",
        fx->root);
    const char *path = temp_file(2, json);
    sc_scene *scene = NULL, *plain = NULL;
    sc_test_ok(sc_scene_create(NULL, &scene, &err), &err);
    st = sc_scene_load_json(scene, path, NULL, NULL, &err);
    remove(path);
    sc_test_ok(st, &err);
    plain = bracket_scene(fx, "", &err, &st);
    sc_test_ok(st, &err);
    sc_camera cam;
    camera_for(scene, &cam);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, scene, &cam, &frame, &err), &err);
    static uint8_t rm[2 * W * H], img[4 * W * H], img_plain[4 * W * H];
    static int ids[2 * W * H];
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    sc_test_ok(sc_gbuffer_read(gb, SC_GBUFFER_MATERIAL, rm, sizeof rm, &err), &err);
    sc_test_ok(sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, sizeof ids, &err), &err);
    sc_test_ok(sc_frame_read_rgba8(frame, img, sizeof img, &err), &err);
    int object_px = 0, face_px = 0;
    for (int i = 0; i < W * H; ++i) {
        if (ids[2 * i] < 0)
            continue;
        const bool face0 = ids[2 * i + 1] == 0;
        const int want_r = face0 ? 230 : 51, want_m = face0 ? 26 : 179; /* 0.9, 0.1 / 0.2, 0.7 in unorm8 */
        if (abs(rm[2 * i] - want_r) > 1 || abs(rm[2 * i + 1] - want_m) > 1)
            fail_msg("pixel %d (face %d): roughness %d / 255, metalness %d / 255; want %d, %d", i,
                     ids[2 * i + 1], rm[2 * i], rm[2 * i + 1], want_r, want_m);
        face_px += face0, object_px += !face0;
    }
    sc_test_ok(sc_renderer_render(fx->renderer, plain, &cam, &frame, &err), &err);
    sc_test_ok(sc_frame_read_rgba8(frame, img_plain, sizeof img_plain, &err), &err);
    int differ = 0;
    for (int i = 0; i < W * H; ++i)
        differ += abs(img[4 * i] - img_plain[4 * i]) + abs(img[4 * i + 1] - img_plain[4 * i + 1]) > 8;
    print_message("roughness/metalness: %d object pixels, %d of face 0, %d pixels differ from the default\n",
                  object_px, face_px, differ);
    assert_true(object_px > 100 && face_px > 100 && differ > (object_px + face_px) / 2);
    sc_scene_destroy(scene), sc_scene_destroy(plain);
}

/* Roughness exactly 0 (a perfect mirror) is a value, not "unset": with sc_material_desc's
 * roughness_set, and from a scene file's "roughness": 0, every covered G-buffer pixel of the
 * bracket (NURBS renderer) and of samples/knot.obj (mesh renderer) holds roughness 0; the same
 * desc without the flag keeps the documented default 0.5 (127 or 128 in the RG8 channel). Without
 * the flag's handling the first two cases read 128 and fail. Scenes stay alive until the end (see
 * fresh_renderer). */
static void check_roughness(fixture *fx, sc_scene *scene, int want_lo, int want_hi, const char *what)
{
    sc_error err = {0};
    sc_camera cam;
    camera_for(scene, &cam);
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, scene, &cam, &frame, &err), &err);
    static uint8_t rm[2 * W * H];
    static int ids[2 * W * H];
    const sc_gbuffer *gb = sc_frame_gbuffer(frame);
    sc_test_ok(sc_gbuffer_read(gb, SC_GBUFFER_MATERIAL, rm, sizeof rm, &err), &err);
    sc_test_ok(sc_gbuffer_read(gb, SC_GBUFFER_IDS, ids, sizeof ids, &err), &err);
    int covered = 0;
    for (int i = 0; i < W * H; ++i) {
        if (ids[2 * i] < 0)
            continue;
        covered++;
        if (rm[2 * i] < want_lo || rm[2 * i] > want_hi)
            fail_msg("%s: pixel %d: roughness %d / 255, want %d..%d", what, i, rm[2 * i], want_lo, want_hi);
    }
    print_message("%s: %d covered pixels, roughness %d..%d / 255\n", what, covered, want_lo, want_hi);
    assert_true(covered > 100);
}

static void test_roughness_zero_is_set(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    const char *files[2] = {"samples/bracket.igs", "samples/knot.obj"};
    enum { N = 4 };
    sc_scene *scenes[N] = {NULL};
    for (int f = 0; f < 2; ++f)
        for (int set = 0; set < 2; ++set) {
            sc_scene **s = &scenes[2 * f + set];
            sc_test_ok(sc_scene_create(NULL, s, &err), &err);
            sc_material_id mid = 0;
            sc_test_ok(
                sc_scene_add_material(
                    *s, &(sc_material_desc){.color = {0.8f, 0.6f, 0.3f}, .roughness_set = set}, &mid, &err),
                &err);
            char path[PATH_MAX + 32];
            snprintf(path, sizeof path, "%s/%s", fx->root, files[f]);
            sc_object_id id = 0;
            sc_test_ok(sc_scene_add(*s, &(sc_object_desc){.file = path, .material = mid}, &id, &err), &err);
            char what[64];
            snprintf(what, sizeof what, "%s, roughness 0%s", files[f], set ? " set" : " unset");
            check_roughness(fx, *s, set ? 0 : 127, set ? 0 : 128, what);
        }
    char json[1024];
    snprintf(json, sizeof json,
             "{\"materials\": {\"mirror\": {\"color\": [0.8, 0.6, 0.3], \"roughness\": 0}},\n"
             " \"objects\": [{\"file\": \"%s/samples/bracket.igs\", \"material\": \"mirror\"}]}\n",
             fx->root);
    const char *path = temp_file(2, json);
    sc_scene *from_file = NULL;
    sc_test_ok(sc_scene_create(NULL, &from_file, &err), &err);
    sc_status st = sc_scene_load_json(from_file, path, NULL, NULL, &err);
    remove(path);
    sc_test_ok(st, &err);
    check_roughness(fx, from_file, 0, 0, "scene file, \"roughness\": 0");
    sc_scene_destroy(from_file);
    for (int i = 0; i < N; ++i)
        sc_scene_destroy(scenes[i]);
}

/* The isosurface renderer's opaque twin (render/frame.c): the beam's von Mises isosurface at 12
 * with a material that scales alpha by a uniform. At opacity 1 the second frame speculates and
 * equals the first (A-buffer path) byte for byte; at opacity 0.5 the speculative frame misses, is
 * drawn again and equals, within 1/255, the first frame of a fresh renderer (which never
 * speculates) of that scene, and differs from the opaque image. */
static void test_isosurface_twin(void **state)
{
    fixture *fx = *state;
    sc_error err = {0};
    const char *mat = temp_file(2, "{\"name\": \"opacity\", \"uniforms\": [{\"name\": \"opacity\", "
                                   "\"type\": \"float\", \"value\": 1.0}], \"visibility\": [\"sc_alpha *= "
                                   "opacity;\"]}");
    sc_scene *scene[2] = {NULL, NULL};
    for (int k = 0; k < 2; ++k) {
        char json[2048];
        snprintf(json, sizeof json,
                 "{\"materials\": {\"m\": {\"file\": \"%s\", \"uniforms\": {\"opacity\": %s}}},\n"
                 " \"objects\": [{\"file\": \"%s/samples/beam_stress.xml\", \"field\": \"von_mises\", "
                 "\"isovalues\": [12], \"material\": \"m\"}]}\n",
                 mat, k == 1 ? "0.5" : "1.0", fx->root);
        const char *path = temp_file(1, json);
        sc_test_ok(sc_scene_create(NULL, &scene[k], &err), &err);
        sc_status st = sc_scene_load_json(scene[k], path, NULL, NULL, &err);
        remove(path);
        sc_test_ok(st, &err);
    }
    remove(mat);
    sc_camera cam;
    camera_for(scene[0], &cam);
    static uint8_t first[4 * W * H], img[4 * W * H], ref[4 * W * H];
    const sc_frame *frame = NULL;
    sc_test_ok(sc_renderer_render(fx->renderer, scene[0], &cam, &frame, &err), &err);
    assert_false(sc_frame_speculating(frame));
    sc_test_ok(sc_frame_read_rgba8(frame, first, sizeof first, &err), &err);
    sc_test_ok(sc_renderer_render(fx->renderer, scene[0], &cam, &frame, &err), &err);
    assert_true(sc_frame_speculating(frame));
    sc_test_ok(sc_frame_read_rgba8(frame, img, sizeof img, &err), &err);
    assert_memory_equal(first, img, sizeof img);
    const unsigned misses = sc_frame_speculation_misses(frame);
    sc_test_ok(sc_renderer_render(fx->renderer, scene[1], &cam, &frame, &err), &err);
    assert_int_equal(sc_frame_speculation_misses(frame), misses + 1);
    sc_test_ok(sc_frame_read_rgba8(frame, img, sizeof img, &err), &err);
    sc_renderer *fresh = NULL;
    sc_test_ok(sc_renderer_create(fx->gpu, &(sc_renderer_desc){.width = W, .height = H}, &fresh, &err), &err);
    sc_test_ok(sc_renderer_render(fresh, scene[1], &cam, &frame, &err), &err);
    assert_false(sc_frame_speculating(frame));
    sc_test_ok(sc_frame_read_rgba8(frame, ref, sizeof ref, &err), &err);
    sc_renderer_destroy(fresh);
    int worst = 0, changed = 0;
    for (int i = 0; i < 4 * W * H; ++i) {
        worst = abs(img[i] - ref[i]) > worst ? abs(img[i] - ref[i]) : worst;
        changed += abs(img[i] - first[i]) > 16;
    }
    print_message(
        "isosurface twin: miss vs never speculating max diff %d / 255; %d channels differ from opaque\n",
        worst, changed);
    assert_true(worst <= 1 && changed > 300);
    for (int k = 0; k < 2; ++k)
        sc_scene_destroy(scene[k]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_clip_plane_on_nurbs_and_isosurface, fresh_renderer),
        cmocka_unit_test_setup(test_glsl_error_on_nurbs_names_material_line, fresh_renderer),
        cmocka_unit_test_setup(test_uniform_change_next_frame, fresh_renderer),
        cmocka_unit_test_setup(test_mesh_base_color_texture, fresh_renderer),
        cmocka_unit_test_setup(test_nurbs_roughness_metalness, fresh_renderer),
        cmocka_unit_test_setup(test_roughness_zero_is_set, fresh_renderer),
        cmocka_unit_test_setup(test_isosurface_twin, fresh_renderer),
        cmocka_unit_test_setup(test_per_face_material, fresh_renderer),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
