#include "apps_cmd.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

static void usage(FILE *f, const char *prog, const char *what, const sc_cmd *table, size_t n)
{
    char upper[32];
    size_t k = 0;
    for (; what[k] && k + 1 < sizeof upper; ++k)
        upper[k] = (char)toupper((unsigned char)what[k]);
    upper[k] = '\0';
    fprintf(f, "usage: %s %s [ARGS]\n\n%ss:\n", prog, upper, what);
    for (size_t i = 0; i < n; ++i)
        fprintf(f, "  %-8s %s\n", table[i].name, table[i].help);
    fprintf(f, "\n'%s %s --help' describes a %s.\n", prog, upper, what);
}

int sc_cmd_dispatch(const char *prog, const char *what, const sc_cmd *table, size_t n, int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout, prog, what, table, n);
        return argc < 2 ? 2 : 0;
    }
    for (size_t i = 0; i < n; ++i)
        if (!strcmp(argv[1], table[i].name))
            return table[i].run(argc - 1, argv + 1);
    fprintf(stderr, "%s: unknown %s '%s'\n", prog, what, argv[1]);
    usage(stderr, prog, what, table, n);
    return 2;
}
