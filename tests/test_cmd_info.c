/* `splinecast info FILE --json` end to end on samples/bracket.igs: every key of the documented set
 * is present (with "skipped", the partial import's record) and its value matches the model loaded
 * here — face, loop and trim-curve counts and the degree histograms counted directly from the
 * faces (not through sc_model_compute_stats), curve sets and kd nodes summed from
 * sc_trim_kd_serialize_stats face by face (not through sc_trim_buffer.stats), partition bytes of
 * each method built here. A truncated file gives exit status 1 and a message naming file:line; a
 * missing file names the path; bad usage gives 2. Partial import: a face with one bad trim curve is
 * skipped and reported by entity and line; with --strict the same entity fails the command. */
#include "support/test_util.h"

#include "model/model.h"
#include "splinecast/sc_model.h"
#include "trim/kd_serialize.h"
#include "trim/partition.h"
#include "trim/segment.h"

#include <cjson/cJSON.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define SAMPLE "samples/bracket.igs"

/* The CLI with its output captured (tests/support/test_util.h). */
static int run(const char *args, char *out, size_t cap)
{
    return sc_test_run_cli(args, out, cap);
}

static int degree_bin(int d)
{
    return d < SC_STATS_DEGREES - 1 ? d : SC_STATS_DEGREES - 1;
}

/* The JSON histogram holds exactly the non-zero bins. */
static void check_histogram(const cJSON *o, const int *expect)
{
    assert_true(cJSON_IsObject(o));
    int keys = 0, nonzero = 0;
    for (const cJSON *it = o->child; it; it = it->next)
        ++keys;
    for (int d = 0; d < SC_STATS_DEGREES; ++d) {
        if (!expect[d])
            continue;
        ++nonzero;
        char key[16];
        snprintf(key, sizeof key, d == SC_STATS_DEGREES - 1 ? "%d+" : "%d", d);
        const cJSON *v = cJSON_GetObjectItem(o, key);
        if (!v)
            fail_msg("degree %s missing", key);
        assert_int_equal(v->valueint, expect[d]);
    }
    assert_int_equal(keys, nonzero);
}

static void test_json_matches_model(void **state)
{
    (void)state;
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    static char out[1 << 16];
    assert_int_equal(run("info " SAMPLE " --json", out, sizeof out), 0);
    cJSON *root = cJSON_Parse(out);
    if (!root)
        fail_msg("not JSON: %s", out);
    static const char *keys[] = {"faces",    "surfaces_by_degree", "trim_curves", "trim_curves_by_degree",
                                 "loops",    "curve_sets",         "kd_nodes",    "partition_bytes",
                                 "import_s", "preprocess_s",       "skipped"};
    int n_keys = 0;
    for (const cJSON *it = root->child; it; it = it->next)
        ++n_keys;
    assert_int_equal(n_keys, (int)(sizeof keys / sizeof keys[0]));
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i)
        if (!cJSON_GetObjectItem(root, keys[i]))
            fail_msg("key %s missing", keys[i]);

    sc_model *m = NULL;
    sc_error err = {0};
    assert_int_equal(sc_model_load(SAMPLE, NULL, &m, &err), SC_OK);
    /* Partial import: what was skipped (nothing in the sample) and why. */
    const cJSON *skipped = cJSON_GetObjectItem(root, "skipped");
    assert_int_equal(cJSON_GetObjectItem(skipped, "entities")->valueint, sc_model_warning_count(m));
    assert_int_equal(cJSON_GetObjectItem(skipped, "faces")->valueint, sc_model_skipped_faces(m));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(skipped, "warnings")), sc_model_warning_count(m));
    int loops = 0, curves = 0, surf[SC_STATS_DEGREES] = {0}, trim[SC_STATS_DEGREES] = {0};
    long long sets = 0, nodes = 0;
    for (int f = 0; f < m->n_faces; ++f) {
        const sc_face *face = &m->faces[f];
        int d =
            face->surface.degree_u > face->surface.degree_v ? face->surface.degree_u : face->surface.degree_v;
        surf[degree_bin(d)]++;
        loops += face->n_loops;
        for (int l = 0; l < face->n_loops; ++l)
            for (int c = 0; c < face->loops[l].n_curves; ++c, ++curves)
                trim[degree_bin(face->loops[l].curves[c].degree)]++;
        if (face->n_loops == 0)
            continue;
        sc_trim_segment *segs = NULL;
        int n = 0;
        assert_int_equal(sc_trim_segments_build(face, &segs, &n, &err), SC_OK);
        sc_trim_buffer b;
        sc_trim_buffer_init(&b, SC_TRIM_KD);
        sc_trim_kd_stats ks = {0};
        assert_int_equal(sc_trim_kd_serialize_stats(segs, n, face, &(sc_trim_build_desc){0}, &b, &ks, &err),
                         SC_OK);
        assert_true(ks.kd_nodes >= 1 && ks.sets_after >= 1);
        sets += ks.sets_after, nodes += ks.kd_nodes;
        sc_trim_buffer_free(&b);
        sc_trim_segments_free(segs, n);
    }
    assert_int_equal(cJSON_GetObjectItem(root, "faces")->valueint, m->n_faces);
    assert_int_equal(cJSON_GetObjectItem(root, "loops")->valueint, loops);
    assert_int_equal(cJSON_GetObjectItem(root, "trim_curves")->valueint, curves);
    check_histogram(cJSON_GetObjectItem(root, "surfaces_by_degree"), surf);
    check_histogram(cJSON_GetObjectItem(root, "trim_curves_by_degree"), trim);
    assert_int_equal(cJSON_GetObjectItem(root, "curve_sets")->valueint, sets);
    assert_int_equal(cJSON_GetObjectItem(root, "kd_nodes")->valueint, nodes);
    const cJSON *pb = cJSON_GetObjectItem(root, "partition_bytes");
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
        sc_trim_buffer b;
        sc_trim_buffer_init(&b, (sc_trim_method)k);
        for (int f = 0; f < m->n_faces; ++f)
            assert_int_equal(sc_trim_buffer_add_face(&b, &m->faces[f], NULL, NULL, &err), SC_OK);
        const cJSON *v = cJSON_GetObjectItem(pb, sc_trim_method_name((sc_trim_method)k));
        assert_non_null(v);
        assert_true(v->valuedouble == (double)sc_trim_buffer_bytes(&b));
        sc_trim_buffer_free(&b);
    }
    double import_s = cJSON_GetObjectItem(root, "import_s")->valuedouble;
    double pre_s = cJSON_GetObjectItem(root, "preprocess_s")->valuedouble;
    assert_true(import_s > 0 && import_s < 60 && pre_s >= 0 && pre_s < 60);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    print_message(
        "bracket: %d faces, %d loops, %d trim curves, %lld curve sets, %lld kd nodes; %.2f s wall\n",
        m->n_faces, loops, curves, sets, nodes,
        (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
    sc_model_destroy(m);
    cJSON_Delete(root);
}

static void test_errors(void **state)
{
    (void)state;
    static char out[8192];
    /* The first 2000 bytes of a good file: the record after them is cut, so the reader must
     * name a line of the file. */
    char bad[512], args[1200];
    snprintf(bad, sizeof bad, "%s/sc_cmdinfo_%ld.igs", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (long)getpid());
    FILE *in = fopen(SAMPLE, "rb"), *o = fopen(bad, "wb");
    assert_non_null(in);
    assert_non_null(o);
    char buf[2000];
    size_t n = fread(buf, 1, sizeof buf, in);
    assert_int_equal(fwrite(buf, 1, n, o), n);
    fclose(in);
    fclose(o);
    snprintf(args, sizeof args, "info %s", bad);
    assert_int_equal(run(args, out, sizeof out), 1);
    char where[600];
    snprintf(where, sizeof where, "%s:", bad);
    const char *at = strstr(out, where);
    if (!at || !(at[strlen(where)] >= '1' && at[strlen(where)] <= '9'))
        fail_msg("no file:line in: %s", out);
    /* with --json the same error is a JSON object naming file and line */
    snprintf(args, sizeof args, "info %s --json", bad);
    assert_int_equal(run(args, out, sizeof out), 1);
    snprintf(where, sizeof where, "\"file\": \"%s\", \"line\": ", bad);
    at = strstr(out, where);
    if (!at || !(at[strlen(where)] >= '1' && at[strlen(where)] <= '9'))
        fail_msg("no JSON file and line in: %s", out);
    unlink(bad);
    assert_int_equal(run("info /nonexistent/model.igs", out, sizeof out), 1);
    assert_non_null(strstr(out, "/nonexistent/model.igs"));
    assert_non_null(strstr(out, "does not exist"));
    assert_int_equal(run("info", out, sizeof out), 2);
    assert_non_null(strstr(out, "usage"));
    assert_int_equal(run("info " SAMPLE " --frobnicate", out, sizeof out), 2);
}

/* A committed fuzz input whose only face uses a trim curve with a control point at 1e155 (the
 * input that once made the trim tolerance infinite): non-strict, the face is skipped and named;
 * --strict turns that skip into the command's error, with the same file:line and entity. */
static void test_partial_and_strict(void **state)
{
    (void)state;
    static char out[8192];
    const char *file = "tests/fuzz-regressions/iges/inf-coordinate-in-face.igs";
    char args[600];
    snprintf(args, sizeof args, "info %s", file);
    assert_int_equal(run(args, out, sizeof out), 0);
    if (!strstr(out, "skipped                1 entities (1 faces)") || !strstr(out, "entity 17 (type 126)") ||
        !strstr(out, "1e+155"))
        fail_msg("partial import not reported: %s", out);
    snprintf(args, sizeof args, "info %s --strict", file);
    assert_int_equal(run(args, out, sizeof out), 1);
    char where[600];
    snprintf(where, sizeof where, "%s:32:", file); /* the curve entity 17 itself */
    if (!strstr(out, where) || !strstr(out, "1e+155") || strstr(out, "faces   "))
        fail_msg("--strict did not fail naming the entity: %s", out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_json_matches_model),
                                       cmocka_unit_test(test_errors),
                                       cmocka_unit_test(test_partial_and_strict)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
