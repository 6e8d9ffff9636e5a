/* A growable list of NURBS curves that owns them: the pieces of one CAD curve (a composite, a
 * trimmed conic) or the curves of one trim loop while a reader collects them. Shared by the
 * IGES and STEP readers and the loop builder. */
#ifndef SC_MATH_CURVE_LIST_H
#define SC_MATH_CURVE_LIST_H

#include "math/nurbs.h"

typedef struct sc_curve_list {
    int n, cap;
    sc_nurbs_curve *c;
} sc_curve_list;

/* Appends *c, taking ownership (*c is zeroed). SC_ERR_NOMEM frees *c. */
sc_status sc_curve_list_push(sc_curve_list *l, sc_nurbs_curve *c);
/* Frees every curve and the array; the list is empty afterwards. */
void sc_curve_list_free(sc_curve_list *l);

#endif
