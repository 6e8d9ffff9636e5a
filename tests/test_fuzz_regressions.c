/* Replays every file of tests/fuzz-regressions/<target>/ — small inputs that once crashed, hung or tripped a
 * sanitizer in a fuzz target (fuzz/fuzz_targets.c), made by the project's own fuzzing — through
 * the same target with the project's normal compiler (and under ASan+UBSan in make test-asan).
 * Each must return (the target aborts on an error without a message); a CPU-time limit turns a
 * regression into a hang into a failure instead of a stuck suite. */
#include "support/test_util.h"

#include "fuzz_targets.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <unistd.h>

static unsigned char *slurp(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    unsigned char *b = NULL;
    size_t n = 0, cap = 0, got;
    do {
        if (n == cap) {
            cap = cap ? 2 * cap : 4096;
            unsigned char *p = realloc(b, cap);
            if (!p) {
                free(b), fclose(fp);
                return NULL;
            }
            b = p;
        }
        got = fread(b + n, 1, cap - n, fp);
        n += got;
    } while (got > 0);
    fclose(fp);
    *size = n;
    return b;
}

static void test_replay(void **state)
{
    (void)state;
    int total = 0;
    for (int t = 0; t < sc_fuzz_target_count; ++t) {
        char dir[256];
        snprintf(dir, sizeof dir, "tests/fuzz-regressions/%s", sc_fuzz_targets[t].name);
        DIR *d = opendir(dir);
        if (!d)
            continue;
        struct dirent *e;
        int n = 0;
        while ((e = readdir(d))) {
            if (e->d_name[0] == '.')
                continue;
            char path[600];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            size_t size = 0;
            unsigned char *data = slurp(path, &size);
            if (!data)
                fail_msg("cannot read %s", path);
            /* A hang ends the test: 10 s of the process's CPU time (SIGPROF), not of the wall
             * clock, which a loaded machine stretches many times over for the same work (the
             * slowest input, iges/pcurve-fit-stagnant-deviation.igs, takes 1.8 s of CPU in the
             * -O0 ASan build). */
            struct itimerval limit = {.it_value = {.tv_sec = 10}}, off = {0};
            setitimer(ITIMER_PROF, &limit, NULL);
            sc_fuzz_targets[t].run(data, size);
            setitimer(ITIMER_PROF, &off, NULL);
            free(data);
            ++n;
        }
        closedir(d);
        print_message("%-8s %d inputs replayed\n", sc_fuzz_targets[t].name, n);
        total += n;
    }
    assert_true(total > 0); /* the directory is committed: none found means a wrong working dir */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_replay),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
