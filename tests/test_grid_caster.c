/* The grid-based ray caster after Üffinger et al. [141] (src/volume/grid_caster.h), checked by
 * brute force: every control point lies in its face's parallelepiped; the grid lists a face in
 * every grid cell its parallelepiped reaches (dense points of the parallelepiped); the DDA visits
 * exactly the grid cells the ray's segment passes (all grid cells clipped against the ray, up to
 * a rounding band); and with the root-isolation kernel the grid's interval lists give the first
 * isosurface of the independent dense marcher on >= 99.5 % of random rays, on the beam sample
 * and on a synthetic two-body scene with very different cell sizes. Bad input is an sc_status. */
#include "support/test_util.h"
#include "support/volume_gen.h"

#include "io/gismo_xml.h"
#include "volume/grid_caster.h"
#include "volume/iso_reference.h"
#include "volume/ray_intervals.h"
#include "volume/raycast_cpu.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct gscene {
    sc_volume_cells *cells;
    sc_volume_faces *faces;
    double diag;
} gscene;

static double waves(const double x[3], void *ud)
{
    (void)ud;
    return sin(2.3 * x[0] + 0.4) * cos(1.7 * x[1] - 0.2) + 0.6 * sin(2.9 * x[2] + 1.3 * x[0]);
}

static void bend(const double p[3], double out[3], void *ud)
{
    const double a = *(const double *)ud;
    out[0] = p[0] + a * sin(1.9 * p[1] + 0.5) * cos(1.1 * p[2]);
    out[1] = p[1] + a * sin(1.3 * p[2] + 0.9) * cos(1.4 * p[0]);
    out[2] = p[2] + a * sin(1.6 * p[0] + 0.2) * cos(0.8 * p[1]);
}

static void gscene_finish(gscene *s)
{
    sc_error err = {0};
    if (sc_volume_faces_build(s->cells, NULL, &s->faces, &err) != SC_OK)
        fail_msg("faces: %s", err.message);
    s->diag = sc_box3_diag(s->cells->aabb);
}

/* Two disjoint warped bodies: a fine one (4 x 4 x 4 quadratic cells in a unit box) and a coarse
 * one (1 x 2 x 1 cubic cells in a 2 x 2 x 1 box), so grid cells sized for one body are badly
 * sized for the other (the case §4.8 names); the field is smooth and cuts both. */
static void gscene_synthetic(gscene *s)
{
    memset(s, 0, sizeof *s);
    sc_nurbs_volume g[2], f[2];
    const int deg0[3] = {2, 2, 2}, spans0[3] = {4, 4, 4}, deg1[3] = {3, 3, 3}, spans1[3] = {1, 2, 1};
    const double lo0[3] = {0, 0, 0}, hi0[3] = {1, 1, 1}, lo1[3] = {1.4, -0.5, 0}, hi1[3] = {3.4, 1.5, 1};
    const double amp = 0.07;
    assert_true(gen_box_volume(&g[0], deg0, spans0, lo0, hi0, 0, bend, (void *)&amp));
    assert_true(gen_box_volume(&g[1], deg1, spans1, lo1, hi1, 0, bend, (void *)&amp));
    for (int p = 0; p < 2; ++p)
        assert_true(gen_field_at_ctrl(&g[p], waves, NULL, &f[p]));
    sc_error err = {0};
    if (sc_volume_cells_build(g, f, 2, &s->cells, &err) != SC_OK)
        fail_msg("cells: %s", err.message);
    for (int p = 0; p < 2; ++p)
        sc_nurbs_volume_free(&g[p]), sc_nurbs_volume_free(&f[p]);
    gscene_finish(s);
}

static void gscene_beam(gscene *s)
{
    memset(s, 0, sizeof *s);
    sc_error err = {0};
    sc_volume_model *m = NULL;
    if (sc_gismo_xml_read("samples/beam_stress.xml", &m, &err) != SC_OK)
        fail_msg("beam: %s", err.message);
    if (sc_volume_cells_from_model(m, "von_mises", SC_VOLUME_REDUCE_MAGNITUDE, &s->cells, &err) != SC_OK)
        fail_msg("beam cells: %s", err.message);
    sc_volume_model_destroy(m);
    gscene_finish(s);
}

static void gscene_free(gscene *s)
{
    sc_volume_faces_destroy(s->faces);
    sc_volume_cells_destroy(s->cells);
}

static sc_grid_caster *build_grid(const gscene *s, const sc_grid_caster_desc *desc)
{
    sc_grid_caster *g = NULL;
    sc_error err = {0};
    if (sc_grid_caster_build(s->faces, desc, &g, &err) != SC_OK)
        fail_msg("grid: %s", err.message);
    return g;
}

static sc_vec3 euclid(const sc_bezier_surface *surf, int i)
{
    const double *p = surf->pw + 4 * i;
    return sc_v3(p[0] / p[3], p[1] / p[3], p[2] / p[3]);
}

/* (a) Containment, which the convex-hull property turns into "the face lies in its
 * parallelepiped": every Euclidean control point of every face is inside, with no slack. Also on
 * the corpus when present. */
static void check_containment(const gscene *s, const char *name)
{
    sc_grid_caster *g = build_grid(s, NULL);
    long points = 0;
    for (int f = 0; f < s->faces->n_faces; ++f) {
        const sc_bezier_surface *surf = &s->faces->faces[f].surf;
        const int n = (surf->degree_u + 1) * (surf->degree_v + 1);
        for (int i = 0; i < n; ++i, ++points)
            if (!sc_obb_contains(&g->faces[f].box, euclid(surf, i), 0))
                fail_msg("%s: control point %d of face %d outside its parallelepiped", name, i, f);
    }
    print_message("%s: %d faces, %ld control points inside their parallelepipeds; grid %d x %d x %d, %d "
                  "non-empty cells, %.2f faces per non-empty cell (max %d), %zu bytes\n",
                  name, s->faces->n_faces, points, g->res[0], g->res[1], g->res[2], g->n_nonempty,
                  (double)g->n_entries / g->n_nonempty, g->max_per_cell, g->bytes);
    sc_grid_caster_destroy(g);
}

static void test_parallelepiped_contains_net(void **state)
{
    (void)state;
    gscene s;
    gscene_synthetic(&s);
    check_containment(&s, "synthetic");
    gscene_free(&s);
    gscene_beam(&s);
    check_containment(&s, "beam");
    gscene_free(&s);
    /* The strongly curved cell of Fig. 4.12: its top face bulges far out of the corner plane. */
    sc_nurbs_volume cg, cf;
    assert_true(gen_curved_tricubic(&cg, 3.0));
    assert_true(gen_field_at_ctrl(&cg, waves, NULL, &cf));
    memset(&s, 0, sizeof s);
    assert_int_equal(sc_volume_cells_build(&cg, &cf, 1, &s.cells, NULL), SC_OK);
    gscene_finish(&s);
    check_containment(&s, "curved tricubic");
    gscene_free(&s);
    sc_nurbs_volume_free(&cg), sc_nurbs_volume_free(&cf);
}

static int listed(const sc_grid_caster *g, int cell, int f)
{
    for (int e = g->start[cell]; e < g->start[cell + 1]; ++e)
        if (g->list[e] == f)
            return 1;
    return 0;
}

/* (b) Conservative lists: points of each parallelepiped (an 11^3 lattice including its corners,
 * edges and faces, plus 200 random points; seed printed) are located in the grid by floor(); the
 * face must be listed in that grid cell. A lattice point exactly on a grid plane belongs to both
 * cells, so it is checked in both. Conversely a listed face's parallelepiped must reach the
 * cell's box at least by its AABB (necessary condition). Heuristic grid and two fixed ones. */
static void check_lists(const gscene *s, const sc_grid_caster_desc *desc, const char *name, uint64_t seed)
{
    sc_grid_caster *g = build_grid(s, desc);
    sc_rng rng = {seed};
    const double m[3] = {g->bounds.min.x, g->bounds.min.y, g->bounds.min.z};
    long checked = 0;
    for (int f = 0; f < g->n_faces; ++f) {
        const sc_obb *b = &g->faces[f].box;
        for (int k = 0; k < 11 * 11 * 11 + 200; ++k) {
            double a[3];
            for (int j = 0; j < 3; ++j)
                a[j] = k < 1331 ? -1 + 0.2 * (k /
                                              (j == 0   ? 1
                                               : j == 1 ? 11
                                                        : 121) %
                                              11)
                                : sc_rng_range(&rng, -1, 1);
            sc_vec3 p = b->center;
            for (int j = 0; j < 3; ++j)
                p = sc_v3_add(p, sc_v3_scale(b->axis[j], a[j] * b->half[j]));
            const double pc[3] = {p.x, p.y, p.z};
            int lo[3], hi[3];
            for (int j = 0; j < 3; ++j) {
                const double x = (pc[j] - m[j]) / g->cell[j];
                lo[j] = (int)floor(x), hi[j] = lo[j];
                if (x == floor(x) && x > 0)
                    lo[j] = lo[j] - 1; /* on a grid plane: both neighbours */
                lo[j] = lo[j] < 0 ? 0 : lo[j], hi[j] = hi[j] >= g->res[j] ? g->res[j] - 1 : hi[j];
            }
            for (int z = lo[2]; z <= hi[2]; ++z)
                for (int y = lo[1]; y <= hi[1]; ++y)
                    for (int x = lo[0]; x <= hi[0]; ++x, ++checked)
                        if (!listed(g, (z * g->res[1] + y) * g->res[0] + x, f))
                            fail_msg("%s (seed %llu): face %d not listed in grid cell (%d,%d,%d) that its "
                                     "parallelepiped point %d reaches",
                                     name, (unsigned long long)seed, f, x, y, z, k);
        }
    }
    sc_vec3 corners[8];
    for (int z = 0; z < g->res[2]; ++z)
        for (int y = 0; y < g->res[1]; ++y)
            for (int x = 0; x < g->res[0]; ++x) {
                const int c = (z * g->res[1] + y) * g->res[0] + x;
                const sc_box3 cb = sc_grid_caster_cell_box(g, x, y, z);
                const double tol = 1e-6 * sc_box3_diag(g->bounds);
                for (int e = g->start[c]; e < g->start[c + 1]; ++e) {
                    sc_obb_corners(&g->faces[g->list[e]].box, corners);
                    sc_box3 bb = sc_box3_empty();
                    for (int i = 0; i < 8; ++i)
                        sc_box3_add(&bb, corners[i]);
                    if (bb.max.x < cb.min.x - tol || bb.min.x > cb.max.x + tol || bb.max.y < cb.min.y - tol ||
                        bb.min.y > cb.max.y + tol || bb.max.z < cb.min.z - tol || bb.min.z > cb.max.z + tol)
                        fail_msg("%s: face %d listed in grid cell %d it cannot reach", name, g->list[e], c);
                }
            }
    print_message("%s: grid %d x %d x %d, %ld entries, %ld point-cell checks\n", name, g->res[0], g->res[1],
                  g->res[2], g->n_entries, checked);
    sc_grid_caster_destroy(g);
}

static void test_lists_conservative(void **state)
{
    (void)state;
    gscene s;
    gscene_synthetic(&s);
    check_lists(&s, NULL, "synthetic, heuristic", 4242);
    check_lists(&s, &(sc_grid_caster_desc){.resolution = {7, 5, 3}}, "synthetic, 7x5x3", 4243);
    check_lists(&s, &(sc_grid_caster_desc){.resolution = {23, 17, 9}}, "synthetic, 23x17x9", 4244);
    gscene_free(&s);
    gscene_beam(&s);
    check_lists(&s, NULL, "beam, heuristic", 4245);
    gscene_free(&s);
}

/* Independent slab clip of o + t d, t in [a, b], against box (grown by g, may be negative). */
static int clip_box(const double o[3], const double d[3], sc_box3 box, double grow, double a, double b)
{
    const double lo[3] = {box.min.x - grow, box.min.y - grow, box.min.z - grow};
    const double hi[3] = {box.max.x + grow, box.max.y + grow, box.max.z + grow};
    for (int k = 0; k < 3; ++k) {
        if (lo[k] > hi[k])
            return 0;
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k])
                return 0;
            continue;
        }
        const double t0 = (lo[k] - o[k]) / d[k], t1 = (hi[k] - o[k]) / d[k];
        a = fmax(a, fmin(t0, t1)), b = fmin(b, fmax(t0, t1));
    }
    return a <= b;
}

/* (c) The DDA against all grid cells: with eps = 1e-9 of the grid diagonal, a cell whose box
 * shrunk by eps meets the ray's part in the grid (t >= 0) must be visited; a visited cell's box
 * grown by eps must meet it; no cell twice; cells in ascending order of their entry. Random rays
 * (from outside and from inside the grid), axis-parallel rays (some exactly on grid planes) and
 * diagonal rays through grid corners. */
static void test_dda_exact(void **state)
{
    (void)state;
    gscene s;
    gscene_synthetic(&s);
    const uint64_t seed = 99;
    sc_rng rng = {seed};
    sc_grid_caster *g = build_grid(&s, &(sc_grid_caster_desc){.resolution = {11, 8, 5}});
    const int n = sc_grid_caster_n_cells(g);
    char *visited = calloc((size_t)n, 1);
    assert_non_null(visited);
    const sc_box3 B = g->bounds;
    const double eps = 1e-9 * sc_box3_diag(B), lo[3] = {B.min.x, B.min.y, B.min.z};
    const double hi[3] = {B.max.x, B.max.y, B.max.z};
    int total_visits = 0, kinds[4] = {0};
    for (int r = 0; r < 600; ++r) {
        double o[3], d[3];
        const int kind = r < 300 ? 0 : r < 400 ? 1 : r < 500 ? 2 : 3;
        for (int k = 0; k < 3; ++k) {
            o[k] = sc_rng_range(&rng, lo[k] - 0.5 * (hi[k] - lo[k]), hi[k] + 0.5 * (hi[k] - lo[k]));
            d[k] = sc_rng_range(&rng, -1, 1);
        }
        if (kind == 1) { /* from inside */
            for (int k = 0; k < 3; ++k)
                o[k] = sc_rng_range(&rng, lo[k], hi[k]);
        } else if (kind == 2) { /* axis-parallel, every other one on a grid plane */
            const int ax = r % 3;
            for (int k = 0; k < 3; ++k) {
                d[k] = k == ax ? (r % 2 ? 1 : -1) : 0;
                if (k != ax && r % 4 < 2)
                    o[k] = lo[k] + (1 + r % (g->res[k] > 1 ? g->res[k] - 1 : 1)) * g->cell[k];
                else if (k != ax)
                    o[k] = sc_rng_range(&rng, lo[k], hi[k]);
            }
        } else if (kind == 3) { /* along a grid diagonal through grid corners */
            const int c0[3] = {r % g->res[0], (r / 3) % g->res[1], (r / 7) % g->res[2]};
            for (int k = 0; k < 3; ++k) {
                d[k] = ((r >> k) & 1 ? 1 : -1) * g->cell[k];
                o[k] = lo[k] + c0[k] * g->cell[k] - 2 * d[k];
            }
        }
        kinds[kind]++;
        sc_ray_frame fr;
        if (!sc_volume_ray_frame(o, d, &fr))
            continue;
        memset(visited, 0, (size_t)n);
        sc_grid_dda it;
        sc_grid_dda_begin(g, &fr, 0, &it);
        double last_entry = -INFINITY;
        for (int c; sc_grid_dda_next(&it, &c);) {
            if (c < 0 || c >= n || visited[c])
                fail_msg("seed %llu ray %d (kind %d): grid cell %d visited twice or out of range",
                         (unsigned long long)seed, r, kind, c);
            visited[c] = 1, ++total_visits;
            const int x = c % g->res[0], y = c / g->res[0] % g->res[1], z = c / (g->res[0] * g->res[1]);
            const sc_box3 cb = sc_grid_caster_cell_box(g, x, y, z);
            if (!clip_box(fr.o, fr.d, cb, eps, 0, INFINITY))
                fail_msg("seed %llu ray %d (kind %d): visited grid cell (%d,%d,%d) the ray misses",
                         (unsigned long long)seed, r, kind, x, y, z);
            double t_in = 0;
            for (int k = 0; k < 3; ++k) { /* entry into the cell: largest near-slab t */
                const double a = k == 0 ? cb.min.x : k == 1 ? cb.min.y : cb.min.z;
                const double b = k == 0 ? cb.max.x : k == 1 ? cb.max.y : cb.max.z;
                if (fr.d[k] != 0)
                    t_in = fmax(t_in, fmin((a - fr.o[k]) / fr.d[k], (b - fr.o[k]) / fr.d[k]));
            }
            if (t_in < last_entry - eps)
                fail_msg("seed %llu ray %d: grid cells out of order", (unsigned long long)seed, r);
            last_entry = fmax(last_entry, t_in);
        }
        for (int z = 0; z < g->res[2]; ++z)
            for (int y = 0; y < g->res[1]; ++y)
                for (int x = 0; x < g->res[0]; ++x) {
                    const int c = (z * g->res[1] + y) * g->res[0] + x;
                    if (!visited[c] &&
                        clip_box(fr.o, fr.d, sc_grid_caster_cell_box(g, x, y, z), -eps, 0, INFINITY))
                        fail_msg("seed %llu ray %d (kind %d): grid cell (%d,%d,%d) crossed but not visited",
                                 (unsigned long long)seed, r, kind, x, y, z);
                }
    }
    print_message("DDA: 600 rays (%d random, %d from inside, %d axis-parallel, %d diagonal), %d grid cells "
                  "visited, all as brute force\n",
                  kinds[0], kinds[1], kinds[2], kinds[3], total_visits);
    assert_true(total_visits > 600);
    free(visited);
    sc_grid_caster_destroy(g);
    gscene_free(&s);
}

/* A ray from a sphere of radius 2 diag around the model towards a random point of its AABB. */
static void sphere_ray(const gscene *s, sc_rng *rng, sc_ray_frame *fr)
{
    const sc_box3 b = s->cells->aabb;
    const sc_vec3 c = sc_v3_scale(sc_v3_add(b.min, b.max), 0.5);
    sc_vec3 u;
    do
        u = sc_v3(sc_rng_range(rng, -1, 1), sc_rng_range(rng, -1, 1), sc_rng_range(rng, -1, 1));
    while (sc_v3_len(u) > 1 || sc_v3_len(u) < 0.1);
    const sc_vec3 o = sc_v3_add(c, sc_v3_scale(sc_v3_norm(u), 2 * s->diag));
    const sc_vec3 t = sc_v3(sc_rng_range(rng, b.min.x, b.max.x), sc_rng_range(rng, b.min.y, b.max.y),
                            sc_rng_range(rng, b.min.z, b.max.z));
    const double oo[3] = {o.x, o.y, o.z}, d[3] = {t.x - o.x, t.y - o.y, t.z - o.z};
    sc_volume_ray_frame(oo, d, fr);
}

enum { N_ISO_RAYS = 400, MAX_IV = 512 };

/* (d) First opaque isosurface hit (root isolation, adaptive search) from the grid's interval
 * lists vs sc_volume_iso_reference: same answer (both miss, or depths within 1e-3 of the model
 * diagonal) on >= 99.5 % of rays, as the interval method is held to in test_iso_cpu.c; the
 * interval method's count is printed beside it on the same rays. */
static void check_iso(const gscene *s, const char *name, uint64_t seed)
{
    sc_grid_caster *g = build_grid(s, NULL);
    sc_grid_mailbox mb;
    assert_int_equal(sc_grid_mailbox_init(&mb, g, NULL), SC_OK);
    sc_volume_hull *hulls = NULL;
    assert_int_equal(sc_volume_hulls_build(s->faces, &hulls, NULL), SC_OK);
    sc_rng rng = {seed};
    const double iso = 0.5 * (s->cells->attr_min + s->cells->attr_max), tol = 1e-3 * s->diag;
    const sc_iso_layer layer = {iso, 1};
    const sc_raycast_desc desc = {.pixel = s->diag / 1000, .layers = &layer, .n_layers = 1};
    int agree_grid = 0, agree_iv = 0, ref_hits = 0;
    long evals_grid = 0, evals_iv = 0;
    sc_grid_ray_stats gs = {0};
    for (int r = 0; r < N_ISO_RAYS; ++r) {
        sc_ray_frame fr;
        sphere_ray(s, &rng, &fr);
        double t_ref;
        int cell;
        const sc_iso_reference_desc rd = {.step = s->diag / 3000};
        const int ref = sc_volume_iso_reference(s->cells, fr.o, fr.d, iso, &rd, &t_ref, &cell);
        ref_hits += ref;
        sc_face_interval iv[MAX_IV];
        for (int m = 0; m < 2; ++m) {
            const int n =
                m ? sc_volume_ray_intervals(s->cells, s->faces, hulls, &fr, &iso, 1, iv, MAX_IV, NULL)
                  : sc_grid_caster_ray(g, &mb, s->cells, s->faces, &fr, &iso, 1, iv, MAX_IV, NULL, &gs);
            sc_raycast_result res;
            sc_volume_raycast_cpu(s->cells, s->faces, &fr, iv, n, &desc, &res);
            const int ok = res.hit == ref && (!ref || fabs(res.opaque.t - t_ref) <= tol);
            *(m ? &agree_iv : &agree_grid) += ok;
            *(m ? &evals_iv : &evals_grid) += res.point_evals;
            if (!ok && !m)
                print_message("  %s ray %d: grid %s t=%.6g, reference %s t=%.6g\n", name, r,
                              res.hit ? "hit" : "miss", res.hit ? res.opaque.t : NAN, ref ? "hit" : "miss",
                              ref ? t_ref : NAN);
        }
    }
    print_message("%s (seed %llu): %d/%d rays hit iso %.4g; agree with the reference: grid %d, interval "
                  "method %d; point evaluations grid %ld, interval %ld; grid cells %ld, box tests %ld\n",
                  name, (unsigned long long)seed, ref_hits, N_ISO_RAYS, iso, agree_grid, agree_iv, evals_grid,
                  evals_iv, gs.grid_cells, gs.box_tests);
    if (agree_grid < 0.995 * N_ISO_RAYS)
        fail_msg("%s (seed %llu): only %d/%d grid rays agree", name, (unsigned long long)seed, agree_grid,
                 N_ISO_RAYS);
    assert_true(ref_hits >= N_ISO_RAYS / 8); /* enough hits for the agreement to mean something */
    sc_volume_hulls_free(hulls, s->faces->n_faces);
    sc_grid_mailbox_free(&mb);
    sc_grid_caster_destroy(g);
}

static void test_iso_vs_reference(void **state)
{
    (void)state;
    gscene s;
    gscene_synthetic(&s);
    check_iso(&s, "synthetic", 5151);
    gscene_free(&s);
    gscene_beam(&s);
    check_iso(&s, "beam", 6161);
    gscene_free(&s);
}

/* The grid's list holds exactly the culled faces whose parallelepiped the ray meets (brute force
 * over all faces with sc_grid_caster_face_ray), once each, ascending in t0: mailboxing and the
 * traversal lose nothing and repeat nothing, also when the mailbox's ray counter wraps around. */
static void test_list_matches_brute_force(void **state)
{
    (void)state;
    gscene s;
    gscene_synthetic(&s);
    const uint64_t seed = 8080;
    sc_rng rng = {seed};
    sc_grid_caster *g = build_grid(&s, NULL);
    sc_grid_mailbox mb;
    assert_int_equal(sc_grid_mailbox_init(&mb, g, NULL), SC_OK);
    const double iso = 0.5 * (s.cells->attr_min + s.cells->attr_max);
    long listed_total = 0;
    mb.ray = UINT_MAX - 100; /* the ray counter wraps around during the 300 rays */
    for (int r = 0; r < 300; ++r) {
        sc_ray_frame fr;
        sphere_ray(&s, &rng, &fr);
        sc_face_interval iv[MAX_IV];
        const int n = sc_grid_caster_ray(g, &mb, s.cells, s.faces, &fr, &iso, 1, iv, MAX_IV, NULL, NULL);
        int expect = 0;
        for (int f = 0; f < s.faces->n_faces; ++f) {
            sc_face_interval b;
            if (!sc_volume_face_visible(s.faces, s.cells, f, iso) ||
                !sc_grid_caster_face_ray(g, f, &fr, &b) || b.t1 < 0)
                continue;
            ++expect;
            int found = 0;
            for (int k = 0; k < n; ++k)
                found += iv[k].face == f;
            if (found != 1)
                fail_msg("seed %llu ray %d: face %d listed %d times", (unsigned long long)seed, r, f, found);
        }
        assert_int_equal(n, expect);
        for (int k = 1; k < n; ++k)
            assert_true(iv[k - 1].t0 <= iv[k].t0);
        listed_total += n;
    }
    print_message("300 rays, %ld intervals, all as the brute force over every face\n", listed_total);
    assert_true(listed_total > 300);
    sc_grid_mailbox_free(&mb);
    sc_grid_caster_destroy(g);
    gscene_free(&s);
}

/* Bad input is an sc_status with a message, never a crash; odd rays and a foreign mailbox are
 * harmless (UBSan checks the conversions). */
static void test_bad_input(void **state)
{
    (void)state;
    gscene s;
    gscene_synthetic(&s);
    sc_grid_caster *g = (sc_grid_caster *)&s; /* must be reset to NULL on failure */
    sc_error err = {0};
    const sc_grid_caster_desc bad[] = {
        {.resolution = {-1, 2, 2}}, {.resolution = {4, 0, 4}}, {.resolution = {100000, 100000, 100000}},
        {.faces_per_cell = -1},     {.max_grid_cells = -5},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; ++i) {
        assert_int_equal(sc_grid_caster_build(s.faces, &bad[i], &g, &err), SC_ERR_INVALID);
        assert_null(g);
        assert_true(err.message[0] != 0);
    }
    /* A far origin (the DDA entry point is inexact there) and a foreign mailbox are harmless. */
    g = build_grid(&s, NULL);
    sc_grid_mailbox mb;
    assert_int_equal(sc_grid_mailbox_init(&mb, g, NULL), SC_OK);
    const double far_o[3] = {1e300, 0.5, 0.5}, far_d[3] = {-1, 1e-300, 0};
    sc_ray_frame fr;
    assert_true(sc_volume_ray_frame(far_o, far_d, &fr));
    sc_face_interval iv[MAX_IV];
    sc_grid_caster_ray(g, &mb, s.cells, s.faces, &fr, NULL, 0, iv, MAX_IV, NULL, NULL);
    const double o[3] = {-1, 0.5, 0.5}, d[3] = {1, 0, 0};
    assert_true(sc_volume_ray_frame(o, d, &fr));
    assert_true(sc_grid_caster_ray(g, &mb, s.cells, s.faces, &fr, NULL, 0, iv, MAX_IV, NULL, NULL) > 0);
    mb.n_faces = 1;
    assert_int_equal(sc_grid_caster_ray(g, &mb, s.cells, s.faces, &fr, NULL, 0, iv, MAX_IV, NULL, NULL), 0);
    mb.n_faces = g->n_faces;
    sc_grid_mailbox_free(&mb);
    sc_grid_caster_destroy(g);
    sc_volume_faces empty = {0};
    assert_int_equal(sc_grid_caster_build(&empty, NULL, &g, &err), SC_ERR_INVALID);
    /* A NaN control point names its face. */
    s.faces->faces[3].surf.pw[0] = NAN;
    assert_int_equal(sc_grid_caster_build(s.faces, NULL, &g, &err), SC_ERR_INVALID);
    assert_int_equal(err.entity, 3);
    assert_null(g);
    gscene_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parallelepiped_contains_net),
        cmocka_unit_test(test_lists_conservative),
        cmocka_unit_test(test_dda_exact),
        cmocka_unit_test(test_list_matches_brute_force),
        cmocka_unit_test(test_iso_vs_reference),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
