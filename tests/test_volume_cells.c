/* Volume preprocessing (thesis §4.4, §4.6.1.1, §4.8): cell attribute bounds and AABBs contain the
 * sampled field and geometry; face adjacency counts of a split cube, across differently
 * parameterised patches and on a cylinder whose inner faces collapse to its axis; face hulls
 * contain their faces; attribute bins keep every face the exact culling test draws. */
#include "support/hull_check.h"
#include "support/test_util.h"
#include "support/volume_gen.h"

#include "volume/bins.h"
#include "volume/cells.h"
#include "volume/faces.h"
#include "volume/hull.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Smooth warp that curves every face; the same function on both sides of an interface keeps
 * the patches conforming. */
static void warp(const double p[3], double out[3], void *ud)
{
    const double a = ud ? *(const double *)ud : 0.08;
    out[0] = p[0] + a * sin(2.1 * p[1] + 0.3) * cos(1.3 * p[2]);
    out[1] = p[1] + a * sin(1.7 * p[2] + 1.1) * cos(0.9 * p[0]);
    out[2] = p[2] + a * sin(1.9 * p[0] + 0.7) * cos(1.2 * p[1]);
}

typedef struct wave_field {
    double k[4][3], ph[4], amp[4];
} wave_field;

static void wave_init(wave_field *w, sc_rng *rng)
{
    for (int i = 0; i < 4; ++i) {
        for (int d = 0; d < 3; ++d)
            w->k[i][d] = sc_rng_range(rng, -4, 4);
        w->ph[i] = sc_rng_range(rng, 0, 6.3), w->amp[i] = sc_rng_range(rng, 0.3, 1);
    }
}

static double wave(const double x[3], void *ud)
{
    const wave_field *w = ud;
    double s = 0;
    for (int i = 0; i < 4; ++i)
        s += w->amp[i] * sin(w->k[i][0] * x[0] + w->k[i][1] * x[1] + w->k[i][2] * x[2] + w->ph[i]);
    return s;
}

/* Every sampled attribute value lies in its cell's bounds and every point in its AABB (a bound
 * taken from the wrong cell, or from homogeneous instead of Euclidean coefficients, breaks this);
 * the cell evaluates like the NURBS patch at the mapped parameter (extraction and the w,v,u cell
 * order); and the bounds are per cell, narrower than the patch's range somewhere. */
static void test_bounds_contain_field(void **state)
{
    (void)state;
    const uint64_t seed = 20261213;
    sc_rng rng = {seed};
    const int deg[3] = {2, 3, 2}, spans[3] = {3, 2, 2};
    const double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 1.5};
    sc_nurbs_volume g, f;
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, warp, NULL));
    /* Random weights make it rational; the field carries the same weights. */
    for (int i = 0; i < g.n[0] * g.n[1] * g.n[2]; ++i)
        g.weights[i] = sc_rng_range(&rng, 0.5, 2);
    wave_field wf;
    wave_init(&wf, &rng);
    assert_true(gen_field_at_ctrl(&g, wave, &wf, &f));
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    assert_int_equal(sc_volume_cells_build(&g, &f, 1, &cs, &err), SC_OK);
    assert_int_equal(cs->n_cells, 12);
    double pmin = INFINITY, pmax = -INFINITY;
    for (int i = 0; i < f.n[0] * f.n[1] * f.n[2]; ++i)
        pmin = fmin(pmin, f.ctrl[i]), pmax = fmax(pmax, f.ctrl[i]);
    int narrower = 0;
    for (int c = 0; c < cs->n_cells; ++c) {
        const sc_volume_cell *cell = &cs->cells[c];
        assert_int_equal(cell->span[0] + 3 * (cell->span[1] + 2 * cell->span[2]), c);
        narrower += cell->attr_max - cell->attr_min < 0.9 * (pmax - pmin);
        for (int s = 0; s < 60; ++s) {
            double uvw[3], p[3], q[3], pp[3];
            for (int d = 0; d < 3; ++d) {
                uvw[d] = sc_rng_uniform(&rng);
                pp[d] = cell->geom.lo[d] + uvw[d] * (cell->geom.hi[d] - cell->geom.lo[d]);
            }
            const double a = sc_volume_cell_attr(cell, uvw, NULL);
            double ref;
            sc_nurbs_volume_eval(&f, pp, &ref);
            if (!(a >= cell->attr_min - 1e-12 && a <= cell->attr_max + 1e-12))
                fail_msg("seed %llu cell %d: value %g outside [%g, %g]", (unsigned long long)seed, c, a,
                         cell->attr_min, cell->attr_max);
            sc_assert_near(a, ref, 1e-11);
            sc_bezier_volume_eval(&cell->geom, uvw, p, NULL);
            sc_nurbs_volume_eval(&g, pp, q);
            for (int d = 0; d < 3; ++d)
                sc_assert_near(p[d], q[d], 1e-11);
            assert_true(p[0] >= cell->aabb.min.x - 1e-12 && p[0] <= cell->aabb.max.x + 1e-12);
            assert_true(p[1] >= cell->aabb.min.y - 1e-12 && p[1] <= cell->aabb.max.y + 1e-12);
            assert_true(p[2] >= cell->aabb.min.z - 1e-12 && p[2] <= cell->aabb.max.z + 1e-12);
        }
    }
    assert_true(narrower > 0);
    sc_volume_cells_destroy(cs);
    /* A field on another basis and a vector field are refused, naming the patch. */
    f.knots[0][3] += 0.01;
    sc_nurbs_volume two[2] = {g, g};
    sc_nurbs_volume fields[2] = {f, f};
    cs = NULL;
    assert_int_equal(sc_volume_cells_build(two, fields, 2, &cs, &err), SC_ERR_INVALID);
    assert_null(cs);
    assert_int_equal(err.entity, 0);
    assert_non_null(strstr(err.message, "patch 0"));
    f.knots[0][3] -= 0.01;
    assert_int_equal(sc_volume_cells_build(&g, &g, 1, &cs, &err), SC_ERR_INVALID);
    sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&f);
}

static double zero_field(const double x[3], void *ud)
{
    (void)ud;
    return x[0];
}

static sc_volume_cells *cells_of(sc_nurbs_volume *g, int n)
{
    sc_nurbs_volume f[4];
    for (int i = 0; i < n; ++i)
        assert_true(gen_field_at_ctrl(&g[i], zero_field, NULL, &f[i]));
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    if (sc_volume_cells_build(g, f, n, &cs, &err) != SC_OK)
        fail_msg("cells: %s", err.message);
    for (int i = 0; i < n; ++i)
        sc_nurbs_volume_free(&f[i]);
    return cs;
}

/* A point on a transition face maps to the same world point in the neighbour cell. */
static void check_neighbor_maps(const sc_volume_cells *cs, const sc_volume_faces *fs, sc_rng *rng)
{
    for (int i = 0; i < fs->n_faces; ++i) {
        const sc_volume_face *f = &fs->faces[i];
        if (f->neighbor < 0)
            continue;
        assert_true(f->neighbor_sym >= 0 && f->neighbor_sym < 8);
        for (int s = 0; s < 10; ++s) {
            double uv[2] = {sc_rng_uniform(rng), sc_rng_uniform(rng)}, uvw[3], nb[3], p[3], q[3];
            sc_volume_face_to_cell(f->side, uv, uvw);
            sc_volume_face_neighbor_uvw(f, uvw, nb);
            sc_bezier_volume_eval(&cs->cells[f->cell].geom, uvw, p, NULL);
            sc_bezier_volume_eval(&cs->cells[f->neighbor].geom, nb, q, NULL);
            for (int d = 0; d < 3; ++d)
                sc_assert_near(p[d], q[d], 1e-12);
        }
    }
}

/* A cube split 2x2x2: 8 cells x 6 = 48 cell faces; the three interior planes hold 4 shared faces
 * each (12 transition faces = 24 cell faces), the remaining 24 are outer, 3 per cell. A neighbour
 * is always across the opposite side in the same direction. */
static void test_split_cube_adjacency(void **state)
{
    (void)state;
    sc_rng rng = {7};
    const int deg[3] = {2, 2, 2}, spans[3] = {2, 2, 2};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    sc_nurbs_volume g;
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, NULL, NULL));
    sc_volume_cells *cs = cells_of(&g, 1);
    sc_volume_faces *fs = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    assert_int_equal(cs->n_cells, 8);
    assert_int_equal(fs->n_transition, 12);
    assert_int_equal(fs->n_outer, 24);
    assert_int_equal(fs->n_degenerate, 0);
    assert_int_equal(fs->n_faces, 36);
    int outer_per_cell[8] = {0};
    for (int i = 0; i < fs->n_faces; ++i) {
        const sc_volume_face *f = &fs->faces[i];
        if (f->neighbor < 0) {
            ++outer_per_cell[f->cell];
            continue;
        }
        assert_int_equal(f->neighbor_side, f->side ^ 1);
        const int dir = SC_FACE_SIDE_DIR(f->side);
        assert_int_equal(abs(cs->cells[f->cell].span[dir] - cs->cells[f->neighbor].span[dir]), 1);
    }
    for (int c = 0; c < 8; ++c)
        assert_int_equal(outer_per_cell[c], 3);
    check_neighbor_maps(cs, fs, &rng);
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs), sc_nurbs_volume_free(&g);
}

static void swap_yz(const double p[3], double out[3], void *ud)
{
    (void)ud;
    out[0] = p[0], out[1] = p[2], out[2] = p[1];
}

/* Two boxes glued at x = 0, the second with u reversed (its u = 0 is at x = 0 too) and v/w
 * swapped, degrees swapped with them: the interface nets match only through a transpose.
 * 12 cell faces, 1 shared: 1 transition + 10 outer. */
static void test_cross_patch_adjacency(void **state)
{
    (void)state;
    sc_rng rng = {11};
    sc_nurbs_volume g[2];
    const int d1[3] = {2, 2, 3}, d2[3] = {2, 3, 2}, spans[3] = {1, 1, 1};
    const double lo1[3] = {0, 0, 0}, hi1[3] = {1, 1, 1};
    /* Box [-1,0] x [0,1] x [0,1] built in (x, z, y) order and then swapped. */
    const double lo2[3] = {-1, 0, 0}, hi2[3] = {0, 1, 1};
    assert_true(gen_box_volume(&g[0], d1, spans, lo1, hi1, 0, NULL, NULL));
    assert_true(gen_box_volume(&g[1], d2, spans, lo2, hi2, 1, swap_yz, NULL));
    sc_volume_cells *cs = cells_of(g, 2);
    sc_volume_faces *fs = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    assert_int_equal(fs->n_transition, 1);
    assert_int_equal(fs->n_outer, 10);
    int t = -1;
    for (int i = 0; i < fs->n_faces; ++i)
        t = fs->faces[i].neighbor >= 0 ? i : t;
    assert_int_equal(fs->faces[t].cell, 0);
    assert_int_equal(fs->faces[t].side, 0);          /* u = 0 of the first box */
    assert_int_equal(fs->faces[t].neighbor_side, 0); /* u = 0 of the reversed second box */
    assert_int_equal(fs->faces[t].neighbor_sym & 1, 1);
    check_neighbor_maps(cs, fs, &rng);
    /* A gap larger than the tolerance separates them again. */
    sc_volume_faces_destroy(fs);
    for (int i = 0; i < g[1].n[0] * g[1].n[1] * g[1].n[2]; ++i)
        g[1].ctrl[3 * i] += 1e-5;
    sc_volume_cells_destroy(cs);
    cs = cells_of(g, 2);
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    assert_int_equal(fs->n_transition, 0);
    assert_int_equal(fs->n_outer, 12);
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
    sc_nurbs_volume_free(&g[0]), sc_nurbs_volume_free(&g[1]);
}

/* Four quarter cylinders: each inner face (u = 0) collapses onto the axis and is dropped (4);
 * neighbouring quarters share their radial faces (4 transitions); outer: 4 mantle quarters and
 * 8 caps, whose single collapsed edge does not make them degenerate. */
static void test_cylinder_degenerate(void **state)
{
    (void)state;
    sc_rng rng = {3};
    sc_nurbs_volume g[4];
    for (int q = 0; q < 4; ++q)
        assert_true(gen_quarter_cylinder(&g[q], q, 1.5, 2));
    sc_volume_cells *cs = cells_of(g, 4);
    sc_volume_faces *fs = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    assert_int_equal(fs->n_degenerate, 4);
    assert_int_equal(fs->n_transition, 4);
    assert_int_equal(fs->n_outer, 12);
    for (int i = 0; i < fs->n_faces; ++i)
        assert_int_not_equal(fs->faces[i].side, 0);
    check_neighbor_maps(cs, fs, &rng);
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
    for (int q = 0; q < 4; ++q)
        sc_nurbs_volume_free(&g[q]);
}

/* Face hulls contain their faces (support/hull_check.h: triangles outward — a flipped or
 * missing triangle, or a hull of the wrong points, fails — and the ray interval through a face
 * point contains that point's depth). Runs on curved (warped), rational (cylinder) and flat
 * (cube) faces; the flat ones take the prism path. */
static void test_hulls_contain_faces(void **state)
{
    (void)state;
    sc_rng rng = {99};
    int flat = 0, solid = 0;
    const int deg[3] = {2, 3, 2}, spans[3] = {2, 1, 2};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, amp = 0.15;
    sc_nurbs_volume g[4];
    assert_true(gen_box_volume(&g[0], deg, spans, lo, hi, 0, warp, (void *)&amp));
    sc_volume_cells *cs = cells_of(g, 1);
    sc_volume_faces *fs = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    hull_check_faces(fs, &rng, 100, 1e-9, &flat, &solid);
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs), sc_nurbs_volume_free(&g[0]);
    assert_true(gen_box_volume(&g[0], deg, spans, lo, hi, 0, NULL, NULL));
    cs = cells_of(g, 1);
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    const int flat_before = flat;
    hull_check_faces(fs, &rng, 100, 1e-9, &flat, &solid);
    assert_int_equal(flat - flat_before, fs->n_faces); /* every face of a box is planar */
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs), sc_nurbs_volume_free(&g[0]);
    for (int q = 0; q < 4; ++q)
        assert_true(gen_quarter_cylinder(&g[q], q, 1, 1));
    cs = cells_of(g, 4);
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    hull_check_faces(fs, &rng, 100, 1e-9, &flat, &solid);
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
    for (int q = 0; q < 4; ++q)
        sc_nurbs_volume_free(&g[q]);
    assert_true(solid > 0 && flat > 0);
    print_message("hulls: %d solid, %d flat (prism)\n", solid, flat);
}

/* qhull trouble is an sc_error, never an exit: a collinear net and a NaN control point. */
static void test_hull_errors(void **state)
{
    (void)state;
    double pw[4 * 4];
    for (int i = 0; i < 4; ++i)
        pw[4 * i] = i, pw[4 * i + 1] = 2 * i, pw[4 * i + 2] = 0, pw[4 * i + 3] = 1;
    sc_bezier_surface s = {.degree_u = 1, .degree_v = 1, .pw = pw, .u1 = 1, .v1 = 1};
    sc_volume_hull h;
    sc_error err = {0};
    assert_int_equal(sc_volume_hull_build(&s, 0, &h, &err), SC_ERR_INVALID);
    assert_non_null(strstr(err.message, "collinear"));
    pw[4 * 2 + 1] = NAN;
    assert_int_equal(sc_volume_hull_build(&s, 0, &h, &err), SC_ERR_INVALID);
}

/* For any isovalue, the bin's faces plus the outer faces include every face the exact culling
 * test of §4.6.1.1 would draw, and a bin holds only faces with a cell overlapping its range. */
static void test_bins_cover_culling(void **state)
{
    (void)state;
    const uint64_t seed = 4242;
    sc_rng rng = {seed};
    const int deg[3] = {2, 2, 2}, spans[3] = {3, 3, 3};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    sc_nurbs_volume g, f;
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, warp, NULL));
    wave_field wf;
    wave_init(&wf, &rng);
    assert_true(gen_field_at_ctrl(&g, wave, &wf, &f));
    sc_volume_cells *cs = NULL;
    assert_int_equal(sc_volume_cells_build(&g, &f, 1, &cs, NULL), SC_OK);
    sc_volume_faces *fs = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    sc_volume_bins *b = NULL;
    assert_int_equal(sc_volume_bins_build(cs, fs, 8, &b, NULL), SC_OK);
    assert_int_equal(b->n_outer, fs->n_outer);
    const double w = (b->hi - b->lo) / b->n_bins;
    for (int k = 0; k < b->n_bins; ++k)
        for (int i = b->offset[k]; i < b->offset[k + 1]; ++i) {
            const sc_volume_face *fc = &fs->faces[b->face_ids[i]];
            const sc_volume_cell *ca = &cs->cells[fc->cell], *cb = &cs->cells[fc->neighbor];
            const double l = b->lo + k * w - 1e-12, h = b->lo + (k + 1) * w + 1e-12;
            assert_true((ca->attr_min <= h && ca->attr_max >= l) || (cb->attr_min <= h && cb->attr_max >= l));
        }
    int drawn_total = 0, visible_total = 0;
    for (int r = 0; r < 300; ++r) {
        const double iso = r == 0   ? cs->attr_min
                           : r == 1 ? cs->attr_max
                                    : sc_rng_range(&rng, cs->attr_min, cs->attr_max);
        const int k = sc_volume_bins_find(b, iso);
        assert_true(k >= 0);
        char drawn[1024] = {0};
        assert_true(fs->n_faces <= 1024);
        for (int i = b->offset[k]; i < b->offset[k + 1]; ++i)
            drawn[b->face_ids[i]] = 1;
        for (int i = 0; i < b->n_outer; ++i)
            drawn[b->outer_ids[i]] = 1;
        for (int i = 0; i < fs->n_faces; ++i) {
            const int vis = sc_volume_face_visible(fs, cs, i, iso);
            if (vis && !drawn[i])
                fail_msg("seed %llu iso %.17g: visible face %d not in bin %d", (unsigned long long)seed, iso,
                         i, k);
            visible_total += vis, drawn_total += drawn[i];
        }
    }
    assert_int_equal(sc_volume_bins_find(b, cs->attr_max + 1), -1);
    print_message("bins: %d faces drawn for %d visible over 300 isovalues (%d faces)\n", drawn_total,
                  visible_total, fs->n_faces);
    assert_true(drawn_total < 300 * fs->n_faces); /* the bins do cull */
    sc_volume_bins_destroy(b), sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
    sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&f);
}

/* From a volume model: a 3-vector field reduced to its y component gives cells whose attribute
 * equals the geometry's y (the field's control values are the control points); a field missing
 * on a patch is an error naming that patch. */
static void test_cells_from_model(void **state)
{
    (void)state;
    sc_rng rng = {5};
    const int deg[3] = {2, 2, 2}, spans[3] = {2, 1, 1};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, lo2[3] = {1, 0, 0}, hi2[3] = {2, 1, 1};
    sc_nurbs_volume g, g2, vec;
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, warp, NULL));
    assert_true(gen_box_volume(&g2, deg, spans, lo2, hi2, 0, warp, NULL));
    assert_int_equal(sc_nurbs_volume_init(&vec, g.degree, g.n, 3), SC_OK);
    for (int d = 0; d < 3; ++d)
        memcpy(vec.knots[d], g.knots[d], sizeof(double) * (size_t)(g.n[d] + g.degree[d] + 1));
    memcpy(vec.ctrl, g.ctrl, sizeof(double) * 3 * (size_t)(g.n[0] * g.n[1] * g.n[2]));
    sc_volume_model *m = NULL;
    assert_int_equal(sc_volume_model_create(&m, NULL), SC_OK);
    assert_int_equal(sc_volume_model_add_patch(m, &g, -1, 0, NULL, NULL), SC_OK);
    assert_int_equal(sc_volume_model_add_field(m, "pos", 0, &vec, NULL), SC_OK);
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    assert_int_equal(sc_volume_cells_from_model(m, "pos", 1, &cs, &err), SC_OK);
    assert_int_equal(cs->n_cells, 2);
    for (int c = 0; c < cs->n_cells; ++c)
        for (int s = 0; s < 50; ++s) {
            const double uvw[3] = {sc_rng_uniform(&rng), sc_rng_uniform(&rng), sc_rng_uniform(&rng)};
            double p[3];
            sc_bezier_volume_eval(&cs->cells[c].geom, uvw, p, NULL);
            sc_assert_near(sc_volume_cell_attr(&cs->cells[c], uvw, NULL), p[1], 1e-12);
        }
    sc_volume_cells_destroy(cs);
    cs = NULL;
    assert_int_equal(sc_volume_model_add_patch(m, &g2, -1, 0, NULL, NULL), SC_OK);
    assert_int_equal(sc_volume_cells_from_model(m, "pos", 1, &cs, &err), SC_ERR_INVALID);
    assert_null(cs);
    assert_int_equal(err.entity, 1);
    assert_non_null(strstr(err.message, "no field 'pos'"));
    sc_volume_model_destroy(m);
    sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&g2), sc_nurbs_volume_free(&vec);
}

/* Hostile nets never crash preprocessing: random (self-intersecting) control nets, a volume
 * collapsed to a point (every face degenerate) and one collapsed to a line segment. Faces, hulls
 * and bins either succeed or return SC_ERR_INVALID; collapsed faces are counted as degenerate. */
static void test_hostile_nets(void **state)
{
    (void)state;
    const uint64_t seed = 99991;
    sc_rng rng = {seed};
    for (int r = 0; r < 60; ++r) {
        const int deg[3] = {1 + (int)(sc_rng_next(&rng) % 3), 1 + (int)(sc_rng_next(&rng) % 3),
                            1 + (int)(sc_rng_next(&rng) % 3)};
        const int spans[3] = {1 + (int)(sc_rng_next(&rng) % 2), 1, 1};
        const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
        sc_nurbs_volume g, f;
        assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, NULL, NULL));
        const int np = g.n[0] * g.n[1] * g.n[2], kind = r % 3;
        for (int i = 0; i < np; ++i) {
            for (int d = 0; d < 3; ++d)
                g.ctrl[3 * i + d] = kind == 0 ? sc_rng_range(&rng, -1, 1) : kind == 1 ? 0.25 : 0;
            if (kind == 2)
                g.ctrl[3 * i] = sc_rng_uniform(&rng); /* all on the x axis */
            g.weights[i] = sc_rng_range(&rng, 0.2, 3);
        }
        assert_true(gen_field_at_ctrl(&g, zero_field, NULL, &f));
        sc_volume_cells *cs = NULL;
        assert_int_equal(sc_volume_cells_build(&g, &f, 1, &cs, NULL), SC_OK);
        sc_volume_faces *fs = NULL;
        assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
        if (kind != 0)
            assert_int_equal(fs->n_degenerate, 6 * cs->n_cells);
        sc_volume_hull *hulls = NULL;
        sc_error err = {0};
        const sc_status st = sc_volume_hulls_build(fs, &hulls, &err);
        if (st != SC_OK && st != SC_ERR_INVALID)
            fail_msg("seed %llu net %d: hulls returned %s", (unsigned long long)seed, r, sc_status_name(st));
        sc_volume_hulls_free(hulls, st == SC_OK ? fs->n_faces : 0);
        sc_volume_bins *b = NULL;
        assert_int_equal(sc_volume_bins_build(cs, fs, 4, &b, NULL), SC_OK);
        sc_volume_bins_destroy(b), sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
        sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bounds_contain_field),  cmocka_unit_test(test_split_cube_adjacency),
        cmocka_unit_test(test_cross_patch_adjacency), cmocka_unit_test(test_cylinder_degenerate),
        cmocka_unit_test(test_hulls_contain_faces),   cmocka_unit_test(test_hull_errors),
        cmocka_unit_test(test_bins_cover_culling),    cmocka_unit_test(test_cells_from_model),
        cmocka_unit_test(test_hostile_nets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
