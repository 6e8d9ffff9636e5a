#include "io/iges_write.h"

#include "core/alloc.h"
#include "core/error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* IGES 5.3 §2.1: 80-column records; columns 1-72 data, 73 the section letter, 74-80 the
 * sequence number. In the parameter section columns 1-64 hold data and 66-72 the pointer back to
 * the directory entry (§2.2.4.5). */
#define REC_DATA     72
#define P_DATA       64
#define MAX_STRING   60
#define MAX_SEQUENCE 9999999 /* columns 74-80 */

/* Status numbers (§2.2.4.4.9): blank/subordinate/use/hierarchy, two digits each. Curves of a
 * trim loop are physically dependent (01) parametric 2D entities (use 05); the 128 and 142 are
 * physically dependent on their 144; 314 is a definition (use 02). */
#define STATUS_FACE       "00000000"
#define STATUS_SURFACE    "00010000"
#define STATUS_ON_SURFACE "00010000"
#define STATUS_PCURVE     "00010500"
#define STATUS_COLOR      "00000200"

typedef struct text {
    char *p;
    size_t n, cap;
} text;

typedef struct color_def {
    float rgb[3];
    int de;
} color_def;

typedef struct writer {
    text sec[4]; /* S, G, D, P */
    int count[4];
    char line[REC_DATA + 1]; /* the G or P record being filled */
    int line_len;
    int width;   /* data columns of the record being filled: 72 (G) or 64 (P) */
    int section; /* 1 (G) or 3 (P) while a parameter list is open */
    int de;      /* directory entry the open P list belongs to */
    int p_first; /* its first P record */
    int n_entities;
    int nomem;
    color_def *colors;
    int n_colors;
} writer;

enum { SEC_S, SEC_G, SEC_D, SEC_P };
static const char SECTION_LETTER[4] = {'S', 'G', 'D', 'P'};

static void text_append(writer *w, text *t, const char *s, size_t n)
{
    if (w->nomem)
        return;
    if (sc_grow((void **)&t->p, &t->cap, t->n + n + 1, 1)) {
        w->nomem = 1;
        return;
    }
    memcpy(t->p + t->n, s, n);
    t->n += n;
    t->p[t->n] = '\0';
}

/* One 80-column record: `data` padded with blanks to 72 columns, then letter and sequence. */
static void emit_record(writer *w, int section, const char *data)
{
    char rec[82];
    snprintf(rec, sizeof rec, "%-72.72s%c%07d\n", data, SECTION_LETTER[section], ++w->count[section]);
    text_append(w, &w->sec[section], rec, 81);
}

static void flush_param_line(writer *w)
{
    char data[REC_DATA + 1];
    w->line[w->line_len] = '\0';
    if (w->section == SEC_P)
        snprintf(data, sizeof data, "%-64s %7d", w->line, w->de);
    else
        snprintf(data, sizeof data, "%s", w->line);
    emit_record(w, w->section, data);
    w->line_len = 0;
}

/* Appends one parameter followed by the parameter delimiter. A parameter never straddles two
 * records (every token here is at most 64 characters), which the standard requires for numbers. */
static void put_token(writer *w, const char *tok)
{
    int n = (int)strlen(tok);
    if (w->line_len + n + 1 > w->width)
        flush_param_line(w);
    memcpy(w->line + w->line_len, tok, (size_t)n);
    w->line_len += n;
    w->line[w->line_len++] = ',';
}

/* Closes the list: the last delimiter becomes the record delimiter. */
static void end_params(writer *w)
{
    if (w->line_len > 0)
        w->line[w->line_len - 1] = ';';
    flush_param_line(w);
}

static void put_int(writer *w, long v)
{
    char tok[32];
    snprintf(tok, sizeof tok, "%ld", v);
    put_token(w, tok);
}

/* The shortest of %.15G..%.17G that strtod reads back to x, with a decimal point always present
 * (§2.2.2.3 real constants) and the exponent letter D (double precision). */
static void format_real(double x, char out[40])
{
    char tmp[40];
    for (int prec = 15; prec <= 17; ++prec) {
        snprintf(tmp, sizeof tmp, "%.*G", prec, x);
        if (strtod(tmp, NULL) == x)
            break;
    }
    char *e = strchr(tmp, 'E');
    size_t mant = e ? (size_t)(e - tmp) : strlen(tmp);
    int has_point = memchr(tmp, '.', mant) != NULL;
    snprintf(out, 40, "%.*s%s%s%s", (int)mant, tmp, has_point ? "" : ".", e ? "D" : "", e ? e + 1 : "");
}

static void put_real(writer *w, double v)
{
    char tok[40];
    format_real(v, tok);
    put_token(w, tok);
}

/* Hollerith string nH...; an empty string is a defaulted parameter. Characters outside printable
 * ASCII become '?', so that a newline in a user string cannot break the 80-column records. */
static void put_string(writer *w, const char *s)
{
    char tok[MAX_STRING + 8];
    int n = s ? (int)strnlen(s, MAX_STRING) : 0;
    int k = n > 0 ? snprintf(tok, sizeof tok, "%dH", n) : 0;
    for (int i = 0; i < n; ++i)
        tok[k++] = s[i] >= ' ' && s[i] <= '~' ? s[i] : '?';
    tok[k] = '\0';
    put_token(w, tok);
}

static int begin_entity(writer *w, int type)
{
    w->section = SEC_P;
    w->width = P_DATA;
    w->line_len = 0;
    w->de = 2 * w->n_entities + 1;
    w->p_first = w->count[SEC_P] + 1;
    put_int(w, type);
    return w->de;
}

/* Closes the entity's parameter list and writes its two directory-entry records (§2.2.4.4). */
static int end_entity(writer *w, int type, int form, const char *status, int color, const char *label)
{
    end_params(w);
    int n_lines = w->count[SEC_P] - w->p_first + 1;
    char rec[REC_DATA + 1];
    snprintf(rec, sizeof rec, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", type, w->p_first, 0, 0, 0, 0, 0, 0, status);
    emit_record(w, SEC_D, rec);
    snprintf(rec, sizeof rec, "%8d%8d%8d%8d%8d%8s%8s%8.8s%8d", type, 0, color, n_lines, form, "", "", label,
             0);
    emit_record(w, SEC_D, rec);
    w->n_entities++;
    return w->de;
}

static int weights_equal(const double *wt, size_t n)
{
    for (size_t i = 1; i < n; ++i)
        if (wt[i] != wt[0])
            return 0;
    return 1;
}

/* Entity 126 in the surface's parameter space: planar (z = 0, normal +z). */
static int write_pcurve(writer *w, const sc_nurbs_curve *c)
{
    const int n = c->n_ctrl;
    const double *first = c->ctrl, *last = c->ctrl + 2 * (n - 1);
    int closed = first[0] == last[0] && first[1] == last[1];
    begin_entity(w, 126);
    put_int(w, n - 1), put_int(w, c->degree), put_int(w, 1), put_int(w, closed);
    put_int(w, weights_equal(c->weights, (size_t)n)), put_int(w, 0);
    for (int i = 0; i < n + c->degree + 1; ++i)
        put_real(w, c->knots[i]);
    for (int i = 0; i < n; ++i)
        put_real(w, c->weights[i]);
    for (int i = 0; i < n; ++i)
        put_real(w, c->ctrl[2 * i]), put_real(w, c->ctrl[2 * i + 1]), put_real(w, 0.0);
    double t0, t1;
    sc_nurbs_curve_domain(c, &t0, &t1);
    put_real(w, t0), put_real(w, t1);
    put_real(w, 0.0), put_real(w, 0.0), put_real(w, 1.0);
    return end_entity(w, 126, 0, STATUS_PCURVE, 0, "PCURVE");
}

/* 1 when the surface's first and last control rows (direction u if `along_u`) coincide, weights
 * included: the closed flag of 128 (PROP1/PROP2) is informative, so exact equality suffices. */
static int surface_closed(const sc_nurbs_surface *s, int along_u)
{
    int n_rows = along_u ? s->n_v : s->n_u;
    for (int r = 0; r < n_rows; ++r) {
        size_t a = along_u ? (size_t)r * (size_t)s->n_u : (size_t)r;
        size_t b = along_u ? a + (size_t)s->n_u - 1 : (size_t)(s->n_v - 1) * (size_t)s->n_u + (size_t)r;
        if (s->weights[a] != s->weights[b] || memcmp(s->ctrl + 3 * a, s->ctrl + 3 * b, 3 * sizeof(double)))
            return 0;
    }
    return 1;
}

static int write_surface(writer *w, const sc_nurbs_surface *s, int color)
{
    size_t n = (size_t)s->n_u * (size_t)s->n_v;
    begin_entity(w, 128);
    put_int(w, s->n_u - 1), put_int(w, s->n_v - 1), put_int(w, s->degree_u), put_int(w, s->degree_v);
    put_int(w, surface_closed(s, 1)), put_int(w, surface_closed(s, 0));
    put_int(w, weights_equal(s->weights, n)), put_int(w, 0), put_int(w, 0);
    for (int i = 0; i < s->n_u + s->degree_u + 1; ++i)
        put_real(w, s->knots_u[i]);
    for (int i = 0; i < s->n_v + s->degree_v + 1; ++i)
        put_real(w, s->knots_v[i]);
    /* Weights and points with the first index fastest (§4.23), which is Splinecast's u-fastest. */
    for (size_t i = 0; i < n; ++i)
        put_real(w, s->weights[i]);
    for (size_t i = 0; i < 3 * n; ++i)
        put_real(w, s->ctrl[i]);
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    put_real(w, u0), put_real(w, u1), put_real(w, v0), put_real(w, v1);
    return end_entity(w, 128, 0, STATUS_SURFACE, color, "SURFACE");
}

/* A loop: its 126 curves, the 102 composite joining them, and the 142 placing it on the surface.
 * Returns the 142's directory entry, or 0 when memory ran out. */
static int write_loop(writer *w, const sc_trim_loop *loop, int surface_de)
{
    int *des = sc_calloc((size_t)loop->n_curves, sizeof *des);
    if (!des) {
        w->nomem = 1;
        return 0;
    }
    for (int i = 0; i < loop->n_curves; ++i)
        des[i] = write_pcurve(w, &loop->curves[i]);
    begin_entity(w, 102);
    put_int(w, loop->n_curves);
    for (int i = 0; i < loop->n_curves; ++i)
        put_int(w, des[i]);
    int composite = end_entity(w, 102, 0, STATUS_PCURVE, 0, "LOOP");
    free(des);
    begin_entity(w, 142);
    /* CRTN 0 (unspecified), SPTR, BPTR, CPTR 0 (no model-space curve), PREF 1 (parameter space). */
    put_int(w, 0), put_int(w, surface_de), put_int(w, composite), put_int(w, 0), put_int(w, 1);
    return end_entity(w, 142, 0, STATUS_ON_SURFACE, 0, "BOUNDARY");
}

static int outer_loop_index(const sc_face *f)
{
    for (int i = 0; i < f->n_loops; ++i)
        if (f->loops[i].outer)
            return i;
    return 0;
}

static int color_de(const writer *w, const sc_face *f)
{
    if (!f->has_color)
        return 0;
    for (int i = 0; i < w->n_colors; ++i)
        if (!memcmp(w->colors[i].rgb, f->color, sizeof f->color))
            return -w->colors[i].de; /* negative: a pointer to a 314 (§2.2.4.4.13) */
    return 0;
}

static void write_face(writer *w, const sc_face *f)
{
    int color = color_de(w, f);
    int surface = write_surface(w, &f->surface, color);
    int outer = outer_loop_index(f);
    int *loops = sc_calloc((size_t)f->n_loops + 1, sizeof *loops);
    if (!loops) {
        w->nomem = 1;
        return;
    }
    for (int k = 0; k < f->n_loops; ++k) /* outer loop first */
        loops[k] = write_loop(w, &f->loops[k == 0 ? outer : (k <= outer ? k - 1 : k)], surface);
    begin_entity(w, 144);
    put_int(w, surface), put_int(w, f->n_loops > 0), put_int(w, f->n_loops > 0 ? f->n_loops - 1 : 0);
    put_int(w, f->n_loops > 0 ? loops[0] : 0);
    for (int k = 1; k < f->n_loops; ++k)
        put_int(w, loops[k]);
    end_entity(w, 144, 0, STATUS_FACE, color, "FACE");
    free(loops);
}

/* Distinct face colours, each one 314 (colour components in percent, §4.76). */
static void write_colors(writer *w, const sc_model *m)
{
    w->colors = sc_calloc((size_t)m->n_faces + 1, sizeof *w->colors);
    if (!w->colors) {
        w->nomem = 1;
        return;
    }
    for (int i = 0; i < m->n_faces; ++i) {
        const sc_face *f = &m->faces[i];
        if (!f->has_color || color_de(w, f) != 0)
            continue;
        color_def *c = &w->colors[w->n_colors++];
        memcpy(c->rgb, f->color, sizeof c->rgb);
        begin_entity(w, 314);
        for (int k = 0; k < 3; ++k)
            put_real(w, 100.0 * (double)f->color[k]);
        c->de = end_entity(w, 314, 0, STATUS_COLOR, 0, "COLOR");
    }
}

typedef struct iges_unit {
    int flag;
    const char *name;
    double mm;
} iges_unit;

/* G14/G15 (§2.2.4.3.14). */
static const iges_unit UNITS[] = {
    {1, "INCH", 25.4}, {2, "MM", 1.0},     {4, "FT", 304.8}, {5, "MI", 1609344.0}, {6, "M", 1000.0},
    {7, "KM", 1e6},    {8, "MIL", 0.0254}, {9, "UM", 0.001}, {10, "CM", 10.0},     {11, "UIN", 2.54e-5}};

static const iges_unit *find_unit(double unit_mm)
{
    for (size_t i = 0; i < sizeof UNITS / sizeof UNITS[0]; ++i)
        if (fabs(unit_mm - UNITS[i].mm) <= 1e-9 * UNITS[i].mm)
            return &UNITS[i];
    return NULL;
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

static double max_coordinate(const sc_model *m)
{
    double mx = 0.0;
    for (int i = 0; i < m->n_faces; ++i) {
        const sc_nurbs_surface *s = &m->faces[i].surface;
        for (size_t k = 0; k < 3 * (size_t)s->n_u * (size_t)s->n_v; ++k)
            mx = fmax(mx, fabs(s->ctrl[k]));
    }
    return mx;
}

static void write_start(writer *w, const char *s)
{
    if (!s)
        s = "Splinecast IGES 5.3 export: trimmed NURBS surfaces (144/128/142/102/126)";
    do {
        size_t n = strcspn(s, "\n");
        do { /* long lines wrap at 72 columns */
            size_t k = n < REC_DATA ? n : REC_DATA;
            char data[REC_DATA + 1];
            snprintf(data, sizeof data, "%.*s", (int)k, s);
            emit_record(w, SEC_S, data);
            s += k, n -= k;
        } while (n > 0);
    } while (*s++ == '\n' && *s);
}

static void write_global(writer *w, const sc_model *m, const char *path, const sc_iges_write_desc *d,
                         const iges_unit *unit)
{
    char stamp[32];
    if (d->timestamp) {
        snprintf(stamp, sizeof stamp, "%s", d->timestamp);
    } else {
        time_t now = time(NULL);
        struct tm tm;
        gmtime_r(&now, &tm);
        strftime(stamp, sizeof stamp, "%Y%m%d.%H%M%S", &tm);
    }
    const char *product = d->product ? d->product : base_name(path);
    double max_coord = max_coordinate(m);
    double resolution = d->min_resolution > 0 ? d->min_resolution : 1e-10 * fmax(max_coord, 1.0);
    w->section = SEC_G;
    w->width = REC_DATA;
    w->line_len = 0;
    put_string(w, ","), put_string(w, ";");
    put_string(w, product), put_string(w, base_name(path));
    put_string(w, "Splinecast"), put_string(w, "Splinecast sc_iges_write 1");
    put_int(w, 32), put_int(w, 38), put_int(w, 6), put_int(w, 308), put_int(w, 15);
    put_string(w, product);
    put_real(w, 1.0); /* model space scale */
    put_int(w, unit->flag), put_string(w, unit->name);
    put_int(w, 1), put_real(w, 1.0); /* line weight gradations, maximum line weight */
    put_string(w, stamp);
    put_real(w, resolution), put_real(w, max_coord);
    put_string(w, d->author), put_string(w, d->organization);
    put_int(w, 11), put_int(w, 0); /* IGES 5.3, no drafting standard */
    put_string(w, stamp);
    end_params(w);
}

static sc_status validate_model(const sc_model *m, const char *path, sc_error *err)
{
    for (int i = 0; i < m->n_faces; ++i) {
        const sc_face *f = &m->faces[i];
        sc_status st = sc_nurbs_surface_validate(&f->surface, err);
        if (st != SC_OK) {
            if (err)
                err->entity = i, snprintf(err->file, sizeof err->file, "%s", path);
            sc_error_prefix(err, "face %d surface: ", i);
            return st;
        }
        for (int c = 0; c < 3; ++c)
            if (f->has_color && !(f->color[c] >= 0.0f && f->color[c] <= 1.0f))
                return sc_error_set(err, SC_ERR_INVALID, path, 0, i, "face %d: colour outside [0,1]", i);
        for (int l = 0; l < f->n_loops; ++l) {
            const sc_trim_loop *loop = &f->loops[l];
            if (loop->n_curves < 1)
                return sc_error_set(err, SC_ERR_INVALID, path, 0, i, "face %d loop %d is empty", i, l);
            for (int k = 0; k < loop->n_curves; ++k) {
                const sc_nurbs_curve *c = &loop->curves[k];
                if (c->dim != 2)
                    return sc_error_set(err, SC_ERR_INVALID, path, 0, i,
                                        "face %d loop %d curve %d has dim %d (trim curves are 2D)", i, l, k,
                                        c->dim);
                st = sc_nurbs_curve_validate(c, err);
                if (st != SC_OK) {
                    if (err)
                        err->entity = i, snprintf(err->file, sizeof err->file, "%s", path);
                    sc_error_prefix(err, "face %d loop %d curve %d: ", i, l, k);
                    return st;
                }
            }
        }
    }
    return SC_OK;
}

static sc_status write_file(writer *w, const char *path, sc_error *err)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot open for writing");
    int ok = 1;
    for (int s = 0; s < 4; ++s)
        if (w->sec[s].n > 0) /* an empty model has no D or P records (and no buffer) */
            ok &= fwrite(w->sec[s].p, 1, w->sec[s].n, fp) == w->sec[s].n;
    char term[REC_DATA + 1], rec[82];
    snprintf(term, sizeof term, "S%07dG%07dD%07dP%07d", w->count[SEC_S], w->count[SEC_G], w->count[SEC_D],
             w->count[SEC_P]);
    snprintf(rec, sizeof rec, "%-72sT%07d\n", term, 1);
    ok &= fputs(rec, fp) >= 0;
    ok &= fclose(fp) == 0;
    if (!ok) {
        remove(path);
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "write failed");
    }
    return SC_OK;
}

sc_status sc_iges_write(const sc_model *m, const char *path, const sc_iges_write_desc *d, sc_error *err)
{
    static const sc_iges_write_desc defaults = {0};
    if (!m || !path)
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1, "sc_iges_write: model and path are required");
    if (!d)
        d = &defaults;
    const iges_unit *unit = find_unit(m->unit_mm);
    if (!unit)
        return sc_error_set(err, SC_ERR_INVALID, path, 0, -1,
                            "unit of %g mm is none of the IGES units (G14 flags 1..11)", m->unit_mm);
    sc_status st = validate_model(m, path, err);
    if (st != SC_OK)
        return st;

    writer w;
    memset(&w, 0, sizeof w);
    write_start(&w, d->start_text);
    write_global(&w, m, path, d, unit);
    write_colors(&w, m);
    for (int i = 0; i < m->n_faces && !w.nomem; ++i)
        write_face(&w, &m->faces[i]);
    if (w.nomem)
        st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory while formatting IGES");
    else if (w.count[SEC_D] > MAX_SEQUENCE || w.count[SEC_P] > MAX_SEQUENCE)
        st = sc_error_set(err, SC_ERR_UNSUPPORTED, path, 0, -1,
                          "model needs %d directory and %d parameter records; IGES sequence numbers "
                          "have 7 digits",
                          w.count[SEC_D], w.count[SEC_P]);
    else
        st = write_file(&w, path, err);
    for (int s = 0; s < 4; ++s)
        free(w.sec[s].p);
    free(w.colors);
    return st;
}
