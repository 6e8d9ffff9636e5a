/* _GNU_SOURCE for dl_iterate_phdr and RTLD_NODELETE (test support only, never the library). */
#define _GNU_SOURCE
#include "test_gpu.h"

#include "test_util.h"

#include <epoxy/gl.h>

#include <dlfcn.h>
#include <link.h>
#include <stdio.h>
#include <string.h>

static char creation_error[1024];

/* Mesa's DRI driver keeps a few global allocations that it frees only through globals of its
 * own; eglTerminate unloads the driver, its .bss disappears, and LeakSanitizer then reports those
 * blocks as leaks from "<unknown module>" although nothing of ours is lost. Pinning the loaded
 * driver (RTLD_NOLOAD | RTLD_NODELETE) keeps it mapped until exit, so LeakSanitizer sees the
 * driver's roots — and still reports every real leak of the library. */
static int pin_driver(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size, (void)data;
    if (info->dlpi_name && (strstr(info->dlpi_name, "_dri.so") || strstr(info->dlpi_name, "libgallium")))
        dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    return 0;
}

int sc_test_gpu_setup(void **state)
{
    sc_error err = {0};
    sc_gpu_context *gpu = NULL;
    if (sc_gpu_context_create(&(sc_gpu_desc){.debug = true}, &gpu, &err) != SC_OK) {
        sc_error_format(&err, creation_error, sizeof creation_error);
        fprintf(stderr, "no GL 4.5 context: %s\n", creation_error);
    }
    dl_iterate_phdr(pin_driver, NULL);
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

bool sc_test_program_has_ssbo(unsigned program, const char *name)
{
    GLint n = 0;
    glGetProgramInterfaceiv(program, GL_SHADER_STORAGE_BLOCK, GL_ACTIVE_RESOURCES, &n);
    for (GLint i = 0; i < n; ++i) {
        char buf[128];
        glGetProgramResourceName(program, GL_SHADER_STORAGE_BLOCK, (GLuint)i, sizeof buf, NULL, buf);
        if (!strcmp(buf, name))
            return true;
    }
    return false;
}
