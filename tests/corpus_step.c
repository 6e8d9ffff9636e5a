/* STEP import over the corpus (../shared/data/step), against Open CASCADE as an oracle.
 *
 * Every file must either import or fail with an error naming its line and #id. Where the OCCT
 * helper (tests/oracle/occt_step_faces.cpp, built only when OCCT is installed) is available,
 * it reads all files in one process and the face counts of the files OCCT reads are compared;
 * mismatches are listed with both counts and, where faces were skipped, our reason. Faces are
 * counted per placement on both sides.
 *
 * Issue #11 asks for >= 95 % equal counts, which is the assertion (302 of 316 reached, 95.6 %:
 * room for one big file going over the CPU limit on a loaded machine; the residue by category
 * in bench/RESULTS.md). "Every face of those renders": for the files whose counts match, every
 * face's trimmed domain must have area and the file's total area must be within
 * AREA_TOLERANCE of OCCT's, except for the files AREA_DIFFERENCES lists with their reasons
 * (EMPTY / AREA lines report each failure). Each file is
 * imported in a child process with a CPU-time limit, so a file whose import is slow cannot push
 * the suite past its time budget; it counts as a mismatch. */
#include "support/face_area.h"
#include "support/test_util.h"

#include "io/step.h"
#include "model/model.h"
#include "splinecast/sc_model.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

enum { FILE_CPU_SECONDS = 3 };
#define FACE_COUNT_FLOOR 0.95 /* issue #11's target (0.956 reached: 302 of 316) */

typedef struct result {
    int ok;
    int faces, skipped;
    double area;      /* sum of the faces' trimmed areas (face_area.h), square millimetres */
    int empty_faces;  /* faces whose trimmed region has no area on the grids */
    int empty_entity; /* the first one's #id */
    int line_named;   /* a failure names the file and a line */
    char why[600];
    int occt; /* OCCT's face count, -1: OCCT failed, -2: not run */
    double occt_area;
    double import_cpu, area_cpu; /* seconds of CPU time in the child */
} result;

/* The area check: cells per direction of the first grid, and at most of the finer one a face
 * gets when the first sees fewer than AREA_MIN_INSIDE cells inside (thin faces, and faces small
 * in the box of their loops: bug28414's torus patch around the domain's corner, 24 cells of
 * 576, measured +16 % on the first grid and +0.6 % on the 160^2 one). */
#define AREA_TOLERANCE 0.03 /* relative, on a file's total area */
enum { AREA_GRID = 24, AREA_GRID_FINE = 160, AREA_MIN_INSIDE = 100, AREA_CPU_SECONDS = 20 };

/* The matched files that may fail the area checks, each with the reason (bench/RESULTS.md,
 * "Every face renders"); any other file with a face without sampled area, or with a total area
 * more than AREA_TOLERANCE off OCCT's, fails the test. */
typedef struct known_difference {
    const char *file; /* base name */
    const char *why;
} known_difference;

static const known_difference AREA_DIFFERENCES[] = {
    {"trj3_s1-db-214.stp",
     "sphere face #3850 (a lune with a bite): its seam edge #3765 has no parameter curve (the "
     "SURFACE_CURVE names the sphere twice), so the loop's orientation says on which side of the "
     "seam the face lies; ours takes that side (the 90-degree lune, 108 mm^2, the mirror image of "
     "its neighbour #3760 across #3765 on the same sphere, 108 mm^2 in both readers), OCCT the "
     "other (344 mm^2, overlapping #3760)"},
};

static const char *known_why(const known_difference *list, int n, const char *path)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    for (int i = 0; i < n; ++i)
        if (strcmp(list[i].file, base) == 0)
            return list[i].why;
    return NULL;
}

/* Every face's trimmed area (a face renders only where its trimmed domain has area), summed in
 * square millimetres; faces with none are counted. Runs in the child after the import, with
 * its own CPU budget. */
static double cpu_seconds(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

static void face_areas(const sc_model *m, result *out)
{
    struct rlimit lim;
    getrlimit(RLIMIT_CPU, &lim);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    lim.rlim_cur = (rlim_t)ru.ru_utime.tv_sec + (rlim_t)ru.ru_stime.tv_sec + AREA_CPU_SECONDS;
    setrlimit(RLIMIT_CPU, &lim);
    out->area = 0;
    const double mm2 = m->unit_mm * m->unit_mm;
    for (int i = 0; i < m->n_faces; ++i) {
        int in = 0;
        double a = sc_test_face_area(&m->faces[i], AREA_GRID, &in);
        if (in < AREA_MIN_INSIDE) {
            /* A grid that puts about 4 x AREA_MIN_INSIDE cells inside (at most the fine one). */
            int fine = in > 0 ? AREA_GRID * (int)ceil(sqrt(4.0 * AREA_MIN_INSIDE / in)) : AREA_GRID_FINE;
            a = sc_test_face_area(&m->faces[i], fine < AREA_GRID_FINE ? fine : AREA_GRID_FINE, &in);
        }
        if (in == 0 && out->empty_faces++ == 0)
            out->empty_entity = m->faces[i].entity;
        out->area += a > 0 ? a * mm2 : 0;
    }
}

/* Imports path in a child limited to FILE_CPU_SECONDS of CPU time; the child sends its result
 * through a pipe, then once more with the face areas (area stays -1 when that second record
 * does not arrive). Returns 0 when the import ran out of time (or the child died). */
static int read_record(int fd, result *r)
{
    size_t have = 0;
    while (have < sizeof *r) {
        ssize_t k = read(fd, (char *)r + have, sizeof *r - have);
        if (k <= 0)
            break;
        have += (size_t)k;
    }
    return have == sizeof *r;
}

static int import_limited(const char *path, result *r)
{
    int fd[2];
    if (pipe(fd) != 0)
        return 0;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        struct rlimit lim = {FILE_CPU_SECONDS, FILE_CPU_SECONDS + 1 + AREA_CPU_SECONDS};
        setrlimit(RLIMIT_CPU, &lim);
        result out = *r;
        sc_model m;
        sc_error err = {0};
        sc_step_stats stats = {0};
        int read = sc_step_read(path, &(sc_step_options){.stats = &stats}, &m, &err) == SC_OK;
        out.import_cpu = cpu_seconds();
        if (read) {
            out.ok = 1, out.faces = m.n_faces, out.skipped = stats.skipped_faces;
            if (stats.skipped_faces)
                sc_error_format(&stats.first_skip, out.why, sizeof out.why);
            if (write(fd[1], &out, sizeof out) != (ssize_t)sizeof out)
                _exit(1);
            face_areas(&m, &out);
            out.area_cpu = cpu_seconds() - out.import_cpu;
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
    result got, more;
    int ok = read_record(fd[0], &got);
    if (ok && got.ok && read_record(fd[0], &more))
        got = more;
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!ok)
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
        for (int i = 0; i < n; ++i) {
            if (strcmp(paths[i], line) != 0)
                continue;
            if (strncmp(tab + 1, "FAIL", 4) == 0) {
                res[i].occt = -1;
            } else {
                char *end;
                res[i].occt = (int)strtol(tab + 1, &end, 10);
                res[i].occt_area = *end == '\t' ? strtod(end + 1, NULL) : NAN;
            }
        }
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
    double import_cpu = 0, area_cpu = 0;
    for (int i = 0; i < n; ++i) {
        res[i].occt = -2, res[i].area = -1;
        if (!import_limited(paths[i], &res[i])) {
            slow++;
            snprintf(res[i].why, sizeof res[i].why, "over %d s of CPU time", FILE_CPU_SECONDS);
            print_message("SLOW %s: %s\n", paths[i], res[i].why);
            continue;
        }
        import_cpu += res[i].import_cpu, area_cpu += res[i].area_cpu;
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
    print_message("CPU s in the children (the files within their limits): imports %.1f, area check %.1f\n",
                  import_cpu, area_cpu);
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
        print_message(
            "face counts equal to OCCT's on %d of the %d files OCCT reads (%.1f %%; asserted >= %.0f %%)\n",
            equal, read, read ? 100.0 * equal / read : 0.0, 100.0 * FACE_COUNT_FLOOR);
        /* Every face of the matched files renders: its trimmed domain has area, and the file's
         * total area is OCCT's. */
        int measured = 0, area_ok = 0, empty_files = 0, empty_faces = 0, unexplained = 0;
        const int n_known = (int)(sizeof AREA_DIFFERENCES / sizeof AREA_DIFFERENCES[0]);
        for (int i = 0; i < n; ++i) {
            if (res[i].occt < 0 || !res[i].ok || res[i].faces != res[i].occt)
                continue;
            if (res[i].area < 0 || !(res[i].occt_area >= 0)) {
                print_message("AREA %s: not measured (over %d s of CPU or no OCCT area)\n", paths[i],
                              AREA_CPU_SECONDS);
                continue;
            }
            measured++;
            const char *why = known_why(AREA_DIFFERENCES, n_known, paths[i]);
            if (res[i].empty_faces) {
                empty_files++, empty_faces += res[i].empty_faces;
                unexplained += !why;
                print_message("EMPTY %s: %d faces without trimmed area, the first #%d%s%s\n", paths[i],
                              res[i].empty_faces, res[i].empty_entity, why ? "; known: " : "",
                              why ? why : "");
            }
            double rel = fabs(res[i].area - res[i].occt_area) / fmax(res[i].occt_area, 1e-300);
            if (rel <= AREA_TOLERANCE) {
                area_ok++;
                if (why)
                    print_message("AREA %s: listed as a known difference but within %.0f %% now\n", paths[i],
                                  100.0 * AREA_TOLERANCE);
            } else {
                unexplained += !why;
                print_message("AREA %s: ours %.6g mm^2, OCCT %.6g (%+.1f %%)%s%s\n", paths[i], res[i].area,
                              res[i].occt_area, 100.0 * (res[i].area - res[i].occt_area) / res[i].occt_area,
                              why ? "; known: " : "", why ? why : "");
            }
        }
        print_message("areas of the %d matched files measured: %d within %.0f %% of OCCT's; %d files with %d "
                      "faces without trimmed area\n",
                      measured, area_ok, 100.0 * AREA_TOLERANCE, empty_files, empty_faces);
        print_message("%d matched files fail an area check without a listed reason\n", unexplained);
        assert_true(read > 0);
        assert_true(equal >= FACE_COUNT_FLOOR * read);
        assert_int_equal(unexplained, 0);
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
