/* Small IGES files written by tests: the sections are generated from entity lists, so pointers
 * and line counts are right unless a test breaks them on purpose. */
#ifndef SC_TEST_IGES_GEN_H
#define SC_TEST_IGES_GEN_H

typedef struct sc_test_iges_ent {
    int type;
    const char *params; /* full parameter data "type,...;"; pointers are DE numbers 2k+1 */
    int form;
    int transform; /* DE number of a 124, 0 = none */
    int color;
} sc_test_iges_ent;

/* S(u,v) = (4u, 2v, uv) on [0,1]^2 (128), the bilinear patch most tests use. */
#define SC_TEST_IGES_BILINEAR                                                                                \
    "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.,0.,0.,4.,0.,0.,0.,2.,0.,4.,2.,1.,0.,1.,0." \
    ",1.;"

/* A global section in millimetres with resolution 1e-6. */
extern const char *sc_test_iges_global;

/* The whole file text of entities e[0..n-1] (entity k has DE number 2k+1); eol "\n", "\r\n" or
 * "" (one 80-column stream). The caller frees it. */
char *sc_test_iges_text(const sc_test_iges_ent *e, int n, const char *global, const char *eol);
/* Writes sc_test_iges_text(e, n, sc_test_iges_global, "\n") to path; 0 on success. */
int sc_test_iges_write(const char *path, const sc_test_iges_ent *e, int n);

#endif
