/* Screen tiles of face hulls (render/volume/hull_tiles.h), the CPU stand-in for pass 1's
 * rasterisation in bench iso: for every pixel of the beam sample's views, the interval list
 * built from the pixel's tile equals the one built from every face (brute force), face by face
 * and in the same order — for an outside view and for an eye inside the model, where hulls
 * straddle the eye plane. Tiles of 1, 8 and 64 pixels. */
#include "support/test_util.h"

#include "io/gismo_xml.h"
#include "render/volume/hull_tiles.h"
#include "volume/ray_intervals.h"

#include <stdlib.h>

static void check_view(const sc_volume_cells *cs, const sc_volume_faces *fs, const sc_volume_hull *hulls,
                       const sc_camera *cam, double iso, int tile, long *compared)
{
    sc_hull_tiles t;
    sc_error err = {0};
    if (sc_hull_tiles_build(cs, fs, hulls, cam, &iso, 1, tile, &t, &err) != SC_OK)
        fail_msg("tiles: %s", err.message);
    for (int py = 0; py < cam->height; ++py)
        for (int px = 0; px < cam->width; ++px) {
            sc_vec3 o, d;
            sc_camera_ray(cam, px + 0.5, py + 0.5, &o, &d);
            const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
            sc_ray_frame fr;
            sc_volume_ray_frame(oo, dd, &fr);
            sc_face_interval all[256], tiled[256];
            int n_cand;
            const int *cand = sc_hull_tiles_at(&t, px + 0.5, py + 0.5, &n_cand);
            const int na = sc_volume_ray_intervals(cs, fs, hulls, &fr, &iso, 1, all, 256, NULL);
            const int nt =
                sc_volume_ray_intervals_among(cs, fs, hulls, &fr, &iso, 1, cand, n_cand, tiled, 256, NULL);
            if (na != nt)
                fail_msg("tile %d, pixel (%d,%d): %d intervals from all faces, %d from the tile", tile, px,
                         py, na, nt);
            for (int k = 0; k < na; ++k)
                if (all[k].face != tiled[k].face || all[k].t0 != tiled[k].t0)
                    fail_msg("tile %d, pixel (%d,%d): interval %d differs", tile, px, py, k);
            *compared += na;
        }
    sc_hull_tiles_free(&t);
}

static void test_tiles_match_brute_force(void **state)
{
    (void)state;
    sc_volume_model *m = NULL;
    sc_error err = {0};
    if (sc_gismo_xml_read("samples/beam_stress.xml", &m, &err) != SC_OK)
        fail_msg("beam: %s", err.message);
    sc_volume_cells *cs = NULL;
    assert_int_equal(sc_volume_cells_from_model(m, "von_mises", 0, &cs, &err), SC_OK);
    sc_volume_model_destroy(m);
    sc_volume_faces *fs = NULL;
    sc_volume_hull *hulls = NULL;
    assert_int_equal(sc_volume_faces_build(cs, NULL, &fs, &err), SC_OK);
    assert_int_equal(sc_volume_hulls_build(fs, &hulls, &err), SC_OK);
    const double iso = 0.5 * (cs->attr_min + cs->attr_max), diag = sc_box3_diag(cs->aabb);
    const sc_vec3 centre = sc_v3_scale(sc_v3_add(cs->aabb.min, cs->aabb.max), 0.5);
    sc_camera out, in;
    assert_int_equal(sc_camera_view("iso", centre, 0.5 * diag, 48, 40, &out, &err), SC_OK);
    sc_camera_fit(&out, centre, 0.5 * diag);
    in = out;
    in.eye = sc_v3_add(centre, sc_v3_scale(sc_v3_sub(out.eye, centre), 0.05)); /* inside the beam */
    long compared = 0;
    const int tiles[3] = {1, 8, 64};
    for (int k = 0; k < 3; ++k) {
        check_view(cs, fs, hulls, &out, iso, tiles[k], &compared);
        check_view(cs, fs, hulls, &in, iso, tiles[k], &compared);
    }
    print_message("%ld intervals identical from tiles and from all faces\n", compared);
    assert_true(compared > 1000);
    sc_volume_hulls_free(hulls, fs->n_faces);
    sc_volume_faces_destroy(fs);
    sc_volume_cells_destroy(cs);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_tiles_match_brute_force)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
