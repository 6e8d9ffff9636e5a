/* Every IGES file of the real-data corpus (../shared/data/iges) through the whole surface
 * renderer at 256x256 (library calls, no CLI, one GL context): it either renders — every covered
 * pixel names one of the model's faces — or fails with a message that names the file (and, for
 * import errors, an entity or a line); nothing crashes, and no GL error is left behind. Per file
 * it prints faces, patches, sub-patches and covered pixels, or the error. Files left after a
 * 200 s budget are listed as not rendered (the corpus label allows minutes, the brief < 4). */
#include "support/surface_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "splinecast/sc_model.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

enum { SIZE = 256 };
static const double BUDGET_S = 200;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void test_corpus_renders(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    char **paths;
    int n = sc_test_list_files("iges", ".igs,.iges", &paths);
    if (n == 0)
        sc_test_skip_no_data();
    int rendered = 0, import_failed = 0, render_failed = 0, skipped = 0;
    double t0 = now_s();
    for (int i = 0; i < n; ++i) {
        const char *name = strrchr(paths[i], '/') ? strrchr(paths[i], '/') + 1 : paths[i];
        if (now_s() - t0 > BUDGET_S) {
            print_message("%-36s not rendered: time budget of %.0f s spent\n", name, BUDGET_S);
            ++skipped;
            continue;
        }
        double t1 = now_s();
        sc_error err = {0};
        char buf[1024];
        sc_model *m = NULL;
        if (sc_model_load(paths[i], NULL, &m, &err) != SC_OK) {
            sc_error_format(&err, buf, sizeof buf);
            print_message("%-36s import FAIL %s\n", name, buf);
            assert_true(err.message[0] != '\0');
            assert_non_null(strstr(buf, name));
            assert_true(err.entity >= 0 || err.line > 0);
            ++import_failed;
            sc_model_destroy(m);
            continue;
        }
        sc_model_stats ms;
        sc_model_compute_stats(m, &ms);
        if (ms.faces == 0) {
            print_message("%-36s ok, no faces: nothing to draw\n", name);
            ++rendered;
            sc_model_destroy(m);
            continue;
        }
        sc_camera cam = sc_test_scene_camera(m, "iso", SIZE, SIZE, 1);
        sc_test_scene s;
        if (sc_test_scene_render(gpu, m, &(sc_surface_renderer_desc){.aa = SC_AA_COVERAGE}, &cam, &s, &err) !=
            SC_OK) {
            /* A render error (e.g. a budget) gets the file's name here: the renderer does not
             * know which file the model came from. */
            sc_error_format(&err, buf, sizeof buf);
            print_message("%-36s render FAIL %s: %s\n", name, paths[i], buf);
            assert_true(err.message[0] != '\0');
            ++render_failed;
            sc_model_destroy(m);
            sc_test_gpu_assert_clean(gpu);
            continue;
        }
        for (int k = 0; k < SIZE * SIZE; ++k)
            assert_true(s.face[k] < m->n_faces);
        print_message("%-36s ok %5d faces %6d patches -> %6u sub-patches, %6d covered px, %.2f s\n", name,
                      ms.faces, s.stats.patches, s.stats.subpatches, s.covered, now_s() - t1);
        ++rendered;
        sc_test_scene_free(&s);
        sc_model_destroy(m);
        sc_test_gpu_assert_clean(gpu);
    }
    print_message("%d files: %d rendered, %d import errors, %d render errors, %d not reached (%.1f s)\n", n,
                  rendered, import_failed, render_failed, skipped, now_s() - t0);
    assert_true(rendered > 0);
    sc_test_free_list(paths, n);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_corpus_renders),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
