/* IGES fixed-format records: the file as 80-column records in the sections S, G, D, P, T
 * (IGES 5.3 §2.2), the global section's delimiters, units and scale, and the free-format
 * parameter data of each entity (tokens with Hollerith strings, D or E exponents).
 *
 * Real files bend the format: some have no line ends at all (one 80-column stream), some end
 * lines with CRLF, some write comments after the record delimiter. A record is therefore
 * found by position, not by line; everything after an entity's record delimiter is ignored. */
#include "io/iges_file.h"

#include "core/alloc.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REC 80

/* Files larger than this are refused before reading (no CAD exchange file here is near it). */
#define IGES_MAX_FILE ((size_t)1 << 31)

/* The file line of the entity's P record, which an editor jumps to; the D record when the
 * parameter pointer itself is bad. */
static int entity_line(const iges_file *f, int idx)
{
    const iges_entity *e = &f->ent[idx];
    return e->p_line >= 1 && e->p_line <= f->n_p ? f->p_rec0 + e->p_line : e->d_line;
}

sc_status iges_fail(iges_file *f, int idx, sc_status st, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (idx < 0 || idx >= f->n_ent)
        return sc_error_set(f->err, st, f->path, 0, -1, "%s", msg);
    return sc_error_set(f->err, st, f->path, entity_line(f, idx), 2 * idx + 1, "entity %d (type %d): %s",
                        2 * idx + 1, f->ent[idx].type, msg);
}

sc_status iges_skip(iges_file *f, int idx, sc_status st, int faces, sc_model *m)
{
    if (st == SC_OK || st == SC_ERR_NOMEM || f->strict || !f->err)
        return st;
    sc_model_skip s = {.why = *f->err,
                       .entity = 2 * idx + 1,
                       .type = f->ent[idx].type,
                       .line = entity_line(f, idx),
                       .faces = faces};
    if (sc_model_add_skip(m, &s) != SC_OK)
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    return SC_OK;
}

sc_status iges_blame(iges_file *f, int idx, sc_status st)
{
    char msg[sizeof f->err->message];
    if (f->err)
        snprintf(msg, sizeof msg, "%s", f->err->message);
    else
        msg[0] = '\0';
    return iges_fail(f, idx, st, "%s", msg[0] ? msg : sc_status_name(st));
}

/* --- reading the file into records ------------------------------------------------------- */

typedef struct record_buf {
    char *rec; /* n * REC chars */
    int n, cap;
} record_buf;

static int push_record(record_buf *b, const char *s, size_t len)
{
    size_t cap = (size_t)b->cap;
    if (b->n == INT_MAX || sc_grow((void **)&b->rec, &cap, (size_t)b->n + 1, REC))
        return -1;
    b->cap = (int)cap;
    char *r = b->rec + (size_t)b->n * REC;
    memset(r, ' ', REC);
    for (size_t i = 0; i < len && i < REC; ++i)
        r[i] = (s[i] == '\0' || s[i] == '\t') ? ' ' : s[i];
    b->n++;
    return 0;
}

/* Splits the bytes into records: every line is one record, except a line longer than 80
 * columns, which is a stream of 80-column records (the form of files written without line
 * ends). Short lines are padded: trailing blanks are often stripped by editors. */
static int split_records(const char *data, size_t size, record_buf *out)
{
    size_t i = 0;
    while (i < size) {
        size_t j = i;
        while (j < size && data[j] != '\n' && data[j] != '\r')
            ++j;
        size_t len = j - i;
        while (len > REC && (data[i + len - 1] == ' '))
            --len; /* blanks after column 80 */
        if (len > 0) {
            for (size_t k = 0; k < len; k += REC)
                if (push_record(out, data + i + k, len - k < REC ? len - k : REC))
                    return -1;
        }
        i = j;
        while (i < size && (data[i] == '\n' || data[i] == '\r'))
            ++i;
    }
    return 0;
}

static sc_status read_all(const char *path, char **data, size_t *size, sc_error *err)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open file: %s", strerror(errno));
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (sc_grow((void **)&buf, &cap, n + 65536, 1)) {
            free(buf), fclose(fp);
            return sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "file too large to read");
        }
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (got == 0)
            break;
        if (n > IGES_MAX_FILE) {
            free(buf), fclose(fp);
            return sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "file larger than %zu bytes", IGES_MAX_FILE);
        }
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "read error");
    }
    *data = buf;
    *size = n;
    return SC_OK;
}

/* --- free-format tokens ------------------------------------------------------------------- */

/* Appends text to f->ptext. */
static int ptext_append(iges_file *f, const char *s, size_t n)
{
    if (sc_grow((void **)&f->ptext, &f->ptext_cap, f->ptext_len + n + 1, 1))
        return -1;
    memcpy(f->ptext + f->ptext_len, s, n);
    f->ptext_len += n;
    f->ptext[f->ptext_len] = '\0';
    return 0;
}

static int push_token(iges_file *f, size_t off, int len)
{
    if (sc_grow((void **)&f->tok, &f->cap_tok, f->n_tok + 1, sizeof *f->tok))
        return -1;
    f->tok[f->n_tok++] = (iges_token){off, len};
    return 0;
}

/* If s[0..n) starts with a Hollerith count "<digits>H", returns the count and sets *skip to
 * the length of the prefix; otherwise -1. */
static long hollerith_count(const char *s, size_t n, size_t *skip)
{
    size_t i = 0;
    while (i < n && s[i] == ' ')
        ++i;
    size_t d0 = i;
    long v = 0;
    while (i < n && isdigit((unsigned char)s[i]) && v < 100000000)
        v = v * 10 + (s[i++] - '0');
    if (i == d0 || i >= n || (s[i] != 'H' && s[i] != 'h'))
        return -1;
    *skip = i + 1;
    return v;
}

/* Splits text[0..n) into tokens at pdelim until rdelim. Returns the number of tokens, or -1
 * with *why set. Tokens are appended to f->tok with offsets relative to `base`. */
static int tokenize(iges_file *f, const char *text, size_t n, size_t base, const char **why)
{
    size_t i = 0;
    int count = 0;
    for (;;) {
        size_t skip;
        long h = hollerith_count(text + i, n - i, &skip);
        size_t start = i, end;
        if (h >= 0) {
            if ((size_t)h > n - i - skip) {
                *why = "Hollerith string runs past the end of the data";
                return -1;
            }
            while (text[start] == ' ')
                ++start;
            end = i + skip + (size_t)h;
            i = end;
            while (i < n && text[i] == ' ')
                ++i;
        } else {
            while (i < n && text[i] != f->pdelim && text[i] != f->rdelim)
                ++i;
            end = i;
            while (start < end && text[start] == ' ')
                ++start;
            while (end > start && text[end - 1] == ' ')
                --end;
        }
        if (end - start > INT_MAX || push_token(f, base + start, (int)(end - start))) {
            *why = "out of memory";
            return -1;
        }
        ++count;
        if (i >= n) {
            *why = "parameter data not terminated by the record delimiter";
            return -1;
        }
        if (text[i] == f->rdelim)
            return count;
        if (text[i] != f->pdelim) {
            *why = "Hollerith string not followed by a delimiter";
            return -1;
        }
        ++i;
    }
}

/* --- number conversion -------------------------------------------------------------------- */

/* Copies a numeric token without blanks, D exponents turned into E. Returns 0 if it does not
 * fit (no IGES number is 63 characters long). */
static int numeric_copy(const char *s, int len, char *buf, int cap)
{
    int k = 0;
    for (int i = 0; i < len; ++i) {
        char c = s[i];
        if (c == ' ')
            continue;
        if (c == 'D' || c == 'd')
            c = 'E';
        if (k + 1 >= cap)
            return 0;
        buf[k++] = c;
    }
    buf[k] = '\0';
    return 1;
}

static int parse_real(const char *s, int len, double *out)
{
    char buf[64];
    if (!numeric_copy(s, len, buf, sizeof buf))
        return 0;
    if (!buf[0]) {
        *out = 0.0;
        return 1;
    }
    char *end;
    errno = 0;
    double v = strtod(buf, &end);
    if (*end != '\0' || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

static int parse_int(const char *s, int len, int *out)
{
    double v;
    if (!parse_real(s, len, &v) || v != floor(v) || v < INT_MIN || v > INT_MAX)
        return 0;
    *out = (int)v;
    return 1;
}

/* --- global section ----------------------------------------------------------------------- */

static double unit_flag_mm(int flag)
{
    static const double mm[] = {0,      25.4, 1.0,    0,     304.8, 1609344.0,
                                1000.0, 1e6,  0.0254, 0.001, 10.0,  0.0000254};
    return flag >= 1 && flag <= 11 ? mm[flag] : 0.0;
}

static double unit_name_mm(const char *s, int len)
{
    static const struct {
        const char *name;
        double mm;
    } names[] = {{"IN", 25.4},      {"INCH", 25.4}, {"MM", 1.0},     {"FT", 304.8},
                 {"MI", 1609344.0}, {"M", 1000.0},  {"KM", 1e6},     {"MIL", 0.0254},
                 {"UM", 0.001},     {"CM", 10.0},   {"UIN", 2.54e-5}};
    size_t skip;
    long h = hollerith_count(s, (size_t)len, &skip);
    if (h < 0 || (size_t)h + skip > (size_t)len)
        return 0.0;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
        if (strlen(names[i].name) == (size_t)h && !strncmp(names[i].name, s + skip, (size_t)h))
            return names[i].mm;
    return 0.0;
}

/* Reads the delimiters (global params 1, 2) and then the parameters after them. Per §2.2.4.3
 * the first two parameters are either empty (',' and ';') or the Hollerith "1Hc". */
static sc_status parse_global(iges_file *f, const char *g, size_t n, int line)
{
    f->pdelim = ',';
    f->rdelim = ';';
    size_t i = 0;
    while (i < n && g[i] == ' ')
        ++i;
    for (int which = 0; which < 2; ++which) {
        if (i + 3 <= n && g[i] == '1' && (g[i + 1] == 'H' || g[i + 1] == 'h')) {
            char c = g[i + 2];
            if (c == ' ' || isdigit((unsigned char)c) || c == 'H' || c == '+' || c == '-' || c == '.')
                return sc_error_set(f->err, SC_ERR_PARSE, f->path, line, -1,
                                    "global section: unusable delimiter '%c'", c);
            if (which == 0)
                f->pdelim = c;
            else
                f->rdelim = c;
            i += 3;
        }
        if (i < n && g[i] == f->rdelim && which == 1)
            return SC_OK; /* only the delimiters: nothing else to read */
        /* The spec puts the new delimiter after "1Hc"; some writers put a comma there. */
        if (i >= n || (g[i] != f->pdelim && !(which == 0 && g[i] == ',')))
            return sc_error_set(f->err, SC_ERR_PARSE, f->path, line, -1,
                                "global section: parameter %d is not a delimiter definition", which + 1);
        ++i;
    }
    if (f->pdelim == f->rdelim)
        return sc_error_set(f->err, SC_ERR_PARSE, f->path, line, -1,
                            "global section: parameter and record delimiter are both '%c'", f->pdelim);
    size_t first = f->n_tok;
    const char *why = NULL;
    int nt = tokenize(f, g + i, n - i, (size_t)(g + i - f->ptext), &why);
    if (nt < 0)
        return sc_error_set(f->err, SC_ERR_PARSE, f->path, line, -1, "global section: %s", why);
    /* Tokens here are parameters 3.. of the global section. */
    const iges_token *t = f->tok + first;
    double scale = 1.0;
    if (nt >= 11 && t[10].len > 0 && (!parse_real(f->ptext + t[10].off, t[10].len, &scale) || !(scale > 0)))
        scale = 1.0;
    int flag = 0;
    if (nt >= 12 && t[11].len > 0 && !parse_int(f->ptext + t[11].off, t[11].len, &flag))
        flag = 0;
    double mm = unit_flag_mm(flag);
    if (mm == 0.0 && nt >= 13)
        mm = unit_name_mm(f->ptext + t[12].off, t[12].len);
    if (mm == 0.0)
        mm = 1.0; /* unknown: IGES's default unit is the millimetre only by convention */
    f->model_scale = scale;
    f->unit_mm = mm / scale;
    f->n_tok = first; /* the global tokens are not entity parameters */
    return SC_OK;
}

/* --- file ---------------------------------------------------------------------------------- */

static int section_order(char c)
{
    switch (c) {
    case 'S': return 0;
    case 'G': return 1;
    case 'D': return 2;
    case 'P': return 3;
    case 'T': return 4;
    default: return -1;
    }
}

sc_status iges_file_open(iges_file *f, const char *path, sc_error *err)
{
    memset(f, 0, sizeof *f);
    f->path = path;
    f->err = err;
    f->unit_mm = 1.0;
    f->model_scale = 1.0;
    char *data = NULL;
    size_t size = 0;
    sc_status st = read_all(path, &data, &size, err);
    if (st != SC_OK)
        return st;
    record_buf rb = {0};
    if (split_records(data, size, &rb)) {
        free(data), free(rb.rec);
        return sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory splitting records");
    }
    free(data);

    /* Sections must appear in the order S G D P T; count each and find where they start. */
    int start[5] = {-1, -1, -1, -1, -1}, count[5] = {0};
    int last = -1;
    for (int r = 0; r < rb.n; ++r) {
        char c = rb.rec[(size_t)r * REC + 72];
        int s = section_order(c);
        if (s < 0 && (c == 'B' || c == 'C' || c == 'F'))
            st = sc_error_set(err, SC_ERR_UNSUPPORTED, path, r + 1, -1,
                              "compressed or binary IGES (section '%c') is not supported", c);
        else if (s < 0)
            st = sc_error_set(err, SC_ERR_PARSE, path, r + 1, -1,
                              "record %d: column 73 is '%c', not a section letter (S, G, D, P, T)", r + 1,
                              isprint((unsigned char)c) ? c : '?');
        else if (s < last)
            st = sc_error_set(err, SC_ERR_PARSE, path, r + 1, -1, "record %d: section '%c' out of order",
                              r + 1, c);
        if (st != SC_OK) {
            free(rb.rec);
            return st;
        }
        if (start[s] < 0)
            start[s] = r;
        count[s]++;
        last = s;
    }
    if (count[1] == 0 || count[2] == 0 || count[3] == 0) {
        free(rb.rec);
        return sc_error_set(err, SC_ERR_PARSE, path, rb.n > 0 ? rb.n : 1, -1,
                            "not an IGES file or truncated: missing %s section (records S:%d G:%d D:%d P:%d)",
                            count[1] == 0   ? "global"
                            : count[2] == 0 ? "directory"
                                            : "parameter",
                            count[0], count[1], count[2], count[3]);
    }
    /* Global text: columns 1-72 of every G record. */
    char line[REC];
    for (int r = 0; r < count[1]; ++r) {
        memcpy(line, rb.rec + (size_t)(start[1] + r) * REC, 72);
        if (ptext_append(f, line, 72)) {
            free(rb.rec);
            return sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory");
        }
    }
    st = parse_global(f, f->ptext, f->ptext_len, start[1] + 1);
    f->ptext_len = 0;
    if (st == SC_OK)
        st = iges_directory_parse(f, rb.rec + (size_t)start[2] * REC, count[2], start[2]);
    if (st == SC_OK) {
        f->n_p = count[3];
        f->p_rec0 = start[3];
        f->p_text = sc_calloc((size_t)count[3], 64);
        if (!f->p_text)
            st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory");
        else
            for (int r = 0; r < count[3]; ++r)
                memcpy(f->p_text + (size_t)r * 64, rb.rec + (size_t)(start[3] + r) * REC, 64);
    }
    free(rb.rec);
    if (st != SC_OK)
        iges_file_close(f);
    return st;
}

void iges_file_close(iges_file *f)
{
    free(f->p_text);
    free(f->ent);
    free(f->ptext);
    free(f->tok);
    f->p_text = NULL, f->ent = NULL, f->ptext = NULL, f->tok = NULL;
    f->n_ent = 0, f->n_p = 0, f->n_tok = 0;
}

sc_status iges_params(iges_file *f, int idx)
{
    if (idx < 0 || idx >= f->n_ent)
        return sc_error_set(f->err, SC_ERR_PARSE, f->path, 0, -1, "entity index %d out of range", idx);
    iges_entity *e = &f->ent[idx];
    if (e->parsed)
        return SC_OK;
    /* A line count running past the P section is clamped: the data ends at its record
     * delimiter anyway, and writers get the count wrong (bad_header.igs). */
    if (e->p_line >= 1 && e->p_line <= f->n_p && e->p_count > f->n_p - e->p_line + 1)
        e->p_count = f->n_p - e->p_line + 1;
    if (e->p_line < 1 || e->p_count < 1 || e->p_line > f->n_p)
        return sc_error_set(f->err, SC_ERR_PARSE, f->path, e->d_line, 2 * idx + 1,
                            "entity %d (type %d): parameter lines %d..%d outside the P section (1..%d)",
                            2 * idx + 1, e->type, e->p_line, e->p_line + e->p_count - 1, f->n_p);
    size_t base = f->ptext_len;
    if (ptext_append(f, f->p_text + (size_t)(e->p_line - 1) * 64, (size_t)e->p_count * 64))
        return iges_fail(f, idx, SC_ERR_NOMEM, "out of memory");
    size_t first = f->n_tok;
    const char *why = NULL;
    int nt = tokenize(f, f->ptext + base, (size_t)e->p_count * 64, base, &why);
    if (nt < 1) {
        f->n_tok = first;
        return iges_fail(f, idx, SC_ERR_PARSE, "%s", why);
    }
    int type;
    const iges_token *t = &f->tok[first];
    if (!parse_int(f->ptext + t->off, t->len, &type) || type != e->type) {
        f->n_tok = first;
        return iges_fail(f, idx, SC_ERR_PARSE, "parameter data starts with '%.*s', not the entity type %d",
                         t->len > 20 ? 20 : t->len, f->ptext + t->off, e->type);
    }
    e->first_tok = first;
    e->n_tok = nt;
    e->parsed = 1;
    return SC_OK;
}

int iges_n_params(iges_file *f, int idx)
{
    if (iges_params(f, idx) != SC_OK)
        return 0;
    return f->ent[idx].n_tok - 1;
}

static sc_status token(iges_file *f, int idx, int i, const iges_token **out)
{
    *out = NULL; /* GCC -O3 cannot see that callers read it only on SC_OK */
    sc_status st = iges_params(f, idx);
    if (st != SC_OK)
        return st;
    const iges_entity *e = &f->ent[idx];
    if (i < 1 || i >= e->n_tok)
        return iges_fail(f, idx, SC_ERR_PARSE, "parameter %d missing (entity has %d)", i, e->n_tok - 1);
    *out = &f->tok[e->first_tok + (size_t)i];
    return SC_OK;
}

sc_status iges_real(iges_file *f, int idx, int i, double *out)
{
    const iges_token *t;
    sc_status st = token(f, idx, i, &t);
    if (st != SC_OK)
        return st;
    if (!parse_real(f->ptext + t->off, t->len, out))
        return iges_fail(f, idx, SC_ERR_PARSE, "parameter %d ('%.*s') is not a real number", i,
                         t->len > 24 ? 24 : t->len, f->ptext + t->off);
    return SC_OK;
}

sc_status iges_int(iges_file *f, int idx, int i, int *out)
{
    const iges_token *t;
    sc_status st = token(f, idx, i, &t);
    if (st != SC_OK)
        return st;
    if (!parse_int(f->ptext + t->off, t->len, out))
        return iges_fail(f, idx, SC_ERR_PARSE, "parameter %d ('%.*s') is not an integer", i,
                         t->len > 24 ? 24 : t->len, f->ptext + t->off);
    return SC_OK;
}

sc_status iges_string(iges_file *f, int idx, int i, char *out, size_t cap)
{
    const iges_token *t;
    sc_status st = token(f, idx, i, &t);
    if (st != SC_OK)
        return st;
    size_t skip;
    const char *s = f->ptext + t->off;
    long h = t->len ? hollerith_count(s, (size_t)t->len, &skip) : 0;
    if (t->len && (h < 0 || (size_t)h + skip > (size_t)t->len))
        return iges_fail(f, idx, SC_ERR_PARSE, "parameter %d ('%.*s') is not a string", i,
                         t->len > 24 ? 24 : t->len, s);
    snprintf(out, cap, "%.*s", t->len ? (int)h : 0, t->len ? s + skip : "");
    return SC_OK;
}

sc_status iges_reals(iges_file *f, int idx, int i, int n, double *out)
{
    for (int k = 0; k < n; ++k) {
        sc_status st = iges_real(f, idx, i + k, &out[k]);
        if (st != SC_OK)
            return st;
    }
    return SC_OK;
}

sc_status iges_de_to_index(iges_file *f, int from, int de, int *out)
{
    if (de == 0) {
        *out = -1;
        return SC_OK;
    }
    if (de < 0 || de % 2 == 0 || (de - 1) / 2 >= f->n_ent)
        return iges_fail(f, from, SC_ERR_PARSE, "pointer %d is not a directory entry (1..%d, odd)", de,
                         2 * f->n_ent - 1);
    *out = (de - 1) / 2;
    return SC_OK;
}

sc_status iges_ptr(iges_file *f, int idx, int i, int *out)
{
    int de = 0;
    sc_status st = iges_int(f, idx, i, &de);
    if (st != SC_OK)
        return st;
    return iges_de_to_index(f, idx, de, out);
}
