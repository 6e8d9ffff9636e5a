#include "test_gpu.h"

#include "test_util.h"

#include <stdio.h>

static char creation_error[1024];

int sc_test_gpu_setup(void **state)
{
    sc_error err = {0};
    sc_gpu_context *gpu = NULL;
    if (sc_gpu_context_create(&(sc_gpu_desc){.debug = true}, &gpu, &err) != SC_OK) {
        sc_error_format(&err, creation_error, sizeof creation_error);
        fprintf(stderr, "no GL 4.5 context: %s\n", creation_error);
    }
    *state = gpu;
    return 0;
}

int sc_test_gpu_teardown(void **state)
{
    sc_gpu_context_destroy(*state);
    return 0;
}

sc_gpu_context *sc_test_gpu(void **state)
{
    if (!*state)
        fail_msg("no headless GL 4.5 core context (llvmpipe expected): %s", creation_error);
    return *state;
}

void sc_test_gpu_assert_clean(sc_gpu_context *gpu)
{
    sc_error err = {0};
    if (sc_gpu_context_take_errors(gpu, &err) > 0)
        fail_msg("%s", err.message);
}
