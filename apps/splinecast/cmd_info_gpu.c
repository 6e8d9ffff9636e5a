/* splinecast info --gpu [--json]: what the GL driver offers and which variants are active. */
#include "apps_cmd.h"

#include "splinecast/sc_gpu.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sc_cmd_info_gpu(int argc, char **argv)
{
    bool json = false;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--json"))
            json = true;
        else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: splinecast info --gpu [--json]\n"
                   "Creates a headless OpenGL 4.5 core context and prints the renderer, limits,\n"
                   "features and the algorithm variants they select.\n");
            return 0;
        } else if (strcmp(argv[i], "--gpu")) {
            fprintf(stderr, "splinecast info --gpu: unknown option '%s'\n", argv[i]);
            return 2;
        }
    }
    sc_error err = {0};
    sc_gpu_context *gpu = NULL;
    if (sc_gpu_context_create(&(sc_gpu_desc){0}, &gpu, &err) != SC_OK) {
        char msg[1024];
        sc_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "splinecast: %s\n", msg);
        return 1;
    }
    const sc_gpu_caps *caps = sc_gpu_context_caps(gpu);
    int rc = 0;
    if (json) {
        char *text = sc_gpu_caps_to_json(caps);
        if (text)
            printf("%s\n", text);
        else
            rc = 1;
        free(text);
    } else {
        sc_gpu_caps_print(caps, stdout);
    }
    sc_gpu_context_destroy(gpu);
    return rc;
}
