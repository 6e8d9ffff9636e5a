/* Material files (src/render/material/, docs/materials.md), without a GPU:
 *  - every built-in in materials/ parses, with its uniforms' types and defaults;
 *  - schema errors name the material file and the line of the offending entry (the JSON has
 *    entries on known lines; an off-by-one in the line scan fails);
 *  - the opaque test: assignments to sc_alpha (=, *=, ++, ...) make a material transparent,
 *    reads, comparisons and comments do not;
 *  - the splice keeps each material line's file line in its line map, rewrites `discard` for
 *    compute stages, and sets SC_MATERIAL_TRANSPARENT / _DISCARDS / _DISPLACEMENT;
 *  - uniforms set by name with their component count, textures from PNG files. */
#include "support/test_util.h"

#include "io/png_write.h"
#include "render/material/material.h"
#include "render/material/material_splice.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static sc_material *parse_ok(const char *json)
{
    sc_error err = {0};
    sc_material *m = NULL;
    if (sc_material_parse(json, "t.json", NULL, &m, &err) != SC_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.message);
    return m;
}

static void expect_error(const char *json, int line, const char *needle)
{
    sc_error err = {0};
    sc_material *m = NULL;
    assert_int_not_equal(sc_material_parse(json, "bad.json", NULL, &m, &err), SC_OK);
    assert_null(m);
    assert_string_equal(err.file, "bad.json");
    if (err.line != line || !strstr(err.message, needle))
        fail_msg("want line %d with '%s', got line %d: %s", line, needle, err.line, err.message);
}

static void test_builtins_parse(void **state)
{
    (void)state;
    static const struct {
        const char *file, *name;
        bool transparent;
    } builtins[] = {{"materials/pbr.json", "pbr", false},
                    {"materials/glass.json", "glass", true},
                    {"materials/xray.json", "xray", true},
                    {"materials/lens.json", "lens", true},
                    {"materials/fade.json", "fade", true},
                    {"materials/clip.json", "clip", false},
                    {"materials/fig54.json", "pbr_lens_fade_out", true}};
    for (size_t i = 0; i < sizeof builtins / sizeof builtins[0]; ++i) {
        sc_error err = {0};
        sc_material *m = NULL;
        if (sc_material_load(builtins[i].file, &m, &err) != SC_OK)
            fail_msg("%s:%d: %s", err.file, err.line, err.message);
        assert_string_equal(sc_material_name(m), builtins[i].name);
        if (sc_material_writes_alpha(m) != builtins[i].transparent)
            fail_msg("%s: writes_alpha %d", builtins[i].file, sc_material_writes_alpha(m));
        assert_true(m->stage[SC_STAGE_VISIBILITY].line_count > 0);
        sc_material_destroy(m);
    }
    sc_material *x = NULL;
    sc_error err = {0};
    assert_int_equal(sc_material_load("materials/xray.json", &x, &err), SC_OK);
    const sc_material_uniform *tint = sc_material_find_uniform(x, "tint");
    assert_non_null(tint);
    assert_int_equal(tint->type, SC_UNIFORM_VEC3);
    assert_true(tint->value[0] == 0.25f && tint->value[1] == 0.6f && tint->value[2] == 1.0f);
    sc_material_destroy(x);
}

static void test_schema_errors_name_the_line(void **state)
{
    (void)state;
    expect_error("{\n  \"name\": \"a\",\n  \"colour\": 1\n}", 3, "unknown key 'colour'");
    expect_error("{\n  \"uniforms\": [\n    {\"name\": \"a\", \"type\": \"float\"},\n"
                 "    {\"name\": \"b\", \"type\": \"mat3\"}\n  ]\n}",
                 4, "'type' must be");
    expect_error("{\n  \"uniforms\": [\n\n    {\"name\": \"sc_alpha\", \"type\": \"float\"}\n  ]\n}", 4,
                 "reserved");
    expect_error("{\"uniforms\": [{\"name\": \"v\", \"type\": \"vec3\", \"value\": [1, 2]}]}", 1,
                 "that many numbers");
    expect_error("{\n\"uniforms\": [\n{\"name\": \"v\", \"type\": \"int\", \"value\": 1.5}]}", 3, "integer");
    expect_error(
        "{\n\"uniforms\": [{\"name\": \"a\", \"type\": \"float\"},\n{\"name\": \"a\", \"type\": \"int\"}]}",
        3, "twice");
    expect_error("{\n  \"visibility\": [\n    \"sc_alpha = 0.5;\",\n    7\n  ]\n}", 4, "array of strings");
    expect_error("{\n  \"name\": \"a\",\n  \"visibility\": [\"x\",]\n}", 3, "not valid JSON");
    /* A missing texture: SC_ERR_IO naming the uniform and its line. */
    sc_error err = {0};
    sc_material *m = NULL;
    assert_int_equal(sc_material_parse("{\"uniforms\": [\n{\"name\": \"t\", \"type\": \"sampler2D\", "
                                       "\"value\": \"no-such.png\"}]}",
                                       "tex.json", "/nonexistent", &m, &err),
                     SC_ERR_IO);
    assert_non_null(strstr(err.message, "tex.json:2: uniform 't'"));
}

static void test_writes_alpha(void **state)
{
    (void)state;
    static const char *const writes[] = {"sc_alpha = 0.5;", "sc_alpha *= x;", "sc_alpha/=2.0;",
                                         "sc_alpha++;",     "--sc_alpha;",    "sc_alpha -= 0.1;",
                                         "sc_alpha += 0.1;"};
    static const char *const reads[] = {
        "x = sc_alpha;",         "if (sc_alpha == 1.0) x = 1.0;", "// sc_alpha = 0.5;",
        "/* sc_alpha = 0.5; */", "float my_sc_alpha = 1.0;",      "x = sc_alpha >= 0.5 ? 1.0 : 0.0;",
        "y = sc_alpha <= 0.5;",  "z = (sc_alpha != 0.0);"};
    for (size_t i = 0; i < sizeof writes / sizeof writes[0]; ++i)
        if (!sc_material_source_writes_alpha(writes[i]))
            fail_msg("missed a write: %s", writes[i]);
    for (size_t i = 0; i < sizeof reads / sizeof reads[0]; ++i)
        if (sc_material_source_writes_alpha(reads[i]))
            fail_msg("a read taken for a write: %s", reads[i]);
}

static void test_splice_maps_lines(void **state)
{
    (void)state;
    sc_material *m = parse_ok("{\n"
                              "  \"uniforms\": [\n"
                              "    {\"name\": \"k\", \"type\": \"float\", \"value\": 2},\n"
                              "    {\"name\": \"c\", \"type\": \"vec3\", \"value\": [1, 0, 0]}\n"
                              "  ],\n"
                              "  \"visibility\": [\n"
                              "    \"if (sc_uv.x > k)\",\n"
                              "    \"    discard;\",\n"
                              "    \"sc_albedo = c; // discard in a comment stays\"\n"
                              "  ],\n"
                              "  \"displacement\": \"sc_position.z += k;\"\n"
                              "}");
    sc_material_splice s;
    sc_error err = {0};
    assert_int_equal(sc_material_splice_build(&(sc_material_splice_desc){.program = m}, &s, &err), SC_OK);
    /* Find each material line in the methods placeholder and check its mapped line. */
    const char *methods = s.placeholders[1].value;
    const sc_shader_line_map *map = &s.maps[1];
    assert_string_equal(map->file, "t.json");
    static const struct {
        const char *text;
        int line;
    } want[] = {{"if (sc_uv.x > k)", 7},
                {"    { sc_material_discarded = true; return; };", 8},
                {"sc_albedo = c; // discard in a comment stays", 9}};
    int k = 1, found = 0;
    for (const char *p = methods; *p; ++k) {
        const char *e = strchr(p, '\n');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        for (size_t w = 0; w < sizeof want / sizeof want[0]; ++w)
            if (strlen(want[w].text) == n && !strncmp(p, want[w].text, n)) {
                assert_int_equal(map->lines[k - 1], want[w].line);
                ++found;
            }
        if (!e)
            break;
        p = e + 1;
    }
    assert_int_equal(found, 3);
    assert_non_null(strstr(s.placeholders[0].value, "uniform vec3 c;"));
    assert_non_null(strstr(s.placeholders[3].value, "sc_position.z += k;"));
    assert_string_equal(s.defines[0].value, "0"); /* no alpha write: no A-buffer path */
    assert_string_equal(s.defines[1].value, "1"); /* a displacement stage */
    assert_string_equal(s.defines[2].value, "1"); /* discards */
    sc_material_splice_free(&s);
    /* The renderer's own transparency (coverage AA) compiles the A-buffer in. */
    assert_int_equal(sc_material_splice_build(
                         &(sc_material_splice_desc){.program = m, .renderer_transparent = true}, &s, &err),
                     SC_OK);
    assert_string_equal(s.defines[0].value, "1");
    sc_material_splice_free(&s);
    sc_material_destroy(m);
}

static void test_set_uniforms_and_textures(void **state)
{
    (void)state;
    sc_material *m = parse_ok("{\"uniforms\": [{\"name\": \"v\", \"type\": \"vec2\"},"
                              "{\"name\": \"on\", \"type\": \"bool\", \"value\": true},"
                              "{\"name\": \"t\", \"type\": \"sampler2D\"}]}");
    sc_error err = {0};
    assert_int_equal(sc_material_set(m, "v", (const float[]){3, 4}, 2, &err), SC_OK);
    assert_true(sc_material_find_uniform(m, "v")->value[1] == 4.0f);
    assert_true(sc_material_find_uniform(m, "on")->value[0] == 1.0f);
    assert_int_equal(sc_material_set(m, "v", (const float[]){3}, 1, &err), SC_ERR_INVALID);
    assert_int_equal(sc_material_set(m, "nope", (const float[]){3}, 1, &err), SC_ERR_INVALID);
    assert_int_equal(sc_material_set(m, "t", (const float[]){3}, 1, &err), SC_ERR_INVALID);
    /* Default texture: one white texel. */
    const sc_material_uniform *t = sc_material_find_uniform(m, "t");
    assert_true(t->width == 1 && t->height == 1 && t->pixels[0] == 255 && t->pixels[3] == 255);
    /* A 2 x 3 PNG, rows top-down in the file, comes back bottom-up. */
    const uint8_t px[2 * 3 * 4] = {10, 0, 0, 255, 20, 0, 0, 255, 30, 0, 0, 255,
                                   40, 0, 0, 255, 50, 0, 0, 255, 60, 0, 0, 255};
    char path[] = "/tmp/sc_material_tex_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(sc_png_write(path, 2, 3, 4, px, false, &err), SC_OK);
    assert_int_equal(sc_material_set_texture(m, "t", path, &err), SC_OK);
    assert_true(t->width == 2 && t->height == 3 && t->revision == 1);
    assert_int_equal(t->pixels[0], 50); /* first stored row = the file's last */
    assert_int_equal(t->pixels[4 * 4], 10);
    remove(path);
    sc_material_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtins_parse),
        cmocka_unit_test(test_schema_errors_name_the_line),
        cmocka_unit_test(test_writes_alpha),
        cmocka_unit_test(test_splice_maps_lines),
        cmocka_unit_test(test_set_uniforms_and_textures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
