/* Subcell boxes of the isosurfaces (volume/iso_boxes.h) and the screen footprint the C backend
 * skips rays with (render/volume/iso_footprint.h):
 *  - every point where the field equals the isovalue lies in an emitted box. The points come
 *    independently of the subdivision: sign changes of field - c along random parameter lines,
 *    bisected to 1e-13 and mapped by the cell's own evaluator. Cells: a warped tricubic cell with
 *    a field that is not linear in x, and a rational quarter cylinder (weights != 1). The boxes
 *    must also prune (a subdivision that kept every subcell would pass the containment check);
 *  - the C backend's image with the footprint equals the image without it bit for bit, while the
 *    footprint removes rays: on a wavy two-patch model, for isovalues inside, at and outside the
 *    field range. */
#include "support/iso_scene.h"
#include "support/test_util.h"
#include "support/volume_gen.h"

#include "render/volume/iso_cpu.h"
#include "render/volume/iso_footprint.h"
#include "volume/iso_boxes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct box_list {
    sc_box3 *b;
    int n, cap;
} box_list;

static void collect(void *user, const sc_box3 *b)
{
    box_list *l = user;
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 256;
        l->b = realloc(l->b, sizeof *l->b * (size_t)l->cap);
        assert_non_null(l->b);
    }
    l->b[l->n++] = *b;
}

static double wavy_field(const double x[3], void *ud)
{
    (void)ud;
    return sin(2.3 * x[0]) + 0.7 * x[1] * x[2] - 0.4 * x[2];
}

static void warp(const double p[3], double out[3], void *ud)
{
    const double a = *(const double *)ud;
    out[0] = p[0] + a * sin(2.1 * p[1] + 0.3) * cos(1.3 * p[2]);
    out[1] = p[1] + a * sin(1.7 * p[2] + 1.1) * cos(0.9 * p[0]);
    out[2] = p[2] + a * sin(1.9 * p[0] + 0.7) * cos(1.2 * p[1]);
}

/* The cells of two patches with their fields; frees the patches. */
static sc_volume_cells *cells_of(sc_nurbs_volume g[2], sc_nurbs_volume f[2])
{
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    if (sc_volume_cells_build(g, f, 2, &cs, &err) != SC_OK)
        fail_msg("cells: %s", err.message);
    for (int i = 0; i < 2; ++i)
        sc_nurbs_volume_free(&g[i]), sc_nurbs_volume_free(&f[i]);
    return cs;
}

static sc_volume_cells *two_cells(void)
{
    sc_nurbs_volume g[2], f[2];
    const int deg[3] = {3, 3, 3}, spans[3] = {1, 1, 1};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, amp = 0.12;
    assert_true(gen_box_volume(&g[0], deg, spans, lo, hi, 0, warp, (void *)&amp));
    assert_true(gen_quarter_cylinder(&g[1], 1, 1.0, 0.8));
    for (int i = 0; i < 2; ++i)
        assert_true(gen_field_at_ctrl(&g[i], wavy_field, NULL, &f[i]));
    return cells_of(g, f);
}

static int in_box(const sc_box3 *b, const double x[3], double tol)
{
    return x[0] >= b->min.x - tol && x[0] <= b->max.x + tol && x[1] >= b->min.y - tol &&
           x[1] <= b->max.y + tol && x[2] >= b->min.z - tol && x[2] <= b->max.z + tol;
}

static double field_at(const sc_volume_cell *c, const double uvw[3])
{
    return sc_volume_cell_attr(c, uvw, NULL);
}

static void test_boxes_contain_isosurface(void **state)
{
    (void)state;
    const uint64_t seed = 424242;
    sc_rng rng = {seed};
    sc_volume_cells *cs = two_cells();
    long points = 0;
    for (int ci = 0; ci < cs->n_cells; ++ci) {
        const sc_volume_cell *cell = &cs->cells[ci];
        for (int k = 1; k <= 3; ++k) {
            const double c = cell->attr_min + 0.25 * k * (cell->attr_max - cell->attr_min);
            box_list l = {0};
            const sc_iso_boxes_desc d = {.iso = &c, .n_iso = 1, .min_size = 0.02 * cell->size};
            const long n = sc_volume_iso_boxes(cell, &d, collect, &l);
            assert_int_equal(n, l.n);
            assert_true(n > 0);
            /* Pruning: the boxes' volume is well below the cell box's (a surface's boxes). */
            double vol = 0;
            for (int i = 0; i < l.n; ++i)
                vol += (l.b[i].max.x - l.b[i].min.x) * (l.b[i].max.y - l.b[i].min.y) *
                       (l.b[i].max.z - l.b[i].min.z);
            const sc_box3 a = cell->aabb;
            const double cell_vol = (a.max.x - a.min.x) * (a.max.y - a.min.y) * (a.max.z - a.min.z);
            if (!(vol < 0.5 * cell_vol))
                fail_msg("cell %d iso %g: boxes cover %g of the cell box's %g (no pruning)", ci, c, vol,
                         cell_vol);
            for (int line = 0; line < 300; ++line) {
                double a0[3], a1[3];
                const int dir = line % 3;
                for (int q = 0; q < 3; ++q)
                    a0[q] = a1[q] = sc_rng_uniform(&rng);
                a0[dir] = 0, a1[dir] = 1;
                double prev_s = 0, prev = field_at(cell, a0) - c;
                for (int s = 1; s <= 64; ++s) {
                    double uvw[3];
                    const double ts = s / 64.0;
                    for (int q = 0; q < 3; ++q)
                        uvw[q] = a0[q] + ts * (a1[q] - a0[q]);
                    const double cur = field_at(cell, uvw) - c;
                    if ((cur > 0) != (prev > 0)) {
                        double lo = prev_s, hi = ts, flo = prev;
                        for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
                            const double mid = 0.5 * (lo + hi);
                            double m[3];
                            for (int q = 0; q < 3; ++q)
                                m[q] = a0[q] + mid * (a1[q] - a0[q]);
                            const double fm = field_at(cell, m) - c;
                            if ((fm > 0) == (flo > 0))
                                lo = mid, flo = fm;
                            else
                                hi = mid;
                        }
                        double m[3], x[3];
                        for (int q = 0; q < 3; ++q)
                            m[q] = a0[q] + 0.5 * (lo + hi) * (a1[q] - a0[q]);
                        sc_volume_bezier_eval(&cell->geom, m, x, NULL);
                        int inside = 0;
                        for (int i = 0; i < l.n && !inside; ++i)
                            inside = in_box(&l.b[i], x, 1e-9 * cell->size);
                        if (!inside)
                            fail_msg(
                                "seed %llu cell %d iso %g: isosurface point (%g %g %g) at uvw (%g %g %g) "
                                "in none of %d boxes",
                                (unsigned long long)seed, ci, c, x[0], x[1], x[2], m[0], m[1], m[2], l.n);
                        ++points;
                    }
                    prev = cur, prev_s = ts;
                }
            }
            free(l.b);
        }
        /* Outside the cell's range there is nothing to box. */
        const double out = cell->attr_max + 1;
        const sc_iso_boxes_desc d = {.iso = &out, .n_iso = 1, .min_size = 0.02 * cell->size};
        box_list l = {0};
        assert_int_equal(sc_volume_iso_boxes(cell, &d, collect, &l), 0);
    }
    assert_true(points > 500);
    print_message("%ld isosurface points, all inside their cell's boxes\n", points);
    sc_volume_cells_destroy(cs);
}

/* Two warped cubic patches side by side with the wavy field: curved faces, two cells per patch. */
static sc_volume_cells *wavy_model(void)
{
    sc_nurbs_volume g[2], f[2];
    const int deg[3] = {3, 2, 2}, spans[3] = {2, 1, 1};
    const double amp = 0.1;
    for (int p = 0; p < 2; ++p) {
        const double lo[3] = {p, 0, 0}, hi[3] = {p + 1, 1, 0.6};
        assert_true(gen_box_volume(&g[p], deg, spans, lo, hi, 0, warp, (void *)&amp));
        assert_true(gen_field_at_ctrl(&g[p], wavy_field, NULL, &f[p]));
    }
    return cells_of(g, f);
}

static void render(const iso_scene *s, const sc_camera *cam, const sc_iso_layer *layers, int n_layers,
                   int no_footprint, sc_iso_cpu_image *im)
{
    const sc_iso_cpu_desc d = {.camera = cam,
                               .layers = layers,
                               .n_layers = n_layers,
                               .pixel = sc_iso_renderer_pixel(cam, s->cells->aabb),
                               .range_min = s->cells->attr_min,
                               .range_max = s->cells->attr_max,
                               .threads = 2,
                               .no_footprint = no_footprint};
    sc_error err = {0};
    if (sc_iso_cpu_render(s->cells, s->faces, s->hulls, &d, im, &err) != SC_OK)
        fail_msg("iso cpu: %s", err.message);
}

static void test_footprint_keeps_image(void **state)
{
    (void)state;
    iso_scene s;
    sc_error err = {0};
    assert_int_equal(iso_scene_init(&s, wavy_model(), &err), SC_OK);
    const double lo = s.cells->attr_min, hi = s.cells->attr_max;
    /* An opaque layer; a transparent one in front of an opaque one; one at the range's end;
     * one outside the range (nothing to trace). */
    const sc_iso_layer cases[4][2] = {
        {{.value = lo + 0.43 * (hi - lo), .opaque = 1}},
        {{.value = lo + 0.3 * (hi - lo)}, {.value = lo + 0.7 * (hi - lo), .opaque = 1}},
        {{.value = hi, .opaque = 1}},
        {{.value = hi + 1, .opaque = 1}}};
    const int n_layers[4] = {1, 2, 1, 1};
    const char *views[2] = {"iso", "front"};
    long skipped = 0;
    for (int v = 0; v < 2; ++v) {
        const sc_camera cam = iso_scene_camera(&s, views[v], 48, 40);
        for (int k = 0; k < 4; ++k) {
            sc_iso_cpu_image a, b;
            render(&s, &cam, cases[k], n_layers[k], 0, &a);
            render(&s, &cam, cases[k], n_layers[k], 1, &b);
            int hits = 0;
            for (int i = 0; i < 48 * 40; ++i) {
                if (memcmp(&a.pixels[i], &b.pixels[i], sizeof a.pixels[i]) != 0)
                    fail_msg("view %s case %d: pixel %d differs with the footprint (depth %g vs %g)",
                             views[v], k, i, a.pixels[i].depth, b.pixels[i].depth);
                hits += a.pixels[i].depth > 0;
            }
            assert_int_equal(a.n_records, b.n_records);
            if (a.n_records)
                assert_memory_equal(a.records, b.records, a.n_records * sizeof *a.records);
            assert_true(a.rays <= b.rays);
            if (k == 0 && !(a.rays < b.rays)) /* rays that miss the isosurface are not traced */
                fail_msg("view %s: %ld rays with the footprint, %ld without", views[v], a.rays, b.rays);
            if (k == 3)
                assert_int_equal(a.rays, 0);
            if (k == 0 && v == 0)
                assert_true(hits > 100); /* the iso view sees the surface face on */
            skipped += b.rays - a.rays;
            sc_iso_cpu_image_free(&a), sc_iso_cpu_image_free(&b);
        }
    }
    print_message("footprint: identical images, %ld rays not traced\n", skipped);
    iso_scene_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_boxes_contain_isosurface),
        cmocka_unit_test(test_footprint_keeps_image),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
