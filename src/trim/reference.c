#include "trim/reference.h"

#include "core/alloc.h"
#include "core/error.h"
#include "trim/bernstein.h"

#include <math.h>
#include <stdlib.h>

/* Subdivision stops at this fraction of the domain size: far below the 1e-6 band the tests
 * exclude around the curves, far above double round-off. */
#define REF_TINY      1e-12
#define REF_MAX_DEPTH 56

sc_status sc_trim_reference_build(const sc_face *face, sc_trim_reference *ref, sc_error *err)
{
    ref->n_pieces = 0;
    ref->pieces = NULL;
    size_t cap = 0;
    sc_box2 box = sc_box2_empty();
    for (int l = 0; l < face->n_loops; ++l) {
        for (int ci = 0; ci < face->loops[l].n_curves; ++ci) {
            sc_bezier_curve *bz = NULL;
            int nb = 0;
            sc_status st = sc_nurbs_curve_to_bezier(&face->loops[l].curves[ci], &bz, &nb);
            if (st == SC_OK && sc_grow((void **)&ref->pieces, &cap, (size_t)(ref->n_pieces + nb),
                                       sizeof(sc_bezier_curve)) != 0)
                st = SC_ERR_NOMEM;
            if (st != SC_OK) {
                for (int i = 0; i < nb; ++i)
                    sc_bezier_curve_free(&bz[i]);
                free(bz);
                sc_trim_reference_free(ref);
                return sc_error_set(err, st, NULL, 0, face->entity, "reference: loop %d curve %d failed", l,
                                    ci);
            }
            for (int i = 0; i < nb; ++i) {
                for (int k = 0; k <= bz[i].degree; ++k) {
                    const double *q = bz[i].pw + 3 * k;
                    sc_box2_add(&box, sc_v2(q[0] / q[2], q[1] / q[2]));
                }
                ref->pieces[ref->n_pieces++] = bz[i];
            }
            free(bz);
        }
    }
    ref->size = sc_box2_is_empty(box) ? 1.0 : fmax(sc_v2_len(sc_v2_sub(box.max, box.min)), 1e-300);
    return SC_OK;
}

void sc_trim_reference_free(sc_trim_reference *ref)
{
    for (int i = 0; i < ref->n_pieces; ++i)
        sc_bezier_curve_free(&ref->pieces[i]);
    free(ref->pieces);
    ref->pieces = NULL;
    ref->n_pieces = 0;
}

static sc_box2 hull_box(const double *pw, int degree)
{
    sc_box2 b = sc_box2_empty();
    for (int k = 0; k <= degree; ++k)
        sc_box2_add(&b, sc_v2(pw[3 * k] / pw[3 * k + 2], pw[3 * k + 1] / pw[3 * k + 2]));
    return b;
}

static sc_vec2 ctrl(const double *pw, int k)
{
    return sc_v2(pw[3 * k] / pw[3 * k + 2], pw[3 * k + 1] / pw[3 * k + 2]);
}

static int crossings(const double *pw, int degree, sc_vec2 p, double tiny, int depth)
{
    sc_box2 b = hull_box(pw, degree);
    sc_vec2 a = ctrl(pw, 0), e = ctrl(pw, degree);
    int ends_differ = (a.y <= p.y) != (e.y <= p.y);
    if (b.max.y < p.y || b.min.y > p.y || b.max.x <= p.x)
        return 0;
    if (b.min.x > p.x)
        return ends_differ;
    if ((b.max.x - b.min.x < tiny && b.max.y - b.min.y < tiny) || depth >= REF_MAX_DEPTH) {
        if (!ends_differ)
            return 0;
        double u = a.x + (p.y - a.y) / (e.y - a.y) * (e.x - a.x);
        return u > p.x;
    }
    double left[3 * (SC_MAX_DEGREE + 1)], right[3 * (SC_MAX_DEGREE + 1)];
    sc_bernstein_split(pw, degree, 3, 0.5, left, right);
    return crossings(left, degree, p, tiny, depth + 1) + crossings(right, degree, p, tiny, depth + 1);
}

int sc_trim_reference_classify(const sc_trim_reference *ref, sc_vec2 p)
{
    int n = 0;
    for (int i = 0; i < ref->n_pieces; ++i)
        n += crossings(ref->pieces[i].pw, ref->pieces[i].degree, p, REF_TINY * ref->size, 0);
    return n & 1;
}

static double box_distance(sc_box2 b, sc_vec2 p)
{
    double dx = fmax(fmax(b.min.x - p.x, p.x - b.max.x), 0);
    double dy = fmax(fmax(b.min.y - p.y, p.y - b.max.y), 0);
    return hypot(dx, dy);
}

static void nearest(const double *pw, int degree, sc_vec2 p, double tiny, int depth, double *best)
{
    sc_box2 b = hull_box(pw, degree);
    if (box_distance(b, p) >= *best)
        return;
    *best =
        fmin(*best, fmin(sc_v2_len(sc_v2_sub(ctrl(pw, 0), p)), sc_v2_len(sc_v2_sub(ctrl(pw, degree), p))));
    /* A piece smaller than 1e-4 of the best distance bounds it to 1e-4 relative: enough to
     * tell a 1e-6 band, and it keeps the number of live pieces per level small (an absolute
     * stop would keep ~sqrt(distance/size) pieces alive). */
    double ext = fmax(b.max.x - b.min.x, b.max.y - b.min.y);
    if (ext < fmax(tiny, 1e-4 * *best) || depth >= REF_MAX_DEPTH)
        return;
    double left[3 * (SC_MAX_DEGREE + 1)], right[3 * (SC_MAX_DEGREE + 1)];
    sc_bernstein_split(pw, degree, 3, 0.5, left, right);
    nearest(left, degree, p, tiny, depth + 1, best);
    nearest(right, degree, p, tiny, depth + 1, best);
}

double sc_trim_reference_distance(const sc_trim_reference *ref, sc_vec2 p)
{
    double best = INFINITY;
    /* End points first give a finite bound, so that most pieces are pruned by their box. */
    for (int i = 0; i < ref->n_pieces; ++i) {
        const sc_bezier_curve *c = &ref->pieces[i];
        best = fmin(best, fmin(sc_v2_len(sc_v2_sub(ctrl(c->pw, 0), p)),
                               sc_v2_len(sc_v2_sub(ctrl(c->pw, c->degree), p))));
    }
    for (int i = 0; i < ref->n_pieces; ++i)
        nearest(ref->pieces[i].pw, ref->pieces[i].degree, p, 1e-10 * ref->size, 0, &best);
    return best;
}
