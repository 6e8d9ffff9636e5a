/* splinecast info FILE [--json] | info --gpu — placeholder until the importer lands. */
#include "apps_cmd.h"

#include <stdio.h>

int sc_cmd_info(int argc, char **argv)
{
    (void)argc, (void)argv;
    fprintf(stderr, "splinecast info: not implemented yet\n");
    return 1;
}
