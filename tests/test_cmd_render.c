/* `splinecast render` end to end (the binary in SC_BIN_DIR): the bracket at 96x96 with all
 * buffers and --json writes a sidecar with the documented keys (camera eye/target/up/fov_y_deg/
 * near/far/width/height, row-major 4x4 view and projection matrices, passes with gpu_ms, the
 * fragment counts and A-buffer use) and PFM buffers of the image's size whose background is
 * depth 0 / face id -1 exactly where the other says so; `--camera out.json` reproduces the PNG
 * byte for byte; a missing file, a bad --size, a bad --aa and a malformed IGES file exit non-zero
 * with a message naming the problem; a partial import renders and warns with each skipped
 * entity (--strict: exit 3). */
#include "support/iges_gen.h"
#include "support/test_util.h"

#include <cjson/cJSON.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

enum { W = 96, H = 96 };

static char g_dir[512];

static int run(const char *args, char *out, size_t cap)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s/splinecast %s 2>&1", sc_test_bin_dir(), args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, cap - 1, p);
    out[n] = '\0';
    int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static unsigned char *slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)n + 1);
    if (fread(b, 1, (size_t)n, f) != (size_t)n)
        n = 0;
    b[n] = 0;
    fclose(f);
    *size = (size_t)n;
    return b;
}

/* A 1-channel little-endian PFM ("Pf", scale < 0), rows bottom-up; returns the pixels. */
static float *read_pfm(const char *path, int *w, int *h)
{
    size_t size;
    unsigned char *b = slurp(path, &size);
    if (!b)
        fail_msg("cannot read %s", path);
    char magic[3] = {0};
    double scale;
    int consumed = 0;
    if (sscanf((const char *)b, "%2s %d %d %lf%n", magic, w, h, &scale, &consumed) != 4)
        fail_msg("%s: bad PFM header", path);
    assert_string_equal(magic, "Pf");
    assert_true(scale < 0); /* little-endian */
    size_t off = (size_t)consumed + 1, n = (size_t)*w * (size_t)*h;
    assert_true(size == off + n * sizeof(float));
    float *px = malloc(n * sizeof(float));
    memcpy(px, b + off, n * sizeof(float));
    free(b);
    return px;
}

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "%s/sc_cmdrender_%ld", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (long)getpid());
    char cmd[600];
    snprintf(cmd, sizeof cmd, "mkdir -p %s", g_dir);
    return system(cmd) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", g_dir);
    return system(cmd) == 0 ? 0 : -1;
}

static const cJSON *item(const cJSON *o, const char *key)
{
    const cJSON *i = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!i)
        fail_msg("sidecar lacks \"%s\"", key);
    return i;
}

static void check_matrix(const cJSON *m)
{
    assert_true(cJSON_IsArray(m));
    assert_int_equal(cJSON_GetArraySize(m), 16);
    const cJSON *e;
    cJSON_ArrayForEach(e, m) assert_true(cJSON_IsNumber(e));
}

static void test_render_outputs(void **state)
{
    (void)state;
    static char out[1 << 17];
    char args[2048];
    snprintf(args, sizeof args,
             "render samples/bracket.igs -o %s/a.png --size %dx%d --buffers depth,faceid,uv,normal --json",
             g_dir, W, H);
    if (run(args, out, sizeof out) != 0)
        fail_msg("render failed: %s", out);
    char path[700];
    snprintf(path, sizeof path, "%s/a.json", g_dir);
    size_t size;
    char *text = (char *)slurp(path, &size);
    assert_non_null(text);
    cJSON *root = cJSON_Parse(text);
    if (!root)
        fail_msg("sidecar is not JSON: %s", text);
    const cJSON *cam = item(root, "camera");
    const char *vec_keys[] = {"eye", "target", "up"};
    for (int k = 0; k < 3; ++k) {
        const cJSON *v = item(cam, vec_keys[k]);
        assert_true(cJSON_IsArray(v));
        assert_int_equal(cJSON_GetArraySize(v), 3);
    }
    const char *num_keys[] = {"fov_y_deg", "near", "far"};
    for (int k = 0; k < 3; ++k)
        assert_true(cJSON_IsNumber(item(cam, num_keys[k])));
    assert_true(item(cam, "near")->valuedouble > 0);
    assert_true(item(cam, "far")->valuedouble > item(cam, "near")->valuedouble);
    assert_int_equal(item(cam, "width")->valueint, W);
    assert_int_equal(item(cam, "height")->valueint, H);
    const cJSON *view = item(root, "view_matrix"), *proj = item(root, "projection_matrix");
    check_matrix(view);
    check_matrix(proj);
    /* Row-major: a view matrix's last row is (0, 0, 0, 1); a perspective projection's is
     * (0, 0, -1, 0). Column-major output would put the translation there instead. */
    const double view_row3[4] = {0, 0, 0, 1}, proj_row3[4] = {0, 0, -1, 0};
    for (int k = 0; k < 4; ++k) {
        sc_assert_near(cJSON_GetArrayItem(view, 12 + k)->valuedouble, view_row3[k], 1e-12);
        sc_assert_near(cJSON_GetArrayItem(proj, 12 + k)->valuedouble, proj_row3[k], 1e-12);
    }
    const cJSON *passes = item(root, "passes"), *p;
    assert_true(cJSON_IsArray(passes) && cJSON_GetArraySize(passes) >= 3);
    int geometry = 0;
    cJSON_ArrayForEach(p, passes)
    {
        assert_true(cJSON_IsString(item(p, "name")));
        assert_true(item(p, "gpu_ms")->valuedouble >= 0);
        geometry += !strcmp(item(p, "name")->valuestring, "geometry");
    }
    assert_int_equal(geometry, 1);
    const cJSON *frag = item(root, "fragments"), *ab = item(root, "abuffer");
    assert_true(item(frag, "covered_pixels")->valuedouble > 0);
    assert_true(cJSON_IsNumber(item(ab, "fragments")));
    assert_true(item(ab, "capacity")->valuedouble > 0);
    /* --json prints the same sidecar to stdout. */
    assert_non_null(strstr(out, "\"projection_matrix\""));

    /* Buffers: dimensions, background consistent between depth and face id. */
    int w, h, w2, h2, w3, h3;
    snprintf(path, sizeof path, "%s/a.depth.pfm", g_dir);
    float *depth = read_pfm(path, &w, &h);
    snprintf(path, sizeof path, "%s/a.faceid.pfm", g_dir);
    float *face = read_pfm(path, &w2, &h2);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    assert_int_equal(w2, W);
    assert_int_equal(h2, H);
    int background = 0, covered = 0;
    for (int i = 0; i < W * H; ++i) {
        if (face[i] == -1.0f) {
            ++background;
            assert_true(depth[i] == 0.0f);
        } else {
            ++covered;
            assert_true(face[i] >= 0 && face[i] < 4 && face[i] == (float)(int)face[i]); /* 4 faces */
            assert_true(depth[i] > 0);
        }
    }
    print_message("bracket %dx%d: %d covered, %d background pixels\n", W, H, covered, background);
    assert_true(covered > W * H / 20 && background > W * H / 20);
    assert_int_equal(covered, item(frag, "covered_pixels")->valueint);
    free(depth);
    free(face);
    const char *three[] = {"uv", "normal"};
    for (int k = 0; k < 2; ++k) { /* 3-channel "PF" buffers */
        snprintf(path, sizeof path, "%s/a.%s.pfm", g_dir, three[k]);
        unsigned char *b = slurp(path, &size);
        assert_non_null(b);
        assert_int_equal(sscanf((const char *)b, "PF %d %d", &w3, &h3), 2);
        assert_int_equal(w3, W);
        assert_int_equal(h3, H);
        assert_true(size > (size_t)W * H * 3 * sizeof(float));
        free(b);
    }

    /* The sidecar's camera reproduces the image exactly. */
    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/b.png --camera %s/a.json", g_dir, g_dir);
    if (run(args, out, sizeof out) != 0)
        fail_msg("re-render failed: %s", out);
    size_t na, nb;
    snprintf(path, sizeof path, "%s/a.png", g_dir);
    unsigned char *a = slurp(path, &na);
    snprintf(path, sizeof path, "%s/b.png", g_dir);
    unsigned char *b = slurp(path, &nb);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    free(a);
    free(b);
    cJSON_Delete(root);
    free(text);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    static char out[1 << 14];
    char args[2048], bad[700];
    snprintf(args, sizeof args, "render /nonexistent/part.igs -o %s/x.png", g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    assert_non_null(strstr(out, "/nonexistent/part.igs"));

    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/x.png --size 0x12", g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    assert_non_null(strstr(out, "--size"));
    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/x.png --size banana", g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    assert_non_null(strstr(out, "--size"));

    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/x.png --aa ss:9", g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    assert_non_null(strstr(out, "--aa"));
    snprintf(args, sizeof args, "render samples/bracket.igs -o %s/x.png --aa blur", g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    assert_non_null(strstr(out, "--aa"));
    snprintf(args, sizeof args,
             "iso samples/beam_stress.xml --field von_mises --iso 8 -o %s/x.png --backend gl", g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    assert_non_null(strstr(out, "--backend"));

    /* Malformed IGES: a start line followed by garbage in the directory section. */
    snprintf(bad, sizeof bad, "%s/bad.igs", g_dir);
    FILE *f = fopen(bad, "w");
    assert_non_null(f);
    fprintf(f, "%-72sS      1\n", "not really IGES");
    fprintf(f, "%-72sD      1\n", "     128 garbage garbage");
    fclose(f);
    snprintf(args, sizeof args, "render %s -o %s/x.png", bad, g_dir);
    assert_true(run(args, out, sizeof out) != 0);
    print_message("malformed IGES: %s", out);
    assert_non_null(strstr(out, "bad.igs"));
    snprintf(bad, sizeof bad, "%s/x.png", g_dir);
    assert_int_equal(access(bad, F_OK), -1); /* no image from a failed run */
}

/* A face and a CSG block (150, not supported): the face renders, the block is reported as
 * `info` reports it (count, faces lost, then file:line, entity and reason). */
static void test_partial_import_warnings(void **state)
{
    (void)state;
    static char out[1 << 14];
    char path[600], args[2048];
    const sc_test_iges_ent e[] = {{128, SC_TEST_IGES_BILINEAR},
                                  {150, "150,1.,1.,1.,0.,0.,0.,1.,0.,0.,0.,0.,1.;"}};
    snprintf(path, sizeof path, "%s/partial.igs", g_dir);
    assert_int_equal(sc_test_iges_write(path, e, 2), 0);
    snprintf(args, sizeof args, "render %s -o %s/p.png --size 32x32", path, g_dir);
    assert_int_equal(run(args, out, sizeof out), 0);
    print_message("partial import: %s", out);
    assert_non_null(strstr(out, "partial.igs: partial import: 1 entities skipped (0 faces)"));
    assert_non_null(strstr(out, "skipped entity 3 (type 150)"));
    assert_non_null(strstr(out, "not supported"));
    snprintf(args, sizeof args, "render %s -o %s/p.png --size 32x32 --strict", path, g_dir);
    assert_int_equal(run(args, out, sizeof out), 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_render_outputs),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_partial_import_warnings),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
