/* splinecast bench SUBCOMMAND — benchmarks that reproduce the thesis's tables. Each subcommand
 * lives in cmd_bench_<name>.c; this file only dispatches on argv[1]. */
#include "apps_cmd.h"

#include <stdio.h>
#include <string.h>

static const sc_cmd benches[] = {
    {"trim", "thesis Table 3.3: trim partitions (kd, SF2009 double-binary, curve list); --gpu on the GPU",
     sc_cmd_bench_trim},
    {"aa", "thesis Table 3.4: anti-aliasing modes vs an 8x8 supersampled reference (RMSE, PSNR, SSIM, ms)",
     sc_bench_aa},
    {"iso", "thesis Table 4.2: isosurface passes, sampling and root-isolation comparisons", sc_bench_iso},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast bench BENCHMARK [ARGS]\n\nbenchmarks:\n");
    for (size_t i = 0; i < sizeof benches / sizeof benches[0]; ++i)
        fprintf(f, "  %-8s %s\n", benches[i].name, benches[i].help);
    fprintf(f, "\n'splinecast bench BENCHMARK --help' describes a benchmark.\n");
}

int sc_cmd_bench(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    /* `bench trim --gpu`: Table 3.3 with every domain drawn as a full-screen quad */
    if (!strcmp(argv[1], "trim"))
        for (int i = 2; i < argc; ++i)
            if (!strcmp(argv[i], "--gpu"))
                return sc_bench_trim_gpu(argc - 1, argv + 1);
    for (size_t i = 0; i < sizeof benches / sizeof benches[0]; ++i)
        if (!strcmp(argv[1], benches[i].name))
            return benches[i].run(argc - 1, argv + 1);
    fprintf(stderr, "splinecast bench: unknown benchmark '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
