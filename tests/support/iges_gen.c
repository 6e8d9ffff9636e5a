/* IGES files for tests (iges_gen.h). */
#include "iges_gen.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void put(text *t, const char *s, size_t n)
{
    if (t->n + n + 1 > t->cap) {
        t->cap = 2 * (t->n + n + 1);
        t->s = realloc(t->s, t->cap);
    }
    memcpy(t->s + t->n, s, n);
    t->n += n;
    t->s[t->n] = '\0';
}

/* One record: data in columns 1-72, then the section letter and sequence number. */
static void record(text *t, const char *data, size_t len, char sec, int seq, const char *eol)
{
    char line[96];
    memset(line, ' ', 80);
    memcpy(line, data, len);
    snprintf(line + 72, 9, "%c%7d", sec, seq);
    put(t, line, 80);
    put(t, eol, strlen(eol));
}

const char *sc_test_iges_global = "1H,,1H;,4Htest,8Htest.igs,3Hgen,3Hgen,32,38,6,308,15,4Htest,1.0,2,2HMM,1,"
                                  "1.0,15H20261213.000000,1E-6,100.0,4Hauth,4Horgn,11,0,15H20261213.000000;";

char *sc_test_iges_text(const sc_test_iges_ent *e, int n, const char *global, const char *eol)
{
    text t = {0};
    record(&t, "splinecast test", 15, 'S', 1, eol);
    size_t gl = strlen(global);
    int g = 0;
    for (size_t i = 0; i < gl; i += 72)
        record(&t, global + i, gl - i < 72 ? gl - i : 72, 'G', ++g, eol);
    int pline = 1;
    int *start = calloc((size_t)n, sizeof(int)), *count = calloc((size_t)n, sizeof(int));
    for (int k = 0; k < n; ++k) {
        size_t len = strlen(e[k].params);
        start[k] = pline;
        count[k] = (int)((len + 63) / 64);
        pline += count[k];
    }
    for (int k = 0; k < n; ++k) {
        char d[200];
        snprintf(d, sizeof d, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", e[k].type, start[k], 0, 0, 0, 0, e[k].transform,
                 0, "00000000");
        record(&t, d, 72, 'D', 2 * k + 1, eol);
        snprintf(d, sizeof d, "%8d%8d%8d%8d%8d%8s%8s%8s%8d", e[k].type, 0, e[k].color, count[k], e[k].form,
                 "", "", "", 0);
        record(&t, d, 72, 'D', 2 * k + 2, eol);
    }
    int seq = 0;
    for (int k = 0; k < n; ++k) {
        size_t len = strlen(e[k].params);
        for (size_t i = 0; i < len; i += 64) {
            char p[80];
            memset(p, ' ', 72);
            memcpy(p, e[k].params + i, len - i < 64 ? len - i : 64);
            snprintf(p + 64, 9, "%8d", 2 * k + 1);
            record(&t, p, 72, 'P', ++seq, eol);
        }
    }
    char tt[80];
    snprintf(tt, sizeof tt, "S%7dG%7dD%7dP%7d", 1, g, 2 * n, seq);
    record(&t, tt, strlen(tt), 'T', 1, eol);
    free(start), free(count);
    return t.s;
}

int sc_test_iges_write(const char *path, const sc_test_iges_ent *e, int n)
{
    char *s = sc_test_iges_text(e, n, sc_test_iges_global, "\n");
    FILE *f = fopen(path, "w");
    int ok = f && s && fputs(s, f) >= 0;
    if (f)
        ok &= fclose(f) == 0;
    free(s);
    return ok ? 0 : -1;
}
