/* splinecast bench SUBCOMMAND — benchmarks that reproduce the thesis's tables. Each subcommand
 * lives in cmd_bench_<name>.c; this file only dispatches on argv[1]. */
#include "apps_cmd.h"

#include <string.h>

static const sc_cmd benches[] = {
    {"trim", "thesis Table 3.3: trim partitions (kd, SF2009 double-binary, curve list); --gpu on the GPU",
     sc_cmd_bench_trim},
    {"aa", "thesis Table 3.4 + silhouettes: AA modes vs a 16x16 supersampled whole image (PSNR, SSIM, ms)",
     sc_bench_aa},
    {"iso", "thesis Table 4.2: isosurface passes, sampling and root-isolation comparisons", sc_bench_iso},
    {"oit", "thesis Table 5.1, Fig. 5.10: A-buffer strategies on stress scenes, planes sweep (+ SVG)",
     sc_bench_oit},
    {"scale", "thesis Table 3.1 sizes: generated 10k-146k-face models, import, preprocessing, frame, memory",
     sc_bench_scale},
    {"warp",
     "thesis Tables 6.1, 6.2: stereo warp grids, hole filling, warp vs render (CAD, hairball, gallery)",
     sc_bench_warp},
};

int sc_cmd_bench(int argc, char **argv)
{
    /* `bench trim --gpu`: Table 3.3 with every domain drawn as a full-screen quad */
    if (argc >= 2 && !strcmp(argv[1], "trim"))
        for (int i = 2; i < argc; ++i)
            if (!strcmp(argv[i], "--gpu"))
                return sc_bench_trim_gpu(argc - 1, argv + 1);
    return sc_cmd_dispatch("splinecast bench", "benchmark", benches, sizeof benches / sizeof benches[0], argc,
                           argv);
}
