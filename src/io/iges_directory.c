/* IGES directory entries (IGES 5.3 §2.2.4.4): two 80-column D records per entity, twenty
 * 8-column integer fields. Only the fields the importer uses are kept: type, parameter pointer
 * and line count, transform pointer, colour, form and the entity label (a group's name). The status field is
 * checked to be a number but not used: which entities are owned by others follows from the references
 * (iges_mark_used), which files get right more often than the subordinate flags. */
#include "io/iges_file.h"

#include "core/alloc.h"

#include <ctype.h>
#include <limits.h>
#include <string.h>

/* Reads field k (0-based, 8 columns) of a D record. Blank is 0; otherwise an optionally signed
 * integer with surrounding blanks. Returns 0 on garbage. */
static int field(const char *rec, int k, int *out)
{
    const char *s = rec + 8 * k;
    int i = 0;
    while (i < 8 && s[i] == ' ')
        ++i;
    int sign = 1;
    if (i < 8 && (s[i] == '-' || s[i] == '+'))
        sign = s[i++] == '-' ? -1 : 1;
    long v = 0;
    int digits = 0;
    while (i < 8 && isdigit((unsigned char)s[i]))
        v = v * 10 + (s[i++] - '0'), ++digits;
    while (i < 8 && s[i] == ' ')
        ++i;
    if (i != 8 || (digits == 0 && sign < 0))
        return 0;
    *out = (int)(sign * v);
    return 1;
}

sc_status iges_directory_parse(iges_file *f, const char *d, int n_d, int d_seq0)
{
    if (n_d % 2)
        return sc_error_set(f->err, SC_ERR_PARSE, f->path, d_seq0 + n_d, -1,
                            "directory section has an odd number of records (%d): truncated entry", n_d);
    f->n_ent = n_d / 2;
    f->ent = sc_calloc((size_t)f->n_ent, sizeof *f->ent);
    if (!f->ent)
        return sc_error_set(f->err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory for %d entities", f->n_ent);
    static const char *names[20] = {"entity type",    "parameter pointer",
                                    "structure",      "line font",
                                    "level",          "view",
                                    "transformation", "label display",
                                    "status",         "sequence",
                                    "entity type",    "line weight",
                                    "colour",         "parameter line count",
                                    "form",           "reserved",
                                    "reserved",       "label",
                                    "subscript",      "sequence"};
    for (int k = 0; k < f->n_ent; ++k) {
        const char *r[2] = {d + (size_t)(2 * k) * 80, d + (size_t)(2 * k + 1) * 80};
        int v[20] = {0};
        iges_entity *e = &f->ent[k];
        e->d_line = d_seq0 + 2 * k + 1;
        for (int j = 0; j < 20; ++j) {
            /* Fields 10/20 (sequence) and 18/19 (label, subscript) are text, not read. */
            if (j == 9 || j == 17 || j == 18 || j == 19)
                continue;
            if (!field(r[j / 10], j % 10, &v[j]))
                return sc_error_set(f->err, SC_ERR_PARSE, f->path, d_seq0 + 2 * k + 1 + j / 10, 2 * k + 1,
                                    "entity %d: directory field %d (%s) '%.8s' is not an integer", 2 * k + 1,
                                    j + 1, names[j], r[j / 10] + 8 * (j % 10));
        }
        if (v[0] != v[10])
            return sc_error_set(f->err, SC_ERR_PARSE, f->path, d_seq0 + 2 * k + 2, 2 * k + 1,
                                "entity %d: type %d on the first directory line but %d on the second",
                                2 * k + 1, v[0], v[10]);
        e->type = v[0];
        e->p_line = v[1];
        e->transform = v[6];
        e->color = v[12];
        e->p_count = v[13];
        e->form = v[14];
        const char *lab = r[1] + 8 * 7;
        int a = 0, b = 8;
        while (a < b && lab[a] == ' ')
            ++a;
        while (b > a && lab[b - 1] == ' ')
            --b;
        memcpy(e->label, lab + a, (size_t)(b - a));
    }
    return SC_OK;
}
