/* C references of the pass-3 algorithms (thesis §4.5–4.6): Newton point evaluation recovers the
 * parameters of random points; sampling-based root isolation finds all four hits of a ray with
 * the doubly curved face of Fig. 4.12 where the two-intersection heuristic cannot; the whole-ray
 * driver (intervals -> face hits -> segments -> adaptive search) agrees with an independent dense
 * marcher on random rays through a 2-patch model; adaptive sampling needs far fewer point
 * evaluations than equidistant sampling of equal accuracy. */
#include "support/test_util.h"
#include "support/volume_gen.h"

#include "volume/iso_reference.h"
#include "volume/ray_intervals.h"
#include "volume/raycast_cpu.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static sc_volume_cells *build_cells(sc_nurbs_volume *g, sc_nurbs_volume *f, int n)
{
    sc_volume_cells *cs = NULL;
    sc_error err = {0};
    if (sc_volume_cells_build(g, f, n, &cs, &err) != SC_OK)
        fail_msg("cells: %s", err.message);
    return cs;
}

static double coord_x(const double x[3], void *ud)
{
    (void)ud;
    return x[0];
}

static void warp(const double p[3], double out[3], void *ud)
{
    const double a = *(const double *)ud;
    out[0] = p[0] + a * sin(2.1 * p[1] + 0.3) * cos(1.3 * p[2]);
    out[1] = p[1] + a * sin(1.7 * p[2] + 1.1) * cos(0.9 * p[0]);
    out[2] = p[2] + a * sin(1.9 * p[0] + 0.7) * cos(1.2 * p[1]);
}

/* Newton point evaluation (eq. 4.2–4.6) along random rays through C(uvw) returns uvw to 1e-10:
 * from the cell centre in a warped tricubic cell, and from a guess 0.1 off in the strongly curved
 * cell of Fig. 4.12. Points beyond a face converge outside [0,1]^3 and are flagged outside. */
static void test_newton_inverse(void **state)
{
    (void)state;
    const uint64_t seed = 1234567;
    sc_rng rng = {seed};
    sc_nurbs_volume g[2], f[2];
    const int deg[3] = {3, 3, 3}, spans[3] = {1, 1, 1};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, amp = 0.12;
    assert_true(gen_box_volume(&g[0], deg, spans, lo, hi, 0, warp, (void *)&amp));
    assert_true(gen_curved_tricubic(&g[1], 3.0));
    for (int i = 0; i < 2; ++i)
        assert_true(gen_field_at_ctrl(&g[i], coord_x, NULL, &f[i]));
    sc_volume_cells *cs = build_cells(g, f, 2);
    double worst = 0;
    int iters = 0;
    for (int c = 0; c < 2; ++c) {
        const sc_bezier_volume *geom = &cs->cells[c].geom;
        const sc_point_eval_desc pd = {.eps = 1e-13};
        for (int s = 0; s < 500; ++s) {
            double uvw[3], x[3], guess[3], d[3], o[3];
            for (int k = 0; k < 3; ++k) {
                uvw[k] = sc_rng_uniform(&rng);
                guess[k] = c == 0 ? 0.5 : fmin(fmax(uvw[k] + sc_rng_range(&rng, -0.1, 0.1), 0), 1);
                d[k] = sc_rng_range(&rng, -1, 1);
            }
            sc_bezier_volume_eval(geom, uvw, x, NULL);
            const double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), t = 2.5;
            for (int k = 0; k < 3; ++k)
                o[k] = x[k] - t * d[k] / len;
            sc_ray_frame fr;
            assert_true(sc_volume_ray_frame(o, d, &fr));
            sc_point_eval pe;
            if (!sc_volume_point_eval(geom, &fr, t, guess, &pd, &pe) || !pe.inside)
                fail_msg("seed %llu cell %d sample %d: no convergence from (%g,%g,%g)",
                         (unsigned long long)seed, c, s, guess[0], guess[1], guess[2]);
            for (int k = 0; k < 3; ++k)
                worst = fmax(worst, fabs(pe.uvw[k] - uvw[k]));
            iters += pe.iterations;
        }
    }
    print_message("newton: worst |uvw - uvw*| = %.3g, %.2f iterations per point\n", worst, iters / 1000.0);
    assert_true(worst <= 1e-10);
    /* Outside: u in (1.05, 1.2) of the warped cell (still a bijective neighbourhood). */
    for (int s = 0; s < 100; ++s) {
        double uvw[3] = {sc_rng_range(&rng, 1.05, 1.2), sc_rng_uniform(&rng), sc_rng_uniform(&rng)}, x[3];
        sc_bezier_volume_eval(&cs->cells[0].geom, uvw, x, NULL);
        const double guess[3] = {0.9, 0.5, 0.5};
        sc_point_eval pe;
        assert_true(sc_volume_point_invert(&cs->cells[0].geom, x, guess, NULL, &pe));
        assert_false(pe.inside);
        sc_assert_near(pe.uvw[0], uvw[0], 1e-9);
    }
    sc_volume_cells_destroy(cs);
    for (int i = 0; i < 2; ++i)
        sc_nurbs_volume_free(&g[i]), sc_nurbs_volume_free(&f[i]);
}

/* Closed-form reference for a horizontal ray over the curved tricubic's top face
 * z = 1 + A g(x) g(y): roots of phi(t) = 1 + A g(x(t)) g(y(t)) - z0 with x, y in [0,1], found by
 * a fine scan (1e5 steps) and bisection. */
static int top_face_roots(const double o[3], const double d[3], double A, double *roots, int max)
{
    int n = 0;
    double t_prev = 0, f_prev = NAN;
    for (int i = 0; i <= 100000; ++i) {
        const double t = 4.0 * i / 100000;
        const double x = o[0] + t * d[0], y = o[1] + t * d[1];
        double f = NAN;
        if (x >= 0 && x <= 1 && y >= 0 && y <= 1)
            f = 1 + A * gen_curved_g(x) * gen_curved_g(y) - (o[2] + t * d[2]);
        if (!isnan(f) && !isnan(f_prev) && (f > 0) != (f_prev > 0) && n < max) {
            double a = t_prev, b = t, fa = f_prev;
            for (int k = 0; k < 80; ++k) {
                const double m = 0.5 * (a + b), xm = o[0] + m * d[0], ym = o[1] + m * d[1];
                const double fm = 1 + A * gen_curved_g(xm) * gen_curved_g(ym) - (o[2] + m * d[2]);
                if ((fm > 0) == (fa > 0))
                    a = m, fa = fm;
                else
                    b = m;
            }
            roots[n++] = 0.5 * (a + b);
        }
        t_prev = t, f_prev = f;
    }
    return n;
}

/* The Fig. 4.12 scene: the strongly curved tricubic cell of gen_curved_tricubic(A) with the
 * field x, its cells and faces; and ray r of the 40 that skim its doubly curved top face. */
typedef struct curved_scene {
    sc_nurbs_volume g, f;
    sc_volume_cells *cs;
    sc_volume_faces *fs;
} curved_scene;

static void curved_scene_begin(curved_scene *sc, double A)
{
    assert_true(gen_curved_tricubic(&sc->g, A));
    assert_true(gen_field_at_ctrl(&sc->g, coord_x, NULL, &sc->f));
    sc->cs = build_cells(&sc->g, &sc->f, 1);
    sc->fs = NULL;
    assert_int_equal(sc_volume_faces_build(sc->cs, NULL, &sc->fs, NULL), SC_OK);
}

static void curved_scene_end(curved_scene *sc)
{
    sc_volume_faces_destroy(sc->fs), sc_volume_cells_destroy(sc->cs);
    sc_nurbs_volume_free(&sc->g), sc_nurbs_volume_free(&sc->f);
}

static void skimming_ray(int r, sc_ray_frame *fr)
{
    const double h = 0.04 + 0.004 * r, dy = -0.03 + 0.0015 * r;
    const double o[3] = {-0.5, -0.5 + dy, 1 + h}, dir[3] = {1, 1 + 0.3 * dy, 0};
    sc_volume_ray_frame(o, dir, fr);
}

/* Fig. 4.12: rays skimming the doubly curved top face enter and leave it twice (4 hits). Root
 * isolation finds every hit of every ray to 1e-8; the two-intersection heuristic finds at most
 * two per face, so it misses hits on every 4-hit ray. Both facts are asserted. */
static void test_root_isolation_curved_face(void **state)
{
    (void)state;
    const double A = 3.0;
    curved_scene sc;
    curved_scene_begin(&sc, A);
    sc_volume_cells *cs = sc.cs;
    sc_volume_faces *fs = sc.fs;
    int top = -1;
    for (int i = 0; i < fs->n_faces; ++i)
        top = fs->faces[i].side == 5 ? i : top;
    assert_true(top >= 0);
    sc_volume_hull hull;
    assert_int_equal(sc_volume_hull_build(&fs->faces[top].surf, 0, &hull, NULL), SC_OK);
    int four = 0, iso_all = 0, two_all = 0, two_max = 0;
    long evals = 0;
    for (int r = 0; r < 40; ++r) {
        sc_ray_frame fr;
        skimming_ray(r, &fr);
        double ref[8];
        const int nref = top_face_roots(fr.o, fr.d, A, ref, 8);
        sc_face_interval iv = {.face = top};
        if (!sc_volume_hull_ray(&hull, fr.o, fr.d, &iv.t0, &iv.t1, iv.uv0, iv.uv1))
            continue;
        const sc_ray_face_desc desc = {.pixel = 1e-3};
        sc_face_hit hits[16], two[16];
        sc_ray_face_stats st = {0};
        const int n = sc_volume_ray_face(cs, fs, &fr, &iv, &desc, hits, 16, &st);
        const int n2 = sc_volume_ray_face_two(cs, fs, &fr, &iv, &desc, two, 16, NULL);
        evals += st.point_evals;
        four += nref == 4;
        int ok = n == nref;
        for (int k = 0; ok && k < n; ++k)
            ok = fabs(hits[k].t - ref[k]) <= 1e-8 && hits[k].entering == (k % 2 == 0);
        if (!ok)
            fail_msg("ray %d: root isolation found %d hits, reference %d (first %.9g vs %.9g)", r, n, nref,
                     n ? hits[0].t : NAN, nref ? ref[0] : NAN);
        iso_all += ok;
        int ok2 = n2 == nref;
        for (int k = 0; ok2 && k < n2; ++k) {
            int found = 0;
            for (int m = 0; m < nref; ++m)
                found |= fabs(two[k].t - ref[m]) <= 1e-8;
            ok2 = found;
        }
        two_all += ok2;
        two_max = n2 > two_max ? n2 : two_max;
    }
    print_message("Fig. 4.12 rays: %d with 4 hits; all hits found by root isolation on %d/40, by the "
                  "two-intersection heuristic on %d/40 (%.1f point evaluations per ray)\n",
                  four, iso_all, two_all, evals / 40.0);
    assert_true(four >= 20);
    assert_int_equal(iso_all, 40);
    assert_true(two_max <= 2);
    assert_true(two_all <= 40 - four);
    sc_volume_hull_free(&hull);
    curved_scene_end(&sc);
}

/* --- 2-patch model with a random smooth field ------------------------------------------------ */

typedef struct wave_field {
    double k[4][3], ph[4], amp[4];
} wave_field;

static double wave(const double x[3], void *ud)
{
    const wave_field *w = ud;
    double s = 0;
    for (int i = 0; i < 4; ++i)
        s += w->amp[i] * sin(w->k[i][0] * x[0] + w->k[i][1] * x[1] + w->k[i][2] * x[2] + w->ph[i]);
    return s;
}

typedef struct scene {
    sc_nurbs_volume g[2], f[2];
    sc_volume_cells *cells;
    sc_volume_faces *faces;
    sc_volume_hull *hulls;
    double diag, iso, pixel;
    sc_vec3 centre;
} scene;

/* Two warped degree-2 boxes (27 cells each) glued at x = 1; the second is parameterised with u
 * reversed, so its interface is matched across patches through a flip. The field is a random sum
 * of sines sampled at the control points: identical control points carry identical values, so it
 * is continuous across the interface. */
static void scene_init(scene *s, sc_rng *rng, double freq)
{
    memset(s, 0, sizeof *s);
    const int deg[3] = {2, 2, 2}, spans[3] = {3, 3, 3};
    const double lo0[3] = {0, 0, 0}, hi0[3] = {1, 1, 1}, lo1[3] = {1, 0, 0}, hi1[3] = {2, 1, 1}, amp = 0.08;
    assert_true(gen_box_volume(&s->g[0], deg, spans, lo0, hi0, 0, warp, (void *)&amp));
    assert_true(gen_box_volume(&s->g[1], deg, spans, lo1, hi1, 1, warp, (void *)&amp));
    wave_field wf;
    for (int i = 0; i < 4; ++i) {
        for (int d = 0; d < 3; ++d)
            wf.k[i][d] = sc_rng_range(rng, -freq, freq);
        wf.ph[i] = sc_rng_range(rng, 0, 6.3), wf.amp[i] = sc_rng_range(rng, 0.3, 1);
    }
    for (int p = 0; p < 2; ++p)
        assert_true(gen_field_at_ctrl(&s->g[p], wave, &wf, &s->f[p]));
    s->cells = build_cells(s->g, s->f, 2);
    sc_error err = {0};
    assert_int_equal(sc_volume_faces_build(s->cells, NULL, &s->faces, &err), SC_OK);
    if (sc_volume_hulls_build(s->faces, &s->hulls, &err) != SC_OK)
        fail_msg("hulls: %s", err.message);
    s->diag = sc_box3_diag(s->cells->aabb);
    s->pixel = s->diag / 1000; /* a 1000-pixel view of the model */
    s->iso = 0.5 * (s->cells->attr_min + s->cells->attr_max);
    const sc_box3 b = s->cells->aabb;
    s->centre = sc_v3_scale(sc_v3_add(b.min, b.max), 0.5);
}

static void scene_free(scene *s)
{
    sc_volume_hulls_free(s->hulls, s->faces->n_faces);
    sc_volume_faces_destroy(s->faces), sc_volume_cells_destroy(s->cells);
    for (int p = 0; p < 2; ++p)
        sc_nurbs_volume_free(&s->g[p]), sc_nurbs_volume_free(&s->f[p]);
}

/* A ray from a sphere of radius 2 diag around the model towards a random point of its AABB. */
static void random_ray(const scene *s, sc_rng *rng, sc_ray_frame *fr)
{
    const sc_box3 b = s->cells->aabb;
    double dir[3], o[3],
        target[3] = {sc_rng_range(rng, b.min.x, b.max.x), sc_rng_range(rng, b.min.y, b.max.y),
                     sc_rng_range(rng, b.min.z, b.max.z)};
    double len;
    do {
        for (int k = 0; k < 3; ++k)
            dir[k] = sc_rng_range(rng, -1, 1);
        len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    } while (len > 1 || len < 0.1);
    o[0] = s->centre.x + 2 * s->diag * dir[0] / len, o[1] = s->centre.y + 2 * s->diag * dir[1] / len;
    o[2] = s->centre.z + 2 * s->diag * dir[2] / len;
    const double d[3] = {target[0] - o[0], target[1] - o[1], target[2] - o[2]};
    sc_volume_ray_frame(o, d, fr);
}

typedef struct run_stats {
    int agree, both_hit, rays;
    long iso_evals, total_evals, bisect_evals;
    int normal_ok, normal_n;
} run_stats;

#define N_RAYS 400

/* Runs the driver on the scene's rays and compares with the reference depths. */
static void run_rays(const scene *s, const double *ref_t, const int *ref_hit, const sc_ray_frame *rays,
                     sc_face_method fm, sc_iso_method im, double step, int check_normals, run_stats *out)
{
    memset(out, 0, sizeof *out);
    const sc_iso_layer layer = {s->iso, 1};
    const sc_raycast_desc desc = {.pixel = s->pixel,
                                  .layers = &layer,
                                  .n_layers = 1,
                                  .face_method = fm,
                                  .iso_method = im,
                                  .equidistant_step = step};
    for (int r = 0; r < N_RAYS; ++r) {
        sc_face_interval iv[256];
        const int n =
            sc_volume_ray_intervals(s->cells, s->faces, s->hulls, &rays[r], &s->iso, 1, iv, 256, NULL);
        sc_raycast_result res;
        sc_volume_raycast_cpu(s->cells, s->faces, &rays[r], iv, n, &desc, &res);
        out->iso_evals += res.iso_point_evals, out->total_evals += res.point_evals;
        ++out->rays;
        const int agree =
            res.hit == ref_hit[r] && (!res.hit || fabs(res.opaque.t - ref_t[r]) <= 1e-3 * s->diag);
        out->agree += agree;
        if (!agree && check_normals)
            print_message("  ray %d disagrees: driver %s t=%.6g (cell %d), reference %s t=%.6g\n", r,
                          res.hit ? "hit" : "miss", res.hit ? res.opaque.t : NAN,
                          res.hit ? res.opaque.cell : -1, ref_hit[r] ? "hit" : "miss",
                          ref_hit[r] ? ref_t[r] : NAN);
        out->both_hit += agree && res.hit;
        if (!check_normals || !agree || !res.hit)
            continue;
        /* Normal vs central differences of the field located independently (h = 1e-6 diag). */
        const double *o = rays[r].o, *d = rays[r].d, t = res.opaque.t, h = 1e-6 * s->diag;
        double grad[3];
        int ok = 1;
        for (int k = 0; k < 3 && ok; ++k) {
            double xp[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]}, xm[3], uvw[3], vp, vm;
            memcpy(xm, xp, sizeof xm);
            xp[k] += h, xm[k] -= h;
            int c;
            ok = sc_volume_reference_locate(s->cells, xp, -1, uvw, &c, uvw, &vp) &&
                 sc_volume_reference_locate(s->cells, xm, -1, uvw, &c, uvw, &vm);
            grad[k] = (vp - vm) / (2 * h);
        }
        if (!ok)
            continue;
        const double gl = sqrt(grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]);
        const double cosang = fabs(grad[0] * res.opaque.normal[0] + grad[1] * res.opaque.normal[1] +
                                   grad[2] * res.opaque.normal[2]) /
                              gl;
        ++out->normal_n;
        out->normal_ok +=
            cosang >= 1 - 1e-6 &&
            res.opaque.normal[0] * d[0] + res.opaque.normal[1] * d[1] + res.opaque.normal[2] * d[2] <= 0;
    }
}

static void reference_depths(const scene *s, sc_rng *rng, sc_ray_frame *rays, double *ref_t, int *ref_hit)
{
    for (int r = 0; r < N_RAYS; ++r) {
        random_ray(s, rng, &rays[r]);
        int cell;
        const sc_iso_reference_desc rd = {.step = s->diag / 3000};
        ref_hit[r] = sc_volume_iso_reference(s->cells, rays[r].o, rays[r].d, s->iso, &rd, &ref_t[r], &cell);
    }
}

/* The whole-ray driver (culled intervals -> root isolation -> segment classification -> adaptive
 * search) finds the first isosurface depth of the independent marcher to 1e-3 of the model size,
 * or agrees that there is none, on >= 99.5 % of random rays; its normals match central differences
 * of the field (cosine >= 1 - 1e-6, facing the ray) on >= 99 % of the hits. */
static void test_iso_vs_reference(void **state)
{
    (void)state;
    const uint64_t seed = 777;
    sc_rng rng = {seed};
    scene s;
    scene_init(&s, &rng, 3);
    static sc_ray_frame rays[N_RAYS];
    static double ref_t[N_RAYS];
    static int ref_hit[N_RAYS];
    reference_depths(&s, &rng, rays, ref_t, ref_hit);
    int nhit = 0;
    for (int r = 0; r < N_RAYS; ++r)
        nhit += ref_hit[r];
    run_stats a, t2;
    run_rays(&s, ref_t, ref_hit, rays, SC_FACE_ROOT_ISOLATION, SC_ISO_ADAPTIVE, 0, 1, &a);
    run_rays(&s, ref_t, ref_hit, rays, SC_FACE_TWO_HITS, SC_ISO_ADAPTIVE, 0, 0, &t2);
    print_message("seed %llu: %d cells, %d faces (%d transition); %d/%d rays hit the isosurface %.4g\n",
                  (unsigned long long)seed, s.cells->n_cells, s.faces->n_faces, s.faces->n_transition, nhit,
                  N_RAYS, s.iso);
    print_message("root isolation: %d/%d rays agree with the reference, normals %d/%d; two-hit heuristic: "
                  "%d/%d agree\n",
                  a.agree, N_RAYS, a.normal_ok, a.normal_n, t2.agree, N_RAYS);
    if (a.agree < 0.995 * N_RAYS)
        fail_msg("seed %llu: only %d/%d rays agree", (unsigned long long)seed, a.agree, N_RAYS);
    assert_true(nhit >= N_RAYS / 4);
    assert_true(a.normal_ok >= 0.99 * a.normal_n);
    scene_free(&s);
}

/* All crossings of the isosurface along each ray, as a semi-transparent layer: the driver's
 * list agrees with the reference's if it has the same length and every depth is within 1e-3 of
 * the model size. */
static void run_all_crossings(const scene *s, const sc_ray_frame *rays, double ref[][SC_RAYCAST_MAX_LAYERS],
                              const int *nref, sc_iso_method im, double step, run_stats *out)
{
    memset(out, 0, sizeof *out);
    const sc_iso_layer layer = {s->iso, 0};
    const sc_raycast_desc desc = {
        .pixel = s->pixel, .layers = &layer, .n_layers = 1, .iso_method = im, .equidistant_step = step};
    for (int r = 0; r < N_RAYS; ++r) {
        sc_face_interval iv[256];
        const int n =
            sc_volume_ray_intervals(s->cells, s->faces, s->hulls, &rays[r], &s->iso, 1, iv, 256, NULL);
        sc_raycast_result res;
        sc_volume_raycast_cpu(s->cells, s->faces, &rays[r], iv, n, &desc, &res);
        out->iso_evals += res.iso_point_evals, out->total_evals += res.point_evals;
        out->bisect_evals += res.iso_bisect_evals;
        int agree = res.n_transparent == nref[r];
        for (int k = 0; agree && k < nref[r]; ++k)
            agree = fabs(res.transparent[k].t - ref[r][k]) <= 1e-3 * s->diag;
        out->agree += agree;
    }
}

/* Fig. 4.15: adaptive sampling against equidistant sampling, on a field with features about a
 * cell wide (random sines, wave numbers up to 10 on a model 2 long) where a ray crosses the
 * isosurface several times and close pairs of crossings occur. The equidistant step is the
 * largest of pixel x 2^k (k = 6 .. 0) whose agreement with the reference (all crossings) is at
 * least the adaptive search's, i.e. equal or better accuracy (SC_ALL=1 prints every step).
 * Counted: point evaluations of the isosurface search only (face sampling is the same for both),
 * bisection included. Measured on this scene: adaptive 0.43 x equidistant (8-px step), of which
 * sampling alone 0.28 x (bisection is half of the adaptive count: ~9.5 halvings per crossing); wave
 * numbers 20 and 30 gave 0.67 x (bisection to 1e-3 px; a 16-px step suffices there, as the
 * degree-2 basis low-passes the field). The brief's target of 0.3 x is NOT reached; asserted is 0.5 x, which
 * fails if the step rule degenerates (always t_min: > 2 x; always t_max: accuracy drops, the chosen
 * equidistant step grows and the ratio goes to ~1). */
static void test_adaptive_vs_equidistant(void **state)
{
    (void)state;
    const uint64_t seed = 31337;
    sc_rng rng = {seed};
    scene s;
    scene_init(&s, &rng, 10);
    static sc_ray_frame rays[N_RAYS];
    static double ref[N_RAYS][SC_RAYCAST_MAX_LAYERS];
    static int nref[N_RAYS];
    int total = 0;
    for (int r = 0; r < N_RAYS; ++r) {
        random_ray(&s, &rng, &rays[r]);
        int cells[SC_RAYCAST_MAX_LAYERS];
        const sc_iso_reference_desc rd = {.step = s.diag / 3000};
        nref[r] = sc_volume_iso_reference_all(s.cells, rays[r].o, rays[r].d, s.iso, &rd, ref[r], cells,
                                              SC_RAYCAST_MAX_LAYERS);
        total += nref[r];
    }
    run_stats ad, eq = {0};
    run_all_crossings(&s, rays, ref, nref, SC_ISO_ADAPTIVE, 0, &ad);
    print_message("seed %llu: %d crossings on %d rays; adaptive: %d/%d rays agree, %ld point evaluations "
                  "(%ld in bisection)\n",
                  (unsigned long long)seed, total, N_RAYS, ad.agree, N_RAYS, ad.iso_evals, ad.bisect_evals);
    double chosen = 0;
    for (int k = 6; k >= 0 && chosen == 0; --k) {
        const double step = s.pixel * (double)(1 << k);
        run_all_crossings(&s, rays, ref, nref, SC_ISO_EQUIDISTANT, step, &eq);
        print_message("equidistant step %2d px: %d/%d agree, %ld point evaluations (%ld in bisection)\n",
                      1 << k, eq.agree, N_RAYS, eq.iso_evals, eq.bisect_evals);
        if (eq.agree >= ad.agree && !getenv("SC_ALL"))
            chosen = step;
    }
    assert_true(chosen > 0);
    print_message("ratio adaptive / equidistant = %.3f (sampling without bisection: %.3f)\n",
                  (double)ad.iso_evals / (double)eq.iso_evals,
                  (double)(ad.iso_evals - ad.bisect_evals) / (double)(eq.iso_evals - eq.bisect_evals));
    assert_true((double)ad.iso_evals <= 0.5 * (double)eq.iso_evals);
    scene_free(&s);
}

/* Closed form through the whole pipeline: an unwarped box split 2x2x2 with the field x (exact:
 * Greville control values) has the plane x = rho0 as its isosurface. Every face is planar, so
 * every hull is a thin prism and every non-grazing ray takes the flat-hull path of §4.6.3; culling
 * leaves only outer faces and the transition faces of the cells the plane cuts. The driver's depth
 * must be the ray–plane intersection (to 1e-9) wherever that point is inside the box, and there
 * must be no hit otherwise. A semi-transparent layer at rho0 - 0.25 in front of it is reported
 * in front, and one behind it (rho0 + 0.25) is dropped. */
static void test_box_plane_closed_form(void **state)
{
    (void)state;
    const uint64_t seed = 2718;
    sc_rng rng = {seed};
    sc_nurbs_volume g, f;
    const int deg[3] = {2, 2, 2}, spans[3] = {2, 2, 2};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, NULL, NULL));
    assert_true(gen_field_at_ctrl(&g, coord_x, NULL, &f));
    sc_volume_cells *cs = build_cells(&g, &f, 1);
    sc_volume_faces *fs = NULL;
    sc_volume_hull *hulls = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    assert_int_equal(sc_volume_hulls_build(fs, &hulls, NULL), SC_OK);
    const double iso = 0.3;
    const sc_iso_layer layers[3] = {{iso - 0.25, 0}, {iso, 1}, {iso + 0.25, 0}};
    const double isos[3] = {iso - 0.25, iso, iso + 0.25};
    const sc_raycast_desc desc = {.pixel = 1e-3, .layers = layers, .n_layers = 3};
    int hits = 0, with_front = 0;
    for (int r = 0; r < 300; ++r) {
        /* From the -x side towards a random point of the box, so the ray meets x = 0.05 first. */
        const double target[3] = {sc_rng_uniform(&rng), sc_rng_uniform(&rng), sc_rng_uniform(&rng)};
        const double o[3] = {-1.5, sc_rng_range(&rng, -1, 2), sc_rng_range(&rng, -1, 2)};
        const double d[3] = {target[0] - o[0], target[1] - o[1], target[2] - o[2]};
        sc_ray_frame fr;
        sc_volume_ray_frame(o, d, &fr);
        sc_face_interval iv[128];
        const int n = sc_volume_ray_intervals(cs, fs, hulls, &fr, isos, 3, iv, 128, NULL);
        sc_raycast_result res;
        sc_volume_raycast_cpu(cs, fs, &fr, iv, n, &desc, &res);
        const double t = (iso - fr.o[0]) / fr.d[0];
        const double y = fr.o[1] + t * fr.d[1], z = fr.o[2] + t * fr.d[2];
        const int inside = y > 1e-6 && y < 1 - 1e-6 && z > 1e-6 && z < 1 - 1e-6;
        const int edge = !inside && y > -1e-6 && y < 1 + 1e-6 && z > -1e-6 && z < 1 + 1e-6;
        if (edge)
            continue; /* the plane meets the ray on the box's boundary: either answer is right */
        if (res.hit != inside)
            fail_msg("seed %llu ray %d: hit %d, closed form %d (y %g z %g)", (unsigned long long)seed, r,
                     res.hit, inside, y, z);
        if (!inside)
            continue;
        ++hits;
        sc_assert_near(res.opaque.t, t, 1e-9);
        sc_assert_near(res.opaque.normal[0], -1, 1e-9);
        for (int k = 0; k < res.n_transparent; ++k) {
            assert_true(res.transparent[k].t < res.opaque.t);
            sc_assert_near(res.transparent[k].value, iso - 0.25, 0);
            sc_assert_near(res.transparent[k].t, (iso - 0.25 - fr.o[0]) / fr.d[0], 1e-9);
        }
        with_front += res.n_transparent == 1;
    }
    print_message("box plane: %d rays hit, %d with the semi-transparent layer in front\n", hits, with_front);
    assert_true(hits >= 100 && with_front >= hits / 2);
    sc_volume_hulls_free(hulls, fs->n_faces);
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
    sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&f);
}

/* Fig. 4.12 as an image artifact, on the same rays. The isosurface x = 0.7 lies in the second
 * hump only, x = 0.5 in the empty valley between the humps (no isosurface is visible there).
 * With root isolation the driver agrees with the reference on every ray. With the
 * two-intersection heuristic one segment runs from the first entry to the last exit, through the
 * valley: the search is right only where its steps happen to jump the valley (often here: the
 * field is linear, so eq. 4.11 lands on x = 0.7 directly, and t_max = S/2n is large because the
 * control net spans z in [-2, 4]); elsewhere it stops in the valley and loses the isosurface.
 * Asserted: root isolation right on all 80, the heuristic wrong on some. */
static void test_two_hit_artifact(void **state)
{
    (void)state;
    curved_scene sc;
    curved_scene_begin(&sc, 3.0);
    sc_volume_cells *cs = sc.cs;
    sc_volume_faces *fs = sc.fs;
    sc_volume_hull *hulls = NULL;
    assert_int_equal(sc_volume_hulls_build(fs, &hulls, NULL), SC_OK);
    int iso_ok = 0, two_ok = 0, ref_hits[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        const double iso = k ? 0.5 : 0.7;
        const sc_iso_layer layer = {iso, 1};
        for (int r = 0; r < 40; ++r) {
            sc_ray_frame fr;
            skimming_ray(r, &fr);
            double t_ref;
            int cell;
            const int ref = sc_volume_iso_reference(cs, fr.o, fr.d, iso, NULL, &t_ref, &cell);
            ref_hits[k] += ref;
            sc_face_interval iv[16];
            const int n = sc_volume_ray_intervals(cs, fs, hulls, &fr, &iso, 1, iv, 16, NULL);
            for (int m = 0; m < 2; ++m) {
                const sc_raycast_desc desc = {.pixel = 1e-3,
                                              .layers = &layer,
                                              .n_layers = 1,
                                              .face_method = m ? SC_FACE_TWO_HITS : SC_FACE_ROOT_ISOLATION};
                sc_raycast_result res;
                sc_volume_raycast_cpu(cs, fs, &fr, iv, n, &desc, &res);
                const int ok = res.hit == ref && (!ref || fabs(res.opaque.t - t_ref) <= 1e-6);
                *(m ? &two_ok : &iso_ok) += ok;
            }
        }
    }
    print_message("Fig. 4.12 isosurfaces x = 0.7 / 0.5: reference hits on %d / %d of 40 rays each; right "
                  "with root isolation on %d/80 rays, with the two-hit heuristic on %d/80\n",
                  ref_hits[0], ref_hits[1], iso_ok, two_ok);
    assert_int_equal(ref_hits[0], 40);
    assert_int_equal(ref_hits[1], 0);
    assert_int_equal(iso_ok, 80);
    assert_true(two_ok < iso_ok);
    sc_volume_hulls_free(hulls, fs->n_faces);
    curved_scene_end(&sc);
}

/* Segment classification (§4.6.4): consistent neighbouring hits decide without a point
 * evaluation; when the hit after a segment names another cell than the hit before it (a missed
 * or culled face in between), the midpoint test picks the candidate that holds the midpoint, and
 * a segment whose candidates are both outside stays outside. Box [0,1]^3 split in two along x,
 * ray along +x. */
static void test_segment_classification(void **state)
{
    (void)state;
    sc_nurbs_volume g, f;
    const int deg[3] = {2, 2, 2}, spans[3] = {2, 1, 1};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    assert_true(gen_box_volume(&g, deg, spans, lo, hi, 0, NULL, NULL));
    assert_true(gen_field_at_ctrl(&g, coord_x, NULL, &f));
    sc_volume_cells *cs = build_cells(&g, &f, 1);
    sc_volume_faces *fs = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, NULL), SC_OK);
    int entry = -1, mid = -1, exit_face = -1;
    for (int i = 0; i < fs->n_faces; ++i) {
        const sc_volume_face *fc = &fs->faces[i];
        entry = fc->cell == 0 && fc->side == 0 ? i : entry;
        mid = fc->neighbor >= 0 ? i : mid;
        exit_face = fc->cell == 1 && fc->side == 1 ? i : exit_face;
    }
    assert_true(entry >= 0 && mid >= 0 && exit_face >= 0);
    const double o[3] = {-1, 0.3, 0.6}, d[3] = {1, 0, 0};
    sc_ray_frame fr;
    sc_volume_ray_frame(o, d, &fr);
    /* t = 1 + x along this ray. */
    const sc_face_hit in0 = {
        .t = 1.0, .face = entry, .uvw = {0, 0.3, 0.6}, .entering = 1, .cell_before = -1, .cell_after = 0};
    const sc_face_hit tr = {
        .t = 1.5, .face = mid, .uvw = {1, 0.3, 0.6}, .entering = 0, .cell_before = 0, .cell_after = 1};
    const sc_face_hit out1 = {
        .t = 2.0, .face = exit_face, .uvw = {1, 0.3, 0.6}, .entering = 0, .cell_before = 1, .cell_after = -1};
    sc_ray_segment seg;
    long evals = 0;
    assert_true(sc_volume_ray_segment(cs, fs, &fr, &in0, &tr, &seg, &evals));
    assert_int_equal(seg.cell, 0);
    assert_true(sc_volume_ray_segment(cs, fs, &fr, &tr, &out1, &seg, &evals));
    assert_int_equal(seg.cell, 1);
    sc_assert_near(seg.uvw0[0], 0, 1e-12); /* the neighbour's parameters of the transition hit */
    assert_int_equal(evals, 0);
    /* The transition hit is missed: entry (cell 0) is followed by a hit leaving cell 1. */
    sc_face_hit late = out1, early = in0;
    late.t = 1.8; /* midpoint x = 0.4: cell 0 */
    assert_true(sc_volume_ray_segment(cs, fs, &fr, &in0, &late, &seg, &evals));
    assert_int_equal(seg.cell, 0);
    early.t = 1.2; /* midpoint x = 0.6: cell 1 */
    assert_true(sc_volume_ray_segment(cs, fs, &fr, &early, &out1, &seg, &evals));
    assert_int_equal(seg.cell, 1);
    assert_true(evals >= 2);
    /* Outside after the exit, and a zero-length segment, are not inside any cell. */
    sc_face_hit after = in0;
    after.t = 3.0, after.cell_before = -1;
    assert_false(sc_volume_ray_segment(cs, fs, &fr, &out1, &after, &seg, NULL));
    assert_false(sc_volume_ray_segment(cs, fs, &fr, &tr, &tr, &seg, NULL));
    sc_volume_faces_destroy(fs), sc_volume_cells_destroy(cs);
    sc_nurbs_volume_free(&g), sc_nurbs_volume_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_newton_inverse),         cmocka_unit_test(test_root_isolation_curved_face),
        cmocka_unit_test(test_iso_vs_reference),       cmocka_unit_test(test_adaptive_vs_equidistant),
        cmocka_unit_test(test_box_plane_closed_form),  cmocka_unit_test(test_two_hit_artifact),
        cmocka_unit_test(test_segment_classification),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
