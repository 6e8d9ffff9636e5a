/* sc_bench_aa_run (src/bench/bench_aa.c, behind `splinecast bench aa`) on a small close-up: it runs, prints
 * the table, appends it with machine / date / GL renderer to --append FILE, and the coverage estimation
 * (§3.5.4) is closer to the 8x8 supersampled reference than binary trimming — PSNR(coverage) > PSNR(none),
 * the claim of Table 3.4 that does not depend on timing; whole-image supersampling gains at least 3 dB
 * from none to ssaa:2 and from ssaa:2 to ssaa:4. */
#include "support/test_util.h"

#include "io/png_read.h"
#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* PSNR column of the table row named `mode` ("| mode | rmse | psnr | ssim | ms |"). */
static double psnr_of(const char *table, const char *mode)
{
    char key[64];
    snprintf(key, sizeof key, "\n| %s |", mode);
    const char *row = strstr(table, key);
    if (!row)
        fail_msg("no row '%s' in:\n%s", mode, table);
    double rmse, psnr;
    if (sscanf(row + strlen(key), " %lf | %lf |", &rmse, &psnr) != 2)
        fail_msg("bad row '%s'", mode);
    return psnr;
}

static void test_bench_aa_runs(void **state)
{
    (void)state;
    char path[512];
    snprintf(path, sizeof path, "%s/sc_bench_aa_%ld.md", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (long)getpid());
    unlink(path);
    char *argv[] = {"aa", "--size", "96", "--frames", "1", "--reference", "8", "--trim-only"};
    sc_error err = {0};
    const sc_bench_aa_desc d = {.size = 96,
                                .frames = 1,
                                .reference = 8,
                                .trim_only = 1,
                                .output = {.append = path, .argc = 8, .argv = argv}};
    if (sc_bench_aa_run(&d, &err) != SC_OK)
        fail_msg("bench aa: %s", err.message);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char text[1 << 14];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    unlink(path);
    assert_non_null(strstr(text, "GL renderer: "));
    assert_non_null(strstr(text, "machine: "));
    double none = psnr_of(text, "none"), coverage = psnr_of(text, "coverage"), ss2 = psnr_of(text, "ss:2");
    print_message("PSNR vs 8x8 supersampling: none %.2f dB, ss:2 %.2f dB, coverage %.2f dB\n", none, ss2,
                  coverage);
    assert_true(coverage > none);
    /* whole-image supersampling converges on the reference: each doubling of k gains */
    const double ssaa2 = psnr_of(text, "ssaa:2"), ssaa4 = psnr_of(text, "ssaa:4");
    print_message("ssaa:2 %.2f dB, ssaa:4 %.2f dB\n", ssaa2, ssaa4);
    assert_true(ssaa2 > none + 3 && ssaa4 > ssaa2 + 3);
    assert_non_null(strstr(text, "coverage against ssaa:4: "));
}

/* --dump: every mode's image and error image are written; the reference's error image is black
 * (it is compared with itself) and none's is not (binary trimming misses the edges' partial
 * pixels), so the error images show differences and nothing else. */
static void test_bench_aa_dump(void **state)
{
    (void)state;
    char dir[512];
    snprintf(dir, sizeof dir, "%s/sc_bench_aa_dump_%ld", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
             (long)getpid());
    assert_int_equal(mkdir(dir, 0700), 0);
    sc_error err = {0};
    const sc_bench_aa_desc d = {.size = 32,
                                .frames = 1,
                                .reference = 4,
                                .trim_only = 1,
                                .dump_dir = dir,
                                .output = {.out = tmpfile()}};
    assert_non_null(d.output.out);
    if (sc_bench_aa_run(&d, &err) != SC_OK)
        fail_msg("bench aa: %s", err.message);
    fclose(d.output.out);
    const char *modes[] = {"reference", "none", "fxaa", "ss:2", "ss:4", "ssaa:2", "ssaa:4", "coverage"};
    long error_sum[2] = {0, 0};
    for (int m = 0; m < 8; ++m)
        for (int e = 0; e < 2; ++e) {
            char path[1024];
            snprintf(path, sizeof path, "%s/trimtest-%s%s.png", dir, modes[m], e ? "-err" : "");
            int w = 0, h = 0;
            uint8_t *px = NULL;
            if (sc_png_read(path, &w, &h, &px, &err) != SC_OK)
                fail_msg("%s: %s", path, err.message);
            assert_true(w == 32 && h == 32);
            for (int i = 0; e && m < 2 && i < w * h; ++i)
                error_sum[m] += px[4 * i] + px[4 * i + 1] + px[4 * i + 2];
            free(px);
            unlink(path);
        }
    rmdir(dir);
    print_message("error image sums: reference %ld, none %ld\n", error_sum[0], error_sum[1]);
    assert_true(error_sum[0] == 0 && error_sum[1] > 0);
}

static void test_bench_aa_usage(void **state)
{
    (void)state;
    static char out[4096];
    assert_int_equal(sc_test_run_cli("bench aa --size huge", out, sizeof out), 2);
    assert_int_equal(sc_test_run_cli("bench aa --frobnicate", out, sizeof out), 2);
    sc_error err = {0};
    assert_int_equal(sc_bench_aa_run(&(sc_bench_aa_desc){.size = 8}, &err), SC_ERR_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bench_aa_runs),
        cmocka_unit_test(test_bench_aa_dump),
        cmocka_unit_test(test_bench_aa_usage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
