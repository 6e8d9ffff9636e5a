/* sc_bench_warp_run (src/bench/bench_warp.c, behind `splinecast bench warp`) at 96 x 64 with two
 * bundled samples as the CAD scene: it runs, prints Tables 6.1, 6.2, Fig. 6.7 and the warp-vs-render
 * table with a row per scene and method, every grid has triangles, every PSNR is finite and every
 * SSIM in (0, 1]; the matched-quality sweeps have a row per threshold; the GLSL quadtree and grid
 * gave the C grid's cell count on every scene (the bench logs a mismatch); the SVG plot is
 * written. (The grids' exact behaviour is tests/test_warp_quadtree.c's and test_warp_grid_*.c's.) */
#include "support/test_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void test_bench_warp_runs(void **state)
{
    (void)state;
    static const char *const parts[] = {"samples/bracket.igs", "samples/vase.igs"};
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len), *log = tmpfile();
    char svg[] = "/tmp/sc_bench_warp_XXXXXX";
    const int fd = mkstemp(svg);
    assert_true(fd >= 0);
    close(fd), unlink(svg);
    const sc_bench_warp_desc d = {.width = 96,
                                  .height = 64,
                                  .tubes = 40,
                                  .files = parts,
                                  .n_files = 2,
                                  .svg = svg,
                                  .output = {.out = out, .log = log}};
    sc_error err = {0};
    if (sc_bench_warp_run(&d, &err) != SC_OK)
        fail_msg("bench warp: %s", err.message);
    fclose(out);
    fclose(log);
    if (strstr(text, "GLSL grid"))
        fail_msg("%s", strstr(text, "GLSL grid"));
    static const char *const scenes[] = {"CAD (2 parts)", "hairball (opaque)", "gallery"};
    static const char *const grids[] = {"Didyk min/max", "cross kernel", "partial cross kernel",
                                        "irregular grid"};
    static const char *const fills[] = {"rubber sheets",
                                        "stretch inpainting",
                                        "depth-aware pyramid",
                                        "opaque-only warp (Fig. 6.7c)",
                                        "warp with transparent depth (6.7d)",
                                        "A-buffer ray casting, source-view colours",
                                        "A-buffer ray casting (6.7e)"};
    for (int s = 0; s < 3; ++s) {
        char key[128];
        for (int g = 0; g < 4; ++g) {
            snprintf(key, sizeof key, "| %s | %s |", scenes[s], grids[g]);
            const char *row = strstr(text, key);
            if (!row)
                fail_msg("no row '%s' in:\n%s", key, text);
            double tris, ratio, qc, qg, grid, grid_gpu, warp, psnr, ssim;
            if (sscanf(row + strlen(key), " %lf | %lf | %lf | %lf | %lf | %lf | %lf | %lf | %lf |", &tris,
                       &ratio, &qc, &qg, &grid, &grid_gpu, &warp, &psnr, &ssim) != 9)
                fail_msg("bad row '%s'", key);
            assert_true(tris > 0 && psnr > 10 && psnr < 100 && ssim > 0 && ssim <= 1);
        }
        for (int f = 0; f < 7; ++f) {
            snprintf(key, sizeof key, "| %s | %s |", scenes[s], fills[f]);
            if (!strstr(text, key))
                fail_msg("no row '%s' in:\n%s", key, text);
        }
    }
    assert_non_null(strstr(text, "(warp + layer) / render"));
    for (int s = 0; s < 3; ++s)
        for (int g = 0; g < 2; ++g) {
            char key[128];
            snprintf(key, sizeof key, "| %s | %s |", scenes[s],
                     g ? "irregular grid, bending tolerance" : "Didyk min/max, disparity threshold");
            int rows = 0;
            for (const char *r = strstr(text, key); r; r = strstr(r + 1, key))
                ++rows;
            assert_int_equal(rows, g ? 6 : 5);
        }
    assert_non_null(strstr(text, "irregular / Didyk |"));
    char path[64], head[8] = {0};
    snprintf(path, sizeof path, "%s-grids.svg", svg);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_int_equal(fread(head, 1, 4, f), 4);
    fclose(f), unlink(path);
    assert_string_equal(head, "<svg");
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_bench_warp_runs)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
