/* Every volume of ../shared/data/volumes imports, gets a generated field (x*y + z fitted with
 * sc_field_fit_expr on each patch) and renders with the GPU isosurface ray caster at 64 x 64
 * without error; the median isovalue must be visible (some pixel hit) in the "iso" view. Skips
 * without the data. */
#define _POSIX_C_SOURCE 200809L /* setenv */
#include "support/iso_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "io/gismo_xml.h"
#include "volume/field_fit.h"

#include <stdio.h>
#include <stdlib.h>

static void test_corpus_volumes(void **state)
{
    char **paths = NULL;
    const int n = sc_test_data_dir() ? sc_test_list_files("volumes", ".xml", &paths) : 0;
    if (n == 0)
        sc_test_skip_no_data();
    sc_expr *e = NULL;
    assert_int_equal(sc_expr_parse("x*y + z", &e, NULL), SC_OK);
    int rendered = 0;
    for (int i = 0; i < n; ++i) {
        sc_volume_model *m = NULL;
        sc_error err = {0};
        if (sc_gismo_xml_read(paths[i], &m, &err) != SC_OK)
            fail_msg("%s: %s", paths[i], err.message);
        for (int p = 0; p < m->n_patches; ++p) {
            sc_nurbs_volume f;
            if (sc_field_fit_expr(&m->patches[p].geom, e, &f, &err) != SC_OK)
                fail_msg("%s patch %d: %s", paths[i], p, err.message);
            assert_int_equal(sc_volume_model_add_field(m, "gen", p, &f, &err), SC_OK);
            sc_nurbs_volume_free(&f);
        }
        sc_volume_cells *cs = NULL;
        if (sc_volume_cells_from_model(m, "gen", 0, &cs, &err) != SC_OK)
            fail_msg("%s: cells: %s", paths[i], err.message);
        sc_volume_model_destroy(m);
        iso_scene s;
        if (iso_scene_init(&s, cs, &err) != SC_OK)
            fail_msg("%s: preprocessing: %s", paths[i], err.message);
        const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max);
        const sc_iso_renderer_desc d = {.values = &iso, .n_values = 1};
        const sc_camera cam = iso_scene_camera(&s, "iso", 64, 64);
        iso_image im;
        if (iso_scene_render(sc_test_gpu(state), &s, &d, &cam, &im, &err) != SC_OK)
            fail_msg("%s: render: %s", paths[i], err.message);
        sc_test_gpu_assert_clean(sc_test_gpu(state));
        int hits = 0;
        for (int k = 0; k < 64 * 64; ++k)
            hits += im.depth[k] > 0;
        print_message("%-28s %5d cells %6d faces drawn  %4d px  %7llu fragments  lists %.1f ms sort %.1f ms "
                      "raycast %.1f ms\n",
                      paths[i], s.cells->n_cells, im.stats.faces_drawn, hits,
                      (unsigned long long)im.stats.ilist.fragments, im.stats.ms_lists, im.stats.ms_sort,
                      im.stats.ms_raycast);
        assert_true(hits > 0);
        ++rendered;
        iso_image_free(&im);
        iso_scene_free(&s);
    }
    sc_expr_destroy(e);
    sc_test_free_list(paths, n);
    print_message("%d volumes rendered\n", rendered);
}

int main(void)
{
    setenv("GALLIVM_PERF", "nopt", 0); /* see test_iso_gpu.c */
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus_volumes)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
