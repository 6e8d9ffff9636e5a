/* Interval lists, passes 1-2 of the isosurface ray caster (thesis §4.6.1.2, §4.6.2, §4.7):
 * - the GPU lists of many overlapping convex hulls (boxes, tetrahedra, sphere-like hulls) equal
 *   those of an independent CPU rasteriser (interval_list_ref.c) away from triangle edges,
 *   entry by entry (face, side, depth to 1e-5 relative, guess to 1e-4), sorted by depth;
 * - a deliberately small budget overflows, grows to what was needed, and the re-run produces
 *   exactly the lists of a large budget; the growth limit is an error, not a truncation;
 * - every sort method (bubble, local insertion, merge, automatic) gives the same sorted lists,
 *   including lists longer than the local arrays; a benchmark prints their time ratios;
 * - allocation grid and page size change only the memory overhead (printed as in Fig. 4.8a),
 *   never the lists, and the overhead obeys its bounds;
 * - bad input is reported, not drawn. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/camera.h"
#include "render/volume/interval_list.h"
#include "render/volume/interval_list_ref.h"
#include "render/volume/pass1.h"
#include "render/volume/pass2.h"

#include <epoxy/gl.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define W  160
#define PI 3.14159265358979323846
#define H  120

/* Growable triangle soup of hulls, one face id per hull. */
typedef struct scene {
    float *pos, *uvw;
    uint32_t nv, cap_v;
    uint32_t *idx, *face;
    uint32_t nt, cap_t;
    uint32_t faces;
} scene;

static void push_vertex(scene *s, const double p[3], const double lo[3], const double hi[3])
{
    if (s->nv == s->cap_v) {
        s->cap_v = s->cap_v ? 2 * s->cap_v : 256;
        s->pos = realloc(s->pos, s->cap_v * 3 * sizeof(float));
        s->uvw = realloc(s->uvw, s->cap_v * 3 * sizeof(float));
        assert_non_null(s->pos);
        assert_non_null(s->uvw);
    }
    for (int k = 0; k < 3; ++k) {
        s->pos[3 * s->nv + k] = (float)p[k];
        s->uvw[3 * s->nv + k] = (float)((p[k] - lo[k]) / (hi[k] - lo[k]));
    }
    s->nv++;
}

/* Adds triangle (a, b, c) of a hull with interior point `in`, wound counter-clockwise seen from
 * outside whatever order the generator used. */
static void push_tri(scene *s, uint32_t a, uint32_t b, uint32_t c, const double in[3], uint32_t face)
{
    const float *pa = &s->pos[3 * a], *pb = &s->pos[3 * b], *pc = &s->pos[3 * c];
    double u[3], v[3], n[3], o[3];
    for (int k = 0; k < 3; ++k)
        u[k] = pb[k] - pa[k], v[k] = pc[k] - pa[k], o[k] = pa[k] - in[k];
    n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
    if (n[0] * o[0] + n[1] * o[1] + n[2] * o[2] < 0) {
        uint32_t t = b;
        b = c, c = t;
    }
    if (s->nt == s->cap_t) {
        s->cap_t = s->cap_t ? 2 * s->cap_t : 256;
        s->idx = realloc(s->idx, s->cap_t * 3 * sizeof(uint32_t));
        s->face = realloc(s->face, s->cap_t * sizeof(uint32_t));
        assert_non_null(s->idx);
        assert_non_null(s->face);
    }
    s->idx[3 * s->nt] = a, s->idx[3 * s->nt + 1] = b, s->idx[3 * s->nt + 2] = c;
    s->face[s->nt++] = face;
}

static void rotate(const double r[3][3], const double c[3], const double p[3], double out[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = c[i] + r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2];
}

/* A random rotation from a random unit quaternion. */
static void random_rotation(sc_rng *rng, double r[3][3])
{
    double q[4], n = 0;
    for (int i = 0; i < 4; ++i) {
        q[i] = sc_rng_range(rng, -1, 1);
        n += q[i] * q[i];
    }
    n = sqrt(n);
    double a = q[0] / n, b = q[1] / n, c = q[2] / n, d = q[3] / n;
    double m[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                      {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)},
                      {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d}};
    memcpy(r, m, sizeof m);
}

static void add_box(scene *s, sc_rng *rng, const double c[3], const double half[3])
{
    double r[3][3], lo[3], hi[3];
    random_rotation(rng, r);
    for (int k = 0; k < 3; ++k)
        lo[k] = c[k] - 2 * half[0] - 2 * half[1] - 2 * half[2], hi[k] = -lo[k] + 2 * c[k];
    uint32_t base = s->nv;
    for (int i = 0; i < 8; ++i) {
        double p[3] = {(i & 1 ? 1 : -1) * half[0], (i & 2 ? 1 : -1) * half[1], (i & 4 ? 1 : -1) * half[2]},
               q[3];
        rotate(r, c, p, q);
        push_vertex(s, q, lo, hi);
    }
    static const int quads[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                    {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; ++f) {
        push_tri(s, base + quads[f][0], base + quads[f][1], base + quads[f][2], c, s->faces);
        push_tri(s, base + quads[f][0], base + quads[f][2], base + quads[f][3], c, s->faces);
    }
    s->faces++;
}

static void add_tetra(scene *s, sc_rng *rng, const double c[3], double size)
{
    double lo[3], hi[3], in[3] = {0, 0, 0}, p[4][3];
    for (int k = 0; k < 3; ++k)
        lo[k] = c[k] - 2 * size, hi[k] = c[k] + 2 * size;
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) {
            p[i][k] = c[k] + sc_rng_range(rng, -size, size) + ((i == k) ? size : 0);
            in[k] += p[i][k] / 4;
        }
    uint32_t base = s->nv;
    for (int i = 0; i < 4; ++i)
        push_vertex(s, p[i], lo, hi);
    for (int i = 0; i < 4; ++i)
        push_tri(s, base + (i + 1) % 4, base + (i + 2) % 4, base + (i + 3) % 4, in, s->faces);
    s->faces++;
}

/* Latitude-longitude sphere: quads between rings are planar trapezoids, so it is convex. */
static void add_sphere(scene *s, const double c[3], double radius, int rings, int sectors)
{
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k)
        lo[k] = c[k] - radius, hi[k] = c[k] + radius;
    uint32_t base = s->nv;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            double th = PI * i / rings, ph = 2 * PI * j / sectors;
            double p[3] = {c[0] + radius * sin(th) * cos(ph), c[1] + radius * cos(th),
                           c[2] + radius * sin(th) * sin(ph)};
            push_vertex(s, p, lo, hi);
            if (i == 0 || i == rings)
                break; /* one pole vertex */
        }
        /* Vertex of ring i (1..rings-1), sector j; poles are base and the last. */
#define RV(i, j)                                                                                             \
    ((i) == 0       ? base                                                                                   \
     : (i) == rings ? base + 1 + (uint32_t)((rings - 1) * sectors)                                           \
                    : base + 1 + (uint32_t)(((i)-1) * sectors + ((j) % sectors)))
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            if (i > 0)
                push_tri(s, RV(i, j), RV(i, j + 1), RV(i + 1, j), c, s->faces);
            if (i < rings - 1)
                push_tri(s, RV(i, j + 1), RV(i + 1, j + 1), RV(i + 1, j), c, s->faces);
        }
#undef RV
    s->faces++;
}

static void scene_free(scene *s)
{
    free(s->pos), free(s->uvw), free(s->idx), free(s->face);
    memset(s, 0, sizeof *s);
}

static sc_hull_mesh_desc scene_desc(const scene *s)
{
    return (sc_hull_mesh_desc){s->pos, s->uvw, s->nv, s->idx, s->face, s->nt};
}

/* `count` random hulls of the three kinds in [-1.2, 1.2]^3, overlapping heavily. */
static void random_scene(scene *s, uint64_t seed, int count)
{
    sc_rng rng = {seed};
    for (int i = 0; i < count; ++i) {
        double c[3] = {sc_rng_range(&rng, -1, 1), sc_rng_range(&rng, -0.8, 0.8), sc_rng_range(&rng, -1, 1)};
        int kind = i % 3;
        if (kind == 0) {
            double half[3] = {sc_rng_range(&rng, 0.1, 0.4), sc_rng_range(&rng, 0.1, 0.4),
                              sc_rng_range(&rng, 0.1, 0.4)};
            add_box(s, &rng, c, half);
        } else if (kind == 1) {
            add_tetra(s, &rng, c, sc_rng_range(&rng, 0.2, 0.5));
        } else {
            add_sphere(s, c, sc_rng_range(&rng, 0.15, 0.4), 6 + i % 5, 8 + i % 7);
        }
    }
}

static void matrices(float mv[16], float mvp[16])
{
    sc_camera cam = {.eye = {1.2, 1.5, 5.5},
                     .target = {0, 0, 0},
                     .up = {0, 1, 0},
                     .fov_y_deg = 45,
                     .near_plane = 1,
                     .far_plane = 20,
                     .width = W,
                     .height = H};
    const double origin[3] = {0, 0, 0};
    sc_camera_gl_matrices(&cam, origin, mv, mvp);
}

static const char *const alloc_name[] = {"interleaved", "global"};

typedef struct ctx {
    sc_pass1 *p1;
    sc_pass2 *p2;
} ctx;

static int setup(void **state)
{
    sc_test_gpu_setup(state);
    return 0;
}

static ctx make_passes(void **state)
{
    sc_test_gpu(state);
    ctx c = {0};
    sc_error err = {0};
    if (sc_pass1_create(&c.p1, &err) != SC_OK || sc_pass2_create(&c.p2, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    return c;
}

static void free_passes(ctx *c)
{
    sc_pass1_destroy(c->p1);
    sc_pass2_destroy(c->p2);
}

#define CHECK(call)                                                                                          \
    do {                                                                                                     \
        sc_error err_ = {0};                                                                                 \
        sc_status st_ = (call);                                                                              \
        if (st_ != SC_OK)                                                                                    \
            fail_msg("%s: %s (%s:%d)", #call, err_.message, err_.file ? err_.file : "", err_.line);          \
    } while (0)

/* Builds, sorts and reads the lists of `faces`. */
static void gpu_lists(ctx *c, const sc_hull_mesh *mesh, const uint32_t *faces, uint32_t nf,
                      const sc_ilist_desc *d, sc_ilist_sort method, sc_ilist_host *out, sc_ilist_stats *stats,
                      int *reruns)
{
    float mv[16], mvp[16];
    matrices(mv, mvp);
    sc_ilist *list = NULL;
    sc_error err = {0};
    if (sc_ilist_create(d, &list, &err) != SC_OK ||
        sc_pass1_build(c->p1, mesh, faces, nf, mv, mvp, list, stats, reruns, &err) != SC_OK ||
        sc_pass2_sort(c->p2, list, method, &err) != SC_OK || sc_ilist_read(list, out, &err) != SC_OK)
        fail_msg("%s (%s:%d)", err.message, err.file ? err.file : "", err.line);
    sc_ilist_destroy(list);
}

static int cmp_entry(const void *a, const void *b)
{
    const sc_ilist_entry *x = a, *y = b;
    if (x->depth != y->depth)
        return x->depth < y->depth ? -1 : 1;
    if (x->face != y->face)
        return x->face < y->face ? -1 : 1;
    if (x->back != y->back)
        return (int)x->back - (int)y->back;
    return memcmp(x->uvw, y->uvw, sizeof x->uvw);
}

/* Every list is sorted by depth (non-decreasing, exactly). */
static void assert_sorted(const sc_ilist_host *h)
{
    for (int p = 0; p < h->width * h->height; ++p)
        for (uint32_t k = h->offsets[p] + 1; k < h->offsets[p + 1]; ++k)
            if (h->entries[k].depth < h->entries[k - 1].depth)
                fail_msg("pixel %d: entry %u depth %.9g before %.9g", p, k - h->offsets[p],
                         h->entries[k - 1].depth, h->entries[k].depth);
}

/* Both lists hold the same entries bit for bit (compared as multisets). */
static void assert_same_lists(const sc_ilist_host *a, const sc_ilist_host *b)
{
    assert_int_equal(a->width, b->width);
    assert_int_equal(a->height, b->height);
    assert_int_equal(a->offsets[a->width * a->height], b->offsets[b->width * b->height]);
    for (int p = 0; p < a->width * a->height; ++p) {
        uint32_t n = a->offsets[p + 1] - a->offsets[p];
        assert_int_equal(n, b->offsets[p + 1] - b->offsets[p]);
        sc_ilist_entry *x = &a->entries[a->offsets[p]], *y = &b->entries[b->offsets[p]];
        qsort(x, n, sizeof *x, cmp_entry);
        qsort(y, n, sizeof *y, cmp_entry);
        for (uint32_t k = 0; k < n; ++k)
            if (cmp_entry(&x[k], &y[k]))
                fail_msg("pixel %d entry %u differs: depth %.9g/%.9g face %u/%u", p, k, x[k].depth,
                         y[k].depth, x[k].face, y[k].face);
    }
}

/* GPU against reference away from edges: same length, and every reference entry is matched by a
 * distinct GPU entry of the same face and side, depth within 1e-5 relative, guess within 1e-4.
 * The GPU interpolates in float from float clip coordinates: relative errors of a few 1e-7 in
 * depth; the guess is in [0,1] and interpolated the same way. Returns compared pixel count. */
static int compare_with_reference(const sc_ilist_host *gpu, const sc_ilist_host *ref,
                                  const unsigned char *near_edge, uint64_t seed)
{
    int compared = 0;
    double worst = 0;
    for (int p = 0; p < W * H; ++p) {
        if (near_edge[p])
            continue;
        uint32_t n = ref->offsets[p + 1] - ref->offsets[p];
        if (gpu->offsets[p + 1] - gpu->offsets[p] != n)
            fail_msg("seed %llu pixel (%d,%d): GPU list has %u entries, reference %u",
                     (unsigned long long)seed, p % W, p / W, gpu->offsets[p + 1] - gpu->offsets[p], n);
        const sc_ilist_entry *g = &gpu->entries[gpu->offsets[p]], *r = &ref->entries[ref->offsets[p]];
        bool used[256] = {false};
        assert_true(n <= 256);
        for (uint32_t i = 0; i < n; ++i) {
            bool found = false;
            for (uint32_t j = 0; j < n && !found; ++j) {
                double rel = fabs(g[j].depth - r[i].depth) / fabs(r[i].depth);
                if (used[j] || g[j].face != r[i].face || g[j].back != r[i].back || rel > 1e-5)
                    continue;
                for (int k = 0; k < 3; ++k)
                    sc_assert_near(g[j].uvw[k], r[i].uvw[k], 1e-4);
                used[j] = found = true;
                if (rel > worst)
                    worst = rel;
            }
            if (!found)
                fail_msg("seed %llu pixel (%d,%d): reference entry face %u %s depth %.9g has no GPU match",
                         (unsigned long long)seed, p % W, p / W, r[i].face, r[i].back ? "back" : "front",
                         r[i].depth);
        }
        compared++;
    }
    print_message(
        "compared %d of %d pixels (others within 0.01 px of an edge), max depth error %.2e relative\n",
        compared, W * H, worst);
    return compared;
}

static void test_lists_match_reference(void **state)
{
    ctx c = make_passes(state);
    const uint64_t seed = 20261213;
    scene s = {0};
    random_scene(&s, seed, 45);
    sc_hull_mesh_desc md = scene_desc(&s);
    sc_hull_mesh *mesh = NULL;
    CHECK(sc_hull_mesh_create(&md, &mesh, &err_));
    /* The caller's culling: every face but each fifth, in a shuffled order. */
    uint32_t faces[64], nf = 0;
    for (uint32_t f = s.faces; f-- > 0;)
        if (f % 5 != 2)
            faces[nf++] = f;
    float mv[16], mvp[16];
    matrices(mv, mvp);
    sc_ilist_host ref;
    unsigned char *near_edge = NULL;
    CHECK(sc_ilist_ref_build(&md, faces, nf, mv, mvp, W, H, 0.01, &ref, &near_edge, &err_));
    uint32_t longest = 0;
    for (int p = 0; p < W * H; ++p)
        if (ref.offsets[p + 1] - ref.offsets[p] > longest)
            longest = ref.offsets[p + 1] - ref.offsets[p];
    assert_true(longest >= 8); /* the scene must really overlap */
    for (int a = 0; a < 2; ++a) {
        sc_ilist_host gpu;
        sc_ilist_stats st;
        gpu_lists(&c, mesh, faces, nf, &(sc_ilist_desc){W, H, 8, 8, 4, 0, 0, (sc_ilist_alloc)a},
                  SC_ILIST_SORT_AUTO, &gpu, &st, NULL);
        assert_sorted(&gpu);
        print_message("%s allocation: ", alloc_name[a]);
        int compared = compare_with_reference(&gpu, &ref, near_edge, seed);
        /* The comparison must cover most of the image. */
        assert_true(compared > W * H * 8 / 10);
        print_message("%u fragments, longest list %u, %u pages = %llu entries allocated, overhead %.1f%%, "
                      "%.2f MiB on the GPU\n",
                      (unsigned)st.fragments, longest, st.pages_needed,
                      (unsigned long long)st.allocated_entries, 100 * st.overhead, st.bytes / 1048576.0);
        assert_int_equal(st.fragments, gpu.offsets[W * H]);
        assert_int_equal(st.dropped, 0);
        sc_ilist_host_free(&gpu);
    }
    free(near_edge);
    sc_ilist_host_free(&ref);
    sc_hull_mesh_destroy(mesh);
    scene_free(&s);
    free_passes(&c);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

/* Boxes stacked around the origin: central pixels get lists of about 2 * count entries, longer
 * than the local-array sort holds. */
static void stacked_scene(scene *s, uint64_t seed, int count)
{
    sc_rng rng = {seed};
    for (int i = 0; i < count; ++i) {
        double c[3] = {sc_rng_range(&rng, -0.2, 0.2), sc_rng_range(&rng, -0.2, 0.2),
                       sc_rng_range(&rng, -0.2, 0.2)};
        double half[3] = {sc_rng_range(&rng, 0.5, 0.9), sc_rng_range(&rng, 0.5, 0.9),
                          sc_rng_range(&rng, 0.5, 0.9)};
        add_box(s, &rng, c, half);
    }
}

static uint32_t all_faces(const scene *s, uint32_t *faces)
{
    for (uint32_t f = 0; f < s->faces; ++f)
        faces[f] = f;
    return s->faces;
}

/* A budget of one page overflows; the pass grows it to exactly the pages needed and re-runs once,
 * and the lists equal those built with a budget far too large to overflow. Before growth, the
 * entries that made it plus the dropped count account for every fragment. A growth limit below
 * the need is SC_ERR_BUDGET. */
static void test_overflow_grows_to_identical_lists(void **state)
{
    ctx c = make_passes(state);
    scene s = {0};
    random_scene(&s, 77, 36);
    sc_hull_mesh_desc md = scene_desc(&s);
    sc_hull_mesh *mesh = NULL;
    CHECK(sc_hull_mesh_create(&md, &mesh, &err_));
    uint32_t faces[64], nf = all_faces(&s, faces);
    sc_ilist_host big, small;
    sc_ilist_stats sb, ss;
    int rb = -1, rs = -1;
    gpu_lists(&c, mesh, faces, nf, &(sc_ilist_desc){W, H, 16, 16, 4, 400000, 0}, SC_ILIST_SORT_AUTO, &big,
              &sb, &rb);
    for (int a = 0; a < 2; ++a) {
        gpu_lists(&c, mesh, faces, nf, &(sc_ilist_desc){W, H, 16, 16, 4, 1, 0, (sc_ilist_alloc)a},
                  SC_ILIST_SORT_AUTO, &small, &ss, &rs);
        print_message(
            "%s, budget 1 page: %d re-run(s), grown to %u pages for %llu fragments (large budget: %d "
            "re-runs)\n",
            alloc_name[a], rs, ss.pages_needed, (unsigned long long)ss.fragments, rb);
        assert_int_equal(rb, 0);
        assert_true(rs >= 1);
        if (a == SC_ILIST_ALLOC_INTERLEAVED) {
            assert_int_equal(rs, 1); /* the need is exact */
            assert_int_equal(ss.pages_needed, sb.pages_needed);
        }
        assert_int_equal(ss.dropped, 0);
        assert_int_equal(ss.fragments, sb.fragments);
        assert_same_lists(&small, &big);
        sc_ilist_host_free(&small);
    }

    /* One overflowing pass by hand: what was kept plus what was dropped is everything. */
    float mv[16], mvp[16];
    matrices(mv, mvp);
    sc_ilist *list = NULL;
    sc_ilist_stats st;
    for (int a = 0; a < 2; ++a) {
        CHECK(sc_ilist_create(&(sc_ilist_desc){W, H, 16, 16, 4, 100, 0, (sc_ilist_alloc)a}, &list, &err_));
        sc_ilist_clear(list);
        CHECK(sc_pass1_draw(c.p1, mesh, faces, nf, mv, mvp, list, &err_));
        sc_ilist_host part;
        CHECK(sc_ilist_read(list, &part, &err_));
        bool overflowed = false;
        CHECK(sc_ilist_finish(list, &st, &overflowed, &err_));
        assert_true(overflowed);
        assert_true(st.dropped > 0);
        assert_int_equal(part.offsets[W * H] + st.dropped, sb.fragments);
        assert_true(part.offsets[W * H] <= 100 * 4);
        assert_true(sc_ilist_budget(list) >= st.pages_needed);
        if (a == SC_ILIST_ALLOC_INTERLEAVED)
            assert_int_equal(sc_ilist_budget(list), sb.pages_needed);
        sc_ilist_host_free(&part);
        sc_ilist_destroy(list);
    }

    /* The growth limit is reported, never a truncated list. */
    CHECK(sc_ilist_create(&(sc_ilist_desc){W, H, 16, 16, 4, 1, 50}, &list, &err_));
    sc_error err = {0};
    assert_int_equal(sc_pass1_build(c.p1, mesh, faces, nf, mv, mvp, list, &st, NULL, &err), SC_ERR_BUDGET);
    print_message("limit: %s\n", err.message);
    sc_ilist_destroy(list);

    sc_ilist_host_free(&big);
    sc_hull_mesh_destroy(mesh);
    scene_free(&s);
    free_passes(&c);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

static const char *const method_name[] = {"auto", "bubble", "insertion", "merge"};

/* All sort methods give the same sorted lists, on lists beyond the local-array capacity too (then
 * insertion falls back to merge), and the merge result matches the reference. */
static void test_sort_methods_agree(void **state)
{
    ctx c = make_passes(state);
    scene s = {0};
    stacked_scene(&s, 4242, 24);
    sc_hull_mesh_desc md = scene_desc(&s);
    sc_hull_mesh *mesh = NULL;
    CHECK(sc_hull_mesh_create(&md, &mesh, &err_));
    uint32_t faces[64], nf = all_faces(&s, faces);
    sc_ilist_host h[4];
    sc_ilist_stats st;
    for (int m = 0; m < 4; ++m) {
        gpu_lists(&c, mesh, faces, nf, &(sc_ilist_desc){W, H, 8, 8, 8, 0, 0}, (sc_ilist_sort)m, &h[m], &st,
                  NULL);
        assert_sorted(&h[m]);
    }
    uint32_t longest = 0;
    for (int p = 0; p < W * H; ++p)
        if (h[0].offsets[p + 1] - h[0].offsets[p] > longest)
            longest = h[0].offsets[p + 1] - h[0].offsets[p];
    print_message("longest list %u (local capacity %d)\n", longest, SC_ILIST_LOCAL_CAP);
    assert_true(longest > SC_ILIST_LOCAL_CAP);
    float mv[16], mvp[16];
    matrices(mv, mvp);
    sc_ilist_host ref;
    unsigned char *near_edge = NULL;
    CHECK(sc_ilist_ref_build(&md, faces, nf, mv, mvp, W, H, 0.01, &ref, &near_edge, &err_));
    compare_with_reference(&h[SC_ILIST_SORT_MERGE], &ref, near_edge, 4242);
    for (int m = 0; m < 4; ++m)
        if (m != SC_ILIST_SORT_BUBBLE)
            assert_same_lists(&h[m], &h[SC_ILIST_SORT_BUBBLE]);
    for (int m = 0; m < 4; ++m)
        sc_ilist_host_free(&h[m]);
    sc_ilist_host_free(&ref);
    free(near_edge);
    sc_hull_mesh_destroy(mesh);
    scene_free(&s);
    free_passes(&c);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/* Benchmark-style output, no timing assertion: pass-2 time of each method on short lists (the
 * random scene) and long ones (the stacked boxes), best of three, as ratios to bubble sort.
 * Wall clock around glFinish: llvmpipe's timer queries do not cover its compute threads. */
static void test_sort_benchmark(void **state)
{
    ctx c = make_passes(state);
    float mv[16], mvp[16];
    matrices(mv, mvp);
    for (int kind = 0; kind < 2; ++kind) {
        scene s = {0};
        if (kind == 0)
            random_scene(&s, 99, 45);
        else
            stacked_scene(&s, 99, 24);
        sc_hull_mesh_desc md = scene_desc(&s);
        sc_hull_mesh *mesh = NULL;
        CHECK(sc_hull_mesh_create(&md, &mesh, &err_));
        uint32_t faces[64], nf = all_faces(&s, faces);
        sc_ilist *list = NULL;
        CHECK(sc_ilist_create(&(sc_ilist_desc){W, H, 8, 8, 8, 0, 0}, &list, &err_));
        double best[4];
        sc_ilist_stats st;
        for (int m = 0; m < 4; ++m) {
            best[m] = INFINITY;
            for (int rep = 0; rep < 3; ++rep) {
                CHECK(sc_pass1_build(c.p1, mesh, faces, nf, mv, mvp, list, &st, NULL, &err_));
                glFinish();
                double t0 = now_ms();
                CHECK(sc_pass2_sort(c.p2, list, (sc_ilist_sort)m, &err_));
                glFinish();
                double ms = now_ms() - t0;
                if (ms < best[m])
                    best[m] = ms;
            }
        }
        sc_ilist_host h;
        CHECK(sc_ilist_read(list, &h, &err_));
        uint32_t covered = 0, longest = 0;
        for (int p = 0; p < W * H; ++p) {
            uint32_t n = h.offsets[p + 1] - h.offsets[p];
            covered += n > 0;
            longest = n > longest ? n : longest;
        }
        sc_ilist_host_free(&h);
        print_message("%s lists: %llu fragments, %.1f per covered pixel, longest %u\n",
                      kind ? "long" : "short", (unsigned long long)st.fragments,
                      (double)st.fragments / (covered ? covered : 1), longest);
        for (int m = 0; m < 4; ++m)
            print_message("  %-9s %8.2f ms   bubble/%s = %.2f\n", method_name[m], best[m], method_name[m],
                          best[SC_ILIST_SORT_BUBBLE] / best[m]);
        sc_ilist_destroy(list);
        sc_hull_mesh_destroy(mesh);
        scene_free(&s);
    }
    free_passes(&c);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

/* Fig. 4.8a: memory overhead (allocated / used - 1) over allocation grid and page size. The
 * lists do not depend on either, nor on the allocation method; used <= touched pages * P <
 * used + G * P (each counter leaves at most one partial page); needed >= touched (global: needed =
 * touched + lost); a single counter wastes less than one page besides lost ones. */
static void test_memory_overhead(void **state)
{
    ctx c = make_passes(state);
    scene s = {0};
    random_scene(&s, 2026, 45);
    sc_hull_mesh_desc md = scene_desc(&s);
    sc_hull_mesh *mesh = NULL;
    CHECK(sc_hull_mesh_create(&md, &mesh, &err_));
    uint32_t faces[64], nf = all_faces(&s, faces);
    static const int grids[] = {1, 4, 8, 16, 32, 64}, pages[] = {1, 2, 4, 8, 16};
    sc_ilist_host first = {0};
    print_message("overhead (allocated/used - 1) of %dx%d lists, grid (rows, with pixels per counter) x page "
                  "size (columns):\n",
                  W, H);
    print_message("allocation  grid   px/ctr");
    for (int j = 0; j < 5; ++j)
        print_message("  P=%-5d", pages[j]);
    print_message("\n");
    for (int a = 0; a < 2; ++a)
        for (int i = 0; i < 6; ++i) {
            print_message("%-11s %2dx%-2d %7.1f", alloc_name[a], grids[i], grids[i],
                          (double)(W * H) / (grids[i] * grids[i]));
            for (int j = 0; j < 5; ++j) {
                sc_ilist_host h;
                sc_ilist_stats st;
                int reruns;
                gpu_lists(&c, mesh, faces, nf,
                          &(sc_ilist_desc){W, H, grids[i], grids[i], pages[j], 0, 0, (sc_ilist_alloc)a},
                          SC_ILIST_SORT_AUTO, &h, &st, &reruns);
                uint64_t G = (uint64_t)grids[i] * grids[i], P = (uint64_t)pages[j];
                assert_int_equal(st.fragments, h.offsets[W * H]);
                assert_true(st.allocated_entries >= st.fragments);
                assert_true((uint64_t)st.pages_touched * P >= st.fragments);
                assert_true((uint64_t)st.pages_touched * P < st.fragments + G * P);
                assert_true(st.pages_needed >= st.pages_touched);
                if (a == SC_ILIST_ALLOC_GLOBAL)
                    assert_int_equal(st.pages_needed, st.pages_touched + st.pages_lost);
                if (G == 1) /* one counter wastes less than a page, plus the pages it lost to races */
                    assert_true(st.allocated_entries - st.fragments < P * (1 + (uint64_t)st.pages_lost));
                print_message("  %6.1f%%", 100 * st.overhead);
                if (!first.offsets) {
                    first = h;
                } else {
                    assert_same_lists(&h, &first);
                    sc_ilist_host_free(&h);
                }
            }
            print_message("\n");
        }
    sc_ilist_host_free(&first);
    sc_hull_mesh_destroy(mesh);
    scene_free(&s);
    free_passes(&c);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

/* Malformed meshes, unknown faces and absurd list sizes are errors that name what is wrong. */
static void test_bad_input(void **state)
{
    ctx c = make_passes(state);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, uvw[9] = {0};
    uint32_t idx[3] = {0, 1, 3}, face = 7;
    sc_hull_mesh *mesh = NULL;
    sc_error err = {0};
    assert_int_equal(sc_hull_mesh_create(&(sc_hull_mesh_desc){pos, uvw, 3, idx, &face, 1}, &mesh, &err),
                     SC_ERR_INVALID);
    assert_null(mesh);
    assert_int_equal(err.entity, 0);
    idx[2] = 2;
    float nan_pos[9] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
    assert_int_equal(sc_hull_mesh_create(&(sc_hull_mesh_desc){nan_pos, uvw, 3, idx, &face, 1}, &mesh, &err),
                     SC_ERR_INVALID);
    CHECK(sc_hull_mesh_create(&(sc_hull_mesh_desc){pos, uvw, 3, idx, &face, 1}, &mesh, &err_));
    sc_ilist *list = NULL;
    assert_int_equal(sc_ilist_create(&(sc_ilist_desc){0, H}, &list, &err), SC_ERR_INVALID);
    assert_null(list);
    CHECK(sc_ilist_create(&(sc_ilist_desc){W, H}, &list, &err_));
    float mv[16], mvp[16];
    matrices(mv, mvp);
    uint32_t unknown = 8;
    assert_int_equal(sc_pass1_draw(c.p1, mesh, &unknown, 1, mv, mvp, list, &err), SC_ERR_INVALID);
    assert_int_equal(err.entity, 8);
    assert_int_equal(sc_pass2_sort(c.p2, list, (sc_ilist_sort)9, &err), SC_ERR_INVALID);
    sc_ilist_destroy(list);
    sc_hull_mesh_destroy(mesh);
    free_passes(&c);
    sc_test_gpu_assert_clean(sc_test_gpu(state));
}

static int setup_done(void **state)
{
    return sc_test_gpu_teardown(state);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lists_match_reference),
        cmocka_unit_test(test_overflow_grows_to_identical_lists),
        cmocka_unit_test(test_sort_methods_agree),
        cmocka_unit_test(test_sort_benchmark),
        cmocka_unit_test(test_memory_overhead),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, setup, setup_done);
}
