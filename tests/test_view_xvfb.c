/* `splinecast view` in a real window under Xvfb on llvmpipe (docs/viewer.md): a script orbits
 * the bracket by a mouse drag, zooms with the wheel, picks a pixel, takes a screenshot and saves
 * the camera. Then `splinecast render --camera` with the saved camera must reproduce the
 * screenshot (|difference| <= 1/255 on >= 99.9 % of the pixels: the viewer draws through the same
 * frame API, so only a different camera or pipeline setting would break it), the screenshot's
 * sidecar must carry render's matrices, the pick must name the face, (u,v) and depth that
 * render's buffers hold at that pixel, and the drag must have moved the camera away from the
 * default view (else the comparison would prove nothing). Skips when xvfb-run is missing.
 * A scene file opens with its objects and camera and matches `render SCENE` the same way.
 * The see-through lens follows the pointer: after `hover X Y` the screenshot of the bracket with
 * materials/lens.json matches `render` of the same scene with the lens centre set to (X, Y) in
 * the scene file, and differs from the screenshot before the hover.
 * Without a display: a malformed script is an error naming its file and line before any window
 * opens, and a missing DISPLAY is a clear error, never a crash. */
#include "support/output_read.h"
#include "support/test_util.h"

#include <cjson/cJSON.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { W = 192, H = 160, PICK_X = 70, PICK_Y = 100 };

static char g_dir[512];

static const cJSON *item(const cJSON *o, const char *key)
{
    const cJSON *i = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!i)
        fail_msg("JSON lacks \"%s\"", key);
    return i;
}

static int setup(void **state)
{
    (void)state;
    return sc_test_temp_dir("view", g_dir, sizeof g_dir);
}

static int teardown(void **state)
{
    (void)state;
    return sc_test_remove_dir(g_dir);
}

/* `splinecast view INPUT --size WxH --script SCRIPT` in a window on a virtual X display; stdout and
 * stderr into out. Under the sanitizer build, Mesa's GLX driver, loaded and unloaded with the
 * window, leaves 112 bytes that LeakSanitizer can only attribute to an "unknown module": leak
 * checking is off for this child (the viewer's pure parts are leak-checked in
 * test_view_input/_controls). */
static int run_view(const char *input, int w, int h, const char *script, char *out, size_t cap)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" "
             "xvfb-run -a -s '-screen 0 640x480x24' %s/splinecast view %s --size %dx%d --script %s",
             sc_test_bin_dir(), input, w, h, script);
    return sc_test_run(cmd, out, cap);
}

/* The two PNGs are w x h and differ by at most 1/255 on >= 99.9 % of the pixels. */
static void assert_pixels_match(const char *a_path, const char *b_path, int w, int h, const char *what)
{
    int w1, h1, w2, h2;
    uint8_t *a = sc_test_read_png(a_path, &w1, &h1), *b = sc_test_read_png(b_path, &w2, &h2);
    assert_non_null(a);
    assert_non_null(b);
    assert_true(w1 == w && h1 == h && w2 == w && h2 == h);
    int off = 0, maxd = 0;
    for (int i = 0; i < w * h; ++i) {
        int d = 0;
        for (int c = 0; c < 3; ++c) {
            int e = abs((int)a[4 * i + c] - (int)b[4 * i + c]);
            d = e > d ? e : d;
        }
        off += d > 1;
        maxd = d > maxd ? d : maxd;
    }
    print_message("%s: %d of %d pixels differ by more than 1/255 (max %d)\n", what, off, w * h, maxd);
    assert_true(off * 1000 <= w * h); /* >= 99.9 % within 1/255 */
    free(a);
    free(b);
}

static void test_view_script_matches_render(void **state)
{
    (void)state;
    if (system("command -v xvfb-run >/dev/null 2>&1") != 0) {
        print_message("SKIP: xvfb-run not found (Debian package xvfb); viewer window test skipped\n");
        skip();
    }
    static char out[1 << 16];
    char path[700], cmd[4096];
    snprintf(path, sizeof path, "%s/orbit.txt", g_dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "# orbit by a drag, zoom in, pick, screenshot, save the camera\n"
            "drag left 96 80 116 90 6\n"
            "wheel 2\n"
            "pick %d %d\n"
            "screenshot %s/shot.png\n"
            "camera %s/cam.json\n",
            PICK_X, PICK_Y, g_dir, g_dir);
    fclose(f);
    if (run_view("samples/bracket.igs", W, H, path, out, sizeof out) != 0)
        fail_msg("view failed: %s", out);
    print_message("%s", out);

    /* The pick line: "pick X Y: object O face F uv U V position X Y Z depth D". */
    const char *line = strstr(out, "pick ");
    assert_non_null(line);
    int px, py, object, face;
    double u, v, pos[3], depth;
    if (sscanf(line, "pick %d %d: object %d face %d uv %lf %lf position %lf %lf %lf depth %lf", &px, &py,
               &object, &face, &u, &v, &pos[0], &pos[1], &pos[2], &depth) != 10)
        fail_msg("pick line not understood: %.200s", line);
    assert_int_equal(px, PICK_X);
    assert_int_equal(py, PICK_Y);
    assert_int_equal(object, 1); /* the first object of the scene (ids start at 1) */

    /* render with the saved camera, with the buffers the pick is checked against. */
    snprintf(cmd, sizeof cmd,
             "%s/splinecast render samples/bracket.igs --camera %s/cam.json -o %s/ref.png "
             "--buffers depth,faceid,uv",
             sc_test_bin_dir(), g_dir, g_dir);
    if (sc_test_run(cmd, out, sizeof out) != 0)
        fail_msg("render failed: %s", out);

    snprintf(path, sizeof path, "%s/shot.png", g_dir);
    char ref_path[700];
    snprintf(ref_path, sizeof ref_path, "%s/ref.png", g_dir);
    assert_pixels_match(path, ref_path, W, H, "screenshot vs render --camera");

    /* The pick against render's buffers at that pixel. */
    int bw, bh, ch;
    snprintf(path, sizeof path, "%s/ref.faceid.pfm", g_dir);
    float *faceid = sc_test_read_pfm(path, &bw, &bh, &ch);
    assert_non_null(faceid);
    assert_true(bw == W && bh == H && ch == 1);
    snprintf(path, sizeof path, "%s/ref.uv.pfm", g_dir);
    float *uv = sc_test_read_pfm(path, &bw, &bh, &ch);
    assert_non_null(uv);
    assert_true(bw == W && bh == H && ch == 3);
    snprintf(path, sizeof path, "%s/ref.depth.pfm", g_dir);
    float *dep = sc_test_read_pfm(path, &bw, &bh, &ch);
    assert_non_null(dep);
    int k = PICK_Y * W + PICK_X;
    assert_true(faceid[k] >= 0); /* the script aims at the part, not the background */
    assert_int_equal(face, (int)faceid[k]);
    sc_assert_near(u, uv[3 * k], 1e-4);
    sc_assert_near(v, uv[3 * k + 1], 1e-4);
    sc_assert_near(depth, dep[k], 1e-4 * dep[k]);

    /* Same matrices in the screenshot's sidecar and render's; the drag moved the camera. */
    snprintf(path, sizeof path, "%s/shot.json", g_dir);
    cJSON *s = sc_test_read_json(path);
    snprintf(path, sizeof path, "%s/ref.json", g_dir);
    cJSON *r = sc_test_read_json(path);
    const char *mats[] = {"view_matrix", "projection_matrix"};
    for (int m = 0; m < 2; ++m)
        for (int i = 0; i < 16; ++i)
            sc_assert_near(cJSON_GetArrayItem(item(s, mats[m]), i)->valuedouble,
                           cJSON_GetArrayItem(item(r, mats[m]), i)->valuedouble, 1e-12);
    snprintf(cmd, sizeof cmd, "%s/splinecast render samples/bracket.igs --size %dx%d -o %s/default.png",
             sc_test_bin_dir(), W, H, g_dir);
    if (sc_test_run(cmd, out, sizeof out) != 0)
        fail_msg("render failed: %s", out);
    snprintf(path, sizeof path, "%s/default.json", g_dir);
    cJSON *d = sc_test_read_json(path);
    double moved = 0;
    for (int i = 0; i < 3; ++i) {
        double a = cJSON_GetArrayItem(item(item(s, "camera"), "eye"), i)->valuedouble;
        double b = cJSON_GetArrayItem(item(item(d, "camera"), "eye"), i)->valuedouble;
        moved += (a - b) * (a - b);
    }
    assert_true(moved > 1e-6);
    cJSON_Delete(s);
    cJSON_Delete(r);
    cJSON_Delete(d);
    free(faceid);
    free(uv);
    free(dep);
}

/* A scene file (docs/scene.md) opens as `render` reads it: its two models and its camera (the
 * window's size replaces the file's, as `render --size` does): the screenshot matches `render
 * SCENE --size` and its sidecar carries the scene file's eye. */
static void test_view_scene_file(void **state)
{
    (void)state;
    if (system("command -v xvfb-run >/dev/null 2>&1") != 0) {
        print_message("SKIP: xvfb-run not found (Debian package xvfb); viewer window test skipped\n");
        skip();
    }
    enum { SW = 160, SH = 120 }; /* the scene camera's 4:3 */
    static char out[1 << 16];
    char script[700], shot[700], ref[700], cmd[4096];
    snprintf(script, sizeof script, "%s/scene.txt", g_dir);
    snprintf(shot, sizeof shot, "%s/scene-shot.png", g_dir);
    snprintf(ref, sizeof ref, "%s/scene-ref.png", g_dir);
    FILE *f = fopen(script, "w");
    assert_non_null(f);
    fprintf(f, "screenshot %s\n", shot);
    fclose(f);
    if (run_view("samples/scenes/models.json", SW, SH, script, out, sizeof out) != 0)
        fail_msg("view of a scene file failed: %s", out);
    if (strstr(out, "the aspect follows the window") == NULL)
        fail_msg("the scene's 512x384 camera should be noted as resized: %s", out);
    snprintf(cmd, sizeof cmd, "%s/splinecast render samples/scenes/models.json --size %dx%d -o %s",
             sc_test_bin_dir(), SW, SH, ref);
    if (sc_test_run(cmd, out, sizeof out) != 0)
        fail_msg("render failed: %s", out);
    assert_pixels_match(shot, ref, SW, SH, "scene file: screenshot vs render");
    char side[720];
    snprintf(side, sizeof side, "%s/scene-shot.json", g_dir);
    cJSON *j = sc_test_read_json(side);
    const double want[3] = {300, -260, 220};
    for (int i = 0; i < 3; ++i)
        assert_true(cJSON_GetArrayItem(item(item(j, "camera"), "eye"), i)->valuedouble == want[i]);
    assert_int_equal(cJSON_GetArraySize(item(j, "objects")), 2);
    cJSON_Delete(j);
}

/* Writes a scene of the bracket with the lens material (its centre at `centre` unless NULL). */
static void lens_scene(const char *path, const char *centre)
{
    char root[512];
    assert_non_null(getcwd(root, sizeof root));
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "{\"materials\": {\"lens\": {\"file\": \"%s/materials/lens.json\", \"uniforms\": {\"radius\": "
            "0.2%s%s}}},\n"
            " \"objects\": [{\"file\": \"%s/samples/bracket.igs\", \"material\": \"lens\"}]}\n",
            root, centre ? ", \"centre\": " : "", centre ? centre : "", root);
    fclose(f);
}

static void test_view_lens_follows_pointer(void **state)
{
    (void)state;
    if (system("command -v xvfb-run >/dev/null 2>&1") != 0) {
        print_message("SKIP: xvfb-run not found (Debian package xvfb); viewer window test skipped\n");
        skip();
    }
    static char out[1 << 16];
    char scene[700], moved[700], script[700], before[700], after[700], ref[700], cam[700], cmd[4096];
    snprintf(scene, sizeof scene, "%s/lens.json", g_dir);
    snprintf(moved, sizeof moved, "%s/lens-moved.json", g_dir);
    snprintf(script, sizeof script, "%s/lens.txt", g_dir);
    snprintf(before, sizeof before, "%s/lens-before.png", g_dir);
    snprintf(after, sizeof after, "%s/lens-after.png", g_dir);
    snprintf(ref, sizeof ref, "%s/lens-ref.png", g_dir);
    snprintf(cam, sizeof cam, "%s/lens-cam.json", g_dir);
    lens_scene(scene, NULL);
    lens_scene(moved, "[0.375, 0.625]"); /* the hover point below, in [0,1]^2 with y up */
    FILE *f = fopen(script, "w");
    assert_non_null(f);
    fprintf(f, "camera %s\nscreenshot %s\nhover %d %d\nscreenshot %s\n", cam, before, W * 3 / 8, H * 3 / 8,
            after);
    fclose(f);
    if (run_view(scene, W, H, script, out, sizeof out) != 0)
        fail_msg("view with a lens failed: %s", out);
    snprintf(cmd, sizeof cmd, "%s/splinecast render %s --size %dx%d --camera %s -o %s", sc_test_bin_dir(),
             moved, W, H, cam, ref);
    if (sc_test_run(cmd, out, sizeof out) != 0)
        fail_msg("render failed: %s", out);
    assert_pixels_match(after, ref, W, H, "lens after hover vs render with that centre");
    int w1, h1, w2, h2, differ = 0;
    uint8_t *a = sc_test_read_png(before, &w1, &h1), *b = sc_test_read_png(after, &w2, &h2);
    assert_true(a && b && w1 == W && w2 == W && h1 == H && h2 == H);
    for (int i = 0; i < 4 * W * H; ++i)
        differ += abs((int)a[i] - (int)b[i]) > 8;
    free(a), free(b);
    print_message("lens: %d channel values changed by the hover\n", differ);
    assert_true(differ > 100);
}

/* Live stereo: `v` shows the anaglyph, `v` again side by side, `e` widens the eyes. Each
 * screenshot must equal `render --stereo anaglyph|sbs --warp cyclops --eye-separation D` with the
 * saved camera (side by side: each eye half the window wide), D as the viewer printed it, and the
 * wider eyes must change the image (else the key would do nothing). */
static void test_view_stereo_matches_render(void **state)
{
    (void)state;
    if (system("command -v xvfb-run >/dev/null 2>&1") != 0) {
        print_message("SKIP: xvfb-run not found (Debian package xvfb); viewer window test skipped\n");
        skip();
    }
    static char out[1 << 16];
    char script[700], cam[700], shot[3][700], ref[700], cmd[4096];
    static const char *const names[3] = {"anaglyph", "sbs", "sbs-wider"};
    snprintf(script, sizeof script, "%s/stereo.txt", g_dir);
    snprintf(cam, sizeof cam, "%s/stereo-cam.json", g_dir);
    for (int i = 0; i < 3; ++i)
        snprintf(shot[i], sizeof shot[i], "%s/stereo-%s.png", g_dir, names[i]);
    FILE *f = fopen(script, "w");
    assert_non_null(f);
    fprintf(f, "wheel 2\ncamera %s\nkey v\nscreenshot %s\nkey v\nscreenshot %s\nkey e\nscreenshot %s\n", cam,
            shot[0], shot[1], shot[2]);
    fclose(f);
    if (run_view("samples/bracket.igs", W, H, script, out, sizeof out) != 0)
        fail_msg("view in stereo failed: %s", out);
    print_message("%s", out);
    double sep[3];
    const char *p = out;
    for (int i = 0; i < 3; ++i) {
        p = strstr(p, "screenshot: wrote");
        p = p ? strstr(p, "eye separation ") : NULL;
        if (!p || sscanf(p, "eye separation %lf", &sep[i]) != 1)
            fail_msg("screenshot %d: no eye separation printed in: %s", i, out);
        p += 15;
    }
    assert_true(sep[0] > 0 && sep[1] == sep[0] && sep[2] > 1.2 * sep[1]);
    for (int i = 0; i < 2; ++i) {
        snprintf(ref, sizeof ref, "%s/stereo-ref-%s.png", g_dir, names[i]);
        snprintf(
            cmd, sizeof cmd,
            "%s/splinecast render samples/bracket.igs --camera %s --size %dx%d --stereo %s --warp cyclops "
            "--eye-separation %.9g -o %s",
            sc_test_bin_dir(), cam, i ? W / 2 : W, H, i ? "sbs" : "anaglyph", sep[i], ref);
        if (sc_test_run(cmd, out, sizeof out) != 0)
            fail_msg("render --stereo failed: %s", out);
        assert_pixels_match(shot[i], ref, W, H,
                            i ? "side by side vs render --stereo sbs"
                              : "anaglyph vs render --stereo anaglyph");
    }
    int w1, h1, w2, h2, differ = 0;
    uint8_t *a = sc_test_read_png(shot[1], &w1, &h1), *b = sc_test_read_png(shot[2], &w2, &h2);
    assert_true(a && b && w1 == W && w2 == W && h1 == H && h2 == H);
    for (int i = 0; i < 4 * W * H; ++i)
        differ += a[i] != b[i];
    free(a), free(b);
    print_message("stereo: %d channel values changed by the wider eye separation\n", differ);
    assert_true(differ > 100);
}

static void test_view_errors_without_display(void **state)
{
    (void)state;
    static char out[1 << 14];
    char path[700], cmd[2048];
    snprintf(path, sizeof path, "%s/bad.txt", g_dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("wait 0\ndrag left 1 2\n", f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "DISPLAY= %s/splinecast view samples/bracket.igs --script %s",
             sc_test_bin_dir(), path);
    assert_int_equal(sc_test_run(cmd, out, sizeof out), 1);
    char want[800];
    snprintf(want, sizeof want, "%s:2: drag: expected", path);
    if (!strstr(out, want))
        fail_msg("no '%s' in: %s", want, out);
    snprintf(cmd, sizeof cmd, "DISPLAY= %s/splinecast view samples/bracket.igs", sc_test_bin_dir());
    assert_int_equal(sc_test_run(cmd, out, sizeof out), 1);
    if (!strstr(out, "no window system"))
        fail_msg("unclear error without a display: %s", out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_view_script_matches_render),  cmocka_unit_test(test_view_scene_file),
        cmocka_unit_test(test_view_lens_follows_pointer),   cmocka_unit_test(test_view_stereo_matches_render),
        cmocka_unit_test(test_view_errors_without_display),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
