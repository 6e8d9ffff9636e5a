/* A small expression language for synthetic attribute fields, e.g.
 *   "sqrt(x^2 + y^2) * exp(-w) + 0.1*sin(2*pi*u)".
 * Variables: x y z (physical position), u v w (patch parameters). Numbers (12, 1.5, 2e-3),
 * + - * / ^ (right-associative, binds tighter than unary minus: -2^2 = -4), parentheses,
 * sin cos tan exp log sqrt abs (one argument), min max pow atan2 (two), the constant pi.
 * The text is parsed once into postfix bytecode; evaluation allocates nothing and follows IEEE
 * arithmetic (log(-1) is NaN; callers that need finite values check). */
#ifndef SC_VOLUME_EXPR_H
#define SC_VOLUME_EXPR_H

#include "splinecast/sc_status.h"

typedef struct sc_expr sc_expr;

/* Variable slots of sc_expr_eval's vars array. */
enum { SC_EXPR_X, SC_EXPR_Y, SC_EXPR_Z, SC_EXPR_U, SC_EXPR_V, SC_EXPR_W, SC_EXPR_NVARS };

/* Parses text. On a syntax error returns SC_ERR_PARSE with a message "column C: what" (C is
 * 1-based) and err->entity = C. Nesting deeper than 100 levels is rejected, not recursed into. */
sc_status sc_expr_parse(const char *text, sc_expr **out, sc_error *err);
double sc_expr_eval(const sc_expr *e, const double vars[SC_EXPR_NVARS]);
/* 1 if the expression reads any of x, y, z (then evaluating it needs the geometry). */
int sc_expr_uses_position(const sc_expr *e);
void sc_expr_destroy(sc_expr *e);

#endif
