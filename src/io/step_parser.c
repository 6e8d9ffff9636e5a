/* The exchange structure of an ISO 10303-21 file (Part 21 §7–10): header section, data
 * sections of simple (`#1 = NAME(...);`) and complex (`#1 = (A(...) B(...));`) instances, into
 * the entity table of step_file.h. One pass over the tokens; parameters go into one arena with
 * sibling links, #ids into a hash table built at the end (forward references resolve there).
 * Errors name the line and the #id of the instance being read. */
#include "io/step_file.h"

#include "core/alloc.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Nesting of parameter lists accepted (real files nest 3: lists of lists of points). */
#define STEP_MAX_NESTING 64

typedef struct parser {
    step_file *f;
    step_lexer lx;
    long long cur_id; /* instance being parsed, for messages; -1 in the header */
} parser;

static uint32_t hash_str(const char *s)
{
    uint32_t h = 2166136261u;
    for (; *s; ++s)
        h = (h ^ (unsigned char)*s) * 16777619u;
    return h;
}

static uint32_t hash_id(long long id)
{
    uint64_t x = (uint64_t)id * 0x9E3779B97F4A7C15ull;
    return (uint32_t)(x >> 32);
}

static sc_status perr(parser *ps, sc_status st, const char *fmt, const char *arg)
{
    char msg[400];
    snprintf(msg, sizeof msg, fmt, arg);
    if (ps->cur_id >= 0)
        return sc_error_set(ps->f->err, st, ps->f->path, ps->lx.tok_line, (int)ps->cur_id, "#%lld: %s",
                            ps->cur_id, msg);
    return sc_error_set(ps->f->err, st, ps->f->path, ps->lx.tok_line, -1, "%s", msg);
}

static sc_status nomem(parser *ps)
{
    return perr(ps, SC_ERR_NOMEM, "%s", "out of memory");
}

static sc_status tok_error(parser *ps, const char *expected)
{
    if (ps->lx.tok == STEP_TOK_ERROR)
        return perr(ps, SC_ERR_PARSE, "%s", ps->lx.text);
    if (ps->lx.tok == STEP_TOK_EOF) {
        char msg[160];
        snprintf(msg, sizeof msg, "unexpected end of file (expected %s)", expected);
        return perr(ps, SC_ERR_PARSE, "%s", msg);
    }
    return perr(ps, SC_ERR_PARSE, "expected %s", expected);
}

/* Index of name in the interned names, or -1 with *slot the free hash slot it would take. */
static int name_slot(const step_file *f, const char *name, uint32_t *slot)
{
    uint32_t mask = (uint32_t)(f->name_hash_cap - 1), k = hash_str(name) & mask;
    while (f->name_hash[k]) {
        int i = f->name_hash[k] - 1;
        if (strcmp(f->names[i], name) == 0)
            return i;
        k = (k + 1) & mask;
    }
    *slot = k;
    return -1;
}

/* Interns name; returns its index or -1 on allocation failure. */
static int intern(step_file *f, const char *name)
{
    if (2 * (f->n_names + 1) > f->name_hash_cap) {
        int cap = f->name_hash_cap ? 2 * f->name_hash_cap : 256;
        int *h = sc_calloc((size_t)cap, sizeof *h);
        if (!h)
            return -1;
        for (int i = 0; i < f->n_names; ++i) {
            uint32_t k = hash_str(f->names[i]) & (uint32_t)(cap - 1);
            while (h[k])
                k = (k + 1) & (uint32_t)(cap - 1);
            h[k] = i + 1;
        }
        free(f->name_hash);
        f->name_hash = h;
        f->name_hash_cap = cap;
    }
    uint32_t k = 0;
    int found = name_slot(f, name, &k);
    if (found >= 0)
        return found;
    size_t cap = (size_t)f->cap_names;
    if (sc_grow((void **)&f->names, &cap, (size_t)f->n_names + 1, sizeof *f->names))
        return -1;
    f->cap_names = (int)cap;
    size_t n = strlen(name) + 1;
    char *copy = malloc(n);
    if (!copy)
        return -1;
    memcpy(copy, name, n);
    f->names[f->n_names] = copy;
    f->name_hash[k] = f->n_names + 1;
    return f->n_names++;
}

int step_name_index(const step_file *f, const char *name)
{
    uint32_t slot;
    return f->name_hash_cap ? name_slot(f, name, &slot) : -1;
}

static int new_param(parser *ps, int kind)
{
    step_file *f = ps->f;
    size_t cap = (size_t)f->cap_par;
    if (f->n_par == INT32_MAX || sc_grow((void **)&f->par, &cap, (size_t)f->n_par + 1, sizeof *f->par))
        return -1;
    f->cap_par = (int)cap;
    step_param *p = &f->par[f->n_par];
    memset(p, 0, sizeof *p);
    p->kind = kind;
    p->next = -1;
    p->name = -1;
    return f->n_par++;
}

/* Copies the lexer's text into the string arena; returns its offset or -1. */
static long long store_text(parser *ps)
{
    step_file *f = ps->f;
    size_t n = ps->lx.text_len + 1;
    if (sc_grow((void **)&f->strings, &f->cap_str, f->n_str + n, 1))
        return -1;
    memcpy(f->strings + f->n_str, ps->lx.text, n);
    long long off = (long long)f->n_str;
    f->n_str += n;
    return off;
}

static sc_status parse_list(parser *ps, int depth, int *out);

/* One parameter starting at the current token; leaves the token after it current. */
static sc_status parse_param(parser *ps, int depth, int *out)
{
    step_lexer *lx = &ps->lx;
    int n = -1;
    switch (lx->tok) {
    case STEP_TOK_LPAREN: return parse_list(ps, depth + 1, out);
    case STEP_TOK_DOLLAR: n = new_param(ps, STEP_P_UNSET); break;
    case STEP_TOK_STAR: n = new_param(ps, STEP_P_DERIVED); break;
    case STEP_TOK_INT:
        if ((n = new_param(ps, STEP_P_INT)) >= 0)
            ps->f->par[n].u.i = lx->ival;
        break;
    case STEP_TOK_REAL:
        if ((n = new_param(ps, STEP_P_REAL)) >= 0)
            ps->f->par[n].u.real = lx->rval;
        break;
    case STEP_TOK_REF:
        if ((n = new_param(ps, STEP_P_REF)) >= 0)
            ps->f->par[n].u.i = lx->ival;
        break;
    case STEP_TOK_STRING:
    case STEP_TOK_ENUM:
    case STEP_TOK_BINARY: {
        int kind = lx->tok == STEP_TOK_STRING ? STEP_P_STRING
                   : lx->tok == STEP_TOK_ENUM ? STEP_P_ENUM
                                              : STEP_P_BINARY;
        long long off = store_text(ps);
        if (off >= 0 && (n = new_param(ps, kind)) >= 0)
            ps->f->par[n].u.i = off;
        break;
    }
    case STEP_TOK_KEYWORD: {
        /* A typed parameter, e.g. LENGTH_MEASURE(0.1) or a select value. */
        int name = intern(ps->f, lx->text);
        if (name < 0 || (n = new_param(ps, STEP_P_TYPED)) < 0)
            return nomem(ps);
        ps->f->par[n].name = name;
        if (step_lexer_next(lx) != STEP_TOK_LPAREN)
            return tok_error(ps, "'(' after a typed parameter's type");
        if (step_lexer_next(lx) == STEP_TOK_RPAREN) {
            ps->f->par[n].u.list.first = -1;
            step_lexer_next(lx);
            *out = n;
            return SC_OK;
        }
        int v;
        sc_status st = parse_param(ps, depth + 1, &v);
        if (st != SC_OK)
            return st;
        ps->f->par[n].u.list.first = v;
        ps->f->par[n].u.list.count = 1;
        if (lx->tok != STEP_TOK_RPAREN)
            return tok_error(ps, "')' closing a typed parameter");
        step_lexer_next(lx);
        *out = n;
        return SC_OK;
    }
    default: return tok_error(ps, "a parameter");
    }
    if (n < 0)
        return nomem(ps);
    step_lexer_next(lx);
    *out = n;
    return SC_OK;
}

/* '(' param, param, ... ')' with the '(' current. */
static sc_status parse_list(parser *ps, int depth, int *out)
{
    step_lexer *lx = &ps->lx;
    if (depth > STEP_MAX_NESTING)
        return perr(ps, SC_ERR_PARSE, "parameter lists nested deeper than %s", "64");
    int list = new_param(ps, STEP_P_LIST);
    if (list < 0)
        return nomem(ps);
    ps->f->par[list].u.list.first = -1;
    int last = -1, count = 0;
    if (step_lexer_next(lx) == STEP_TOK_RPAREN) {
        step_lexer_next(lx);
        *out = list;
        return SC_OK;
    }
    for (;;) {
        int c;
        sc_status st = parse_param(ps, depth, &c);
        if (st != SC_OK)
            return st;
        if (last < 0)
            ps->f->par[list].u.list.first = c;
        else
            ps->f->par[last].next = c;
        last = c;
        if (count == INT32_MAX)
            return perr(ps, SC_ERR_NOMEM, "%s", "list too long");
        count++;
        if (lx->tok == STEP_TOK_RPAREN)
            break;
        if (lx->tok != STEP_TOK_COMMA)
            return tok_error(ps, "',' or ')' in a parameter list");
        step_lexer_next(lx);
    }
    ps->f->par[list].u.list.count = count;
    step_lexer_next(lx);
    *out = list;
    return SC_OK;
}

/* NAME(params) with NAME current: one part. */
static sc_status parse_part(parser *ps, step_part *part)
{
    int name = intern(ps->f, ps->lx.text);
    if (name < 0)
        return nomem(ps);
    if (step_lexer_next(&ps->lx) != STEP_TOK_LPAREN)
        return tok_error(ps, "'(' after the entity name");
    part->type = name;
    return parse_list(ps, 0, &part->params);
}

static sc_status push_part(parser *ps, const step_part *part)
{
    step_file *f = ps->f;
    size_t cap = (size_t)f->cap_parts;
    if (f->n_parts == INT32_MAX ||
        sc_grow((void **)&f->parts, &cap, (size_t)f->n_parts + 1, sizeof *f->parts))
        return nomem(ps);
    f->cap_parts = (int)cap;
    f->parts[f->n_parts++] = *part;
    return SC_OK;
}

/* #id = ...; with the #id current. */
static sc_status parse_instance(parser *ps)
{
    step_lexer *lx = &ps->lx;
    step_file *f = ps->f;
    ps->cur_id = lx->ival;
    int line = lx->tok_line;
    if (lx->ival > INT32_MAX)
        return perr(ps, SC_ERR_PARSE, "%s", "instance number too large");
    if (step_lexer_next(lx) != STEP_TOK_EQUALS)
        return tok_error(ps, "'=' after the instance number");
    step_entity e = {.id = (int)ps->cur_id, .line = line, .part0 = f->n_parts};
    step_lexer_next(lx);
    sc_status st;
    if (lx->tok == STEP_TOK_KEYWORD) {
        step_part part;
        if ((st = parse_part(ps, &part)) || (st = push_part(ps, &part)))
            return st;
        e.n_parts = 1;
    } else if (lx->tok == STEP_TOK_LPAREN) {
        step_lexer_next(lx);
        while (lx->tok == STEP_TOK_KEYWORD) {
            step_part part;
            if ((st = parse_part(ps, &part)) || (st = push_part(ps, &part)))
                return st;
            e.n_parts++;
        }
        if (lx->tok != STEP_TOK_RPAREN || e.n_parts == 0)
            return tok_error(ps, "an entity name or ')' in a complex instance");
        step_lexer_next(lx);
    } else
        return tok_error(ps, "an entity name or '(' after '='");
    if (lx->tok != STEP_TOK_SEMI)
        return tok_error(ps, "';' ending the instance");
    size_t cap = (size_t)f->cap_ent;
    if (f->n_ent == INT32_MAX || sc_grow((void **)&f->ent, &cap, (size_t)f->n_ent + 1, sizeof *f->ent))
        return nomem(ps);
    f->cap_ent = (int)cap;
    f->ent[f->n_ent++] = e;
    ps->cur_id = -1;
    return SC_OK;
}

/* Header entities (FILE_DESCRIPTION, FILE_NAME, FILE_SCHEMA, ...) up to ENDSEC. The parts go
 * into the arena too; only the schema name is kept. */
static sc_status parse_header(parser *ps)
{
    step_lexer *lx = &ps->lx;
    for (;;) {
        if (step_lexer_next(lx) != STEP_TOK_KEYWORD)
            return tok_error(ps, "a header entity or ENDSEC");
        if (strcmp(lx->text, "ENDSEC") == 0)
            break;
        int schema = strcmp(lx->text, "FILE_SCHEMA") == 0;
        step_part part;
        sc_status st = parse_part(ps, &part);
        if (st != SC_OK)
            return st;
        if (schema && !ps->f->schema[0]) {
            const step_param *l = &ps->f->par[part.params];
            int c = l->u.list.count ? l->u.list.first : -1;
            if (c >= 0 && ps->f->par[c].kind == STEP_P_LIST && ps->f->par[c].u.list.count)
                c = ps->f->par[c].u.list.first;
            if (c >= 0 && ps->f->par[c].kind == STEP_P_STRING)
                snprintf(ps->f->schema, sizeof ps->f->schema, "%s", ps->f->strings + ps->f->par[c].u.i);
        }
        if (lx->tok != STEP_TOK_SEMI)
            return tok_error(ps, "';' after a header entity");
    }
    if (step_lexer_next(lx) != STEP_TOK_SEMI)
        return tok_error(ps, "';' after ENDSEC");
    return SC_OK;
}

static sc_status build_id_hash(parser *ps)
{
    step_file *f = ps->f;
    size_t cap = 16;
    while (cap < 2 * (size_t)f->n_ent)
        cap *= 2;
    f->id_hash = sc_calloc(cap, sizeof *f->id_hash);
    if (!f->id_hash)
        return nomem(ps);
    f->id_hash_cap = (int)cap;
    uint32_t mask = (uint32_t)(cap - 1);
    for (int i = 0; i < f->n_ent; ++i) {
        uint32_t k = hash_id(f->ent[i].id) & mask;
        while (f->id_hash[k]) {
            const step_entity *o = &f->ent[f->id_hash[k] - 1];
            if (o->id == f->ent[i].id)
                break;
            k = (k + 1) & mask;
        }
        /* A second definition of a #id (seen in real exports, repeating the first) is not
         * reachable: references go to the first, as other readers do; it is counted. */
        if (f->id_hash[k])
            f->n_duplicates++;
        else
            f->id_hash[k] = i + 1;
    }
    return SC_OK;
}

int step_find(const step_file *f, long long id)
{
    if (!f->id_hash_cap || id < 0 || id > INT32_MAX)
        return -1;
    uint32_t mask = (uint32_t)(f->id_hash_cap - 1), k = hash_id(id) & mask;
    while (f->id_hash[k]) {
        int i = f->id_hash[k] - 1;
        if (f->ent[i].id == id)
            return i;
        k = (k + 1) & mask;
    }
    return -1;
}

/* Moves the lexer to the first line after `from` that starts with "#digits =" (or ENDSEC), or
 * to the end; lines are counted on the way. Each call moves past at least one line end. */
static void resync(step_lexer *lx, const char *from, int line)
{
    const char *p = from;
    while (p < lx->end) {
        if (*p++ != '\n')
            continue;
        line++;
        const char *q = p;
        while (q < lx->end && (*q == ' ' || *q == '\t' || *q == '\r'))
            q++;
        if (q + 6 <= lx->end && strncmp(q, "ENDSEC", 6) == 0)
            break;
        if (q < lx->end && *q == '#') {
            const char *d = q + 1;
            while (d < lx->end && *d >= '0' && *d <= '9')
                d++;
            while (d < lx->end && (*d == ' ' || *d == '\t'))
                d++;
            if (d > q + 1 && d < lx->end && *d == '=')
                break;
        }
    }
    lx->p = p < lx->end ? p : lx->end;
    lx->line = line;
    lx->tok = STEP_TOK_SEMI; /* as after a complete instance */
}

sc_status step_file_parse(step_file *f, const char *path, const char *buf, size_t len, sc_error *err)
{
    memset(f, 0, sizeof *f);
    f->path = path ? path : "";
    f->err = err;
    f->buf = malloc(len + 1);
    if (!f->buf)
        return sc_error_set(err, SC_ERR_NOMEM, f->path, 0, -1, "out of memory reading the file");
    memcpy(f->buf, buf, len);
    f->buf[len] = '\0';
    f->len = len;
    parser ps = {.f = f, .cur_id = -1};
    step_lexer *lx = &ps.lx;
    step_lexer_init(lx, f->buf, len);
    sc_status st = SC_OK;
    if (step_lexer_next(lx) != STEP_TOK_KEYWORD || strcmp(lx->text, "ISO-10303-21") != 0)
        st = perr(&ps, SC_ERR_PARSE, "%s", "not a STEP file (no ISO-10303-21; at the start)");
    else if (step_lexer_next(lx) != STEP_TOK_SEMI)
        st = tok_error(&ps, "';' after ISO-10303-21");
    int data = 0;
    while (st == SC_OK) {
        if (step_lexer_next(lx) != STEP_TOK_KEYWORD) {
            st = tok_error(&ps, "HEADER, DATA or END-ISO-10303-21");
            break;
        }
        if (strcmp(lx->text, "END-ISO-10303-21") == 0)
            break;
        if (strcmp(lx->text, "HEADER") == 0) {
            if (step_lexer_next(lx) != STEP_TOK_SEMI)
                st = tok_error(&ps, "';' after HEADER");
            else
                st = parse_header(&ps);
            continue;
        }
        if (strcmp(lx->text, "DATA") != 0) {
            st = perr(&ps, SC_ERR_PARSE, "unexpected section '%s'", lx->text);
            break;
        }
        /* DATA; or DATA('name', (schema)); (Part 21 edition 3) */
        step_lexer_next(lx);
        if (lx->tok == STEP_TOK_LPAREN) {
            int dummy;
            if ((st = parse_list(&ps, 0, &dummy)) != SC_OK)
                break;
        }
        if (lx->tok != STEP_TOK_SEMI) {
            st = tok_error(&ps, "';' after DATA");
            break;
        }
        data = 1;
        for (;;) {
            step_lexer_next(lx);
            if (lx->tok == STEP_TOK_REF) {
                /* An unreadable instance (a corrupt string, a damaged name) is skipped: the parse
                 * resumes at the next line that starts an instance. A reference to it fails
                 * where it is used, naming it. */
                const char *start = lx->p;
                int start_line = lx->tok_line;
                sc_error *keep = f->err, local = {0};
                f->err = &local;
                st = parse_instance(&ps);
                f->err = keep;
                if (st == SC_OK)
                    continue;
                if (st != SC_ERR_PARSE || lx->nomem) {
                    if (keep)
                        *keep = local;
                    break;
                }
                if (f->n_bad++ == 0)
                    f->first_bad = local;
                st = SC_OK;
                ps.cur_id = -1;
                resync(lx, start, start_line);
                continue;
            }
            if (lx->tok == STEP_TOK_KEYWORD && strcmp(lx->text, "ENDSEC") == 0) {
                if (step_lexer_next(lx) != STEP_TOK_SEMI)
                    st = tok_error(&ps, "';' after ENDSEC");
                break;
            }
            if (lx->tok == STEP_TOK_EOF || lx->nomem) {
                st = tok_error(&ps, "an instance (#id = ...) or ENDSEC");
                break;
            }
            /* Text that is no instance: skipped like an unreadable one. */
            sc_error *keep = f->err, local = {0};
            f->err = &local;
            tok_error(&ps, "an instance (#id = ...) or ENDSEC");
            f->err = keep;
            if (f->n_bad++ == 0)
                f->first_bad = local;
            resync(lx, lx->p, lx->line);
        }
    }
    if (st == SC_OK && lx->nomem)
        st = nomem(&ps);
    if (st == SC_OK && !data)
        st = perr(&ps, SC_ERR_PARSE, "%s", "no DATA section");
    if (st == SC_OK)
        st = build_id_hash(&ps);
    step_lexer_free(lx);
    return st;
}

sc_status step_file_open(step_file *f, const char *path, sc_error *err)
{
    memset(f, 0, sizeof *f);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open file");
    char *buf = NULL;
    size_t len = 0, cap = 0, n;
    char chunk[1 << 16];
    while ((n = fread(chunk, 1, sizeof chunk, fp)) > 0) {
        if (sc_grow((void **)&buf, &cap, len + n, 1)) {
            free(buf);
            fclose(fp);
            return sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "file too large to read");
        }
        memcpy(buf + len, chunk, n);
        len += n;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "read error");
    }
    sc_status st = step_file_parse(f, path, buf ? buf : "", len, err);
    free(buf);
    return st;
}

void step_file_close(step_file *f)
{
    free(f->buf);
    free(f->ent);
    free(f->parts);
    free(f->par);
    free(f->strings);
    for (int i = 0; i < f->n_names; ++i)
        free(f->names[i]);
    free(f->names);
    free(f->name_hash);
    free(f->id_hash);
    memset(f, 0, sizeof *f);
}
