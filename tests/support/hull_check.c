#include "hull_check.h"

#include "volume/hull.h"

void hull_check_faces(const sc_volume_faces *fs, sc_rng *rng, int samples, double tol, int *flat, int *solid)
{
    sc_volume_hull *hulls = NULL;
    sc_error err = {0};
    if (sc_volume_hulls_build(fs, &hulls, &err) != SC_OK)
        fail_msg("hulls: %s", err.message);
    for (int i = 0; i < fs->n_faces; ++i) {
        const sc_volume_hull *h = &hulls[i];
        *flat += h->flat, *solid += !h->flat;
        assert_true(h->n_tris >= 4);
        double lo[3], hi[3], scale2 = 0; /* squared extent of the hull: the rays start 5 extents out */
        for (int c = 0; c < 3; ++c)
            lo[c] = hi[c] = h->pos[c];
        for (int v = 1; v < h->n_verts; ++v)
            for (int c = 0; c < 3; ++c)
                lo[c] = fmin(lo[c], h->pos[3 * v + c]), hi[c] = fmax(hi[c], h->pos[3 * v + c]);
        for (int c = 0; c < 3; ++c)
            scale2 += (hi[c] - lo[c]) * (hi[c] - lo[c]);
        for (int s = 0; s < samples; ++s) {
            double p[3];
            const double u = sc_rng_uniform(rng), v = sc_rng_uniform(rng);
            sc_bezier_surface_eval(&fs->faces[i].surf, u, v, p, NULL, NULL);
            double depth = INFINITY; /* how far inside the hull p is */
            for (int t = 0; t < h->n_tris; ++t) {
                const double *pl = h->planes + 4 * t;
                const double dist = pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2] - pl[3];
                if (dist > tol)
                    fail_msg("face %d: point (%g,%g) is %g outside hull facet %d", i, u, v, dist, t);
                depth = fmin(depth, -dist);
            }
            /* The ray test below needs p inside: a point on the hull's boundary (a face's edge at
             * a hull vertex, a flat part of a net) is only touched by a ray, at whatever rounding
             * puts it. */
            if (!(depth > 1e-7 * sqrt(scale2)))
                continue;
            /* A ray through the face point from five hull extents before it: p is at t = back (t in
             * units of the non-unit direction, as sc_volume_hull_ray takes it). */
            const double dir[3] = {sc_rng_range(rng, -1, 1), sc_rng_range(rng, -1, 1),
                                   sc_rng_range(rng, -1, 1)};
            const double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
            const double back = 5 * sqrt(scale2) / (len > 0 ? len : 1);
            const double o[3] = {p[0] - back * dir[0], p[1] - back * dir[1], p[2] - back * dir[2]};
            double t0, t1, uv0[2], uv1[2];
            if (!sc_volume_hull_ray(h, o, dir, &t0, &t1, uv0, uv1))
                fail_msg("face %d: the ray through face point (%g,%g) misses the hull (%d triangles, %d "
                         "vertices, flat %d)",
                         i, u, v, h->n_tris, h->n_verts, h->flat);
            const double slack = tol / (len > 0 ? len : 1);
            if (!(t0 <= back + slack && t1 >= back - slack))
                fail_msg("face %d: hull interval [%g, %g] misses the face point at t = %g", i, t0, t1, back);
            /* Interpolated over a hull triangle of vertices in [0,1]^2: inside it up to rounding. */
            for (int c = 0; c < 2; ++c)
                if (!(uv0[c] >= -1e-12 && uv0[c] <= 1 + 1e-12 && uv1[c] >= -1e-12 && uv1[c] <= 1 + 1e-12))
                    fail_msg("face %d: initial guesses (%g,%g) / (%g,%g) outside [0,1]^2", i, uv0[0], uv0[1],
                             uv1[0], uv1[1]);
        }
    }
    sc_volume_hulls_free(hulls, fs->n_faces);
}
