#include "trim/curveset.h"

#include "core/alloc.h"
#include "core/error.h"

#include <stdlib.h>
#include <string.h>

sc_box2 sc_trim_curve_set_box(const sc_trim_segment *segs, const int *idx, int n)
{
    sc_box2 b = sc_box2_empty();
    for (int i = 0; i < n; ++i) {
        sc_box2_add(&b, segs[idx[i]].box.min);
        sc_box2_add(&b, segs[idx[i]].box.max);
    }
    return b;
}

sc_status sc_trim_curve_sets_append(sc_trim_curve_sets *sets, const sc_trim_curve_set *proto,
                                    const sc_trim_segment *segs, const int *idx, int n, sc_error *err)
{
    size_t cap = (size_t)sets->cap;
    if (sc_grow((void **)&sets->sets, &cap, (size_t)sets->n + 1, sizeof(sc_trim_curve_set)) != 0)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "curve sets: out of memory");
    sets->cap = (int)cap;
    sc_trim_curve_set *s = &sets->sets[sets->n];
    *s = *proto;
    s->seg = sc_calloc((size_t)n, sizeof(int));
    if (!s->seg)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "curve sets: out of memory");
    memcpy(s->seg, idx, (size_t)n * sizeof(int));
    s->n = n;
    s->box = sc_trim_curve_set_box(segs, idx, n);
    ++sets->n;
    return SC_OK;
}

void sc_trim_curve_sets_free(sc_trim_curve_sets *sets)
{
    for (int i = 0; i < sets->n; ++i)
        free(sets->sets[i].seg);
    free(sets->sets);
    sets->sets = NULL;
    sets->n = sets->cap = 0;
}

static int same_run(const sc_trim_segment *a, const sc_trim_segment *b, double tol)
{
    return a->loop == b->loop && a->dir_u == b->dir_u && a->dir_v == b->dir_v &&
           fabs(a->p1.x - b->p0.x) <= tol && fabs(a->p1.y - b->p0.y) <= tol;
}

/* Emits the run ring[start .. start+len) (cyclic) as one set, reordered to increasing v
 * (increasing u for horizontal runs). */
static sc_status emit_run(sc_trim_curve_sets *sets, const sc_trim_segment *segs, const int *ring, int m,
                          int start, int len, int *tmp, sc_error *err)
{
    const sc_trim_segment *s0 = &segs[ring[start]];
    int reverse = s0->dir_v != 0 ? s0->dir_v < 0 : s0->dir_u < 0;
    for (int i = 0; i < len; ++i)
        tmp[reverse ? len - 1 - i : i] = ring[(start + i) % m];
    sc_trim_curve_set proto = {.loop = s0->loop, .dir_u = s0->dir_u, .dir_v = s0->dir_v};
    proto.du = s0->dir_v != 0 ? s0->dir_u * s0->dir_v : s0->dir_u;
    return sc_trim_curve_sets_append(sets, &proto, segs, tmp, len, err);
}

sc_status sc_trim_curve_sets_build(const sc_trim_segment *segs, int n_segs, double connect_tol,
                                   sc_trim_curve_sets *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    int *ring = sc_calloc((size_t)n_segs + 1, sizeof(int)), *tmp = sc_calloc((size_t)n_segs + 1, sizeof(int));
    sc_status st = SC_OK;
    if (!ring || !tmp)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "curve sets: out of memory");
    for (int first = 0; st == SC_OK && first < n_segs;) {
        /* One loop's segments are consecutive in `segs` (segment.h keeps loop order). */
        int end = first;
        while (end < n_segs && segs[end].loop == segs[first].loop)
            ++end;
        int m = 0;
        for (int i = first; i < end; ++i)
            if (segs[i].dir_u != 0 || segs[i].dir_v != 0)
                ring[m++] = i;
        first = end;
        if (m == 0)
            continue;
        /* Start at a run boundary so that a run crossing the loop's first segment (wrap-around)
         * is emitted once, whole. */
        int start = -1;
        for (int i = 0; i < m && start < 0; ++i)
            if (!same_run(&segs[ring[(i + m - 1) % m]], &segs[ring[i]], connect_tol))
                start = i;
        if (start < 0) {
            st = emit_run(out, segs, ring, m, 0, m, tmp, err);
            continue;
        }
        for (int done = 0; st == SC_OK && done < m;) {
            int len = 1;
            while (done + len < m &&
                   same_run(&segs[ring[(start + len - 1) % m]], &segs[ring[(start + len) % m]], connect_tol))
                ++len;
            st = emit_run(out, segs, ring, m, start, len, tmp, err);
            start = (start + len) % m;
            done += len;
        }
    }
    free(ring);
    free(tmp);
    if (st != SC_OK)
        sc_trim_curve_sets_free(out);
    return st;
}
