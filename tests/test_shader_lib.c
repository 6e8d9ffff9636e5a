/* Shader composer (src/gpu/shader_lib.c): nested includes resolved once each, placeholders
 * spliced, and compile errors reported at the ORIGINAL file and line — checked against the
 * driver (llvmpipe) with shaders whose broken line is known, and the log mapping for the other
 * vendors' formats on fixed strings. */
#include "support/test_gpu.h"
#include "support/test_util.h"

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"

#include <epoxy/gl.h>

#include <stdio.h>
#include <string.h>

static const sc_embedded_shader files[] = {
    {"main.glsl", "#version 450 core\n"
                  "#include \"common/a.glsl\"\n"
                  "#include \"common/b.glsl\"\n"
                  "layout(local_size_x = 1) in;\n"
                  "layout(std430, binding = 0) buffer Out { int v[]; };\n"
                  "@extra_functions@ // a comment may mention @unknown@ freely\n"
                  "void main() {\n"
                  "    v[0] = fa();\n"
                  "    v[1] = fb();\n"
                  "    v[2] = fc();\n"
                  "    v[3] = @value@;\n"
                  "    v[4] = extra();\n"
                  "    v[5] = SC_TEST_DEFINE;\n"
                  "}\n"},
    /* a is included by main and again by b: the second include must be dropped; b and c include
     * each other. */
    {"common/a.glsl", "// marker-a\nint fa() { return 11; }\n"},
    {"common/b.glsl",
     "#include \"common/a.glsl\"\n#include \"common/c.glsl\"\nint fb() { return fa() + 10; }\n"},
    {"common/c.glsl",
     "// marker-c\n#include \"common/b.glsl\"\nint fc() { return 33; }"}, /* cycle + no final \n */
    {"broken_top.glsl", "#version 450 core\n"
                        "#include \"common/a.glsl\"\n"
                        "layout(local_size_x = 1) in;\n"
                        "void main() {\n"
                        "    int x = fa();\n"
                        "    x = undefined_name;\n" /* line 6 */
                        "}\n"},
    {"broken_inc.glsl", "#version 450 core\n"
                        "#include \"common/a.glsl\"\n"
                        "#include \"common/bad.glsl\"\n"
                        "layout(local_size_x = 1) in;\n"
                        "void main() { }\n"},
    {"common/bad.glsl", "// comment\n"
                        "\n"
                        "int bad() {\n"
                        "    return 1 +;\n" /* line 4 */
                        "}\n"},
    {"missing.glsl", "#version 450 core\n"
                     "layout(local_size_x = 1) in;\n"
                     "#include \"common/nope.glsl\"\n"
                     "void main() { }\n"},
    {"placeholder.glsl", "#version 450 core\n"
                         "layout(local_size_x = 1) in;\n"
                         "@body@\n"
                         "void main() { }\n"},
    {"noversion.glsl", "layout(local_size_x = 1) in;\nvoid main() { }\n"},
    {NULL, NULL}};

static const sc_embedded_shader stages[] = {
    {"st/v.glsl",
     "#version 450 core\nlayout(location = 0) in vec2 p;\nvoid main() { gl_Position = vec4(p, 0, 1); }\n"},
    {"st/tc.glsl", "#version 450 core\n"
                   "layout(vertices = 3) out;\n"
                   "void main() {\n"
                   "    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;\n"
                   "    gl_TessLevelOuter[0] = gl_TessLevelOuter[1] = gl_TessLevelOuter[2] = 4.0;\n"
                   "    gl_TessLevelInner[0] = 4.0;\n"
                   "}\n"},
    {"st/te.glsl",
     "#version 450 core\n"
     "layout(triangles) in;\n"
     "void main() {\n"
     "    gl_Position = gl_TessCoord.x * gl_in[0].gl_Position + gl_TessCoord.y * gl_in[1].gl_Position +\n"
     "                  gl_TessCoord.z * gl_in[2].gl_Position;\n"
     "}\n"},
    {"st/g.glsl", "#version 450 core\n"
                  "layout(triangles) in;\n"
                  "layout(triangle_strip, max_vertices = 3) out;\n"
                  "void main() {\n"
                  "    for (int i = 0; i < 3; ++i) { gl_Position = gl_in[i].gl_Position; EmitVertex(); }\n"
                  "    @geometry_extra@\n"
                  "}\n"},
    {"st/f.glsl", "#version 450 core\nout vec4 c;\nvoid main() { c = vec4(1); }\n"},
    {NULL, NULL}};

/* Every stage kind compiles and links through the composer; an error in the geometry stage
 * (spliced through a placeholder on line 6) names that stage, file and line. */
static void test_all_stages(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_shader_define extra = {"geometry_extra", "EndPrimitive();"};
    sc_program_desc d = {.vertex = "st/v.glsl",
                         .tess_control = "st/tc.glsl",
                         .tess_eval = "st/te.glsl",
                         .geometry = "st/g.glsl",
                         .fragment = "st/f.glsl",
                         .compose = {.files = stages, .placeholders = &extra, .placeholder_count = 1}};
    GLuint prog = 0;
    if (sc_shader_program_create(&d, &prog, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    GLint n = 0;
    glGetProgramiv(prog, GL_ATTACHED_SHADERS, &n);
    assert_int_equal(n, 0); /* shaders are detached and deleted once linked */
    glDeleteProgram(prog);
    extra.value = "EndPrimitive(q);";
    assert_int_equal(sc_shader_program_create(&d, &prog, &err), SC_ERR_GPU);
    assert_string_equal(err.file, "st/g.glsl");
    assert_int_equal(err.line, 6);
    assert_non_null(strstr(err.message, "geometry shader"));
    sc_gpu_context_take_errors(gpu, NULL);
    /* Compute together with graphics stages is refused before compiling anything. */
    d.compute = "st/v.glsl";
    assert_int_equal(sc_shader_program_create(&d, &prog, &err), SC_ERR_INVALID);
    sc_test_gpu_assert_clean(gpu);
}

static int count(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *p = hay; (p = strstr(p, needle)); p += strlen(needle))
        ++n;
    return n;
}

static const sc_shader_define placeholders[] = {
    {"value", "40 + 4"},
    {"extra_functions", "int extra() {\n    return 55;\n}\n"},
};
static const sc_shader_define defines[] = {{"SC_TEST_DEFINE", "66"}};

/* Composition: each file appears once although a is included twice and b/c include each other;
 * the program built from it returns the values of every included function, the inline and the
 * multi-line placeholder and the define — so nothing was dropped or duplicated (a duplicate
 * definition would not compile). */
static void test_includes_and_placeholders(void **state)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    sc_shader_compose_desc cd = {.files = files,
                                 .placeholders = placeholders,
                                 .placeholder_count = 2,
                                 .defines = defines,
                                 .define_count = 1};
    sc_shader_source src;
    assert_int_equal(sc_shader_compose("main.glsl", &cd, &src, &err), SC_OK);
    assert_int_equal(count(src.text, "marker-a"), 1);
    assert_int_equal(count(src.text, "marker-c"), 1);
    assert_int_equal(count(src.text, "int fb()"), 1);
    assert_int_equal(count(src.text, "@value@"), 0);
    assert_int_equal(count(src.text, "@extra_functions@"), 0);
    assert_int_equal(count(src.text, "@unknown@"), 1); /* in a comment: copied, not an error */
    assert_int_equal(src.file_count, 5);               /* main, a, b, c, @extra_functions@ */
    assert_string_equal(src.files[0], "main.glsl");
    assert_string_equal(src.files[4], "@extra_functions@");
    sc_shader_source_free(&src);

    GLuint prog = 0;
    assert_int_equal(
        sc_shader_program_create(&(sc_program_desc){.compute = "main.glsl", .compose = cd}, &prog, &err),
        SC_OK);
    sc_gpu_buffer buf;
    assert_int_equal(sc_gpu_buffer_create(&buf, 6 * sizeof(int), NULL, &err), SC_OK);
    glUseProgram(prog);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf.id);
    glDispatchCompute(1, 1, 1);
    int v[6];
    assert_int_equal(sc_gpu_buffer_read(&buf, 0, sizeof v, v, &err), SC_OK);
    const int want[6] = {11, 21, 33, 44, 55, 66};
    for (int i = 0; i < 6; ++i)
        assert_int_equal(v[i], want[i]);
    sc_gpu_buffer_destroy(&buf);
    glDeleteProgram(prog);
    sc_test_gpu_assert_clean(gpu);
}

static void expect_compile_error(void **state, const char *path, const sc_shader_compose_desc *cd,
                                 const char *file, int line)
{
    sc_gpu_context *gpu = sc_test_gpu(state);
    sc_error err = {0};
    GLuint prog = 7;
    assert_int_equal(
        sc_shader_program_create(&(sc_program_desc){.compute = path, .compose = *cd}, &prog, &err),
        SC_ERR_GPU);
    assert_int_equal(prog, 0);
    if (strcmp(err.file, file) || err.line != line)
        fail_msg("error reported at %s:%d, want %s:%d (%s)", err.file, err.line, file, line, err.message);
    /* The mapped log names the file too, not the driver's numeric source string. */
    assert_non_null(strstr(err.message, file));
    sc_gpu_context_take_errors(gpu, NULL); /* the driver may also report the failure as debug output */
}

/* A broken line after an include (line numbers must be restored after the included text), in an
 * included file, and inside a multi-line placeholder value. */
static void test_errors_point_at_original_line(void **state)
{
    sc_shader_compose_desc cd = {.files = files};
    expect_compile_error(state, "broken_top.glsl", &cd, "broken_top.glsl", 6);
    expect_compile_error(state, "broken_inc.glsl", &cd, "common/bad.glsl", 4);
    const sc_shader_define body = {"body", "int f() {\n    return q;\n}"};
    cd.placeholders = &body, cd.placeholder_count = 1;
    expect_compile_error(state, "placeholder.glsl", &cd, "@body@", 2);
}

/* Composition errors are found before the driver sees the text and name the including line. */
static void test_compose_errors(void **state)
{
    (void)state;
    sc_error err = {0};
    sc_shader_source src;
    sc_shader_compose_desc cd = {.files = files};
    assert_int_equal(sc_shader_compose("missing.glsl", &cd, &src, &err), SC_ERR_PARSE);
    assert_string_equal(err.file, "missing.glsl");
    assert_int_equal(err.line, 3);
    assert_non_null(strstr(err.message, "common/nope.glsl"));
    assert_null(src.text);

    assert_int_equal(sc_shader_compose("placeholder.glsl", &cd, &src, &err), SC_ERR_PARSE);
    assert_string_equal(err.file, "placeholder.glsl");
    assert_int_equal(err.line, 3);
    assert_non_null(strstr(err.message, "@body@"));

    /* A chain of 40 nested includes stops at the depth limit with the including line named. */
    sc_embedded_shader chain[42];
    char names[41][32], sources[41][64];
    for (int i = 0; i <= 40; ++i) {
        snprintf(names[i], sizeof names[i], "chain/%d.glsl", i);
        if (i == 0)
            snprintf(sources[i], sizeof sources[i], "#version 450 core\n#include \"chain/1.glsl\"\n");
        else
            snprintf(sources[i], sizeof sources[i], "// %d\n#include \"chain/%d.glsl\"\n", i, i + 1);
        chain[i] = (sc_embedded_shader){names[i], sources[i]};
    }
    chain[41] = (sc_embedded_shader){NULL, NULL};
    sc_shader_compose_desc deep = {.files = chain};
    assert_int_equal(sc_shader_compose("chain/0.glsl", &deep, &src, &err), SC_ERR_PARSE);
    assert_non_null(strstr(err.message, "deeper"));
    assert_int_equal(err.line, 2);

    assert_int_equal(sc_shader_compose("noversion.glsl", &cd, &src, &err), SC_ERR_PARSE);
    assert_int_equal(err.line, 1);
    assert_int_equal(sc_shader_compose("absent.glsl", &cd, &src, &err), SC_ERR_IO);
}

/* The log mapper understands the three vendors' location formats, maps composed lines through
 * the source map and leaves other lines alone. */
static void test_map_log_formats(void **state)
{
    (void)state;
    char *names[] = {"top.glsl", "common/x.glsl"};
    int line_file[] = {0, 1, 1, 0};
    int line_number[] = {1, 1, 2, 3};
    sc_shader_source src = {
        .files = names, .file_count = 2, .line_file = line_file, .line_number = line_number, .line_count = 4};
    char buf[512], file[64];
    int line = 0;
    assert_int_equal(
        sc_shader_map_log(&src, "0:3(5): error: `q' undeclared\n", buf, sizeof buf, file, sizeof file, &line),
        1);
    assert_string_equal(buf, "common/x.glsl:2: error: `q' undeclared\n");
    assert_int_equal(line, 2);
    assert_int_equal(sc_shader_map_log(&src, "0(2) : error C1008: undefined variable \"q\"", buf, sizeof buf,
                                       file, sizeof file, &line),
                     1);
    assert_string_equal(buf, "common/x.glsl:1: error C1008: undefined variable \"q\"\n");
    assert_int_equal(sc_shader_map_log(&src, "ERROR: 0:4: 'q' : undeclared identifier\nnote\n", buf,
                                       sizeof buf, file, sizeof file, &line),
                     1);
    assert_string_equal(file, "top.glsl");
    assert_int_equal(line, 3);
    assert_string_equal(buf, "top.glsl:3: 'q' : undeclared identifier\nnote\n");
    /* A line outside the map is not invented into a location. */
    assert_int_equal(sc_shader_map_log(&src, "0:9(1): error: x\n", buf, sizeof buf, file, sizeof file, &line),
                     0);
    assert_string_equal(buf, "0:9(1): error: x\n");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_includes_and_placeholders),
        cmocka_unit_test(test_errors_point_at_original_line),
        cmocka_unit_test(test_compose_errors),
        cmocka_unit_test(test_map_log_formats),
        cmocka_unit_test(test_all_stages),
    };
    return cmocka_run_group_tests(tests, sc_test_gpu_setup, sc_test_gpu_teardown);
}
