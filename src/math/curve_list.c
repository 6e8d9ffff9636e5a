/* Curve lists (curve_list.h). */
#include "math/curve_list.h"

#include "core/alloc.h"

#include <stdlib.h>
#include <string.h>

void sc_curve_list_free(sc_curve_list *l)
{
    for (int i = 0; i < l->n; ++i)
        sc_nurbs_curve_free(&l->c[i]);
    free(l->c);
    memset(l, 0, sizeof *l);
}

sc_status sc_curve_list_push(sc_curve_list *l, sc_nurbs_curve *c)
{
    size_t cap = (size_t)l->cap;
    if (sc_grow((void **)&l->c, &cap, (size_t)l->n + 1, sizeof *l->c)) {
        sc_nurbs_curve_free(c);
        return SC_ERR_NOMEM;
    }
    l->cap = (int)cap;
    l->c[l->n++] = *c;
    memset(c, 0, sizeof *c);
    return SC_OK;
}
