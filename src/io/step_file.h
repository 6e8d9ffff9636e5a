/* Internal state shared by the STEP reader's files (step_*.c): the lexer over one ISO 10303-21
 * exchange file, the entity table of its DATA section and the parameter accessors every
 * converter uses.
 *
 * The file is read once into memory and parsed in one linear pass: every instance becomes an
 * entity (its #id, the line it starts on, one or more parts — a complex instance
 * `#5 = (A(..) B(..))` has several, a simple one exactly one) and its parameters become nodes of
 * one arena. A list node points to its first child; siblings are chained by `next`, so nested
 * lists need no second pass. References stay #ids until used and are resolved through a hash
 * table, so forward references cost nothing. Every access is checked and errors name the #id,
 * its line and its type. Chains that can recurse (composite curves, offsets of offsets,
 * assemblies) carry a depth bounded by STEP_MAX_DEPTH. */
#ifndef SC_IO_STEP_FILE_H
#define SC_IO_STEP_FILE_H

#include "core/error.h"
#include "splinecast/sc_status.h"

#include <stddef.h>

/* Deepest chain of references a converter follows (cycles in a corrupt file end here). */
#define STEP_MAX_DEPTH 64

/* --- lexer (step_lexer.c) ------------------------------------------------------------------ */

typedef enum step_tok {
    STEP_TOK_EOF = 0,
    STEP_TOK_KEYWORD, /* entity or type name, upper case (user-defined ones start with '!') */
    STEP_TOK_REF,     /* #123 */
    STEP_TOK_INT,
    STEP_TOK_REAL,
    STEP_TOK_STRING, /* decoded to UTF-8 into the lexer's text buffer */
    STEP_TOK_ENUM,   /* .NAME. (name without the dots) */
    STEP_TOK_BINARY, /* "..." (kept as written) */
    STEP_TOK_LPAREN,
    STEP_TOK_RPAREN,
    STEP_TOK_COMMA,
    STEP_TOK_SEMI,
    STEP_TOK_EQUALS,
    STEP_TOK_DOLLAR, /* unset */
    STEP_TOK_STAR,   /* derived */
    STEP_TOK_ERROR   /* message in the lexer's text buffer */
} step_tok;

typedef struct step_lexer {
    const char *p, *end;
    int line;
    step_tok tok;
    int tok_line;
    long long ival; /* INT, REF */
    double rval;    /* REAL (and INT as a double) */
    char *text;     /* KEYWORD, STRING, ENUM, BINARY, ERROR: NUL-terminated */
    size_t text_len, text_cap;
    int nomem;
} step_lexer;

void step_lexer_init(step_lexer *lx, const char *buf, size_t len);
void step_lexer_free(step_lexer *lx);
/* Reads the next token into lx->tok (and its value). Comments are skipped. */
step_tok step_lexer_next(step_lexer *lx);

/* --- entity table (step_parser.c) --------------------------------------------------------- */

typedef enum step_kind {
    STEP_P_UNSET,   /* $ */
    STEP_P_DERIVED, /* * */
    STEP_P_INT,
    STEP_P_REAL,
    STEP_P_STRING,
    STEP_P_ENUM,
    STEP_P_BINARY,
    STEP_P_REF,
    STEP_P_LIST,
    STEP_P_TYPED /* TYPE_NAME(value): `name` is the type, the value is the first child */
} step_kind;

typedef struct step_param {
    int kind;
    int next; /* next sibling in the enclosing list, -1 at the end */
    int name; /* TYPED: interned type name */
    union {
        double real; /* REAL */
        long long i; /* INT; REF: the #id; STRING, ENUM, BINARY: offset into step_file.strings */
        struct {
            int first; /* LIST, TYPED: first child, -1 if none */
            int count; /* LIST: number of children */
        } list;
    } u;
} step_param;

typedef struct step_part {
    int type;   /* interned name */
    int params; /* LIST node of the part's parameters */
} step_part;

typedef struct step_entity {
    int id;    /* #id */
    int line;  /* line of the instance's '#' */
    int part0; /* first of n_parts consecutive parts */
    int n_parts;
} step_entity;

typedef struct step_file {
    const char *path;
    sc_error *err;
    char *buf; /* whole file */
    size_t len;

    step_entity *ent;
    int n_ent, cap_ent;
    step_part *parts;
    int n_parts, cap_parts;
    step_param *par;
    int n_par, cap_par;
    char *strings; /* NUL-terminated decoded strings, enumeration names */
    size_t n_str, cap_str;

    char **names; /* interned type names */
    int n_names, cap_names;
    int *name_hash; /* open addressing, name index + 1, 0 = empty */
    int name_hash_cap;

    int *id_hash; /* open addressing over #ids: entity index + 1, 0 = empty */
    int id_hash_cap;

    char schema[128];   /* first FILE_SCHEMA name */
    int n_duplicates;   /* instances whose #id was already defined (the first one is used) */
    int n_bad;          /* instances skipped as unreadable (the parse resumed at the next line's #id =) */
    sc_error first_bad; /* why the first one was skipped */
} step_file;

/* Reads and parses path. On failure err names the file and line (and #id where known). */
sc_status step_file_open(step_file *f, const char *path, sc_error *err);
/* Parses an in-memory text (path only names it in messages); buf is copied. */
sc_status step_file_parse(step_file *f, const char *path, const char *buf, size_t len, sc_error *err);
void step_file_close(step_file *f);

/* Entity index of #id, -1 if the file has none. */
int step_find(const step_file *f, long long id);
/* Interned name index of a type name, -1 if no instance or typed parameter uses it. */
int step_name_index(const step_file *f, const char *name);
const char *step_type_name(const step_file *f, int idx); /* of the first part */

/* Parameter list node of the part of entity idx whose type is `name` (interned index); -1 when
 * the entity has no such part. For simple instances this is the instance's own parameters. */
int step_part_params(const step_file *f, int idx, int name);
/* Whether entity idx has a part of type name (name index, -1 never matches). */
int step_is(const step_file *f, int idx, int name);

/* i-th (0-based) child of a LIST node, -1 if there are fewer. Linear in i: iterate with
 * f->par[n].next where a list is long. */
int step_child(const step_file *f, int list, int i);
const char *step_str(const step_file *f, int node); /* STRING/ENUM/BINARY text, "" otherwise */

/* Fills f->err with "#id (TYPE): message" at the entity's line and returns st. */
sc_status step_fail(step_file *f, int idx, sc_status st, const char *fmt, ...) SC_PRINTF(4, 5);
/* For an error a helper left in f->err: keeps status and message, sets file/line/#id and
 * prefixes "#id (TYPE): ". */
sc_status step_blame(step_file *f, int idx, sc_status st);

/* Typed accessors of parameter i (0-based) of list node `list` belonging to entity idx; any
 * mismatch is SC_ERR_PARSE naming the entity, the parameter and what was expected. A REAL
 * accessor accepts integers and a TYPED measure wrapper (LENGTH_MEASURE(1.)). */
sc_status step_real(step_file *f, int idx, int list, int i, double *out);
sc_status step_int(step_file *f, int idx, int list, int i, long long *out);
/* A reference as an entity index (an unknown #id is an error; $ gives -1 when allow_unset). */
sc_status step_ref(step_file *f, int idx, int list, int i, int allow_unset, int *out);
/* A LIST parameter: its node and length. */
sc_status step_list(step_file *f, int idx, int list, int i, int *node, int *count);
/* An enumeration (.T. -> "T") or a string parameter; "" for $. */
sc_status step_enum(step_file *f, int idx, int list, int i, const char **out);
sc_status step_string(step_file *f, int idx, int list, int i, const char **out);
/* n reals of a LIST parameter (a cartesian point's coordinates, a direction's ratios). */
sc_status step_reals(step_file *f, int idx, int list, int i, double *out, int min_n, int max_n, int *n);
/* A reference node's entity index (node already known to be REF) or an error. */
sc_status step_node_ref(step_file *f, int idx, int node, int *out);
sc_status step_node_real(step_file *f, int idx, int node, double *out);

#endif
