/* Every volume of ../shared/data/volumes imports, gets a generated field (x*y + z fitted with
 * sc_field_fit_expr on each patch) and renders with the GPU isosurface ray caster at 64 x 64
 * without error; the median isovalue must be visible (some pixel hit) in the "iso" view. On the
 * CPU, the face hulls of every volume contain their faces, and the pass-3 C reference with
 * adaptive sampling finds the reference's first isosurface hit on the sampled pixel rays at
 * least as often as equidistant sampling does. Skips without the data. */
#define _POSIX_C_SOURCE 200809L /* setenv */
#include "support/hull_check.h"
#include "support/iso_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "io/gismo_xml.h"
#include "volume/field_fit.h"
#include "volume/iso_reference.h"
#include "volume/raycast_cpu.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Volume i of the corpus with the generated field, preprocessed (faces, hulls). */
static void load_scene(const char *path, const sc_expr *e, iso_scene *s)
{
    sc_volume_model *m = NULL;
    sc_error err = {0};
    if (sc_gismo_xml_read(path, &m, &err) != SC_OK)
        fail_msg("%s: %s", path, err.message);
    for (int p = 0; p < m->n_patches; ++p) {
        sc_nurbs_volume f;
        if (sc_field_fit_expr(&m->patches[p].geom, e, &f, &err) != SC_OK)
            fail_msg("%s patch %d: %s", path, p, err.message);
        assert_int_equal(sc_volume_model_add_field(m, "gen", p, &f, &err), SC_OK);
        sc_nurbs_volume_free(&f);
    }
    sc_volume_cells *cs = NULL;
    if (sc_volume_cells_from_model(m, "gen", 0, &cs, &err) != SC_OK)
        fail_msg("%s: cells: %s", path, err.message);
    sc_volume_model_destroy(m);
    if (iso_scene_init(s, cs, &err) != SC_OK)
        fail_msg("%s: preprocessing: %s", path, err.message);
}

/* The corpus volume files (skips the test without the data) and the generated field. */
static int corpus_volumes(char ***paths, sc_expr **e)
{
    const int n = sc_test_data_dir() ? sc_test_list_files("volumes", ".xml", paths) : 0;
    if (n == 0)
        sc_test_skip_no_data();
    assert_int_equal(sc_expr_parse("x*y + z", e, NULL), SC_OK);
    return n;
}

static void test_corpus_volumes(void **state)
{
    char **paths = NULL;
    sc_expr *e = NULL;
    const int n = corpus_volumes(&paths, &e);
    int rendered = 0;
    for (int i = 0; i < n; ++i) {
        sc_error err = {0};
        iso_scene s;
        load_scene(paths[i], e, &s);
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

/* Hulls: 20 samples per face (hull_check.h). Rays: 40 pixels per volume of a 256 x 256 view;
 * a hit is right when it is within 1e-3 of the model size of sc_volume_iso_reference's (the
 * issue's accuracy bound). Adaptive sampling (eq. 4.9-4.15) must be right wherever equidistant
 * one-pixel sampling is, on at least 99 % of all rays. Before the predicted Newton guess and the
 * halving of failed steps (iso_search.c) adaptive sampling lost hits on camembert.xml that
 * equidistant sampling found; before sliver facets were dropped (hull.c) both lost 8 of 12 hits
 * on terrificPart01_vol.xml. */
static void test_corpus_cpu_rays(void **state)
{
    (void)state;
    char **paths = NULL;
    sc_expr *e = NULL;
    const int n = corpus_volumes(&paths, &e);
    sc_rng rng = {2026};
    int rays = 0, wrong_adaptive = 0, wrong_equidistant = 0, flat = 0, solid = 0;
    long evals_adaptive = 0, evals_equidistant = 0;
    for (int i = 0; i < n; ++i) {
        iso_scene s;
        load_scene(paths[i], e, &s);
        print_message("%s: %d faces\n", paths[i], s.faces->n_faces);
        hull_check_faces(s.faces, &rng, 20, 1e-9 * s.diag, &flat, &solid);
        const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max), tol = 1e-3 * s.diag;
        const sc_camera cam = iso_scene_camera(&s, "iso", 256, 256);
        const double pixel = sc_iso_renderer_pixel(&cam, s.cells->aabb);
        for (int k = 0; k < 40; ++k) {
            sc_vec3 o, d;
            sc_camera_ray(&cam, 256 * sc_rng_uniform(&rng), 256 * sc_rng_uniform(&rng), &o, &d);
            const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
            sc_ray_frame fr;
            sc_volume_ray_frame(oo, dd, &fr);
            double t_ref;
            int c_ref;
            const double ref =
                sc_volume_iso_reference(s.cells, oo, dd, iso, NULL, &t_ref, &c_ref) ? t_ref : INFINITY;
            sc_raycast_result ra, re;
            const double ta = sc_volume_raycast_first_hit(s.cells, s.faces, s.hulls, &fr, iso, pixel,
                                                          SC_FACE_ROOT_ISOLATION, SC_ISO_ADAPTIVE, &ra);
            const double te = sc_volume_raycast_first_hit(s.cells, s.faces, s.hulls, &fr, iso, pixel,
                                                          SC_FACE_ROOT_ISOLATION, SC_ISO_EQUIDISTANT, &re);
            evals_adaptive += ra.iso_point_evals, evals_equidistant += re.iso_point_evals;
            const int bad_a = isinf(ref) != isinf(ta) || (!isinf(ref) && fabs(ta - ref) > tol);
            const int bad_e = isinf(ref) != isinf(te) || (!isinf(ref) && fabs(te - ref) > tol);
            if (bad_a && !bad_e)
                fail_msg("%s ray %d: adaptive t = %.9g, equidistant t = %.9g, reference %.9g", paths[i], k,
                         ta, te, ref);
            wrong_adaptive += bad_a, wrong_equidistant += bad_e, ++rays;
        }
        iso_scene_free(&s);
    }
    print_message("%d hulls (%d prisms) contain their faces; %d rays: %d adaptive / %d equidistant hits "
                  "wrong; isosurface point evaluations %ld / %ld\n",
                  flat + solid, flat, rays, wrong_adaptive, wrong_equidistant, evals_adaptive,
                  evals_equidistant);
    assert_true(wrong_adaptive * 100 <= rays);
    sc_expr_destroy(e);
    sc_test_free_list(paths, n);
}

int main(void)
{
    setenv("GALLIVM_PERF", "nopt", 0); /* see test_iso_gpu.c */
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus_cpu_rays),
                                       cmocka_unit_test(test_corpus_volumes)};
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
