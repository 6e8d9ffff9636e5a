#include "volume/expr.h"

#include "core/alloc.h"
#include "core/error.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_NESTING 100
/* Postfix code of an expression nested at most MAX_NESTING deep needs a bounded stack, but a
 * long flat sum does not nest; the stack bound is tracked while compiling. */
#define MAX_STACK 256

typedef enum op {
    OP_NUM,
    OP_VAR,
    OP_NEG,
    OP_ADD,
    OP_SUB,
    OP_MUL,
    OP_DIV,
    OP_POW,
    OP_SIN,
    OP_COS,
    OP_TAN,
    OP_EXP,
    OP_LOG,
    OP_SQRT,
    OP_ABS,
    OP_MIN,
    OP_MAX,
    OP_ATAN2
} op;

typedef struct instr {
    op op;
    int var;
    double num;
} instr;

struct sc_expr {
    instr *code;
    size_t n, cap;
    int uses_position;
};

typedef struct parser {
    const char *text, *p;
    sc_expr *e;
    int depth, stack, max_stack;
    sc_error *err;
    sc_status st;
} parser;

static const struct {
    const char *name;
    op op;
    int args;
} functions[] = {{"sin", OP_SIN, 1}, {"cos", OP_COS, 1},   {"tan", OP_TAN, 1},    {"exp", OP_EXP, 1},
                 {"log", OP_LOG, 1}, {"sqrt", OP_SQRT, 1}, {"abs", OP_ABS, 1},    {"min", OP_MIN, 2},
                 {"max", OP_MAX, 2}, {"pow", OP_POW, 2},   {"atan2", OP_ATAN2, 2}};
static const char variables[SC_EXPR_NVARS] = {'x', 'y', 'z', 'u', 'v', 'w'};

static int column(const parser *ps)
{
    return (int)(ps->p - ps->text) + 1;
}

static void fail(parser *ps, const char *what)
{
    if (ps->st != SC_OK)
        return;
    int col = column(ps);
    if (*ps->p)
        ps->st =
            sc_error_set(ps->err, SC_ERR_PARSE, NULL, 0, col, "column %d: %s (at '%.10s')", col, what, ps->p);
    else
        ps->st = sc_error_set(ps->err, SC_ERR_PARSE, NULL, 0, col, "column %d: %s (at end of expression)",
                              col, what);
}

/* Appends an instruction; `pops` operands are consumed and one result pushed. */
static void emit(parser *ps, op o, int var, double num, int pops)
{
    if (ps->st != SC_OK)
        return;
    if (sc_grow((void **)&ps->e->code, &ps->e->cap, ps->e->n + 1, sizeof *ps->e->code)) {
        ps->st = sc_error_set(ps->err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory compiling the expression");
        return;
    }
    ps->e->code[ps->e->n++] = (instr){o, var, num};
    ps->stack += 1 - pops;
    if (ps->stack > ps->max_stack)
        ps->max_stack = ps->stack;
    if (ps->max_stack > MAX_STACK)
        fail(ps, "expression too large");
}

static void skip_space(parser *ps)
{
    while (isspace((unsigned char)*ps->p))
        ++ps->p;
}

static int accept(parser *ps, char c)
{
    skip_space(ps);
    if (*ps->p != c)
        return 0;
    ++ps->p;
    return 1;
}

static void expression(parser *ps);

/* Numbers are scanned here rather than by strtod alone, which would also take "inf", "nan" and
 * hexadecimal forms that are not part of the language. */
static void number(parser *ps)
{
    const char *s = ps->p;
    int digits = 0;
    while (isdigit((unsigned char)*s))
        ++s, ++digits;
    if (*s == '.')
        for (++s; isdigit((unsigned char)*s); ++s)
            ++digits;
    if (!digits) {
        fail(ps, "malformed number");
        return;
    }
    if (*s == 'e' || *s == 'E') {
        const char *t = s + 1;
        if (*t == '+' || *t == '-')
            ++t;
        if (!isdigit((unsigned char)*t)) {
            ps->p = s;
            fail(ps, "malformed exponent");
            return;
        }
        while (isdigit((unsigned char)*t))
            ++t;
        s = t;
    }
    char buf[64];
    size_t len = (size_t)(s - ps->p);
    if (len >= sizeof buf) {
        fail(ps, "number too long");
        return;
    }
    memcpy(buf, ps->p, len);
    buf[len] = '\0';
    ps->p = s;
    emit(ps, OP_NUM, 0, strtod(buf, NULL), 0);
}

static void primary(parser *ps)
{
    skip_space(ps);
    const char *start = ps->p;
    if (isdigit((unsigned char)*ps->p) || *ps->p == '.') {
        number(ps);
        return;
    }
    if (accept(ps, '(')) {
        expression(ps);
        if (ps->st == SC_OK && !accept(ps, ')'))
            fail(ps, "expected ')'");
        return;
    }
    if (!isalpha((unsigned char)*ps->p)) {
        fail(ps, *ps->p ? "expected a number, variable, function or '('" : "expression ends too early");
        return;
    }
    while (isalnum((unsigned char)*ps->p) || *ps->p == '_')
        ++ps->p;
    size_t len = (size_t)(ps->p - start);
    if (len == 1)
        for (int v = 0; v < SC_EXPR_NVARS; ++v)
            if (*start == variables[v]) {
                ps->e->uses_position |= v <= SC_EXPR_Z;
                emit(ps, OP_VAR, v, 0, 0);
                return;
            }
    if (len == 2 && !strncmp(start, "pi", 2)) {
        emit(ps, OP_NUM, 0, 3.14159265358979323846, 0);
        return;
    }
    for (size_t f = 0; f < sizeof functions / sizeof functions[0]; ++f) {
        if (strlen(functions[f].name) != len || strncmp(start, functions[f].name, len))
            continue;
        if (!accept(ps, '(')) {
            fail(ps, "expected '(' after a function name");
            return;
        }
        for (int a = 0; a < functions[f].args && ps->st == SC_OK; ++a) {
            if (a > 0 && !accept(ps, ',')) {
                fail(ps, functions[f].args == 2 ? "expected ',' (this function takes two arguments)"
                                                : "expected ','");
                return;
            }
            expression(ps);
        }
        if (ps->st == SC_OK && !accept(ps, ')'))
            fail(ps,
                 functions[f].args == 1 ? "expected ')' (this function takes one argument)" : "expected ')'");
        emit(ps, functions[f].op, 0, 0, functions[f].args);
        return;
    }
    ps->p = start;
    fail(ps, "unknown name (variables are x y z u v w)");
}

static void unary(parser *ps);

/* '^' is right-associative and its exponent may carry a sign: 2^-1 = 0.5, 2^3^2 = 512. */
static void power(parser *ps)
{
    primary(ps);
    if (ps->st == SC_OK && accept(ps, '^')) {
        unary(ps);
        emit(ps, OP_POW, 0, 0, 2);
    }
}

static void unary(parser *ps)
{
    if (++ps->depth > MAX_NESTING) {
        fail(ps, "expression nested too deeply");
        return;
    }
    if (accept(ps, '-')) {
        unary(ps);
        emit(ps, OP_NEG, 0, 0, 1);
    } else if (accept(ps, '+')) {
        unary(ps);
    } else {
        power(ps);
    }
    --ps->depth;
}

static void term(parser *ps)
{
    unary(ps);
    for (;;) {
        if (ps->st != SC_OK)
            return;
        op o;
        if (accept(ps, '*'))
            o = OP_MUL;
        else if (accept(ps, '/'))
            o = OP_DIV;
        else
            return;
        unary(ps);
        emit(ps, o, 0, 0, 2);
    }
}

static void expression(parser *ps)
{
    if (++ps->depth > MAX_NESTING) {
        fail(ps, "expression nested too deeply");
        return;
    }
    term(ps);
    for (;;) {
        if (ps->st != SC_OK)
            break;
        op o;
        if (accept(ps, '+'))
            o = OP_ADD;
        else if (accept(ps, '-'))
            o = OP_SUB;
        else
            break;
        term(ps);
        emit(ps, o, 0, 0, 2);
    }
    --ps->depth;
}

sc_status sc_expr_parse(const char *text, sc_expr **out, sc_error *err)
{
    *out = NULL;
    sc_expr *e = sc_calloc(1, sizeof *e);
    if (!e)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory compiling the expression");
    parser ps = {.text = text, .p = text, .e = e, .err = err, .st = SC_OK};
    expression(&ps);
    skip_space(&ps);
    if (ps.st == SC_OK && *ps.p)
        fail(&ps, *ps.p == ')' ? "unbalanced ')'" : "expected an operator");
    if (ps.st != SC_OK) {
        sc_expr_destroy(e);
        return ps.st;
    }
    *out = e;
    return SC_OK;
}

double sc_expr_eval(const sc_expr *e, const double vars[SC_EXPR_NVARS])
{
    double s[MAX_STACK + 1];
    int top = -1;
    for (size_t i = 0; i < e->n; ++i) {
        const instr *in = &e->code[i];
        switch (in->op) {
        case OP_NUM: s[++top] = in->num; break;
        case OP_VAR: s[++top] = vars[in->var]; break;
        case OP_NEG: s[top] = -s[top]; break;
        case OP_ADD: --top, s[top] += s[top + 1]; break;
        case OP_SUB: --top, s[top] -= s[top + 1]; break;
        case OP_MUL: --top, s[top] *= s[top + 1]; break;
        case OP_DIV: --top, s[top] /= s[top + 1]; break;
        case OP_POW: --top, s[top] = pow(s[top], s[top + 1]); break;
        case OP_MIN: --top, s[top] = fmin(s[top], s[top + 1]); break;
        case OP_MAX: --top, s[top] = fmax(s[top], s[top + 1]); break;
        case OP_ATAN2: --top, s[top] = atan2(s[top], s[top + 1]); break;
        case OP_SIN: s[top] = sin(s[top]); break;
        case OP_COS: s[top] = cos(s[top]); break;
        case OP_TAN: s[top] = tan(s[top]); break;
        case OP_EXP: s[top] = exp(s[top]); break;
        case OP_LOG: s[top] = log(s[top]); break;
        case OP_SQRT: s[top] = sqrt(s[top]); break;
        case OP_ABS: s[top] = fabs(s[top]); break;
        }
    }
    return top == 0 ? s[0] : NAN;
}

int sc_expr_uses_position(const sc_expr *e)
{
    return e->uses_position;
}

void sc_expr_destroy(sc_expr *e)
{
    if (!e)
        return;
    free(e->code);
    free(e);
}
