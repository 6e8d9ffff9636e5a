/* splinecast bench trim [--grid N] [--append FILE] [FILES...] — thesis Table 3.3 on the CPU (the
 * bench itself: src/bench/bench_trim.c, sc_bench.h). Dispatched from cmd_bench.c. */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast bench trim [--grid N] [--append FILE] [FILES...]\n\n"
               "Classifies an N x N grid (default 64) over every face's domain with the kd, SF2009\n"
               "double-binary and curve-list methods, parity only and with the boundary search of\n"
               "coverage AA for one grid cell, and prints the rows of thesis Table 3.3. Without\n"
               "FILES, every .igs/.iges in ../shared/data/iges. --append FILE also appends the table,\n"
               "machine, date and command to FILE (e.g. bench/RESULTS.md).\n");
}

int sc_cmd_bench_trim(int argc, char **argv)
{
    sc_bench_trim_desc d = {0}; /* output.argc 0: the log records the real command line */
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--grid") && i + 1 < argc) {
            char *end;
            long g = strtol(argv[++i], &end, 10);
            if (*end || g < 1 || g > 4096) {
                fprintf(stderr, "splinecast bench trim: --grid wants 1..4096, got '%s'\n", argv[i]);
                return 2;
            }
            d.grid = (int)g;
        } else if (!strcmp(argv[i], "--append") && i + 1 < argc) {
            d.output.append = argv[++i];
        } else if (!strcmp(argv[i], "--grid") || !strcmp(argv[i], "--append")) {
            fprintf(stderr, "splinecast bench trim: %s needs a value\n", argv[i]);
            return 2;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "splinecast bench trim: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else {
            d.files = (const char *const *)(argv + i);
            d.n_files = argc - i;
            break;
        }
    }
    sc_error err = {0};
    return sc_bench_trim_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench trim", &err);
}
