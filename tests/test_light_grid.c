/* The light-culling grid (thesis §5.5.3, Figs. 5.7–5.8; src/render/light/) on llvmpipe:
 *  - conservative, for every rasterisation mode the driver has: on random sets of point and spot
 *    lights (some crossing the near plane or the viewport's edge, 100 of them: 4 layers), points
 *    sampled inside each light's volume (the ball of its range; the spot's cone sector) are
 *    projected with the camera's matrices — an oracle independent of the proxies' tangent-plane
 *    bounds — and the tile of every visible sample must hold the light's bit, in the GPU grid and
 *    in the C reference (sc_light_grid_reference); perspective and orthographic cameras;
 *  - GPU against C: the full-screen fallback equals the reference bit for bit; a rasterised mode
 *    holds every tile of the reference shrunk by a thousandth of a tile and none outside the
 *    reference grown by its dilation;
 *  - directional lights are in every tile; a light behind the camera in none, and it is not
 *    enumerated (the grid holds only visible lights).
 * Shading through the grid (tests/test_light_shading.c) checks that the images agree. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "render/light/light_grid.h"

#include <stdlib.h>
#include <string.h>

enum { W = 100, H = 70, TILE = 8, LIGHTS = 100, SAMPLES = 400 };

static sc_camera camera(bool ortho)
{
    return (sc_camera){.eye = sc_v3(0, 0, 0),
                       .target = sc_v3(0, 0, -1),
                       .up = sc_v3(0, 1, 0),
                       .fov_y_deg = 50,
                       .near_plane = 0.5,
                       .far_plane = 40,
                       .width = W,
                       .height = H,
                       .projection = ortho ? SC_PROJECTION_ORTHOGRAPHIC : SC_PROJECTION_PERSPECTIVE,
                       .ortho_height = 12};
}

static sc_vec3 random_unit(sc_rng *r)
{
    for (;;) {
        sc_vec3 v = sc_v3(sc_rng_range(r, -1, 1), sc_rng_range(r, -1, 1), sc_rng_range(r, -1, 1));
        double l = sc_v3_len(v);
        if (l > 0.05 && l <= 1)
            return sc_v3_scale(v, 1 / l);
    }
}

static void random_lights(sc_rng *r, sc_light *lights, int n)
{
    for (int i = 0; i < n; ++i) {
        const bool spot = i % 3 == 2;
        const double outer = sc_rng_range(r, 5, 80) * 3.14159265358979 / 180;
        lights[i] = (sc_light){
            .type = spot ? SC_LIGHT_SPOT : SC_LIGHT_POINT,
            .position = sc_v3(sc_rng_range(r, -14, 14), sc_rng_range(r, -10, 10), sc_rng_range(r, -30, 2)),
            .direction = random_unit(r),
            .radiance = sc_v3(1, 1, 1),
            .range = sc_rng_range(r, 0.2, 6),
            .cos_outer = cos(outer),
            .cos_inner = cos(0.5 * outer)};
    }
}

/* A point inside the light's volume: uniform in the ball of its range, rejected outside a
 * spot's cone. */
static bool sample_volume(sc_rng *r, const sc_light *l, sc_vec3 *p)
{
    for (int tries = 0; tries < 1000; ++tries) {
        sc_vec3 d = sc_v3(sc_rng_range(r, -1, 1), sc_rng_range(r, -1, 1), sc_rng_range(r, -1, 1));
        double len = sc_v3_len(d);
        if (len > 1 || len < 1e-9)
            continue;
        if (l->type == SC_LIGHT_SPOT && sc_v3_dot(d, l->direction) < l->cos_outer * len)
            continue;
        *p = sc_v3_add(l->position, sc_v3_scale(d, 0.9999 * l->range));
        return true;
    }
    return false;
}

/* The tile the eye-space point p shows in, by the camera's projection matrix; false when p is
 * outside the view volume. */
static bool tile_of(const sc_camera *c, sc_vec3 p, int *tx, int *ty)
{
    double m[16];
    sc_camera_projection_matrix(c, m);
    const double q[4] = {p.x, p.y, p.z, 1};
    double clip[4] = {0};
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k)
            clip[i] += m[4 * i + k] * q[k];
    if (-p.z < c->near_plane || -p.z > c->far_plane || clip[3] <= 0)
        return false;
    const double x = clip[0] / clip[3], y = clip[1] / clip[3];
    if (fabs(x) >= 1 || fabs(y) >= 1)
        return false;
    *tx = (int)floor(0.5 * (x + 1) * W / TILE), *ty = (int)floor(0.5 * (y + 1) * H / TILE);
    return true;
}

static bool bit(const uint32_t *bits, const sc_light_grid_layout *g, int tx, int ty, int i)
{
    return bits[((size_t)(i / 32) * g->tiles_y + ty) * g->tiles_x + tx] >> (i % 32) & 1u;
}

/* Checks the grid of one mode and one camera; returns the tiles set beyond the reference. */
static long check_mode(sc_gpu_context *gpu, sc_light_raster mode, bool ortho, uint64_t seed)
{
    sc_error err = {0};
    sc_light_grid grid;
    sc_test_ok(sc_light_grid_create(&grid, sc_gpu_context_caps(gpu), mode, TILE, &err), &err);
    sc_rng r = {seed};
    sc_light lights[LIGHTS + 2];
    random_lights(&r, lights, LIGHTS);
    lights[LIGHTS] = (sc_light){.type = SC_LIGHT_DIRECTIONAL, .direction = sc_v3(0, 0, 1)};
    lights[LIGHTS + 1] = (sc_light){.type = SC_LIGHT_POINT, .position = sc_v3(0, 0, 5), .range = 1};
    const sc_camera cam = camera(ortho);
    sc_test_ok(sc_light_grid_build(&grid, &(sc_light_rig){lights, LIGHTS + 2, 0.0}, &cam, &err), &err);
    const sc_light_grid_layout g = grid.layout;
    assert_int_equal(g.tiles_x, (W + TILE - 1) / TILE);
    assert_int_equal(g.layers, (grid.visible + 31) / 32);
    const size_t words = sc_light_grid_words(&g);
    uint32_t *gpu_bits = calloc(words, 4), *ref = calloc(words, 4), *shrunk = calloc(words, 4),
             *grown = calloc(words, 4);
    sc_test_ok(sc_light_grid_read(&grid, gpu_bits, words, &err), &err);
    sc_test_gpu_assert_clean(gpu);
    sc_light_grid_reference(grid.proxies, grid.visible, &g, ref);
    int *slot = malloc(sizeof(int) * (LIGHTS + 2)); /* rig light -> bit, -1 = not visible */
    for (int i = 0; i < LIGHTS + 2; ++i)
        slot[i] = -1;
    for (int k = 0; k < grid.visible; ++k)
        slot[grid.visible_index[k]] = k;
    assert_int_equal(slot[LIGHTS + 1], -1); /* behind the eye */
    assert_true(slot[LIGHTS] >= 0);
    long checked = 0;
    for (int i = 0; i < LIGHTS; ++i)
        for (int s = 0; s < SAMPLES; ++s) {
            sc_vec3 p;
            int tx, ty;
            if (!sample_volume(&r, &lights[i], &p) || !tile_of(&cam, p, &tx, &ty))
                continue;
            if (slot[i] < 0)
                fail_msg("%s: light %d reaches tile (%d, %d) but was culled as invisible",
                         sc_light_raster_name(mode), i, tx, ty);
            if (!bit(gpu_bits, &g, tx, ty, slot[i]) || !bit(ref, &g, tx, ty, slot[i]))
                fail_msg("%s%s: light %d (bit %d) reaches tile (%d, %d), missing from the %s grid",
                         sc_light_raster_name(mode), ortho ? " ortho" : "", i, slot[i], tx, ty,
                         bit(ref, &g, tx, ty, slot[i]) ? "GPU" : "reference");
            ++checked;
        }
    for (int ty = 0; ty < g.tiles_y; ++ty)
        for (int tx = 0; tx < g.tiles_x; ++tx)
            assert_true(bit(gpu_bits, &g, tx, ty, slot[LIGHTS]));
    /* GPU against C. */
    sc_light_proxy *q = malloc(sizeof *q * (size_t)(grid.visible + 1));
    const float shrink = 1e-3f, grow = grid.dilation + 1e-3f;
    for (int pass = 0; pass < 2; ++pass) {
        for (int k = 0; k < grid.visible; ++k) {
            const float d = pass ? grow : -shrink;
            q[k] = (sc_light_proxy){grid.proxies[k].x0 - d, grid.proxies[k].y0 - d, grid.proxies[k].x1 + d,
                                    grid.proxies[k].y1 + d};
        }
        sc_light_grid_reference(q, grid.visible, &g, pass ? grown : shrunk);
    }
    long extra = 0;
    for (size_t w = 0; w < words; ++w) {
        if (mode == SC_LIGHT_RASTER_FULLSCREEN && gpu_bits[w] != ref[w])
            fail_msg("fullscreen: word %zu is %08x, the reference %08x", w, gpu_bits[w], ref[w]);
        if ((shrunk[w] & ~gpu_bits[w]) || (gpu_bits[w] & ~grown[w]))
            fail_msg("%s: word %zu is %08x, outside [%08x, %08x] (reference shrunk, grown by %g)",
                     sc_light_raster_name(mode), w, gpu_bits[w], shrunk[w], grown[w], grow);
        extra += __builtin_popcount(gpu_bits[w] & ~ref[w]);
    }
    print_message("%-12s %-11s %d of %d lights visible, %d layers, %ld samples in view; dilation %.3f tiles; "
                  "%ld tile bits beyond the reference\n",
                  sc_light_raster_name(mode), ortho ? "orthographic" : "perspective", grid.visible,
                  LIGHTS + 2, g.layers, checked, grid.dilation, extra);
    assert_true(checked > 1000);
    assert_true(g.layers >= 3);
    free(q), free(slot), free(gpu_bits), free(ref), free(shrunk), free(grown);
    sc_light_grid_destroy(&grid);
    return extra;
}

static void test_grid_conservative_every_mode(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    int modes = 0;
    for (int m = SC_LIGHT_RASTER_CONSERVATIVE; m <= SC_LIGHT_RASTER_FULLSCREEN; ++m) {
        if (!sc_light_raster_available(caps, (sc_light_raster)m)) {
            print_message("%s: not available on %s, not tested\n", sc_light_raster_name((sc_light_raster)m),
                          caps->renderer);
            continue;
        }
        for (uint64_t seed = 1; seed <= 3; ++seed)
            for (int ortho = 0; ortho < 2; ++ortho)
                check_mode(gpu, (sc_light_raster)m, ortho, 0x9e3779b97f4a7c15ull * seed);
        ++modes;
    }
    assert_true(modes >= 2);
}

/* "off" puts every light (not only the visible ones) in every tile. */
static void test_grid_off_has_every_light(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_light_grid grid;
    sc_test_ok(sc_light_grid_create(&grid, sc_gpu_context_caps(gpu), SC_LIGHT_RASTER_OFF, TILE, &err), &err);
    sc_rng r = {7};
    sc_light lights[40];
    random_lights(&r, lights, 40);
    const sc_camera cam = camera(false);
    sc_test_ok(sc_light_grid_build(&grid, &(sc_light_rig){lights, 40, 0.0}, &cam, &err), &err);
    assert_int_equal(grid.visible, 40);
    const size_t words = sc_light_grid_words(&grid.layout);
    uint32_t *bits = calloc(words, 4);
    sc_test_ok(sc_light_grid_read(&grid, bits, words, &err), &err);
    const size_t layer = words / 2;
    for (size_t w = 0; w < layer; ++w) {
        assert_int_equal(bits[w], 0xffffffffu);
        assert_int_equal(bits[layer + w], 0xffu);
    }
    free(bits);
    sc_light_grid_destroy(&grid);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_conservative_every_mode),
        cmocka_unit_test(test_grid_off_has_every_light),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
