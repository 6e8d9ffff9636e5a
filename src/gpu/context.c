/* One GL 4.5 core context, made headless through EGL (Mesa surfaceless or an EGL device,
 * rendering only into FBOs, no pbuffer), or adopted: the context an application made current on
 * this thread, e.g. a GLFW window's, so that the library itself needs no window system library.
 * Both paths end in the same finish_context(): version check, debug output, capability probe.
 *
 * EGL hands out one display per platform and device, shared by every context of the process,
 * and eglTerminate would pull it from under the others (EGL_KHR_display_reference, which would
 * count references, is not in Mesa 22.3). So displays are initialised when first needed and
 * left to EGL's own teardown at exit; a context destroys only itself. */
#include "gpu/caps.h"

#include "core/alloc.h"
#include "core/error.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <stdlib.h>
#include <string.h>

struct sc_gpu_context {
    sc_gpu_mode mode;
    EGLDisplay display;
    EGLContext egl;
    void (*make_current)(void *user); /* SC_GPU_CURRENT: the application's callbacks */
    void (*swap)(void *user);
    void *user;
    sc_gpu_caps caps;
    bool debug;
    int error_count;
    char first_error[512];
};

/* Why a platform failed, kept so that the final error names every attempt. */
typedef struct attempt_log {
    char text[400];
} attempt_log;

static void log_attempt(attempt_log *log, const char *platform, const char *what)
{
    size_t n = strlen(log->text);
    snprintf(log->text + n, sizeof log->text - n, "%s%s: %s", n ? "; " : "", platform, what);
}

static bool has_word(const char *list, const char *word)
{
    size_t k = strlen(word);
    for (const char *p = list; p && (p = strstr(p, word)); p += k)
        if ((p == list || p[-1] == ' ') && (p[k] == ' ' || p[k] == '\0'))
            return true;
    return false;
}

static void GLAPIENTRY on_debug_message(GLenum source, GLenum type, GLuint id, GLenum severity,
                                        GLsizei length, const GLchar *message, const void *user)
{
    (void)source, (void)id, (void)length;
    sc_gpu_context *ctx = (sc_gpu_context *)user;
    if (type != GL_DEBUG_TYPE_ERROR && severity != GL_DEBUG_SEVERITY_HIGH)
        return;
    if (ctx->error_count++ == 0)
        snprintf(ctx->first_error, sizeof ctx->first_error, "GL debug: %s", message);
}

static sc_status finish_context(sc_gpu_context *ctx, const char *platform, sc_error *err)
{
    if (!glGetString(GL_VERSION))
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "%s: no OpenGL context is current on this thread",
                            platform);
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 45)
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1,
                            "%s: OpenGL 4.5 core is required, the driver offers %d.%d (%s)", platform, major,
                            minor, (const char *)glGetString(GL_RENDERER));
    if (ctx->debug) {
        GLint flags = 0;
        glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
        if (!(flags & GL_CONTEXT_FLAG_DEBUG_BIT))
            return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "%s: no debug context (KHR_debug)", platform);
        glEnable(GL_DEBUG_OUTPUT);
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS); /* errors arrive in the call that caused them */
        glDebugMessageCallback(on_debug_message, ctx);
        glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, NULL, GL_TRUE);
    }
    sc_gpu_caps_probe(&ctx->caps, platform);
    return SC_OK;
}

/* The first EGL device that is not Mesa's software device, or NULL. */
static EGLDeviceEXT find_hardware_device(void)
{
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    /* libepoxy aborts on a call to a missing entry point: check before calling. */
    if (!has_word(client, "EGL_EXT_device_base") &&
        !(has_word(client, "EGL_EXT_device_enumeration") && has_word(client, "EGL_EXT_device_query")))
        return NULL;
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!eglQueryDevicesEXT(16, devices, &count))
        return NULL;
    for (EGLint i = 0; i < count; ++i) {
        const char *ext = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
        if (!has_word(ext, "EGL_MESA_device_software"))
            return devices[i];
    }
    return NULL;
}

static sc_status try_egl_display(sc_gpu_context *ctx, EGLDisplay display, const char *platform,
                                 attempt_log *log, sc_error *err)
{
    EGLint egl_major = 0, egl_minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &egl_major, &egl_minor)) {
        log_attempt(log, platform, "no display");
        return SC_ERR_GPU;
    }
    const char *ext = eglQueryString(display, EGL_EXTENSIONS);
    if (!has_word(ext, "EGL_KHR_surfaceless_context")) {
        log_attempt(log, platform, "no EGL_KHR_surfaceless_context");
        return SC_ERR_GPU;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        log_attempt(log, platform, "no desktop OpenGL API");
        return SC_ERR_GPU;
    }
    /* Rendering goes to FBOs only, so any OpenGL-renderable config will do; EGL_SURFACE_TYPE 0
     * keeps configs without window/pbuffer support eligible. */
    EGLConfig config = NULL;
    EGLint nconfig = 0;
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    if (has_word(ext, "EGL_KHR_no_config_context"))
        config = EGL_NO_CONFIG_KHR;
    else if (!eglChooseConfig(display, config_attribs, &config, 1, &nconfig) || nconfig < 1) {
        log_attempt(log, platform, "no OpenGL config");
        return SC_ERR_GPU;
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                  4,
                                  EGL_CONTEXT_MINOR_VERSION,
                                  5,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                  EGL_CONTEXT_OPENGL_DEBUG,
                                  ctx->debug ? EGL_TRUE : EGL_FALSE,
                                  EGL_NONE};
    EGLContext egl = eglCreateContext(display, config, EGL_NO_CONTEXT, ctx_attribs);
    if (egl == EGL_NO_CONTEXT) {
        char what[96];
        snprintf(what, sizeof what, "no OpenGL 4.5 core context (EGL error 0x%04x)", (unsigned)eglGetError());
        log_attempt(log, platform, what);
        return SC_ERR_GPU;
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl)) {
        log_attempt(log, platform, "context cannot be made current");
        eglDestroyContext(display, egl);
        return SC_ERR_GPU;
    }
    ctx->display = display;
    ctx->egl = egl;
    return finish_context(ctx, platform, err);
}

static sc_status create_headless(sc_gpu_context *ctx, sc_gpu_platform platform, sc_error *err)
{
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client || !has_word(client, "EGL_EXT_platform_base"))
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1,
                            "EGL lacks client extensions (EGL_EXT_platform_base)");
    attempt_log log = {""};
    EGLDeviceEXT device = platform == SC_GPU_PLATFORM_SURFACELESS ? NULL : find_hardware_device();
    bool has_device_platform = has_word(client, "EGL_EXT_platform_device");
    bool surfaceless = has_word(client, "EGL_MESA_platform_surfaceless");
    /* Order: the hardware device first, then Mesa surfaceless (llvmpipe on machines without GPU). */
    for (int step = 0; step < 2; ++step) {
        EGLDisplay display = EGL_NO_DISPLAY;
        const char *name = step == 0 ? "egl-device" : "egl-surfaceless";
        if (step == 0) {
            if (platform == SC_GPU_PLATFORM_SURFACELESS)
                continue;
            if (!device || !has_device_platform) {
                log_attempt(&log, name, "no hardware EGL device");
                continue;
            }
            display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, NULL);
        } else {
            if (platform == SC_GPU_PLATFORM_DEVICE)
                continue;
            if (!surfaceless) {
                log_attempt(&log, name, "no EGL_MESA_platform_surfaceless");
                continue;
            }
            display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
        }
        sc_status st = try_egl_display(ctx, display, name, &log, err);
        if (st == SC_OK || ctx->egl != EGL_NO_CONTEXT)
            return st; /* a context was made: its own failure (e.g. GL 4.0 only) is the answer */
    }
    return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "no headless OpenGL 4.5 core context: %s", log.text);
}

/* SC_GPU_CURRENT: whoever made the context (GLFW, SDL, Qt ...) keeps it; the library only checks
 * it and probes its capabilities. */
static sc_status adopt_current(sc_gpu_context *ctx, const sc_gpu_desc *desc, sc_error *err)
{
    ctx->make_current = desc->make_current;
    ctx->swap = desc->swap;
    ctx->user = desc->user;
    return finish_context(ctx, "current", err);
}

void sc_gpu_prepare_driver(const sc_gpu_desc *desc)
{
    if (desc && desc->volumes)
        setenv("GALLIVM_PERF", "nopt", 0); /* see sc_gpu_desc.volumes; other drivers ignore it */
}

sc_status sc_gpu_context_create(const sc_gpu_desc *desc, sc_gpu_context **out, sc_error *err)
{
    const sc_gpu_desc defaults = {0};
    if (!out)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "sc_gpu_context_create: out is NULL");
    *out = NULL;
    if (!desc)
        desc = &defaults;
    sc_gpu_prepare_driver(desc);
    sc_gpu_context *ctx = sc_calloc(1, sizeof *ctx);
    if (!ctx)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for the GPU context");
    ctx->mode = desc->mode;
    ctx->display = EGL_NO_DISPLAY;
    ctx->egl = EGL_NO_CONTEXT;
    ctx->debug = desc->debug;
    sc_status st = desc->mode == SC_GPU_CURRENT ? adopt_current(ctx, desc, err)
                                                : create_headless(ctx, desc->platform, err);
    if (st != SC_OK) {
        sc_gpu_context_destroy(ctx);
        return st;
    }
    *out = ctx;
    return SC_OK;
}

void sc_gpu_context_destroy(sc_gpu_context *ctx)
{
    if (!ctx)
        return;
    if (ctx->display != EGL_NO_DISPLAY) {
        eglMakeCurrent(ctx->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (ctx->egl != EGL_NO_CONTEXT)
            eglDestroyContext(ctx->display, ctx->egl);
        eglReleaseThread();
    }
    free(ctx);
}

sc_status sc_gpu_context_make_current(sc_gpu_context *ctx, sc_error *err)
{
    if (!ctx)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no GPU context");
    if (ctx->mode == SC_GPU_CURRENT) {
        if (!ctx->make_current)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                                "an adopted context without a make_current callback is made current by "
                                "its owner");
        ctx->make_current(ctx->user);
        return SC_OK;
    }
    if (!eglMakeCurrent(ctx->display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx->egl))
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "eglMakeCurrent failed (0x%04x)",
                            (unsigned)eglGetError());
    return SC_OK;
}

void sc_gpu_context_swap(sc_gpu_context *ctx)
{
    if (ctx && ctx->swap)
        ctx->swap(ctx->user);
}

const sc_gpu_caps *sc_gpu_context_caps(const sc_gpu_context *ctx)
{
    return ctx ? &ctx->caps : NULL;
}

int sc_gpu_context_take_errors(sc_gpu_context *ctx, sc_error *err)
{
    if (!ctx)
        return 0;
    int n = ctx->error_count;
    if (n > 0)
        sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "%d GL error(s); first: %s", n, ctx->first_error);
    ctx->error_count = 0;
    ctx->first_error[0] = '\0';
    return n;
}
