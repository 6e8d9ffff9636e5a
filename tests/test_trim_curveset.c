/* Curve sets (thesis §3.5.1) and their optimisation (§3.5.2, eq. 3.1–3.2), on random faces:
 *  - every non-degenerate segment is in exactly one set; a set's segments share loop and
 *    directions, are stored in increasing v (increasing u for horizontal sets), are connected
 *    end to start in that order, and its box is the union of theirs;
 *  - runs are maximal: two sets of one loop that meet end to start with equal directions would
 *    have been one run (this catches a wrong wrap-around at the loop start);
 *  - the optimisation keeps all invariants (curve splits included: the pieces still tile the
 *    curve), never raises the total cost, and splits on faces with big overlapping sets;
 *  - the heap pops keys in non-increasing order. */
#include "support/test_util.h"
#include "support/trim_faces.h"

#include "trim/curveset.h"
#include "trim/curveset_optimize.h"
#include "trim/heap.h"

#include <stdlib.h>
#include <string.h>

static void check_sets(const sc_trim_segment *segs, int n, const sc_trim_curve_sets *sets, int maximal,
                       uint64_t seed)
{
    int *owner = calloc((size_t)n, sizeof(int));
    for (int i = 0; i < n; ++i)
        owner[i] = -1;
    for (int k = 0; k < sets->n; ++k) {
        const sc_trim_curve_set *s = &sets->sets[k];
        assert_true(s->n >= 1);
        sc_box2 box = sc_box2_empty();
        for (int j = 0; j < s->n; ++j) {
            const sc_trim_segment *g = &segs[s->seg[j]];
            if (owner[s->seg[j]] != -1)
                fail_msg("seed %llu: segment %d in sets %d and %d", (unsigned long long)seed, s->seg[j],
                         owner[s->seg[j]], k);
            owner[s->seg[j]] = k;
            assert_int_equal(g->loop, s->loop);
            assert_int_equal(g->dir_u, s->dir_u);
            assert_int_equal(g->dir_v, s->dir_v);
            sc_box2_add(&box, g->box.min), sc_box2_add(&box, g->box.max);
            if (j > 0) {
                /* In set order: the previous segment's upper (or right) end is this one's lower
                 * (left) end, exactly. */
                const sc_trim_segment *h = &segs[s->seg[j - 1]];
                int fwd = s->dir_v != 0 ? s->dir_v > 0 : s->dir_u > 0;
                sc_vec2 prev_end = fwd ? h->p1 : h->p0, this_start = fwd ? g->p0 : g->p1;
                sc_assert_near(prev_end.x, this_start.x, 1e-9);
                sc_assert_near(prev_end.y, this_start.y, 1e-9);
                double key_prev = s->dir_v != 0 ? h->box.max.y : h->box.max.x;
                double key = s->dir_v != 0 ? g->box.min.y : g->box.min.x;
                assert_true(key_prev <= key + 1e-12);
            }
        }
        assert_true(box.min.x == s->box.min.x && box.max.x == s->box.max.x && box.min.y == s->box.min.y &&
                    box.max.y == s->box.max.y);
    }
    for (int i = 0; i < n; ++i) {
        int degenerate = segs[i].dir_u == 0 && segs[i].dir_v == 0;
        if (degenerate != (owner[i] == -1))
            fail_msg("seed %llu: segment %d (dir %d,%d) owner %d", (unsigned long long)seed, i, segs[i].dir_u,
                     segs[i].dir_v, owner[i]);
    }
    if (maximal) {
        /* Loop end of set a followed by loop start of set b, same key -> not maximal. */
        for (int a = 0; a < sets->n; ++a)
            for (int b = 0; b < sets->n; ++b) {
                const sc_trim_curve_set *sa = &sets->sets[a], *sb = &sets->sets[b];
                if (a == b || sa->loop != sb->loop || sa->dir_u != sb->dir_u || sa->dir_v != sb->dir_v)
                    continue;
                int fa = sa->dir_v != 0 ? sa->dir_v > 0 : sa->dir_u > 0;
                const sc_trim_segment *last = &segs[sa->seg[fa ? sa->n - 1 : 0]];
                const sc_trim_segment *first = &segs[sb->seg[fa ? 0 : sb->n - 1]];
                if (fabs(last->p1.x - first->p0.x) <= 1e-12 && fabs(last->p1.y - first->p0.y) <= 1e-12)
                    fail_msg("seed %llu: sets %d and %d of loop %d continue each other",
                             (unsigned long long)seed, a, b, sa->loop);
            }
    }
    free(owner);
}

static void test_sets_and_optimisation(void **state)
{
    (void)state;
    const uint64_t seed = 4242;
    sc_rng rng = {seed};
    int before = 0, after = 0, curve_splits = 0;
    for (int trial = 0; trial < 30; ++trial) {
        sc_face f = {0};
        f.entity = -1;
        sc_test_star_loop(&rng, sc_v2(0.5, 0.5), 0.45, 3 + trial % 9, trial & 1, &f);
        for (int h = 0; h < 1 + trial % 5; ++h)
            sc_test_star_loop(&rng, sc_v2(sc_rng_range(&rng, 0.3, 0.7), sc_rng_range(&rng, 0.3, 0.7)), 0.08,
                              3 + h, h & 1, &f);
        if (trial % 3 == 0)
            sc_test_circle_loop(sc_v2(0.5, 0.5), 0.1, trial % 2, 1, &f);
        sc_trim_segment *segs = NULL;
        int n = 0;
        assert_int_equal(sc_trim_segments_build(&f, &segs, &n, NULL), SC_OK);
        sc_trim_curve_sets sets;
        assert_int_equal(sc_trim_curve_sets_build(segs, n, 1e-9, &sets, NULL), SC_OK);
        check_sets(segs, n, &sets, 1, seed);
        size_t cap = (size_t)n;
        sc_trim_optimize_stats st;
        const sc_box2 dom = {{0, 0}, {1, 1}};
        assert_int_equal(sc_trim_curve_sets_optimize(&segs, &n, &cap, &sets, dom, &st, NULL), SC_OK);
        check_sets(segs, n, &sets, 0, seed);
        assert_true(st.cost_after <= st.cost_before + 1e-12);
        assert_int_equal(st.sets_after, sets.n);
        before += st.sets_before, after += st.sets_after, curve_splits += st.curve_splits;
        sc_trim_curve_sets_free(&sets);
        sc_trim_segments_free(segs, n);
        sc_face_free(&f);
    }
    print_message("30 faces: %d curve sets before optimisation, %d after (%d splits inside a curve)\n",
                  before, after, curve_splits);
    assert_true(after > before); /* overlapping outer sets do get split */
}

static void test_heap_order(void **state)
{
    (void)state;
    sc_rng rng = {9};
    sc_heap h = {0};
    for (int i = 0; i < 1000; ++i)
        assert_int_equal(sc_heap_push(&h, (sc_heap_entry){sc_rng_uniform(&rng), i, 0}), SC_OK);
    sc_heap_entry e;
    double last = INFINITY;
    int n = 0;
    while (sc_heap_pop(&h, &e)) {
        assert_true(e.key <= last);
        last = e.key;
        ++n;
    }
    assert_int_equal(n, 1000);
    sc_heap_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sets_and_optimisation),
        cmocka_unit_test(test_heap_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
