/* splinecast bench oit — thesis Table 5.1 and Fig. 5.10 (the bench itself: src/bench/bench_oit.c,
 * sc_bench.h). Dispatched from cmd_bench.c; argv[0] is "oit". */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast bench oit [--size N] [--frames N] [--planes N] [--tubes N] [--svg FILE]\n"
               "                            [--only table|overhead|planes|lights] [--append FILE]\n"
               "  --size N        N x N pixels (default 128)\n"
               "  --frames N      timed frames per row, median reported (default 3)\n"
               "  --planes N      Fig. 5.10 sweep up to N planes (default 64)\n"
               "  --tubes N       hairball tubes (default 1500)\n"
               "  --svg FILE      write the Fig. 5.10 plot as SVG\n"
               "  --only SECTION  run one section: table (Table 5.1), overhead (opaque-only, §5.6),\n"
               "                  planes (Fig. 5.10), lights (§5.5.3); repeatable; default all\n"
               "  --append FILE   append the tables with machine, date and GL renderer\n");
}

int sc_bench_oit(int argc, char **argv)
{
    sc_bench_oit_desc d = {0}; /* output.argc 0: the log records the real command line */
    const struct {
        const char *name;
        int lo, hi, *out;
    } ints[] = {{"--size", 16, 1024, &d.size},
                {"--frames", 1, 1000, &d.frames},
                {"--planes", 2, 512, &d.max_planes},
                {"--tubes", 1, 100000, &d.tubes}};
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        }
        if (i + 1 == argc || strncmp(argv[i], "--", 2)) {
            fprintf(stderr, "splinecast bench oit: unknown or incomplete option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
        const char *o = argv[i], *v = argv[++i];
        bool known = false;
        for (size_t k = 0; k < sizeof ints / sizeof ints[0]; ++k)
            if (!strcmp(o, ints[k].name)) {
                known = true;
                if (sc_cli_parse_int(v, ints[k].lo, ints[k].hi, ints[k].out)) {
                    fprintf(stderr, "splinecast bench oit: %s wants %d..%d, got '%s'\n", o, ints[k].lo,
                            ints[k].hi, v);
                    return 2;
                }
            }
        if (!strcmp(o, "--svg"))
            d.svg = v, known = true;
        else if (!strcmp(o, "--only")) {
            static const char *const names[] = {"table", "overhead", "planes", "lights"};
            unsigned bit = 0;
            for (unsigned k = 0; k < 4; ++k)
                if (!strcmp(v, names[k]))
                    bit = 1u << k; /* SC_BENCH_OIT_TABLE, _OVERHEAD, _PLANES, _LIGHTS */
            if (!bit) {
                fprintf(stderr,
                        "splinecast bench oit: --only wants table, overhead, planes or lights, got '%s'\n",
                        v);
                return 2;
            }
            d.sections |= bit, known = true;
        } else if (!strcmp(o, "--append"))
            d.output.append = v, known = true;
        if (!known) {
            fprintf(stderr, "splinecast bench oit: unknown option '%s'\n", o);
            usage(stderr);
            return 2;
        }
    }
    sc_error err = {0};
    return sc_bench_oit_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench oit", &err);
}
