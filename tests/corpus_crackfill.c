/* Crack-fill leftovers on corpus models whose faces share edges (issue #12 §2): after the 2.5D
 * crack detection and 3x3 fill (thesis §3.6.3) no pixel inside a silhouette is background, i.e.
 * no background pixel has all 8 neighbours covered. The same count without the fill is printed
 * and must be positive over the set, so the check sees the cracks it is about. 256², coverage AA
 * (trim-edge pixels of both faces at a shared edge go to the A-buffer, which is what leaves the
 * G-buffer holes the fill must close).
 * See-through pixels are found on the G-buffer (a face's pixel pair with another face or the
 * background between) but counted as the user sees them: only where the composited image also
 * shows it, i.e. the pixel's colour lies more than SEE_THROUGH_STEP outside the range of its two
 * neighbours' colours in some channel. With coverage AA a G-buffer hole at a trim edge is often
 * covered by the A-buffer's partial fragments of both faces, so it looks like the face around it;
 * the G-buffer count is printed beside. */
#include "support/surface_scene.h"
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/crackfill.h"
#include "splinecast/sc_model.h"

#include <math.h>

#include <stdio.h>
#include <string.h>

enum { SIZE = 256 };
/* 8-bit sRGB steps: along one face, the middle of three pixels is never this far outside its two
 * neighbours' range (the shading varies smoothly); a see-through pixel showing the background or
 * a face behind is mostly 15-190 outside it (hammer.iges and BIGES.igs without the fill). */
enum { SEE_THROUGH_STEP = 12 };

static const char *const k_models[] = {"hammer.iges", "BIGES.igs", "CTS17806-38038.igs", "PRO20359-L1.igs",
                                       "OCC8842_cylinder_CATIA.igs"};

/* Background pixels whose 8 neighbours are all covered. */
static int enclosed_holes(const sc_test_scene *s)
{
    int holes = 0;
    for (int y = 1; y + 1 < s->height; ++y)
        for (int x = 1; x + 1 < s->width; ++x) {
            if (s->face[y * s->width + x] >= 0)
                continue;
            int covered = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    covered += (dx || dy) && s->face[(y + dy) * s->width + x + dx] >= 0;
            holes += covered == 8;
        }
    return holes;
}

/* Pixels that see through one face to something behind: both neighbours of the horizontal or
 * the vertical pair belong to one face at similar depths, and the pixel shows another face more
 * than SC_CRACKFILL_DEFAULT_GAP farther, or the background (the streaks of light pixels along
 * face junctions of BIGES.igs at 512², where the face behind is only 1.2 % farther). The fill
 * must remove at least 80 % of them. */
/* How far (8-bit steps, the largest channel) pixel i's colour lies outside the range of a's and b's. */
static int outside(const sc_test_scene *s, int i, int a, int b)
{
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
        const int v = s->rgba[4 * i + c], va = s->rgba[4 * a + c], vb = s->rgba[4 * b + c];
        const int lo = va < vb ? va : vb, hi = va < vb ? vb : va;
        const int d = v < lo ? lo - v : v > hi ? v - hi : 0;
        worst = d > worst ? d : worst;
    }
    return worst;
}

/* G-buffer see-through pixels; *visible gets those the composited image shows. */
static int see_through(const sc_test_scene *s, int *visible)
{
    static const int pairs[2][2] = {{1, 0}, {0, 1}};
    int n = 0;
    for (int y = 1; y + 1 < s->height; ++y)
        for (int x = 1; x + 1 < s->width; ++x) {
            const int i = y * s->width + x;
            for (int k = 0; k < 2; ++k) {
                const int a = i - pairs[k][1] * s->width - pairs[k][0],
                          b = i + pairs[k][1] * s->width + pairs[k][0];
                if (s->face[a] < 0 || s->face[a] != s->face[b] || s->face[i] == s->face[a])
                    continue;
                double dmax = fmax(s->depth[a], s->depth[b]);
                if (fabs(s->depth[a] - s->depth[b]) > SC_CRACKFILL_DEFAULT_SIMILAR * dmax)
                    continue;
                if (s->face[i] < 0 || s->depth[i] > (1 + SC_CRACKFILL_DEFAULT_GAP) * dmax) {
                    ++n;
                    *visible += outside(s, i, a, b) > SEE_THROUGH_STEP;
                    break;
                }
            }
        }
    return n;
}

static void test_no_holes_after_crack_fill(void **state)
{
    const char *dir = sc_test_data_dir();
    if (!dir)
        sc_test_skip_no_data();
    sc_gpu_context *gpu = sc_test_gpu(state);
    int without_total = 0, with_total = 0, models = 0, through_without = 0, through_with = 0;
    int seen_without = 0, seen_with = 0;
    for (size_t k = 0; k < sizeof k_models / sizeof k_models[0]; ++k) {
        char path[1024];
        snprintf(path, sizeof path, "%s/iges/%s", dir, k_models[k]);
        sc_error err = {0};
        sc_model *m = NULL;
        if (sc_model_load(path, NULL, &m, &err) != SC_OK) {
            print_message("%s: not loaded (%s), skipped\n", k_models[k], err.message);
            sc_model_destroy(m);
            continue;
        }
        sc_camera cam = sc_test_scene_camera(m, "iso", SIZE, SIZE, 1);
        int holes[2], through[2], seen[2] = {0, 0};
        for (int fill = 0; fill < 2; ++fill) {
            sc_test_scene s;
            if (sc_test_scene_render_frame(gpu, m, &(sc_surface_renderer_desc){.aa = SC_AA_COVERAGE},
                                           &(sc_frame_desc){.crack_fill = fill}, &cam, &s, &err) != SC_OK)
                fail_msg("%s: %s", k_models[k], err.message);
            holes[fill] = enclosed_holes(&s);
            through[fill] = see_through(&s, &seen[fill]);
            sc_test_scene_free(&s);
        }
        print_message("%-28s enclosed background pixels: %4d without crack fill, %d with; see-through "
                      "pixels in the image %4d, %d (in the G-buffer %d, %d)\n",
                      k_models[k], holes[0], holes[1], seen[0], seen[1], through[0], through[1]);
        without_total += holes[0], with_total += holes[1], ++models;
        through_without += through[0], through_with += through[1];
        seen_without += seen[0], seen_with += seen[1];
        sc_model_destroy(m);
    }
    if (models == 0)
        sc_test_skip_no_data();
    assert_true(without_total > 0);
    assert_int_equal(with_total, 0);
    assert_true(seen_without > 0);
    assert_int_equal(seen_with, 0);
    /* in the G-buffer not 0: where sub-pixel fillets meet (hammer.iges) a crack's chosen source
     * can still be a crack after the second round (3 of 23 left), but the A-buffer's partial
     * fragments cover those in the image */
    assert_true(through_with * 5 <= through_without);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_holes_after_crack_fill),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
