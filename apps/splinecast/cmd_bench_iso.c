/* splinecast bench iso [--size WxH] [--ray-size WxH] [--rays N] [--max-cells N] [--append FILE]
 *                      [--grid-size WxH] [--vs-vtk [--vtk-size N]] [--models A,B]
 * Thesis Table 4.2 and the §4.8 comparisons (the bench itself: src/bench/bench_iso.c, sc_bench.h).
 * Dispatched by `splinecast bench` (cmd_bench.c); argv[0] is "iso". */
#include "apps_cmd.h"
#include "cli_util.h"

#include "splinecast/sc_bench.h"

#include <stdio.h>
#include <string.h>

int sc_bench_iso(int argc, char **argv)
{
    sc_bench_iso_desc d = {0}; /* output.argc 0: the log records the real command line */
    for (int i = 1; i < argc; ++i) {
        double v;
        if (!strcmp(argv[i], "--size") && i + 1 < argc &&
            !sc_cli_parse_size(argv[i + 1], &d.width, &d.height))
            ++i;
        else if (!strcmp(argv[i], "--ray-size") && i + 1 < argc &&
                 !sc_cli_parse_size(argv[i + 1], &d.ray_width, &d.ray_height))
            ++i;
        else if (!strcmp(argv[i], "--rays") && i + 1 < argc && !sc_cli_parse_double(argv[i + 1], &v) &&
                 v >= 0 && v <= 1e6)
            d.rays = v > 0 ? (int)v : -1, ++i; /* the descriptor's 0 means the default */
        else if (!strcmp(argv[i], "--max-cells") && i + 1 < argc && !sc_cli_parse_double(argv[i + 1], &v) &&
                 v >= 0 && v <= 1e9)
            d.max_cells = (int)v, ++i;
        else if (!strcmp(argv[i], "--append") && i + 1 < argc)
            d.output.append = argv[++i];
        else if (!strcmp(argv[i], "--models") && i + 1 < argc)
            d.models = argv[++i];
        else if (!strcmp(argv[i], "--vs-vtk"))
            d.vs_vtk = 1;
        else if (!strcmp(argv[i], "--vtk-size") && i + 1 < argc && !sc_cli_parse_double(argv[i + 1], &v) &&
                 v >= 1 && v <= 4096)
            d.vtk_size = (int)v, ++i;
        else if (!strcmp(argv[i], "--grid-size") && i + 1 < argc &&
                 !sc_cli_parse_size(argv[i + 1], &d.grid_width, &d.grid_height))
            ++i;
        else {
            FILE *f = strcmp(argv[i], "--help") && strcmp(argv[i], "-h") ? stderr : stdout;
            fprintf(f, "usage: splinecast bench iso [--size WxH] [--ray-size WxH] [--rays N] [--max-cells N] "
                       "[--append FILE] [--grid-size WxH] [--vs-vtk [--vtk-size N]] [--models A,B]\n");
            return f == stdout ? 0 : 2;
        }
    }
    sc_error err = {0};
    return sc_bench_iso_run(&d, &err) == SC_OK ? 0 : sc_cli_fail("bench iso", &err);
}
