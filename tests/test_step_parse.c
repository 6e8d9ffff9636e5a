/* STEP Part 21 lexer and parser (src/io/step_lexer.c, step_parser.c, step_access.c) on small
 * hand-written exchange files: string escapes decode to the UTF-8 they stand for, complex
 * instances keep every part, $ * enumerations, typed and nested parameters read back, forward
 * references resolve, comments and line breaks anywhere are skipped with lines counted, and
 * every malformed input fails naming the line and the #id. A long generated file checks that
 * parsing is linear (it would time out, not fail, if it were quadratic: no timing assert). */
#include "support/test_util.h"

#include "io/step_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *head = "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('t'),'2;1');\n"
                          "FILE_NAME('a.stp','2026-12-18',(''),(''),'','','');\n"
                          "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n";

static sc_status parse(const char *data, step_file *f, sc_error *err)
{
    char *text = malloc(strlen(head) + strlen(data) + 64);
    sprintf(text, "%s%sENDSEC;\nEND-ISO-10303-21;\n", head, data);
    sc_status st = step_file_parse(f, "mem.stp", text, strlen(text), err);
    free(text);
    return st;
}

static const char *string_of(step_file *f, int id, int i)
{
    int e = step_find(f, id);
    assert_true(e >= 0);
    const char *s = NULL;
    assert_int_equal(step_string(f, e, f->parts[f->ent[e].part0].params, i, &s), SC_OK);
    return s;
}

static void test_strings(void **state)
{
    (void)state;
    step_file f;
    sc_error err = {0};
    /* '' quote, \\ backslash, \X2\ UTF-16 (alpha, and a surrogate pair for U+1F600),
     * \X4\ UCS-4, \X\ ISO 8859-1 byte, \S\ (char + 128), \P?\ ignored; a line break inside. */
    const char *data = "#1=PRODUCT('it''s','a\\\\b','\\X2\\03B1D83DDE00\\X0\\z','\\X4\\0001F7CA\\X0\\',"
                       "'\\X\\E9t\\S\\i','\\PA\\x\ny');\n";
    assert_int_equal(parse(data, &f, &err), SC_OK);
    assert_string_equal(string_of(&f, 1, 0), "it's");
    assert_string_equal(string_of(&f, 1, 1), "a\\b");
    assert_string_equal(string_of(&f, 1, 2), "\xCE\xB1\xF0\x9F\x98\x80z");
    assert_string_equal(string_of(&f, 1, 3), "\xF0\x9F\x9F\x8A");
    assert_string_equal(string_of(&f, 1, 4), "\xC3\xA9t\xC3\xA9");
    assert_string_equal(string_of(&f, 1, 5), "xy");
    assert_string_equal(f.schema, "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }");
    step_file_close(&f);
}

static void test_instances(void **state)
{
    (void)state;
    step_file f;
    sc_error err = {0};
    /* Forward reference (#10 uses #20 defined later), comment between tokens, complex instance,
     * $ and *, enumeration, typed parameter, nested lists, negative and exponent numbers. */
    const char *data = "#10 = B_SPLINE_CURVE_WITH_KNOTS('',2,(#20,#21,#22),.UNSPECIFIED.,.F.,.F.,(3,3),\n"
                       "  (0.,1.E0),.UNSPECIFIED.) /* a comment ; with ' quote */ ;\n"
                       "#20=CARTESIAN_POINT('',(0.,-1.5E-3,2));\n#21=CARTESIAN_POINT('',(1.,1.,0.));\n"
                       "#22=CARTESIAN_POINT('',(2.,0.,0.));\n"
                       "#30=( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) );\n"
                       "#31=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-05),#30,'d',$);\n"
                       "#32=X(((1,2),(3)),());\n";
    assert_int_equal(parse(data, &f, &err), SC_OK);
    assert_int_equal(f.n_ent, 7);
    int c = step_find(&f, 10);
    assert_int_equal(f.ent[c].line, 8); /* 7 header lines, then the instance */
    int l = f.parts[f.ent[c].part0].params, pts, n, p;
    assert_int_equal(step_list(&f, c, l, 2, &pts, &n), SC_OK);
    assert_int_equal(n, 3);
    assert_int_equal(step_node_ref(&f, c, step_child(&f, pts, 0), &p), SC_OK);
    assert_int_equal(f.ent[p].id, 20);
    double xyz[3];
    assert_int_equal(step_reals(&f, p, f.parts[f.ent[p].part0].params, 1, xyz, 3, 3, &n), SC_OK);
    assert_true(xyz[0] == 0 && xyz[1] == -1.5e-3 && xyz[2] == 2);
    const char *e;
    assert_int_equal(step_enum(&f, c, l, 3, &e), SC_OK);
    assert_string_equal(e, "UNSPECIFIED");
    /* Complex instance: three parts, found by name. */
    int u = step_find(&f, 30);
    assert_int_equal(f.ent[u].n_parts, 3);
    int si = step_part_params(&f, u, step_name_index(&f, "SI_UNIT"));
    assert_true(si >= 0);
    assert_int_equal(step_enum(&f, u, si, 0, &e), SC_OK);
    assert_string_equal(e, "MILLI");
    assert_true(step_is(&f, u, step_name_index(&f, "LENGTH_UNIT")));
    assert_false(step_is(&f, u, step_name_index(&f, "PLANE_ANGLE_UNIT")));
    /* Typed parameter reads as its number; $ as an unset reference. */
    int m = step_find(&f, 31), ml = f.parts[f.ent[m].part0].params, r;
    double v;
    assert_int_equal(step_real(&f, m, ml, 0, &v), SC_OK);
    assert_true(v == 1e-5);
    assert_int_equal(step_ref(&f, m, ml, 3, 1, &r), SC_OK);
    assert_int_equal(r, -1);
    /* Nested lists. */
    int x = step_find(&f, 32), xl = f.parts[f.ent[x].part0].params, outer;
    assert_int_equal(step_list(&f, x, xl, 0, &outer, &n), SC_OK);
    assert_int_equal(n, 2);
    assert_int_equal(f.par[step_child(&f, outer, 0)].u.list.count, 2);
    assert_int_equal(f.par[step_child(&f, outer, 1)].u.list.count, 1);
    assert_int_equal(step_list(&f, x, xl, 1, &outer, &n), SC_OK);
    assert_int_equal(n, 0);
    /* Accessor mismatches name the #id and line. */
    assert_int_equal(step_real(&f, c, l, 0, &v), SC_ERR_PARSE);
    assert_int_equal(err.entity, 10);
    assert_int_equal(err.line, 8);
    assert_non_null(strstr(err.message, "#10"));
    step_file_close(&f);
}

/* An unreadable instance is skipped (counted, the first reason kept with its line and #id) and
 * the parse resumes at the next line that starts an instance; `kept` instances survive. */
typedef struct bad_case {
    const char *data;
    int line, id;
    const char *what;
    int kept;
} bad_case;

static void test_errors(void **state)
{
    (void)state;
    const bad_case cases[] = {
        {"#1=A(1);\n#2=B('unterminated);\n", 9, 2, "unterminated", 1},
        {"#1=A(1);\n#2=B(1,,2);\n", 9, 2, "parameter", 1},
        {"#1=A(1)\n#2=B(1);\n", 9, 1, "';'", 1},
        {"#1=A(1);\n\n#7=B(#99);\n#7 C(1);\n", 11, 7, "'='", 2},
        {"#1=A(.X);\n", 8, 1, "enumeration", 0},
        {"#1=A(1 /* never closed\n);\n", 8, 1, "comment", 0},
        {"#1=A(\\X2\\GG\\X0\\);\n", 8, 1, "character", 0},
        {"#1=(A(1) 5);\n", 8, 1, "complex", 0},
        /* A string broken across instances: the parse resumes at #3. */
        {"#1=A('x');\n#2=B('broken);\n#3=C(1);\n#4=D(2);\n", 9, 2, "unterminated", 3},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        step_file f;
        sc_error err = {0};
        assert_int_equal(parse(cases[i].data, &f, &err), SC_OK);
        const sc_error *bad = &f.first_bad;
        print_message("case %zu: %s:%d: %s (%d skipped, %d kept)\n", i, bad->file, bad->line, bad->message,
                      f.n_bad, f.n_ent);
        assert_int_equal(f.n_bad, 1);
        assert_int_equal(bad->status, SC_ERR_PARSE);
        assert_int_equal(bad->line, cases[i].line);
        assert_int_equal(bad->entity, cases[i].id);
        assert_non_null(strstr(bad->message, cases[i].what));
        assert_string_equal(bad->file, "mem.stp");
        assert_int_equal(f.n_ent, cases[i].kept);
        step_file_close(&f);
    }
    /* Not a STEP file at all, and no DATA section. */
    step_file f;
    sc_error err = {0};
    assert_int_equal(step_file_parse(&f, "x.stp", "solid x\n", 8, &err), SC_ERR_PARSE);
    assert_int_equal(err.line, 1);
    step_file_close(&f);
    const char *nodata = "ISO-10303-21;\nHEADER;\nENDSEC;\nEND-ISO-10303-21;\n";
    assert_int_equal(step_file_parse(&f, "x.stp", nodata, strlen(nodata), &err), SC_ERR_PARSE);
    assert_non_null(strstr(err.message, "DATA"));
    step_file_close(&f);
}

/* A duplicate #id keeps the first definition (counted); an undefined reference is an error
 * when used, naming the instance that uses it. */
static void test_references(void **state)
{
    (void)state;
    step_file f;
    sc_error err = {0};
    assert_int_equal(parse("#1=A(#2,#3);\n#2=B(1);\n#2=B(2);\n", &f, &err), SC_OK);
    assert_int_equal(f.n_duplicates, 1);
    int a = step_find(&f, 1), l = f.parts[f.ent[a].part0].params, b;
    assert_int_equal(step_ref(&f, a, l, 0, 0, &b), SC_OK);
    long long v;
    assert_int_equal(step_int(&f, b, f.parts[f.ent[b].part0].params, 0, &v), SC_OK);
    assert_int_equal(v, 1);
    assert_int_equal(step_ref(&f, a, l, 1, 0, &b), SC_ERR_PARSE);
    assert_int_equal(err.entity, 1);
    assert_int_equal(err.line, 8);
    assert_non_null(strstr(err.message, "#3"));
    step_file_close(&f);
}

/* 200000 instances with references to later ones: linear parsing finishes in well under a
 * second; every instance and reference is there. */
static void test_long_file(void **state)
{
    (void)state;
    const int n = 200000;
    size_t cap = (size_t)n * 64 + 1024, len = 0;
    char *data = malloc(cap);
    for (int i = 1; i <= n; ++i)
        len += (size_t)snprintf(data + len, cap - len, "#%d=CARTESIAN_POINT('',(%d.,0.5,-1.E2),#%d);\n", i, i,
                                i < n ? i + 1 : 1);
    step_file f;
    sc_error err = {0};
    assert_int_equal(parse(data, &f, &err), SC_OK);
    free(data);
    assert_int_equal(f.n_ent, n);
    for (int i = 1; i <= n; i += 9973) {
        int e = step_find(&f, i), r;
        assert_true(e >= 0);
        assert_int_equal(f.ent[e].line, 7 + i);
        assert_int_equal(step_ref(&f, e, f.parts[f.ent[e].part0].params, 2, 0, &r), SC_OK);
        assert_int_equal(f.ent[r].id, i < n ? i + 1 : 1);
    }
    step_file_close(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strings),    cmocka_unit_test(test_instances), cmocka_unit_test(test_errors),
        cmocka_unit_test(test_references), cmocka_unit_test(test_long_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
