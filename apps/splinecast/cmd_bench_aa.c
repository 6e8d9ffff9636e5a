/* splinecast bench aa — thesis Table 3.4 and silhouettes (the bench itself: src/bench/bench_aa.c,
 * sc_bench.h). Dispatched from cmd_bench.c; argv[0] is "aa". */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef SC_SOURCE_DIR
#define SAMPLES_DIR SC_SOURCE_DIR "/samples"
#else
#define SAMPLES_DIR "samples"
#endif
#define DEFAULT_MODEL SAMPLES_DIR "/trimtest.igs"

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast bench aa [FILE] [--size N] [--zoom Z] [--frames N] [--reference K]\n"
               "                           [--trim-only] [--append FILE] [--dump DIR]\n"
               "  FILE            trim-edge scene (default samples/trimtest.igs), top view close-up;\n"
               "                  then the silhouette scenes samples/sphere.igs, samples/torus.igs and\n"
               "                  ../shared/data/iges/hammer.iges (iso view)\n"
               "  --size N        N x N pixels (default 128)\n"
               "  --zoom Z        zoom of the trim scene's fitted top view (default 2.5)\n"
               "  --frames N      timed frames per mode, median reported (default 9)\n"
               "  --reference K   the reference is the scene at K times the size, no AA, box-filtered\n"
               "                  (K x K supersampling of the whole image; default 16, size x K <= 8192)\n"
               "  --trim-only     only the trim-edge scene\n"
               "  --append FILE   append the tables with machine, date and GL renderer\n"
               "  --dump DIR      write each scene's reference, each mode's image and its error image\n"
               "                  (x8, red: brighter, blue: darker than the reference) to DIR\n");
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

int sc_bench_aa(int argc, char **argv)
{
    /* output.argc 0: the log records the real command line */
    sc_bench_aa_desc d = {.model = DEFAULT_MODEL, .samples_dir = SAMPLES_DIR};
    for (int i = 1; i < argc; ++i) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(o, "--size") && v)
            bad = parse_int(v, 16, 4096, &d.size), ++i;
        else if (!strcmp(o, "--frames") && v)
            bad = parse_int(v, 1, 1000, &d.frames), ++i;
        else if (!strcmp(o, "--reference") && v)
            bad = parse_int(v, 2, 16, &d.reference), ++i;
        else if (!strcmp(o, "--trim-only"))
            d.trim_only = 1;
        else if (!strcmp(o, "--zoom") && v)
            bad = sc_cli_parse_double(v, &d.zoom) || !(d.zoom >= 1 && d.zoom <= 1e6), ++i;
        else if (!strcmp(o, "--append") && v)
            d.output.append = v, ++i;
        else if (!strcmp(o, "--dump") && v)
            d.dump_dir = v, ++i;
        else if (o[0] != '-')
            d.model = o;
        else {
            fprintf(stderr, "splinecast bench aa: unknown or incomplete option '%s'\n", o);
            usage(stderr);
            return 2;
        }
        if (bad) {
            fprintf(stderr, "splinecast bench aa: %s: bad value '%s'\n", o, v);
            return 2;
        }
    }
    sc_error err = {0};
    return sc_bench_aa_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench aa", &err);
}
