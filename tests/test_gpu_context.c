/* Headless GL context (src/gpu): the capability probe reports sane limits consistent with the GL
 * 4.5 minimums, a compute shader fills an SSBO that C checks value by value, an FBO clear reads
 * back exactly, KHR_debug errors are collected, timers and buffer range checks work. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "gpu/timer.h"

#include <cjson/cJSON.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <stdlib.h>
#include <string.h>

/* GL 4.5 (§23, Table 23.x) guarantees these minimums; a probe that read the wrong enum or
 * none at all would report 0 or garbage. */
static void test_caps_sane(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const sc_gpu_caps *c = sc_gpu_context_caps(gpu);
    assert_true(c->gl_major * 10 + c->gl_minor >= 45);
    assert_true(strlen(c->renderer) > 0 && strlen(c->glsl_version) > 0);
    assert_true(c->tessellation && c->compute);
    assert_true(c->max_tess_gen_level >= 64);
    assert_true(c->max_ssbo_size >= (1ll << 24));
    assert_true(c->max_compute_work_group_size[0] >= 1024 && c->max_compute_work_group_size[1] >= 1024 &&
                c->max_compute_work_group_size[2] >= 64);
    assert_true(c->max_compute_work_group_invocations >= 1024);
    assert_true(c->max_texture_size >= 16384);
    assert_true(c->max_draw_buffers >= 8);
    /* The default strategy is lock-free with early termination, on 64-bit links only where the
     * driver has 64-bit atomics (never on llvmpipe). */
    assert_int_equal(c->abuffer_insert,
                     c->int64_atomics ? SC_ABUFFER_INSERT_LOCK_FREE_ET : SC_ABUFFER_INSERT_LOCK_FREE32_ET);
    assert_true(sc_abuffer_insert_available(c, c->abuffer_insert));
    assert_int_equal(sc_abuffer_insert_available(c, SC_ABUFFER_INSERT_LOCK_FREE), c->int64_atomics);
    /* The JSON form carries the same values. */
    char *json = sc_gpu_caps_to_json(c);
    assert_non_null(json);
    cJSON *root = cJSON_Parse(json);
    assert_non_null(root);
    assert_string_equal(cJSON_GetObjectItem(root, "renderer")->valuestring, c->renderer);
    cJSON *limits = cJSON_GetObjectItem(root, "limits");
    assert_int_equal(cJSON_GetObjectItem(limits, "max_tess_gen_level")->valueint, c->max_tess_gen_level);
    cJSON *variants = cJSON_GetObjectItem(root, "variants");
    assert_string_equal(cJSON_GetObjectItem(variants, "abuffer_insert")->valuestring,
                        sc_abuffer_insert_name(c->abuffer_insert));
    cJSON_Delete(root);
    free(json);
    sc_test_gpu_assert_clean(gpu);
}

static const sc_embedded_shader fill_files[] = {
    {"test/fill.glsl",
     "#version 450 core\n"
     "layout(local_size_x = 64) in;\n"
     "layout(std430, binding = 0) buffer Out { uvec2 v[]; };\n"
     "uniform uint n;\n"
     "void main() {\n"
     "    uint i = gl_GlobalInvocationID.x;\n"
     "    if (i >= n) return;\n"
     "    v[i] = uvec2(i * 2654435761u ^ (i >> 3), floatBitsToUint(float(i) * 0.5 + 1.0));\n"
     "}\n"},
    {NULL, NULL}};

/* Every element of an SSBO written by a compute shader equals the C value of the same function:
 * an integer hash (exact) and float(i)*0.5+1 (exact in float for i < 2^23). n is not a multiple
 * of the work-group size, so a missing bounds check or a short dispatch shows. */
static void test_compute_fills_ssbo(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const unsigned n = 100003;
    sc_error err = {0};
    GLuint prog = 0;
    assert_int_equal(
        sc_shader_program_create(
            &(sc_program_desc){.compute = "test/fill.glsl", .compose = {.files = fill_files}}, &prog, &err),
        SC_OK);
    sc_gpu_buffer buf;
    /* One extra element past n must stay untouched (zero). */
    assert_int_equal(sc_gpu_buffer_create(&buf, (n + 1) * 8, NULL, &err), SC_OK);
    sc_gpu_timer *timer = NULL;
    assert_int_equal(sc_gpu_timer_create(1, &timer, &err), SC_OK);
    glUseProgram(prog);
    glUniform1ui(glGetUniformLocation(prog, "n"), n);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf.id);
    sc_gpu_timer_begin(timer, 0);
    glDispatchCompute((n + 63) / 64, 1, 1);
    sc_gpu_timer_end(timer, 0);
    unsigned *out = malloc((n + 1) * 8);
    assert_int_equal(sc_gpu_buffer_read(&buf, 0, (n + 1) * 8, out, &err), SC_OK);
    for (unsigned i = 0; i < n; ++i) {
        float f = (float)i * 0.5f + 1.0f;
        unsigned fb;
        memcpy(&fb, &f, 4);
        if (out[2 * i] != (i * 2654435761u ^ (i >> 3)) || out[2 * i + 1] != fb)
            fail_msg("element %u: got (%u, %u), want (%u, %u)", i, out[2 * i], out[2 * i + 1],
                     i * 2654435761u ^ (i >> 3), fb);
    }
    assert_int_equal(out[2 * n], 0);
    assert_int_equal(out[2 * n + 1], 0);
    double ms = sc_gpu_timer_ms(timer, 0);
    assert_true(ms >= 0.0);
    assert_true(sc_gpu_timer_ms(timer, 0) < 0.0); /* consumed: a stale result is not reported twice */
    free(out);
    sc_gpu_timer_destroy(timer);
    sc_gpu_buffer_destroy(&buf);
    glDeleteProgram(prog);
    sc_test_gpu_assert_clean(gpu);
}

/* An FBO cleared to values exactly representable in the targets reads back bit-exactly:
 * k/255 in RGBA8 and 3.5 / -0.25 in R32F. */
static void test_fbo_clear_readback(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    const int w = 37, h = 21;
    sc_error err = {0};
    sc_gpu_texture color, depth;
    assert_int_equal(sc_gpu_texture_create(&color, w, h, GL_RGBA8, &err), SC_OK);
    assert_int_equal(sc_gpu_texture_create(&depth, w, h, GL_R32F, &err), SC_OK);
    GLuint fbo;
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, color.id, 0);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT1, depth.id, 0);
    const GLenum draw[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1}; /* clear indexes draw buffers */
    glNamedFramebufferDrawBuffers(fbo, 2, draw);
    assert_int_equal(glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER), GL_FRAMEBUFFER_COMPLETE);
    const GLfloat c[4] = {51.0f / 255, 102.0f / 255, 204.0f / 255, 1.0f};
    const GLfloat d[4] = {3.5f, 0, 0, 0};
    glClearNamedFramebufferfv(fbo, GL_COLOR, 0, c);
    glClearNamedFramebufferfv(fbo, GL_COLOR, 1, d);
    unsigned char *px = malloc((size_t)w * h * 4);
    float *fl = malloc((size_t)w * h * 4);
    assert_int_equal(sc_gpu_texture_read(&color, GL_RGBA, GL_UNSIGNED_BYTE, (size_t)w * h * 4, px, &err),
                     SC_OK);
    assert_int_equal(sc_gpu_texture_read(&depth, GL_RED, GL_FLOAT, (size_t)w * h * 4, fl, &err), SC_OK);
    for (int i = 0; i < w * h; ++i) {
        if (px[4 * i] != 51 || px[4 * i + 1] != 102 || px[4 * i + 2] != 204 || px[4 * i + 3] != 255)
            fail_msg("pixel %d: %d %d %d %d", i, px[4 * i], px[4 * i + 1], px[4 * i + 2], px[4 * i + 3]);
        assert_true(fl[i] == 3.5f);
    }
    free(px);
    free(fl);
    glDeleteFramebuffers(1, &fbo);
    sc_gpu_texture_destroy(&color);
    sc_gpu_texture_destroy(&depth);
    sc_test_gpu_assert_clean(gpu);
}

/* A deliberate GL error is collected by the debug callback and reported once. */
static void test_debug_errors_collected(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_test_gpu_assert_clean(gpu);
    glEnable(0x1234); /* not a capability: GL_INVALID_ENUM */
    sc_error err = {0};
    assert_true(sc_gpu_context_take_errors(gpu, &err) >= 1);
    assert_int_equal(err.status, SC_ERR_GPU);
    assert_non_null(strstr(err.message, "GL debug"));
    glGetError(); /* the error flag itself is separate from the debug message */
    assert_int_equal(sc_gpu_context_take_errors(gpu, NULL), 0);
}

/* Out-of-range and absurd requests are sc_errors, not GL errors. */
static void test_buffer_validation(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_gpu_buffer buf;
    assert_int_equal(sc_gpu_buffer_create(&buf, 0, NULL, &err), SC_ERR_INVALID);
    assert_int_equal(sc_gpu_buffer_create(&buf, 16, NULL, &err), SC_OK);
    unsigned v[8];
    assert_int_equal(sc_gpu_buffer_read(&buf, 8, 16, v, &err), SC_ERR_INVALID);
    assert_int_equal(sc_gpu_buffer_upload(&buf, 17, 0, v, &err), SC_ERR_INVALID);
    const unsigned in[2] = {7, 9};
    assert_int_equal(sc_gpu_buffer_upload(&buf, 8, 8, in, &err), SC_OK);
    assert_int_equal(sc_gpu_buffer_read(&buf, 0, 16, v, &err), SC_OK);
    assert_int_equal(v[0], 0);
    assert_int_equal(v[2], 7);
    assert_int_equal(v[3], 9);
    sc_gpu_buffer_destroy(&buf);
    sc_gpu_texture tex;
    assert_int_equal(sc_gpu_texture_create(&tex, 0, 4, GL_RGBA8, &err), SC_ERR_INVALID);
    sc_test_gpu_assert_clean(gpu);
}

/* Forcing the EGL device platform either works (a GPU) or fails with SC_ERR_GPU naming the
 * platform (llvmpipe's software device is skipped on purpose); it never crashes. The group's
 * context is current again afterwards. */
static void test_device_platform_clear_failure(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_gpu_context *dev = NULL;
    sc_status st = sc_gpu_context_create(&(sc_gpu_desc){.platform = SC_GPU_PLATFORM_DEVICE}, &dev, &err);
    if (st == SC_OK) {
        assert_string_equal(sc_gpu_context_caps(dev)->platform, "egl-device");
        sc_gpu_context_destroy(dev);
    } else {
        assert_int_equal(st, SC_ERR_GPU);
        assert_null(dev);
        assert_non_null(strstr(err.message, "egl-device"));
    }
    assert_int_equal(sc_gpu_context_make_current(gpu, &err), SC_OK);
    sc_test_gpu_assert_clean(gpu);
}

/* Two headless contexts share EGL's one display: destroying the second must leave the first
 * usable (an eglTerminate in destroy would take the shared display with it). */
static void test_second_context_leaves_first_alive(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_gpu_context *other = NULL;
    assert_int_equal(sc_gpu_context_create(&(sc_gpu_desc){0}, &other, &err), SC_OK);
    sc_gpu_context_destroy(other);
    assert_int_equal(sc_gpu_context_make_current(gpu, &err), SC_OK);
    sc_gpu_buffer buf;
    assert_int_equal(sc_gpu_buffer_create(&buf, 64, NULL, &err), SC_OK);
    sc_gpu_buffer_fill_u32(&buf, 0xdeadbeefu);
    unsigned v[16];
    assert_int_equal(sc_gpu_buffer_read(&buf, 0, sizeof v, v, &err), SC_OK);
    for (int i = 0; i < 16; ++i)
        assert_int_equal(v[i], 0xdeadbeefu);
    sc_gpu_buffer_destroy(&buf);
    sc_test_gpu_assert_clean(gpu);
}

static int g_current_calls, g_swap_calls;
static void count_current(void *user)
{
    (void)user;
    ++g_current_calls;
}
static void count_swap(void *user)
{
    (void)user;
    ++g_swap_calls;
}

/* SC_GPU_CURRENT adopts the context current on the thread (here the group's headless one, as an
 * application's window context would be): same driver, the application's callbacks for make
 * current and swap, and destroying it leaves the context itself alive. With no context current it
 * fails with SC_ERR_GPU saying so, never crashes. */
static void test_adopt_current_context(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_gpu_context *adopted = NULL;
    g_current_calls = g_swap_calls = 0;
    assert_int_equal(
        sc_gpu_context_create(
            &(sc_gpu_desc){.mode = SC_GPU_CURRENT, .make_current = count_current, .swap = count_swap},
            &adopted, &err),
        SC_OK);
    assert_string_equal(sc_gpu_context_caps(adopted)->platform, "current");
    assert_string_equal(sc_gpu_context_caps(adopted)->renderer, sc_gpu_context_caps(gpu)->renderer);
    assert_int_equal(sc_gpu_context_make_current(adopted, &err), SC_OK);
    sc_gpu_context_swap(adopted);
    assert_int_equal(g_current_calls, 1);
    assert_int_equal(g_swap_calls, 1);
    sc_gpu_context_destroy(adopted);
    /* without callbacks: make_current is the owner's job, swap does nothing */
    assert_int_equal(sc_gpu_context_create(&(sc_gpu_desc){.mode = SC_GPU_CURRENT}, &adopted, &err), SC_OK);
    assert_int_equal(sc_gpu_context_make_current(adopted, &err), SC_ERR_INVALID);
    sc_gpu_context_swap(adopted);
    sc_gpu_context_destroy(adopted);
    /* the adopted context was never destroyed: GL still works on it */
    GLint major = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    assert_true(major >= 4);

    EGLDisplay display = eglGetCurrentDisplay();
    assert_true(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT));
    adopted = NULL;
    assert_int_equal(sc_gpu_context_create(&(sc_gpu_desc){.mode = SC_GPU_CURRENT}, &adopted, &err),
                     SC_ERR_GPU);
    assert_null(adopted);
    assert_non_null(strstr(err.message, "no OpenGL context is current"));
    assert_int_equal(sc_gpu_context_make_current(gpu, &err), SC_OK);
    sc_test_gpu_assert_clean(gpu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_caps_sane),
        cmocka_unit_test(test_compute_fills_ssbo),
        cmocka_unit_test(test_fbo_clear_readback),
        cmocka_unit_test(test_debug_errors_collected),
        cmocka_unit_test(test_buffer_validation),
        cmocka_unit_test(test_device_platform_clear_failure),
        cmocka_unit_test(test_adopt_current_context),
        cmocka_unit_test(test_second_context_leaves_first_alive),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
