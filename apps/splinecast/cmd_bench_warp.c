/* splinecast bench warp — thesis Tables 6.1 and 6.2 (the bench itself: src/bench/bench_warp.c,
 * sc_bench.h). Dispatched from cmd_bench.c; argv[0] is "warp". */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <string.h>

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: splinecast bench warp [--size WxH] [--separation S] [--tubes N] [--scaling] [--svg PREFIX] "
        "[--append FILE] [PART.igs...]\n"
        "  --size WxH        per eye (default 512x288)\n"
        "  --separation S    eye separation / convergence distance (default 0.0333)\n"
        "  --tubes N         hairball tubes (default 600)\n"
        "  --scaling         Fig. 6.15: CAD and hairball at 720p, 1080p, 1440p and 4K (slow on llvmpipe)\n"
        "  --svg PREFIX      plots PREFIX-grids.svg (Fig. 6.12/6.13), with --scaling PREFIX-scaling.svg\n"
        "  --append FILE     append the tables with machine, date and command\n"
        "  PART.igs...       the CAD scene's parts (default: corpus parts of ../shared/data/iges)\n");
}

int sc_bench_warp(int argc, char **argv)
{
    static const char *files[32];
    sc_bench_warp_desc d = {.files = files, .output = {.argc = argc, .argv = argv}};
    for (int i = 1; i < argc; ++i) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(o, "--help") || !strcmp(o, "-h"))
            return usage(stdout), 0;
        if (!strcmp(o, "--scaling")) {
            d.scaling = 1;
            continue;
        }
        if (o[0] != '-') {
            if (d.n_files == 32)
                return fprintf(stderr, "splinecast bench warp: more than 32 parts\n"), 2;
            files[d.n_files++] = o;
            continue;
        }
        const char *why = NULL;
        if (!v)
            why = "option needs a value";
        else if (!strcmp(o, "--size"))
            why = sc_cli_parse_size(v, &d.width, &d.height) ? "--size: expected WxH, e.g. 512x288" : NULL;
        else if (!strcmp(o, "--separation"))
            why = sc_cli_parse_double(v, &d.separation) || !(d.separation > 0 && d.separation < 1)
                      ? "--separation: expected a number in (0, 1)"
                      : NULL;
        else if (!strcmp(o, "--tubes"))
            why = sc_cli_parse_int(v, 1, 100000, &d.tubes) ? "--tubes: expected 1..100000" : NULL;
        else if (!strcmp(o, "--svg"))
            d.svg = v;
        else if (!strcmp(o, "--append"))
            d.output.append = v;
        else
            why = "unknown option";
        if (why) {
            fprintf(stderr, "splinecast bench warp: %s '%s'\n", why,
                    v && strcmp(why, "unknown option") ? v : o);
            usage(stderr);
            return 2;
        }
        ++i;
    }
    sc_error err = {0};
    return sc_bench_warp_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench warp", &err);
}
