/* Shared helpers for the cmocka tests: corpus lookup, a seeded RNG, and tolerance asserts. */
#ifndef SC_TEST_UTIL_H
#define SC_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

/* ../shared/data relative to the repository root (ctest runs there), or $SC_DATA_DIR.
 * Returns NULL when absent; the caller then skips with a message (sc_test_skip_no_data). */
const char *sc_test_data_dir(void);
/* Prints why and calls cmocka's skip(). */
#define sc_test_skip_no_data()                                                                               \
    do {                                                                                                     \
        print_message("SKIP: ../shared/data not found (set SC_DATA_DIR); corpus test skipped\n");            \
        skip();                                                                                              \
    } while (0)

/* Lists files in <data>/<sub> ending in one of the extensions (e.g. ".igs,.iges"), sorted.
 * Returns the count; *paths is malloc'ed (free with sc_test_free_list). */
int sc_test_list_files(const char *sub, const char *exts, char ***paths);
void sc_test_free_list(char **paths, int n);
/* The whole file, NUL-terminated (malloc'ed); *size its length if size is non-NULL. Fails the
 * running test when it cannot be read. */
char *sc_test_read_file(const char *path, size_t *size);

/* Directory of the build tree (for running the CLI from tests): $SC_BIN_DIR or "build". */
const char *sc_test_bin_dir(void);

/* Runs the shell command `cmd` with stderr folded into stdout, captures up to cap-1 bytes of its
 * output into out (NUL-terminated) and returns its exit status (-1 if it did not exit). */
int sc_test_run(const char *cmd, char *out, size_t cap);
/* A fresh directory $TMPDIR/sc_<tag>_<pid> (or /tmp/...) into dir; returns 0 on success. */
int sc_test_temp_dir(const char *tag, char *dir, size_t cap);
/* Removes a directory made by sc_test_temp_dir with everything in it; returns 0 on success. */
int sc_test_remove_dir(const char *dir);

/* Runs `$SC_BIN_DIR/splinecast ARGS` with stderr folded into stdout, captures up to cap-1 bytes
 * of its output into out (NUL-terminated) and returns its exit status (-1 if it did not exit). */
int sc_test_run_cli(const char *args, char *out, size_t cap);

/* Fails the running test with the library's error (where it was raised, and why) unless the
 * sc_status expression st is SC_OK (0); err points at the sc_error the call filled. */
#define sc_test_ok(st, err)                                                                                  \
    do {                                                                                                     \
        if ((st) != 0)                                                                                       \
            fail_msg("%s:%d: %s", (err)->file, (err)->line, (err)->message);                                 \
    } while (0)

/* xorshift64* with an explicit state, so each test prints and reuses its seed. */
typedef struct sc_rng {
    uint64_t s;
} sc_rng;
static inline uint64_t sc_rng_next(sc_rng *r)
{
    r->s ^= r->s >> 12, r->s ^= r->s << 25, r->s ^= r->s >> 27;
    return r->s * 2685821657736338717ull;
}
/* Uniform in [0,1). */
static inline double sc_rng_uniform(sc_rng *r)
{
    return (double)(sc_rng_next(r) >> 11) * 0x1.0p-53;
}
static inline double sc_rng_range(sc_rng *r, double a, double b)
{
    return a + (b - a) * sc_rng_uniform(r);
}

/* Fails with both values and the tolerance printed when |a-b| > tol. */
#define sc_assert_near(a, b, tol)                                                                            \
    do {                                                                                                     \
        double a_ = (a), b_ = (b), t_ = (tol);                                                               \
        if (!(fabs(a_ - b_) <= t_))                                                                          \
            fail_msg("%s = %.17g vs %s = %.17g differ by %.3g > %.3g", #a, a_, #b, b_, fabs(a_ - b_), t_);   \
    } while (0)

#endif
