/* Ray-interval list of one ray: culled hull intersections, sorted (thesis §4.6.1–4.6.2). */
#include "volume/ray_intervals.h"

int sc_volume_ray_intervals(const sc_volume_cells *cells, const sc_volume_faces *faces,
                            const sc_volume_hull *hulls, const sc_ray_frame *fr, const double *iso, int n_iso,
                            sc_face_interval *out, int max_out, int *total)
{
    return sc_volume_ray_intervals_among(cells, faces, hulls, fr, iso, n_iso, NULL, faces->n_faces, out,
                                         max_out, total);
}

int sc_volume_ray_intervals_among(const sc_volume_cells *cells, const sc_volume_faces *faces,
                                  const sc_volume_hull *hulls, const sc_ray_frame *fr, const double *iso,
                                  int n_iso, const int *cand, int n_cand, sc_face_interval *out, int max_out,
                                  int *total)
{
    int n = 0, all = 0;
    for (int k = 0; k < n_cand; ++k) {
        const int f = cand ? cand[k] : k;
        sc_face_interval iv = {.face = f};
        if (!sc_volume_face_visible_any(faces, cells, f, iso, n_iso) ||
            !sc_volume_hull_ray(&hulls[f], fr->o, fr->d, &iv.t0, &iv.t1, iv.uv0, iv.uv1) || iv.t1 < 0)
            continue;
        ++all;
        n = sc_face_interval_insert(out, n, max_out, &iv);
    }
    if (total)
        *total = all;
    return n;
}
