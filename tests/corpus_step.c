/* STEP import over the corpus (../shared/data/step), against Open CASCADE as an oracle.
 *
 * Every file must either import or fail with an error naming its line and #id. Where the OCCT
 * helper (tests/oracle/occt_step_faces.cpp, built only when OCCT is installed) is available,
 * it reads all files in one process and the face counts of the files OCCT reads are compared;
 * mismatches are listed with both counts and, where faces were skipped, our reason. Faces are
 * counted per placement on both sides.
 *
 * Issue #11 asks for >= 95 % equal counts; the reader is not there yet (about 90 %, the residue
 * by category in bench/RESULTS.md). The assertion is a regression floor a little below what the
 * reader reaches, and the test prints the measured share beside the target. Each file is
 * imported in a child process with a CPU-time limit, so a file whose import is slow cannot push
 * the suite past its time budget; it counts as a mismatch. */
#include "support/test_util.h"

#include "io/step.h"
#include "model/model.h"
#include "splinecast/sc_model.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

enum { FILE_CPU_SECONDS = 3 };
#define FACE_COUNT_FLOOR 0.85 /* regression floor (about 0.90 reached); the target is 0.95 */

typedef struct result {
    int ok;
    int faces, skipped;
    int line_named; /* a failure names the file and a line */
    char why[600];
    int occt; /* OCCT's face count, -1: OCCT failed, -2: not run */
} result;

/* Imports path in a child limited to FILE_CPU_SECONDS of CPU time; the child sends its result
 * through a pipe. Returns 0 when the child ran out of time (or died). */
static int import_limited(const char *path, result *r)
{
    int fd[2];
    if (pipe(fd) != 0)
        return 0;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        struct rlimit lim = {FILE_CPU_SECONDS, FILE_CPU_SECONDS + 1};
        setrlimit(RLIMIT_CPU, &lim);
        result out = *r;
        sc_model m;
        sc_error err = {0};
        sc_step_stats stats = {0};
        if (sc_step_read(path, &(sc_step_options){.stats = &stats}, &m, &err) == SC_OK) {
            out.ok = 1, out.faces = m.n_faces, out.skipped = stats.skipped_faces;
            if (stats.skipped_faces)
                sc_error_format(&stats.first_skip, out.why, sizeof out.why);
            sc_model_free(&m);
        } else {
            sc_error_format(&err, out.why, sizeof out.why);
            out.line_named = err.line > 0 && strcmp(err.file, path) == 0;
        }
        ssize_t w = write(fd[1], &out, sizeof out);
        _exit(w == (ssize_t)sizeof out ? 0 : 1);
    }
    close(fd[1]);
    if (pid < 0) {
        close(fd[0]);
        return 0;
    }
    result got;
    size_t have = 0;
    while (have < sizeof got) {
        ssize_t k = read(fd[0], (char *)&got + have, sizeof got - have);
        if (k <= 0)
            break;
        have += (size_t)k;
    }
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (have != sizeof got)
        return 0;
    *r = got;
    return 1;
}

/* Starts the helper over all files; it runs while we import (its output, a line per file, fits
 * in the pipe). NULL when it is not built. */
static FILE *occt_start(char **paths, int n)
{
#ifdef SC_OCCT_STEP_FACES
    size_t len = strlen(SC_OCCT_STEP_FACES) + 16;
    for (int i = 0; i < n; ++i)
        len += strlen(paths[i]) + 3;
    char *cmd = malloc(len);
    size_t at = (size_t)snprintf(cmd, len, "%s", SC_OCCT_STEP_FACES);
    for (int i = 0; i < n; ++i)
        at += (size_t)snprintf(cmd + at, len - at, " '%s'", paths[i]);
    snprintf(cmd + at, len - at, " 2>/dev/null");
    FILE *p = popen(cmd, "r");
    free(cmd);
    return p;
#else
    (void)paths, (void)n;
    return NULL;
#endif
}

/* Reads the helper's counts into res[i].occt. Returns 0 when it did not run to the end. */
static int occt_finish(FILE *p, char **paths, int n, result *res)
{
    char line[4096];
    while (fgets(line, sizeof line, p)) {
        char *tab = strchr(line, '\t');
        if (!tab)
            continue; /* OCCT's own messages */
        *tab = '\0';
        for (int i = 0; i < n; ++i)
            if (strcmp(paths[i], line) == 0)
                res[i].occt = strncmp(tab + 1, "FAIL", 4) == 0 ? -1 : atoi(tab + 1);
    }
    return pclose(p) == 0;
}

static void test_corpus_step(void **state)
{
    (void)state;
    char **paths;
    int n = sc_test_list_files("step", ".stp,.step", &paths);
    if (n == 0)
        sc_test_skip_no_data();
    result *res = calloc((size_t)n, sizeof *res);
    FILE *occt = occt_start(paths, n);
    int imported = 0, failed = 0, unnamed = 0, slow = 0;
    for (int i = 0; i < n; ++i) {
        res[i].occt = -2;
        if (!import_limited(paths[i], &res[i])) {
            slow++;
            snprintf(res[i].why, sizeof res[i].why, "over %d s of CPU time", FILE_CPU_SECONDS);
            print_message("SLOW %s: %s\n", paths[i], res[i].why);
            continue;
        }
        if (res[i].ok) {
            imported++;
        } else {
            failed++;
            print_message("FAIL %s\n", res[i].why);
            /* A failure names the line and the instance (#id; -1 only before the first one). */
            unnamed += !res[i].line_named;
        }
    }
    print_message("%d files: %d imported, %d failed with file:line: #id, %d over %d s of CPU\n", n, imported,
                  failed, slow, FILE_CPU_SECONDS);
    assert_int_equal(unnamed, 0);
    if (!occt || !occt_finish(occt, paths, n, res)) {
        print_message(
            "SKIP: OCCT oracle not built (libocct-data-exchange-dev missing); counts not compared\n");
    } else {
        int read = 0, equal = 0;
        for (int i = 0; i < n; ++i) {
            if (res[i].occt < 0)
                continue;
            read++;
            int ours = res[i].ok ? res[i].faces : -1;
            if (ours == res[i].occt) {
                equal++;
                continue;
            }
            print_message("MISMATCH %s: ours %d (skipped %d), OCCT %d%s%s\n", paths[i], ours, res[i].skipped,
                          res[i].occt, res[i].why[0] ? ": " : "", res[i].why);
        }
        print_message("face counts equal to OCCT's on %d of the %d files OCCT reads (%.1f %%; target 95 %%, "
                      "floor %.0f %%)\n",
                      equal, read, read ? 100.0 * equal / read : 0.0, 100.0 * FACE_COUNT_FLOOR);
        assert_true(read > 0);
        assert_true(equal >= FACE_COUNT_FLOOR * read);
    }
    free(res);
    sc_test_free_list(paths, n);
}

/* The public loader dispatches .stp / .step to the STEP reader and extracts patches. */
static void test_model_load_step(void **state)
{
    (void)state;
    const char *dir = sc_test_data_dir();
    if (!dir)
        sc_test_skip_no_data();
    char path[1024];
    snprintf(path, sizeof path, "%s/step/OCC2368.stp", dir);
    sc_model *m = NULL;
    sc_error err = {0};
    assert_int_equal(sc_model_load(path, NULL, &m, &err), SC_OK);
    assert_true(m->n_faces > 0);
    for (int i = 0; i < m->n_faces; ++i)
        assert_true(m->faces[i].n_patches > 0);
    sc_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_load_step),
        cmocka_unit_test(test_corpus_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
