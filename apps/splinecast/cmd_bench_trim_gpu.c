/* splinecast bench trim --gpu [--size N] [--append FILE.md] [MODEL...] — thesis Table 3.3 on the
 * GPU (the bench itself: src/bench/bench_trim_gpu.c, sc_bench.h). */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int usage(FILE *f, int status)
{
    fprintf(f, "usage: splinecast bench trim --gpu [--size N] [--append FILE.md] [MODEL...]\n"
               "Draws every trimmed face's domain over an N x N target (default 256) per trim\n"
               "method and times the classification (default models: every file of ../shared/data/iges\n"
               "that imports).\n");
    return status;
}

int sc_bench_trim_gpu(int argc, char **argv)
{
    sc_bench_trim_gpu_desc d = {0}; /* output.argc 0: the log records the real command line */
    const char **files = calloc((size_t)argc, sizeof *files);
    if (!files)
        return 1;
    int rc = -1;
    for (int i = 1; i < argc && rc < 0; ++i) {
        if (!strcmp(argv[i], "--gpu") || !strcmp(argv[i], "trim"))
            continue; /* the dispatcher's own words ("bench trim --gpu") */
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            rc = usage(stdout, 0);
        else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*end || v < 1 || v > 16384)
                rc = usage(stderr, 2);
            d.size = (int)v;
        } else if (!strcmp(argv[i], "--append") && i + 1 < argc)
            d.output.append = argv[++i];
        else if (argv[i][0] == '-')
            rc = usage(stderr, 2);
        else
            files[d.n_files++] = argv[i];
    }
    if (rc < 0) {
        sc_error err = {0};
        d.files = files;
        rc = sc_bench_trim_gpu_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench trim --gpu", &err);
    }
    free(files);
    return rc;
}
