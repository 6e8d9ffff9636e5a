/* splinecast: the command-line tool. Each subcommand lives in cmd_<name>.c and is listed here. */
#include "apps_cmd.h"

#include <stdio.h>
#include <string.h>

static const sc_cmd commands[] = {
    {"info", "model statistics, trim structures, GPU capabilities", sc_cmd_info},
    {"render", "render a trimmed NURBS model (IGES) to PNG", sc_cmd_render},
    {"demo", "render the bundled sample to out/demo.png", sc_cmd_demo},
    {"bench", "benchmarks of the thesis's tables: trim", sc_cmd_bench},
    {"volume", "volume models (G+Smo XML, VTU): info, add-field", sc_cmd_volume},
    {"iso", "isosurfaces of a volume field, GPU ray casting -> PNG", sc_cmd_iso},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast COMMAND [ARGS]\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].help);
    fprintf(f, "\n'splinecast COMMAND --help' describes a command.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "splinecast: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
