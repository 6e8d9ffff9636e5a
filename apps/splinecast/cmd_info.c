/* splinecast info FILE [--json] [--strict] — what a model or volume file holds (sc_info.h); `info --gpu
 * [--json]` — the GPU capabilities (cmd_info_gpu.c). */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_info.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast info FILE [--json] [--strict]\n"
               "       splinecast info --gpu [--json]\n\n"
               "IGES and STEP models: faces, surfaces by maximal degree, trim curves by degree, loops,\n"
               "curve sets, kd-tree nodes, partition bytes per trimming method, import time (parsing and\n"
               "Bezier extraction), preprocessing time (the kd method's trim structures, thesis 3.5) and\n"
               "the entities partial import skipped, with the reason for each. --strict: the first\n"
               "entity that would be skipped is an error (exit 1) naming it.\n"
               "Volumes (.xml, .vtu): as `splinecast volume info`.\n");
}

static int is_volume(const char *path)
{
    const size_t n = strlen(path);
    return (n > 4 && !strcasecmp(path + n - 4, ".xml")) || (n > 4 && !strcasecmp(path + n - 4, ".vtu"));
}

int sc_cmd_info(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i)
        if (!strcmp(argv[i], "--gpu"))
            return sc_cmd_info_gpu(argc, argv);
    const char *path = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (sc_cli_common_option(argv[i]))
            continue;
        else if (argv[i][0] == '-')
            return sc_cli_usage_error("info", "unknown option", argv[i], usage);
        else if (!path)
            path = argv[i];
        else
            return sc_cli_usage_error("info", "more than one FILE", argv[i], usage);
    }
    if (!path)
        return sc_cli_usage_error("info", "FILE is required", NULL, usage);
    sc_error err = {0};
    const sc_status st = is_volume(path) ? sc_info_volume(path, sc_cli_json(), stdout, &err)
                                         : sc_info_model(path, &(sc_load_desc){.strict = sc_cli_strict()},
                                                         sc_cli_json(), stdout, &err);
    return st == SC_OK ? 0 : sc_cli_fail("info", &err);
}
