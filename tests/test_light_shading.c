/* Shading through the light grid (thesis §5.5.3–5.5.4) on llvmpipe, through the public scene
 * and renderer API: the torus of samples/knot.obj in a PBR material, lit by a world-space
 * directional light, 24 coloured point lights and 8 spot lights around it.
 *  - GLSL against C: at every interior pixel the image equals sc_shade (src/render/shading.c)
 *    of the read-back depth, normal and albedo channels under the scene's eye-space lights,
 *    within 2/255 (8-bit albedo and 16-bit normal in, float against double arithmetic);
 *    and so after Reinhard (exposure 2) and ACES (exposure 3) tone mapping (src/render/tonemap.c);
 *  - the outline post pass draws exactly the C reference's mask (src/render/outline.c) of the
 *    read-back object, face and depth channels and leaves every other pixel unchanged;
 *  - culling loses nothing: the frames with the probe's grid, the full-screen fallback and no
 *    culling ("off") are the same image within 1/255;
 *  - bad light fields are SC_ERR_INVALID naming the field; a scene file's unknown light key is
 *    SC_ERR_PARSE naming the light and the key;
 *  - the point and spot lights matter: without them the reference differs by more than 8/255 on
 *    a good share of the pixels (so the checks above can fail). */
#include "support/test_util.h"

#include "api/scene_object.h"
#include "render/outline.h"
#include "render/tonemap.h"
#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { W = 96, H = 72 };

typedef struct fixture {
    sc_gpu_context *gpu;
    sc_scene *scene;
    sc_camera camera;
} fixture;

static int setup(void **state)
{
    static fixture fx;
    sc_error err = {0};
    if (sc_gpu_context_create(&(sc_gpu_desc){0}, &fx.gpu, &err) != SC_OK ||
        sc_scene_create(NULL, &fx.scene, &err) != SC_OK) {
        print_message("%s\n", err.message);
        return -1;
    }
    sc_material_id m = 0;
    sc_object_id id = 0;
    if (sc_scene_add_material(
            fx.scene, &(sc_material_desc){.color = {0.7f, 0.6f, 0.5f}, .roughness = 0.4f, .metalness = 0.3f},
            &m, &err) != SC_OK ||
        sc_scene_add(fx.scene, &(sc_object_desc){.file = "samples/knot.obj", .material = m}, &id, &err) !=
            SC_OK) {
        print_message("%s\n", err.message);
        return -1;
    }
    sc_scene_add_light(
        fx.scene, &(sc_light_desc){.space = SC_LIGHT_WORLD, .direction = {0.3, -0.2, 1}, .intensity = 0.3f},
        NULL, &err);
    sc_rng r = {42};
    for (int i = 0; i < 32; ++i) {
        const double a = 2 * 3.14159265358979 * i / 24;
        const bool spot = i >= 24;
        sc_light_desc d = {
            .space = SC_LIGHT_WORLD,
            .type = spot ? SC_LIGHT_SPOT : SC_LIGHT_POINT,
            .position = spot ? (sc_vec3){sc_rng_range(&r, -60, 60), sc_rng_range(&r, -60, 60), 60}
                             : (sc_vec3){55 * cos(a), 55 * sin(a), sc_rng_range(&r, -15, 25)},
            .direction = {sc_rng_range(&r, -0.5, 0.5), sc_rng_range(&r, -0.5, 0.5), -1},
            .color = {(float)sc_rng_uniform(&r), (float)sc_rng_uniform(&r), (float)sc_rng_uniform(&r)},
            .intensity = spot ? 3000.0f : 600.0f,
            .range = spot ? 120.0f : (float)sc_rng_range(&r, 20, 45),
            .inner_deg = 10,
            .outer_deg = (float)sc_rng_range(&r, 15, 40)};
        if (sc_scene_add_light(fx.scene, &d, NULL, &err) != SC_OK) {
            print_message("%s\n", err.message);
            return -1;
        }
    }
    sc_scene_set_ambient(fx.scene, 0.03f);
    sc_box3 box;
    if (sc_scene_bounds(fx.scene, &box, &err) != SC_OK ||
        sc_camera_view("iso", (sc_vec3){0, 0, 0}, 1, W, H, &fx.camera, &err) != SC_OK) {
        print_message("%s\n", err.message);
        return -1;
    }
    sc_camera_fit_bounds(&fx.camera, box);
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    sc_scene_destroy(fx->scene);
    sc_gpu_context_destroy(fx->gpu);
    return 0;
}

typedef struct image {
    uint8_t rgba[W * H * 4];
    float depth[W * H], normal[3 * W * H], albedo[3 * W * H], object[W * H], face[W * H];
} image;

static void render(fixture *fx, const sc_renderer_desc *desc, image *out)
{
    sc_error err = {0};
    sc_renderer *r = NULL;
    sc_renderer_desc d = *desc;
    d.width = W, d.height = H;
    sc_test_ok(sc_renderer_create(fx->gpu, &d, &r, &err), &err);
    const sc_frame *f = NULL;
    sc_test_ok(sc_renderer_render(r, fx->scene, &fx->camera, &f, &err), &err);
    sc_test_ok(sc_frame_read_rgba8(f, out->rgba, sizeof out->rgba, &err), &err);
    const sc_channel ch[] = {SC_CHANNEL_DEPTH, SC_CHANNEL_NORMAL, SC_CHANNEL_ALBEDO, SC_CHANNEL_OBJECT,
                             SC_CHANNEL_FACE};
    float *const dst[] = {out->depth, out->normal, out->albedo, out->object, out->face};
    for (int k = 0; k < 5; ++k)
        sc_test_ok(
            sc_frame_read_channel(f, ch[k], dst[k], (size_t)sc_channel_components(ch[k]) * W * H, &err),
            &err);
    sc_renderer_destroy(r);
}

/* sc_shade of pixel (x, y)'s read-back depth, normal and albedo (rows top first; the ray
 * through the pixel centre, GL y up); proj: the camera's projection matrix. */
static sc_vec3 reference(const image *img, const sc_light_rig *rig, const double proj[16], int x, int y)
{
    const int i = y * W + x;
    const double nx = 2.0 * (x + 0.5) / W - 1, ny = 1 - 2.0 * (y + 0.5) / H;
    const sc_vec3 pos = sc_v3_scale(sc_v3(nx / proj[0], ny / proj[5], -1), img->depth[i]);
    const sc_vec3 n = sc_v3(img->normal[3 * i], img->normal[3 * i + 1], img->normal[3 * i + 2]);
    const sc_vec3 alb = sc_v3(img->albedo[3 * i], img->albedo[3 * i + 1], img->albedo[3 * i + 2]);
    return sc_shade(rig, pos, n, alb, 0.4, 0.3);
}

/* Every interior pixel against the C reference, for tone mapping op after exposure. */
static void check_shading(fixture *fx, sc_tonemap op, float exposure)
{
    sc_error err = {0};
    image *img = malloc(sizeof *img);
    render(fx, &(sc_renderer_desc){.tonemap = op, .exposure = exposure}, img);
    sc_camera cam = fx->camera;
    sc_light_rig rig, directional;
    sc_test_ok(sc_scene_light_rig(fx->scene, &cam, &rig, &err), &err);
    assert_int_equal(rig.count, 33);
    directional = rig;
    directional.count = 1; /* the world directional light comes first */
    double p[16];
    sc_camera_projection_matrix(&cam, p);
    int checked = 0, worst = 0, lit = 0;
    for (int y = 1; y < H - 1; ++y)
        for (int x = 1; x < W - 1; ++x) {
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior = interior && img->object[(y + dy) * W + x + dx] > 0;
            if (!interior)
                continue;
            const int i = y * W + x;
            const sc_vec3 c = reference(img, &rig, p, x, y), c1 = reference(img, &directional, p, x, y);
            const double want[3] = {c.x, c.y, c.z}, without[3] = {c1.x, c1.y, c1.z};
            bool differs = false;
            for (int k = 0; k < 3; ++k) {
                const double ref =
                    sc_srgb_encode(sc_tonemap_apply(op, exposure > 0 ? exposure : 1, want[k])) * 255.0;
                const int diff = abs(img->rgba[4 * i + k] - (int)lround(ref));
                worst = diff > worst ? diff : worst;
                if (diff > 2)
                    fail_msg("%s x %g: pixel (%d, %d) channel %d: %d, reference %.2f", sc_tonemap_name(op),
                             exposure, x, y, k, img->rgba[4 * i + k], ref);
                differs = differs || fabs(sc_srgb_encode(want[k]) - sc_srgb_encode(without[k])) * 255.0 > 8;
            }
            lit += differs;
            ++checked;
        }
    print_message("tone mapping %s, exposure %g: %d interior pixels, largest difference %d / 255; %d lit "
                  "visibly by the point and spot lights\n",
                  sc_tonemap_name(op), exposure, checked, worst, lit);
    assert_true(checked > W * H / 16);
    assert_true(lit > checked / 4);
    free(img);
}

static void test_glsl_matches_c_reference(void **state)
{
    check_shading(*state, SC_TONEMAP_NONE, 0);
    check_shading(*state, SC_TONEMAP_REINHARD, 2);
    check_shading(*state, SC_TONEMAP_ACES, 3);
}

/* The outline pass draws exactly sc_outline_reference's mask of the read-back ids and depths and
 * leaves every other pixel as it was. */
static void test_outline_matches_reference(void **state)
{
    fixture *fx = *state;
    image *plain = malloc(sizeof *plain), *lined = malloc(sizeof *lined);
    render(fx, &(sc_renderer_desc){0}, plain);
    render(fx, &(sc_renderer_desc){.outline = true, .outline_color = {1, 0.5f, 0}}, lined);
    int object[W * H], face[W * H];
    uint8_t mask[W * H];
    for (int i = 0; i < W * H; ++i)
        object[i] = (int)lined->object[i], face[i] = (int)lined->face[i];
    sc_outline_reference(object, face, lined->depth, W, H, mask);
    const int line[3] = {255, (int)lround(sc_srgb_encode(0.5) * 255), 0};
    int drawn = 0;
    for (int i = 0; i < W * H; ++i) {
        drawn += mask[i];
        for (int k = 0; k < 3; ++k) {
            const int want = mask[i] ? line[k] : plain->rgba[4 * i + k];
            if (abs(lined->rgba[4 * i + k] - want) > (mask[i] ? 1 : 0))
                fail_msg("pixel (%d, %d) channel %d: %d, want %d (%s)", i % W, i / W, k,
                         lined->rgba[4 * i + k], want, mask[i] ? "outline" : "untouched");
        }
    }
    print_message("outline: %d pixels drawn, as the reference\n", drawn);
    assert_true(drawn > 100);
    free(plain), free(lined);
}

static void test_culling_loses_nothing(void **state)
{
    fixture *fx = *state;
    image *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    render(fx, &(sc_renderer_desc){.light_grid = SC_LIGHT_RASTER_OFF}, a);
    const sc_light_raster modes[] = {SC_LIGHT_RASTER_AUTO, SC_LIGHT_RASTER_FULLSCREEN,
                                     SC_LIGHT_RASTER_MULTISAMPLE};
    for (int m = 0; m < 3; ++m) {
        render(fx, &(sc_renderer_desc){.light_grid = modes[m]}, b);
        int worst = 0;
        for (int i = 0; i < W * H * 4; ++i)
            worst = abs(a->rgba[i] - b->rgba[i]) > worst ? abs(a->rgba[i] - b->rgba[i]) : worst;
        print_message("%s against off: largest difference %d / 255\n", sc_light_raster_name(modes[m]), worst);
        assert_true(worst <= 1);
    }
    free(a), free(b);
}

/* Bad light descriptions are errors naming the field (API) and the key and light (scene file). */
static void test_bad_lights_rejected(void **state)
{
    (void)state;
    sc_error err = {0};
    sc_scene *s = NULL;
    sc_test_ok(sc_scene_create(NULL, &s, &err), &err);
    const sc_light_desc bad[] = {{.type = SC_LIGHT_SPOT, .inner_deg = 40, .outer_deg = 30},
                                 {.type = SC_LIGHT_SPOT, .outer_deg = 95},
                                 {.type = SC_LIGHT_POINT, .range = -1},
                                 {.color = {1, -1, 0}},
                                 {.type = (sc_light_type)7}};
    const char *const field[] = {"inner_deg", "inner_deg", "range", "color", "type"};
    for (int i = 0; i < 5; ++i) {
        assert_int_equal(sc_scene_add_light(s, &bad[i], NULL, &err), SC_ERR_INVALID);
        if (!strstr(err.message, field[i]))
            fail_msg("light %d: '%s' does not name %s", i, err.message, field[i]);
    }
    char dir[256], path[300], out[512];
    assert_int_equal(sc_test_temp_dir("lights", dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/scene.json", dir);
    FILE *f = fopen(path, "w");
    fprintf(f,
            "{\"objects\": [{\"file\": \"%s/samples/knot.obj\"}],\n"
            " \"lights\": [{\"type\": \"point\", \"range\": 3},\n"
            "            {\"type\": \"spot\", \"colour\": [1, 0, 0]}]}\n",
            getcwd(out, sizeof out));
    fclose(f);
    assert_int_equal(sc_scene_load_json(s, path, NULL, NULL, &err), SC_ERR_PARSE);
    if (!strstr(err.message, "lights[1]") || !strstr(err.message, "colour"))
        fail_msg("'%s' does not name lights[1] and 'colour'", err.message);
    sc_test_remove_dir(dir);
    sc_scene_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glsl_matches_c_reference),
        cmocka_unit_test(test_culling_loses_nothing),
        cmocka_unit_test(test_outline_matches_reference),
        cmocka_unit_test(test_bad_lights_rejected),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
