/* splinecast bench scale — thesis-size models (the bench itself: src/bench/bench_scale.c,
 * sc_bench.h). Dispatched from cmd_bench.c; argv[0] is "scale". */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_SIZES = 16 };

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast bench scale [--faces N[,N...]] [--holes H] [--size WxH] [--frames N]\n"
               "                              [--threads T] [--dir DIR] [--keep] [--append FILE]\n"
               "  --faces N,...   model sizes in faces (default 10000,40000,146000)\n"
               "  --holes H       mean holes per face, 4 cubic curves each (default 1: ~8 curves/face)\n"
               "  --size WxH      frame size (default 1280x720)\n"
               "  --frames N      timed frames, median reported; 0 = no rendering (default 3)\n"
               "  --threads T     parallel preprocessing threads (default: every core)\n"
               "  --dir DIR       where the generated IGES files are written (default $TMPDIR or /tmp)\n"
               "  --keep          keep the IGES files\n"
               "  --append FILE   append the table with machine, date and GL renderer\n");
}

/* A whole number in [lo, hi] through the shared double parser. */
static int parse_count(const char *s, int lo, int hi, int *out)
{
    double v;
    if (sc_cli_parse_double(s, &v) || !(v >= lo && v <= hi) || v != (int)v)
        return -1;
    *out = (int)v;
    return 0;
}

/* "N,N,..." into sizes; returns the count, -1 when malformed. */
static int parse_sizes(const char *s, int *sizes)
{
    int n = 0;
    char buf[256];
    if (strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ","))
        if (n >= MAX_SIZES || parse_count(tok, 1, 10000000, &sizes[n++]))
            return -1;
    return n > 0 ? n : -1;
}

/* Exit status 2 for an unknown option (value NULL) or a bad value. */
static int reject(const char *option, const char *value)
{
    if (value)
        fprintf(stderr, "splinecast bench scale: %s: bad value '%s'\n", option, value);
    else {
        fprintf(stderr, "splinecast bench scale: unknown or incomplete option '%s'\n", option);
        usage(stderr);
    }
    return 2;
}

int sc_bench_scale(int argc, char **argv)
{
    static int sizes[MAX_SIZES];
    sc_bench_scale_desc d = {0}; /* output.argc 0: the log records the real command line */
    for (int i = 1; i < argc; ++i) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(o, "--faces") && v)
            bad = (d.n_sizes = parse_sizes(v, sizes)) < 0, d.faces = sizes, ++i;
        else if (!strcmp(o, "--holes") && v)
            bad = parse_count(v, 1, 100000, &d.holes_per_face), ++i;
        else if (!strcmp(o, "--size") && v)
            bad = sc_cli_parse_size(v, &d.width, &d.height), ++i;
        else if (!strcmp(o, "--frames") && v) {
            bad = parse_count(v, 0, 1000, &d.frames), ++i;
            d.frames = d.frames ? d.frames : -1;
        } else if (!strcmp(o, "--threads") && v)
            bad = parse_count(v, 1, 256, &d.threads), ++i;
        else if (!strcmp(o, "--dir") && v)
            d.dir = v, ++i;
        else if (!strcmp(o, "--keep"))
            d.keep = 1;
        else if (!strcmp(o, "--append") && v)
            d.output.append = v, ++i;
        else
            return reject(o, NULL);
        if (bad)
            return reject(o, v);
    }
    sc_error err = {0};
    return sc_bench_scale_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench scale", &err);
}
