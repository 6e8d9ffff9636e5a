/* GPU test helpers: a headless debug context per test group, and a check that GL reported no
 * error. Without a context the tests fail with the reason (llvmpipe is expected everywhere). */
#ifndef SC_TEST_GPU_H
#define SC_TEST_GPU_H

#include "splinecast/sc_gpu.h"

#include <stdbool.h>

/* cmocka group setup/teardown: *state becomes the context (or NULL with the reason printed). */
int sc_test_gpu_setup(void **state);
int sc_test_gpu_teardown(void **state);
/* The group's context; fails the test with the creation error if there is none. */
sc_gpu_context *sc_test_gpu(void **state);
/* Fails the test if KHR_debug reported an error since the last check. */
void sc_test_gpu_assert_clean(sc_gpu_context *gpu);
/* Whether the linked program has the shader storage block `name` among its active resources
 * (an A-buffer compiled out has none of sc_abuffer_*). */
bool sc_test_program_has_ssbo(unsigned program, const char *name);

#endif
