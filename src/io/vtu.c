#include "io/vtu.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/base64.h"
#include "io/xml_error.h"
#include "io/xml_escape.h"
#include "math/bezier.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sc_vtu_bezier_hex_index(int i, int j, int k, const int degree[3])
{
    const int p = degree[0], q = degree[1], r = degree[2];
    const int ib = i == 0 || i == p, jb = j == 0 || j == q, kb = k == 0 || k == r;
    const int corner_ij = i ? (j ? 2 : 1) : (j ? 3 : 0); /* counter-clockwise in the k = 0 face */
    switch (ib + jb + kb) {
    case 3: return corner_ij + (k ? 4 : 0);
    case 2: {
        /* Edges 0-3 bottom (u, v at u=max, u at v=max, v), 4-7 the same on top, 8-11 vertical
         * from corners 0..3; interior points always run in the increasing parameter. */
        int offset = 8;
        if (!ib)
            return offset + (i - 1) + (j ? (p - 1) + (q - 1) : 0) + (k ? 2 * ((p - 1) + (q - 1)) : 0);
        if (!jb)
            return offset + (j - 1) + (i ? p - 1 : 2 * (p - 1) + (q - 1)) + (k ? 2 * ((p - 1) + (q - 1)) : 0);
        offset += 4 * (p - 1) + 4 * (q - 1);
        return offset + (k - 1) + (r - 1) * corner_ij;
    }
    case 1: {
        /* Faces u=0, u=max, v=0, v=max, w=0, w=max; each face's interior points are listed with its
         * lower-numbered free direction fastest. */
        int offset = 8 + 4 * ((p - 1) + (q - 1) + (r - 1));
        if (ib)
            return offset + (j - 1) + (q - 1) * (k - 1) + (i ? (q - 1) * (r - 1) : 0);
        offset += 2 * (q - 1) * (r - 1);
        if (jb)
            return offset + (i - 1) + (p - 1) * (k - 1) + (j ? (r - 1) * (p - 1) : 0);
        offset += 2 * (r - 1) * (p - 1);
        return offset + (i - 1) + (p - 1) * (j - 1) + (k ? (p - 1) * (q - 1) : 0);
    }
    default: {
        int offset = 8 + 4 * ((p - 1) + (q - 1) + (r - 1)) +
                     2 * ((q - 1) * (r - 1) + (r - 1) * (p - 1) + (p - 1) * (q - 1));
        return offset + (i - 1) + (p - 1) * ((j - 1) + (q - 1) * (k - 1));
    }
    }
}

/* Integer-valued array entries arrive as doubles; anything out of int range becomes -1 (then
 * rejected by the range checks) instead of an undefined conversion. */
static int to_int(double x)
{
    return x >= -1e9 && x <= 1e9 ? (int)x : -1;
}

static int cell_points(const int degree[3])
{
    return (degree[0] + 1) * (degree[1] + 1) * (degree[2] + 1);
}

static int little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* --- writer ------------------------------------------------------------------------------- */

typedef struct out_arrays {
    size_t n_points, n_cells;
    double *pts, *wts;
    double **fields; /* per field name, dims[f] values per point */
    int *dims;
    int *degrees, *patch;
    const char **names;
    int n_names;
} out_arrays;

static void free_arrays(out_arrays *a)
{
    free(a->pts), free(a->wts), free(a->degrees), free(a->patch), free(a->dims), free(a->names);
    for (int f = 0; a->fields && f < a->n_names; ++f)
        free(a->fields[f]);
    free(a->fields);
}

static void free_cells(sc_bezier_volume *cells, int count)
{
    for (int i = 0; i < count; ++i)
        sc_bezier_volume_free(&cells[i]);
    free(cells);
}

/* Writes one cell's homogeneous points (dim+1 doubles each, tensor order) into Euclidean values
 * at VTK positions starting at point `base`. */
static void scatter(const sc_bezier_volume *c, size_t base, double *dst, int dim, double *wts)
{
    for (int k = 0; k <= c->degree[2]; ++k)
        for (int j = 0; j <= c->degree[1]; ++j)
            for (int i = 0; i <= c->degree[0]; ++i) {
                size_t t = ((size_t)k * (size_t)(c->degree[1] + 1) + (size_t)j) * (size_t)(c->degree[0] + 1) +
                           (size_t)i;
                const double *pw = c->pw + t * (size_t)(c->dim + 1);
                size_t at = base + (size_t)sc_vtu_bezier_hex_index(i, j, k, c->degree);
                for (int d = 0; d < dim; ++d)
                    dst[at * (size_t)dim + (size_t)d] = pw[d] / pw[c->dim];
                if (wts)
                    wts[at] = pw[c->dim];
            }
}

static sc_status build_arrays(const sc_volume_model *m, out_arrays *a, sc_error *err)
{
    memset(a, 0, sizeof *a);
    a->n_names = sc_volume_model_field_names(m, NULL, 0);
    a->names = sc_calloc((size_t)a->n_names + 1, sizeof *a->names);
    a->dims = sc_calloc((size_t)a->n_names + 1, sizeof *a->dims);
    a->fields = sc_calloc((size_t)a->n_names + 1, sizeof *a->fields);
    if (!a->names || !a->dims || !a->fields)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory writing VTU");
    sc_volume_model_field_names(m, a->names, a->n_names);
    for (int f = 0; f < a->n_names; ++f)
        for (int i = 0; i < m->n_fields; ++i) {
            if (strcmp(m->fields[i].name, a->names[f]))
                continue;
            if (a->dims[f] && a->dims[f] != m->fields[i].f.dim)
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, m->fields[i].patch,
                                    "field '%s' has %d components on patch %d but %d elsewhere; a VTU point "
                                    "array needs one count",
                                    a->names[f], m->fields[i].f.dim, m->fields[i].patch, a->dims[f]);
            a->dims[f] = m->fields[i].f.dim;
        }
    for (int p = 0; p < m->n_patches; ++p) {
        const sc_nurbs_volume *g = &m->patches[p].geom;
        size_t cells = (size_t)sc_volume_span_count(g, 0) * (size_t)sc_volume_span_count(g, 1) *
                       (size_t)sc_volume_span_count(g, 2);
        a->n_cells += cells;
        a->n_points += cells * (size_t)cell_points(g->degree);
    }
    a->pts = sc_calloc(a->n_points, 3 * sizeof(double));
    a->wts = sc_calloc(a->n_points, sizeof(double));
    a->degrees = sc_calloc(a->n_cells, 3 * sizeof(int));
    a->patch = sc_calloc(a->n_cells, sizeof(int));
    if (!a->pts || !a->wts || !a->degrees || !a->patch)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory writing VTU (%zu points)",
                            a->n_points);
    for (int f = 0; f < a->n_names; ++f) {
        a->fields[f] = sc_calloc(a->n_points, (size_t)a->dims[f] * sizeof(double));
        if (!a->fields[f])
            return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory writing VTU field '%s'",
                                a->names[f]);
        for (size_t i = 0; i < a->n_points * (size_t)a->dims[f]; ++i)
            a->fields[f][i] = NAN;
    }
    size_t cell0 = 0, base = 0;
    for (int p = 0; p < m->n_patches; ++p) {
        sc_bezier_volume *cells = NULL;
        int count = 0;
        if (sc_nurbs_volume_to_bezier(&m->patches[p].geom, &cells, &count) != SC_OK)
            return sc_error_set(err, SC_ERR_INVALID, NULL, 0, p, "patch %d (id %d): Bézier extraction failed",
                                p, m->patches[p].id);
        int npc = cell_points(m->patches[p].geom.degree);
        for (int c = 0; c < count; ++c) {
            scatter(&cells[c], base + (size_t)c * (size_t)npc, a->pts, 3, a->wts);
            memcpy(a->degrees + 3 * (cell0 + (size_t)c), cells[c].degree, 3 * sizeof(int));
            a->patch[cell0 + (size_t)c] = m->patches[p].id;
        }
        free_cells(cells, count);
        for (int f = 0; f < a->n_names; ++f) {
            int fi = sc_volume_model_find_field(m, a->names[f], p);
            if (fi < 0)
                continue;
            int fcount = 0;
            if (sc_nurbs_volume_to_bezier(&m->fields[fi].f, &cells, &fcount) != SC_OK || fcount != count) {
                free_cells(cells, fcount);
                return sc_error_set(err, SC_ERR_INVALID, NULL, 0, p,
                                    "patch %d (id %d), field '%s': Bézier extraction failed", p,
                                    m->patches[p].id, a->names[f]);
            }
            for (int c = 0; c < count; ++c)
                scatter(&cells[c], base + (size_t)c * (size_t)npc, a->fields[f], a->dims[f], NULL);
            free_cells(cells, fcount);
        }
        cell0 += (size_t)count;
        base += (size_t)count * (size_t)npc;
    }
    return SC_OK;
}

typedef enum vtype { T_F64, T_I64, T_I32, T_U8 } vtype;
static const char *const vtype_name[] = {"Float64", "Int64", "Int32", "UInt8"};
static const size_t vtype_size[] = {8, 8, 4, 1};

/* One DataArray. Values come from `get(user, i)` as doubles (exact for the integer ranges used). */
typedef double (*getter)(const void *user, size_t i);

static void write_array(FILE *f, const char *name, vtype t, int comps, size_t n, getter get, const void *user,
                        int binary, const char *indent)
{
    fprintf(f, "%s<DataArray type=\"%s\" Name=\"", indent, vtype_name[t]);
    sc_xml_fputs_escaped(f, name);
    fprintf(f, "\" NumberOfComponents=\"%d\" format=\"%s\">\n", comps, binary ? "binary" : "ascii");
    size_t total = n * (size_t)comps, per_line = comps == 1 ? 8 : (size_t)comps; /* one tuple a line */
    if (!binary) {
        for (size_t i = 0; i < total; ++i) {
            double v = get(user, i);
            if (t == T_F64)
                fprintf(f, "%.17g", v);
            else
                fprintf(f, "%lld", (long long)v);
            fputc((i + 1) % per_line == 0 ? '\n' : ' ', f);
        }
    } else {
        /* VTK's inline binary: base64 of a UInt32 byte count, then base64 of the raw bytes, each
         * padded on its own (vtkXMLDataParser decodes the header separately). */
        size_t bytes = total * vtype_size[t];
        unsigned char hdr[4];
        uint32_t nb = (uint32_t)bytes;
        memcpy(hdr, &nb, 4);
        char h64[8];
        sc_base64_encode(hdr, 4, h64);
        fwrite(h64, 1, 8, f);
        /* Encode in chunks of 3*1024 bytes so no padding appears mid-stream. */
        unsigned char raw[3 * 1024];
        char enc[4 * 1024];
        size_t fill = 0;
        for (size_t i = 0; i < total; ++i) {
            double v = get(user, i);
            union {
                double d;
                int64_t l;
                int32_t w;
                uint8_t b;
            } u;
            if (t == T_F64)
                u.d = v;
            else if (t == T_I64)
                u.l = (int64_t)v;
            else if (t == T_I32)
                u.w = (int32_t)v;
            else
                u.b = (uint8_t)v;
            memcpy(raw + fill, &u, vtype_size[t]);
            fill += vtype_size[t];
            if (fill == sizeof raw) {
                sc_base64_encode(raw, fill, enc);
                fwrite(enc, 1, sc_base64_encoded_size(fill), f);
                fill = 0;
            }
        }
        if (fill) {
            sc_base64_encode(raw, fill, enc);
            fwrite(enc, 1, sc_base64_encoded_size(fill), f);
        }
        fputc('\n', f);
    }
    fprintf(f, "%s</DataArray>\n", indent);
}

static double get_dbl(const void *u, size_t i)
{
    return ((const double *)u)[i];
}
static double get_int(const void *u, size_t i)
{
    return ((const int *)u)[i];
}
static double get_index(const void *u, size_t i)
{
    return (void)u, (double)i;
}
static double get_offset(const void *u, size_t i)
{
    return (double)((const size_t *)u)[i];
}
static double get_type(const void *u, size_t i)
{
    return (void)u, (void)i, SC_VTK_BEZIER_HEXAHEDRON;
}

sc_status sc_vtu_write(const char *path, const sc_volume_model *m, const sc_vtu_desc *desc, sc_error *err)
{
    int binary = desc && desc->binary;
    if (binary && !little_endian())
        return sc_error_set(err, SC_ERR_UNSUPPORTED, path, 0, -1,
                            "binary VTU output needs a little-endian host");
    out_arrays a;
    sc_status st = build_arrays(m, &a, err);
    size_t *offsets = st == SC_OK ? sc_calloc(a.n_cells + 1, sizeof *offsets) : NULL;
    if (st == SC_OK && !offsets)
        st = sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory writing VTU");
    if (st == SC_OK && binary && a.n_points * 3 * 8 > UINT32_MAX)
        st = sc_error_set(err, SC_ERR_UNSUPPORTED, path, 0, -1, "too many points for a UInt32 binary header");
    FILE *f = st == SC_OK ? fopen(path, "w") : NULL;
    if (st == SC_OK && !f)
        st = sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot create: %s", strerror(errno));
    if (st != SC_OK) {
        free(offsets);
        free_arrays(&a);
        return st;
    }
    for (size_t c = 0, acc = 0; c < a.n_cells; ++c) {
        acc += (size_t)cell_points(a.degrees + 3 * c);
        offsets[c] = acc;
    }
    fputs("<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"UnstructuredGrid\" version=\"2.2\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt32\">\n"
          " <UnstructuredGrid>\n",
          f);
    fprintf(f, "  <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", a.n_points, a.n_cells);
    fputs("   <PointData RationalWeights=\"RationalWeights\">\n", f);
    write_array(f, "RationalWeights", T_F64, 1, a.n_points, get_dbl, a.wts, binary, "    ");
    for (int i = 0; i < a.n_names; ++i)
        write_array(f, a.names[i], T_F64, a.dims[i], a.n_points, get_dbl, a.fields[i], binary, "    ");
    fputs("   </PointData>\n   <CellData HigherOrderDegrees=\"HigherOrderDegrees\">\n", f);
    write_array(f, "HigherOrderDegrees", T_I32, 3, a.n_cells, get_int, a.degrees, binary, "    ");
    write_array(f, "PatchId", T_I32, 1, a.n_cells, get_int, a.patch, binary, "    ");
    fputs("   </CellData>\n   <Points>\n", f);
    write_array(f, "Points", T_F64, 3, a.n_points, get_dbl, a.pts, binary, "    ");
    fputs("   </Points>\n   <Cells>\n", f);
    write_array(f, "connectivity", T_I64, 1, a.n_points, get_index, NULL, binary, "    ");
    write_array(f, "offsets", T_I64, 1, a.n_cells, get_offset, offsets, binary, "    ");
    write_array(f, "types", T_U8, 1, a.n_cells, get_type, NULL, binary, "    ");
    fputs("   </Cells>\n  </Piece>\n </UnstructuredGrid>\n</VTKFile>\n", f);
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    free(offsets);
    free_arrays(&a);
    if (bad)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "write failed: %s", strerror(errno));
    return SC_OK;
}

/* --- reader ------------------------------------------------------------------------------- */

typedef struct vreader {
    const char *file;
    sc_error *err;
    int header64;     /* header_type UInt64 */
    int legacy_edges; /* file version < 2.2: vertical edges 10 and 11 stored swapped */
} vreader;

/* VTK 9.1 renumbered the higher-order hexahedron's vertical edges at corners 2 and 3 and marks
 * files in the new order with version 2.2; its reader swaps the two edges' points in older files,
 * and so does this one, so that both interpret a file the same way. */
static int stored_index(const vreader *r, int local, const int deg[3])
{
    if (!r->legacy_edges || deg[2] < 2)
        return local;
    int e10 = 8 + 4 * (deg[0] - 1) + 4 * (deg[1] - 1) + 2 * (deg[2] - 1), len = deg[2] - 1;
    if (local >= e10 && local < e10 + len)
        return local + len;
    if (local >= e10 + len && local < e10 + 2 * len)
        return local - len;
    return local;
}

static int is_elem(const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name);
}

static xmlNode *child(const xmlNode *n, const char *name)
{
    for (xmlNode *c = n ? n->children : NULL; c; c = c->next)
        if (is_elem(c, name))
            return c;
    return NULL;
}

static int attr_is(const xmlNode *n, const char *name, const char *value)
{
    xmlChar *s = xmlGetProp(n, (const xmlChar *)name);
    int eq = s && !strcmp((const char *)s, value);
    xmlFree(s);
    return eq;
}

static long attr_long(const xmlNode *n, const char *name, long dflt)
{
    xmlChar *s = xmlGetProp(n, (const xmlChar *)name);
    if (!s)
        return dflt;
    char *end;
    long v = strtol((const char *)s, &end, 10);
    int ok = end != (char *)s && !*end;
    xmlFree(s);
    return ok ? v : -2;
}

/* Type name -> element size, signedness, float. Returns 0 if unknown. */
static int type_info(const char *t, size_t *size, int *is_float, int *is_signed)
{
    static const struct {
        const char *name;
        size_t size;
        int f, s;
    } types[] = {{"Float32", 4, 1, 1}, {"Float64", 8, 1, 1}, {"Int8", 1, 0, 1},  {"UInt8", 1, 0, 0},
                 {"Int16", 2, 0, 1},   {"UInt16", 2, 0, 0},  {"Int32", 4, 0, 1}, {"UInt32", 4, 0, 0},
                 {"Int64", 8, 0, 1},   {"UInt64", 8, 0, 0}};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; ++i)
        if (!strcmp(t, types[i].name)) {
            *size = types[i].size, *is_float = types[i].f, *is_signed = types[i].s;
            return 1;
        }
    return 0;
}

static double decode_value(const unsigned char *p, size_t size, int is_float, int is_signed)
{
    if (is_float) {
        if (size == 4) {
            float f;
            memcpy(&f, p, 4);
            return f;
        }
        double d;
        memcpy(&d, p, 8);
        return d;
    }
    uint64_t u = 0;
    memcpy(&u, p, size); /* little-endian host checked by the caller */
    if (is_signed && size < 8 && (u >> (8 * size - 1)) & 1)
        u |= ~(uint64_t)0 << (8 * size);
    return is_signed ? (double)(int64_t)u : (double)u;
}

/* Reads a DataArray into doubles; it must hold exactly `tuples` tuples of `comps` components
 * (comps 0: take NumberOfComponents, returned in *comps_out). */
static sc_status read_array(vreader *r, const xmlNode *node, size_t tuples, int comps, int *comps_out,
                            double **out)
{
    *out = NULL;
    int line = (int)xmlGetLineNo(node);
    xmlChar *name = xmlGetProp(node, (const xmlChar *)"Name");
    char nm[64];
    snprintf(nm, sizeof nm, "%s", name ? (const char *)name : "?");
    xmlFree(name);
    long nc = attr_long(node, "NumberOfComponents", 1);
    if (nc < 1 || nc > 64 || (comps && nc != comps))
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                            "DataArray '%s': NumberOfComponents %ld, expected %d", nm, nc, comps ? comps : 1);
    if (comps_out)
        *comps_out = (int)nc;
    xmlChar *type = xmlGetProp(node, (const xmlChar *)"type");
    size_t size;
    int is_float, is_signed;
    int known = type && type_info((const char *)type, &size, &is_float, &is_signed);
    xmlFree(type);
    if (!known)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                            "DataArray '%s': unknown or missing type", nm);
    size_t total = tuples * (size_t)nc;
    double *v = sc_calloc(total ? total : 1, sizeof *v);
    char *text = (char *)xmlNodeGetContent(node);
    sc_status st = SC_OK;
    if (!v || !text) {
        st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, -1, "DataArray '%s': out of memory", nm);
    } else if (attr_is(node, "format", "ascii")) {
        size_t n = 0;
        char *p = text, *end;
        for (;;) {
            while (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')
                line += *p++ == '\n';
            if (!*p)
                break;
            double x = strtod(p, &end);
            if (end == p) {
                st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                  "DataArray '%s': value %zu '%.12s' is not a number", nm, n, p);
                break;
            }
            if (n == total) {
                st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                                  "DataArray '%s': more than the %zu values expected (%zu tuples x %ld)", nm,
                                  total, tuples, nc);
                break;
            }
            v[n++] = x;
            p = end;
        }
        if (st == SC_OK && n != total)
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, (int)xmlGetLineNo(node), -1,
                              "DataArray '%s': %zu values, expected %zu (%zu tuples x %ld)", nm, n, total,
                              tuples, nc);
    } else if (attr_is(node, "format", "binary")) {
        size_t len = strlen(text), used = 0, hsize = r->header64 ? 8 : 4;
        unsigned char *bytes = sc_calloc(len / 4 * 3 + 16, 1);
        /* VTK encodes the byte-count header and the data as two separately padded base64 streams;
         * a single joint stream is accepted as well (then the first block is longer than the
         * header and the data follow it). */
        long hn = bytes ? sc_base64_decode(text, len, bytes, &used) : -1;
        uint64_t declared = 0;
        if (hn >= (long)hsize)
            memcpy(&declared, bytes, hsize);
        const unsigned char *data = bytes + hsize;
        long dn = hn - (long)hsize;
        if (hn == (long)hsize) {
            data = bytes;
            dn = sc_base64_decode(text + used, len - used, bytes, NULL);
        }
        if (!bytes)
            st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, -1, "DataArray '%s': out of memory", nm);
        else if (hn < (long)hsize || dn < 0)
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1, "DataArray '%s': bad base64 data", nm);
        else if (declared != total * size || (size_t)dn < total * size)
            st = sc_error_set(
                r->err, SC_ERR_PARSE, r->file, line, -1,
                "DataArray '%s': %llu bytes declared, %ld present, expected %zu (%zu tuples x %ld x %zu)", nm,
                (unsigned long long)declared, dn, total * size, tuples, nc, size);
        else
            for (size_t i = 0; i < total; ++i)
                v[i] = decode_value(data + i * size, size, is_float, is_signed);
        free(bytes);
    } else {
        st = sc_error_set(
            r->err, SC_ERR_UNSUPPORTED, r->file, line, -1,
            "DataArray '%s': only format=\"ascii\" and inline \"binary\" are supported (not appended)", nm);
    }
    xmlFree(text);
    if (st != SC_OK) {
        free(v);
        return st;
    }
    *out = v;
    return SC_OK;
}

static xmlNode *named_array(const xmlNode *parent, const char *name)
{
    for (xmlNode *c = parent ? parent->children : NULL; c; c = c->next)
        if (is_elem(c, "DataArray") && attr_is(c, "Name", name))
            return c;
    return NULL;
}

typedef struct pfield {
    char *name;
    int comps;
    double *vals;
} pfield;

typedef struct grid {
    size_t np, nc;
    double *pts, *wts, *conn, *offs, *types, *degs;
    size_t n_conn;
} grid;

static void free_grid(grid *g)
{
    free(g->pts), free(g->wts), free(g->conn), free(g->offs), free(g->types), free(g->degs);
}

/* One cell into a patch: degree, clamped Bézier knots, control points gathered in tensor order. */
static sc_status read_cell(vreader *r, const grid *g, size_t c, int line, sc_volume_model *m,
                           const pfield *fl, int n_fl)
{
    size_t begin = c ? (size_t)g->offs[c - 1] : 0, end = (size_t)g->offs[c];
    int type = to_int(g->types[c]), deg[3] = {1, 1, 1};
    if (type != SC_VTK_BEZIER_HEXAHEDRON && type != SC_VTK_HEXAHEDRON)
        return sc_error_set(
            r->err, SC_ERR_UNSUPPORTED, r->file, line, (int)c,
            "cell %zu has VTK type %d; only Bézier (79) and linear (12) hexahedra are volumes", c, type);
    if (type == SC_VTK_BEZIER_HEXAHEDRON) {
        if (g->degs) {
            for (int d = 0; d < 3; ++d)
                deg[d] = to_int(g->degs[3 * c + (size_t)d]);
        } else { /* VTK's rule without HigherOrderDegrees: the same degree in all directions */
            int n = (int)lround(cbrt((double)(end - begin)));
            deg[0] = deg[1] = deg[2] = n - 1;
        }
    }
    for (int d = 0; d < 3; ++d)
        if (deg[d] < 1 || deg[d] > SC_MAX_DEGREE)
            return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, (int)c,
                                "cell %zu: degree %d in direction %d", c, deg[d], d);
    if (end < begin || end > g->n_conn || end - begin != (size_t)cell_points(deg))
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, (int)c,
                            "cell %zu: %zu points in connectivity, degrees %d %d %d need %d", c,
                            end >= begin ? end - begin : 0, deg[0], deg[1], deg[2], cell_points(deg));
    int n[3] = {deg[0] + 1, deg[1] + 1, deg[2] + 1};
    sc_nurbs_volume vol;
    if (sc_nurbs_volume_init(&vol, deg, n, 3) != SC_OK)
        return sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, (int)c, "cell %zu: out of memory", c);
    for (int d = 0; d < 3; ++d)
        for (int i = 0; i < 2 * n[d]; ++i)
            vol.knots[d][i] = i < n[d] ? 0.0 : 1.0;
    sc_status st = SC_OK;
    int rational = 0;
    for (int k = 0; k < n[2] && st == SC_OK; ++k)
        for (int j = 0; j < n[1] && st == SC_OK; ++j)
            for (int i = 0; i < n[0] && st == SC_OK; ++i) {
                size_t t = ((size_t)k * (size_t)n[1] + (size_t)j) * (size_t)n[0] + (size_t)i;
                int local = stored_index(r, sc_vtu_bezier_hex_index(i, j, k, deg), deg);
                double idx = g->conn[begin + (size_t)local];
                if (!(idx >= 0 && idx < (double)g->np)) {
                    st = sc_error_set(r->err, SC_ERR_PARSE, r->file, line, (int)c,
                                      "cell %zu: point %d refers to point index %.0f of %zu", c, local, idx,
                                      g->np);
                    break;
                }
                size_t pi = (size_t)idx;
                for (int d = 0; d < 3; ++d)
                    vol.ctrl[3 * t + (size_t)d] = g->pts[3 * pi + (size_t)d];
                vol.weights[t] = g->wts ? g->wts[pi] : 1.0;
                rational |= vol.weights[t] != 1.0;
                if (!isfinite(g->pts[3 * pi]) || !isfinite(g->pts[3 * pi + 1]) ||
                    !isfinite(g->pts[3 * pi + 2]))
                    st = sc_error_set(r->err, SC_ERR_INVALID, r->file, line, (int)c,
                                      "cell %zu: control point %d (point %zu) is not finite", c, local, pi);
                else if (!(vol.weights[t] > 0) || !isfinite(vol.weights[t]))
                    st = sc_error_set(r->err, SC_ERR_INVALID, r->file, line, (int)c,
                                      "cell %zu: weight of control point %d (point %zu) is %g (must be > 0)",
                                      c, local, pi, vol.weights[t]);
            }
    int patch = m->n_patches;
    if (st == SC_OK && sc_volume_model_add_patch(m, &vol, (int)c, rational, NULL, r->err) != SC_OK)
        st = SC_ERR_NOMEM;
    /* Fields: a cell has a field when its values there are not all NaN (the writer's mark for
     * "not defined on this patch"). */
    for (int fi = 0; fi < n_fl && st == SC_OK; ++fi) {
        int comps = fl[fi].comps;
        sc_nurbs_volume f;
        if (sc_nurbs_volume_init(&f, deg, n, comps) != SC_OK) {
            st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, (int)c, "cell %zu: out of memory", c);
            break;
        }
        for (int d = 0; d < 3; ++d)
            memcpy(f.knots[d], vol.knots[d], sizeof(double) * (size_t)(2 * n[d]));
        memcpy(f.weights, vol.weights, sizeof(double) * (size_t)cell_points(deg));
        size_t nan = 0, total = 0;
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) {
                    size_t t = ((size_t)k * (size_t)n[1] + (size_t)j) * (size_t)n[0] + (size_t)i;
                    size_t pi = (size_t)g->conn[begin + (size_t)stored_index(
                                                            r, sc_vtu_bezier_hex_index(i, j, k, deg), deg)];
                    for (int q = 0; q < comps; ++q, ++total) {
                        double x = fl[fi].vals[pi * (size_t)comps + (size_t)q];
                        f.ctrl[t * (size_t)comps + (size_t)q] = x;
                        nan += isnan(x) != 0;
                    }
                }
        if (nan && nan != total)
            st = sc_error_set(r->err, SC_ERR_INVALID, r->file, line, (int)c,
                              "cell %zu, field '%s': %zu of %zu values are NaN", c, fl[fi].name, nan, total);
        else if (!nan && sc_volume_model_add_field(m, fl[fi].name, patch, &f, r->err) != SC_OK)
            st = r->err->status;
        sc_nurbs_volume_free(&f);
    }
    sc_nurbs_volume_free(&vol);
    return st;
}

static sc_status read_grid(vreader *r, xmlDoc *doc, sc_volume_model *m)
{
    xmlNode *root = xmlDocGetRootElement(doc);
    if (!is_elem(root, "VTKFile") || !attr_is(root, "type", "UnstructuredGrid"))
        return sc_error_set(
            r->err, SC_ERR_PARSE, r->file, root ? (int)xmlGetLineNo(root) : 0, -1,
            "not a VTK XML UnstructuredGrid file (root must be <VTKFile type=\"UnstructuredGrid\">)");
    int line = (int)xmlGetLineNo(root);
    xmlChar *comp = xmlGetProp(root, (const xmlChar *)"compressor");
    xmlFree(comp);
    if (comp)
        return sc_error_set(r->err, SC_ERR_UNSUPPORTED, r->file, line, -1,
                            "compressed VTU files are not supported");
    if (attr_is(root, "byte_order", "BigEndian") || !little_endian())
        return sc_error_set(r->err, SC_ERR_UNSUPPORTED, r->file, line, -1,
                            "only little-endian VTU data is supported");
    r->header64 = attr_is(root, "header_type", "UInt64");
    xmlChar *ver = xmlGetProp(root, (const xmlChar *)"version");
    int major = 0, minor = 0;
    if (ver && sscanf((const char *)ver, "%d.%d", &major, &minor) < 1)
        major = 0;
    xmlFree(ver);
    r->legacy_edges = major < 2 || (major == 2 && minor < 2);
    if (child(root, "AppendedData"))
        return sc_error_set(r->err, SC_ERR_UNSUPPORTED, r->file, line, -1,
                            "appended VTU data is not supported (write ascii or inline binary)");
    xmlNode *ug = child(root, "UnstructuredGrid"), *piece = child(ug, "Piece");
    if (!piece)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1, "no UnstructuredGrid/Piece element");
    for (xmlNode *c = piece->next; c; c = c->next)
        if (is_elem(c, "Piece"))
            return sc_error_set(r->err, SC_ERR_UNSUPPORTED, r->file, (int)xmlGetLineNo(c), -1,
                                "more than one Piece is not supported");
    line = (int)xmlGetLineNo(piece);
    long np = attr_long(piece, "NumberOfPoints", -1), nc = attr_long(piece, "NumberOfCells", -1);
    if (np < 0 || nc < 0)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                            "Piece needs NumberOfPoints and NumberOfCells");
    if (nc == 0)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1, "the grid has no cells: not a volume");
    grid g = {.np = (size_t)np, .nc = (size_t)nc};
    xmlNode *pts = NULL, *cells = child(piece, "Cells");
    for (xmlNode *c = child(piece, "Points"), *a = c ? c->children : NULL; a && !pts; a = a->next)
        if (is_elem(a, "DataArray"))
            pts = a;
    xmlNode *conn = named_array(cells, "connectivity"), *offs = named_array(cells, "offsets"),
            *types = named_array(cells, "types");
    if (!pts || !conn || !offs || !types)
        return sc_error_set(r->err, SC_ERR_PARSE, r->file, line, -1,
                            "Piece needs Points and Cells (connectivity, offsets, types) data arrays");
    xmlNode *pd = child(piece, "PointData"), *cd = child(piece, "CellData");
    xmlNode *wnode = named_array(pd, "RationalWeights"), *dnode = named_array(cd, "HigherOrderDegrees");
    pfield *fl = NULL;
    int n_fl = 0;
    sc_status st = read_array(r, pts, g.np, 3, NULL, &g.pts);
    if (st == SC_OK)
        st = read_array(r, offs, g.nc, 1, NULL, &g.offs);
    if (st == SC_OK)
        st = read_array(r, types, g.nc, 1, NULL, &g.types);
    if (st == SC_OK && wnode)
        st = read_array(r, wnode, g.np, 1, NULL, &g.wts);
    if (st == SC_OK && dnode)
        st = read_array(r, dnode, g.nc, 3, NULL, &g.degs);
    /* Offsets must increase; the last one is the connectivity length. */
    for (size_t c = 0; st == SC_OK && c < g.nc; ++c)
        if (!(g.offs[c] >= (c ? g.offs[c - 1] : 0) && g.offs[c] <= 1e12))
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, (int)xmlGetLineNo(offs), (int)c,
                              "offsets: cell %zu ends at %.0f, before its start", c, g.offs[c]);
    if (st == SC_OK) {
        g.n_conn = (size_t)g.offs[g.nc - 1];
        st = read_array(r, conn, g.n_conn, 1, NULL, &g.conn);
    }
    int n_arrays = 0;
    for (xmlNode *a = pd ? pd->children : NULL; a; a = a->next)
        n_arrays += is_elem(a, "DataArray");
    if (st == SC_OK && !(fl = sc_calloc((size_t)n_arrays + 1, sizeof *fl)))
        st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, -1, "out of memory");
    for (xmlNode *a = pd ? pd->children : NULL; a && st == SC_OK; a = a->next) {
        if (!is_elem(a, "DataArray") || a == wnode)
            continue;
        /* Arrays wider than a field can be (tensors of other tools' output) are left out. */
        if (attr_long(a, "NumberOfComponents", 1) > SC_MAX_DIM) {
            xmlChar *nm = xmlGetProp(a, (const xmlChar *)"Name");
            sc_status ns =
                sc_volume_model_add_note(m, "%s:%ld: point data '%s' skipped: more than %d components",
                                         r->file, xmlGetLineNo(a), nm ? (const char *)nm : "?", SC_MAX_DIM);
            xmlFree(nm);
            if (ns != SC_OK)
                st = sc_error_set(r->err, SC_ERR_NOMEM, r->file, line, -1, "out of memory");
            continue;
        }
        pfield *f = &fl[n_fl++];
        f->name = (char *)xmlGetProp(a, (const xmlChar *)"Name");
        if (!f->name || !*f->name)
            st = sc_error_set(r->err, SC_ERR_PARSE, r->file, (int)xmlGetLineNo(a), -1,
                              "point data array without a Name");
        else
            st = read_array(r, a, g.np, 0, &f->comps, &f->vals);
    }
    for (size_t c = 0; c < g.nc && st == SC_OK; ++c)
        st = read_cell(r, &g, c, (int)xmlGetLineNo(cells), m, fl, n_fl);
    for (int i = 0; i < n_fl; ++i) {
        xmlFree(fl[i].name);
        free(fl[i].vals);
    }
    free(fl);
    free_grid(&g);
    return st;
}

sc_status sc_vtu_read(const char *path, sc_volume_model **out, sc_error *err)
{
    *out = NULL;
    sc_error local = {0};
    vreader r = {.file = path, .err = err ? err : &local};
    xmlParserCtxt *ctx = xmlNewParserCtxt();
    if (!ctx)
        return sc_error_set(r.err, SC_ERR_NOMEM, path, 0, -1, "cannot create an XML parser");
    FILE *f = fopen(path, "rb");
    if (!f) {
        xmlFreeParserCtxt(ctx);
        return sc_error_set(r.err, SC_ERR_IO, path, 0, -1, "cannot open: %s", strerror(errno));
    }
    fclose(f);
    xmlDoc *doc = xmlCtxtReadFile(ctx, path, NULL, SC_XML_PARSE_OPTIONS | XML_PARSE_HUGE);
    if (!doc) {
        sc_status st = sc_xml_parse_error(ctx, path, r.err);
        xmlFreeParserCtxt(ctx);
        return st;
    }
    sc_status st = sc_volume_model_create(out, r.err);
    if (st == SC_OK)
        st = read_grid(&r, doc, *out);
    if (st == SC_OK)
        st = sc_volume_model_validate(*out, r.err);
    if (st != SC_OK) {
        sc_volume_model_destroy(*out);
        *out = NULL;
        if (!r.err->file[0])
            snprintf(r.err->file, sizeof r.err->file, "%s", path);
    }
    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctx);
    return st;
}
