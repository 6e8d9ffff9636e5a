/* Internal state shared by the IGES reader's files (iges_*.c): the parsed sections of one file
 * and the helpers every entity converter uses to read parameters and report errors.
 *
 * Entities are addressed by their 0-based index in the directory; the IGES "DE number" (the
 * odd 1-based sequence number of the entity's first D line) is 2*index+1 and is what errors
 * name. Every parameter access is bounds-checked, every pointer is range-checked, and
 * references that can recurse (102, 124, 308, 408, 141...) carry a depth so that cycles in a
 * corrupt file end in an error instead of a stack overflow. */
#ifndef SC_IO_IGES_FILE_H
#define SC_IO_IGES_FILE_H

#include "core/error.h"
#include "io/iges.h"
#include "math/curve_list.h"
#include "math/nurbs.h"
#include "model/model.h"

#include <stddef.h>

/* Deepest chain of entity references followed (composite of composites, transform chains,
 * nested subfigures). Real files nest a few levels; a cycle hits this limit. */
#define IGES_MAX_DEPTH 32

/* M_PI is not in C11. */
#define IGES_PI 3.14159265358979323846

/* One parameter token: a slice of iges_file.ptext (Hollerith strings keep their "nH" prefix). */
typedef struct iges_token {
    size_t off;
    int len;
} iges_token;

typedef struct iges_entity {
    int type, form;
    int d_line;    /* record (line) number in the file of the first D record */
    int p_line;    /* P sequence number of the first parameter line (the DE pointer) */
    int p_count;   /* number of P lines */
    int transform; /* raw DE pointer to a 124 entity, 0 = none */
    int color;     /* raw colour field: > 0 colour number, < 0 pointer to a 314 */
    int parsed;    /* parameters tokenised */
    size_t first_tok;
    int n_tok;
    int used;      /* referenced by a face or a subfigure: not imported on its own */
    char label[9]; /* directory entity label (field 18), blanks trimmed */
} iges_entity;

typedef struct iges_file {
    const char *path; /* as given to sc_iges_read, for messages */
    sc_error *err;
    char pdelim, rdelim;
    double model_scale;     /* global 13 */
    double unit_mm;         /* from global 14/15 */
    double tol;             /* trim tolerance in model units (after the default is resolved) */
    double size, centre[3]; /* estimated model size (box diagonal, > 0) and box centre */
    sc_iges_stats *stats;   /* measurements requested by the caller, or NULL */
    int strict;             /* 1: an entity that cannot be imported fails the import (no skips) */
    int n_bridged;          /* loop gaps closed by a line */

    /* Records of the P section, columns 1..64 each (NUL-free copies), indexed by sequence-1. */
    char *p_text;
    int n_p;
    int p_rec0; /* records before the P section: P sequence k is file record p_rec0 + k */

    int n_ent;
    iges_entity *ent;

    char *ptext; /* concatenated parameter data of all parsed entities */
    size_t ptext_len, ptext_cap;
    iges_token *tok;
    size_t n_tok, cap_tok;
} iges_file;

/* --- records (iges_records.c) ------------------------------------------------------------- */

/* Reads the file, splits it into 80-column records (with or without line ends, CRLF or LF),
 * parses the global section and the directory (iges_directory_parse). */
sc_status iges_file_open(iges_file *f, const char *path, sc_error *err);
void iges_file_close(iges_file *f);
/* Tokenises the entity's parameter data (idempotent). The first token is the entity type. */
sc_status iges_params(iges_file *f, int idx);

/* Parameter accessors. `i` counts from 1 after the type token, as the IGES spec numbers
 * parameters. Empty parameters read as the default (0). Missing/unparsable ones are
 * SC_ERR_PARSE naming the entity and its P line. */
sc_status iges_int(iges_file *f, int idx, int i, int *out);
sc_status iges_real(iges_file *f, int idx, int i, double *out);
/* A DE pointer parameter as an entity index; 0 gives -1 ("none"); out of range is an error. */
sc_status iges_ptr(iges_file *f, int idx, int i, int *out);
/* n reals starting at parameter i. */
sc_status iges_reals(iges_file *f, int idx, int i, int n, double *out);
/* A string parameter (Hollerith nH...) into out (truncated to cap - 1 bytes); empty reads "". */
sc_status iges_string(iges_file *f, int idx, int i, char *out, size_t cap);
/* Number of parameters the entity has (excluding the type). */
int iges_n_params(iges_file *f, int idx);

/* Converts a raw DE pointer (odd, 1-based) to an index; 0 → -1. Errors name entity `from`. */
sc_status iges_de_to_index(iges_file *f, int from, int de, int *out);

/* Fills f->err with "entity N (type T): message" at the entity's P line and returns st. */
sc_status iges_fail(iges_file *f, int idx, sc_status st, const char *fmt, ...) SC_PRINTF(4, 5);
/* Like iges_fail for an error of a helper (e.g. NURBS validation) already in f->err: keeps
 * its status and message, sets file/line/entity and prefixes the entity. */
sc_status iges_blame(iges_file *f, int idx, sc_status st);
/* Partial import: the failure st of entity idx (reason in f->err, which must be set) becomes a
 * skip record on m naming idx (type, DE number, line) with `faces` faces lost, and SC_OK is
 * returned. st itself is returned for SC_OK, SC_ERR_NOMEM and in strict mode. */
sc_status iges_skip(iges_file *f, int idx, sc_status st, int faces, sc_model *m);

/* --- directory (iges_directory.c) --------------------------------------------------------- */

/* Parses the D section records (pairs of 80-column lines) into f->ent. `d` points at the first
 * D record, n_d records of 80 chars; d_rec0 records precede the D section in the file. */
sc_status iges_directory_parse(iges_file *f, const char *d, int n_d, int d_rec0);

/* --- transforms (iges_transform.c) -------------------------------------------------------- */

/* The full 3x4 matrix of entity idx's transform chain (identity if none). */
sc_status iges_entity_matrix(iges_file *f, int idx, double m[12]);
/* The matrix of a 124 entity with its own chain applied (depth guards cycles). */
sc_status iges_transform_matrix(iges_file *f, int idx, int depth, double m[12]);
void iges_matrix_mul(const double a[12], const double b[12], double out[12]);
void iges_matrix_identity(double m[12]);
int iges_matrix_is_identity(const double m[12]);

/* --- curves (sc_curve_list.c) --------------------------------------------------------------- */

/* How an IGES curve's own parameter maps onto its NURBS parameter: needed where a surface is
 * built from the curve (120 generatrix, 122 directrix), because trim curves use the IGES one. */
typedef enum iges_map_kind {
    IGES_MAP_IDENTITY, /* NURBS parameter = IGES parameter */
    IGES_MAP_ARC,      /* IGES parameter = angle; NURBS = rational arc of n_seg equal segments */
    IGES_MAP_UNIT_ARC  /* IGES parameter t in [0, 1] is the angle a0 + t (a1 - a0) of IGES_MAP_ARC */
} iges_map_kind;

typedef struct iges_param_map {
    iges_map_kind kind;
    double a0, a1; /* angle range for IGES_MAP_ARC and IGES_MAP_UNIT_ARC (a1 > a0) */
    int n_seg;
} iges_param_map;

/* Maps an IGES parameter value to the NURBS parameter (exact, monotone). */
double iges_map_apply(const iges_param_map *m, double t);

/* Appends the NURBS pieces of curve entity idx (dim 3, its transform chain applied) to out.
 * map (may be NULL) receives the parameter map when the entity is a single-piece curve. */
sc_status iges_curve_build(iges_file *f, int idx, int depth, sc_curve_list *out, iges_param_map *map);
/* Whether idx is a curve entity iges_curve_build understands. */
int iges_is_curve(int type);
/* Builds a rational circular arc of sweep [a0,a1] (a1 > a0, at most 2*pi) in the frame
 * centre + r*(cos a * ex + sin a * ey), parametrised over [a0,a1] with the IGES_MAP_ARC rule. */
sc_status iges_arc_nurbs(const double centre[3], const double ex[3], const double ey[3], double r, double a0,
                         double a1, sc_nurbs_curve *out, iges_param_map *map);

/* --- surfaces (iges_surfaces.c) ----------------------------------------------------------- */

typedef enum iges_surf_kind {
    IGES_SURF_NURBS, /* a NURBS surface with its (u,v) maps */
    IGES_SURF_PLANE  /* a plane: built later over the box of its trim curves */
} iges_surf_kind;

/* A surface entity converted: its NURBS (model space), the maps from the IGES (u,v) to the
 * NURBS (u,v), or for a plane the frame whose coordinates are the IGES parameters. */
typedef struct iges_surface {
    iges_surf_kind kind;
    sc_nurbs_surface s;
    iges_param_map map_u, map_v;
    double origin[3], ex[3], ey[3]; /* plane: P(u,v) = origin + u*ex + v*ey (model space) */
    sc_curve_list boundary;         /* 108 bounded plane: its bounding curve (model space) */
    int unbounded_v; /* 192/194: v runs over a provisional range, to be cut to the trim loops */
} iges_surface;

int iges_is_surface(int type);
sc_status iges_surface_build(iges_file *f, int idx, int depth, iges_surface *out);
void iges_surface_free(iges_surface *s);
/* 114 parametric spline surface as a bicubic B-spline in its IGES parameters (iges_spline_surface.c). */
sc_status iges_spline_surface(iges_file *f, int idx, sc_nurbs_surface *s);

/* --- topology (iges_topology.c) ----------------------------------------------------------- */

/* Converts a face-defining entity (128/108/120/... untrimmed, 143, 144, 510) to a face and
 * appends it to m. reversed applies a shell's orientation. */
sc_status iges_face_build(iges_file *f, int idx, int reversed, sc_model *m);
/* Appends the faces of a 186 solid or 514 shell. */
sc_status iges_shell_build(iges_file *f, int idx, sc_model *m);
/* Marks every entity referenced by idx (recursively) as used. */
void iges_mark_used(iges_file *f, int idx, int depth);

/* --- attributes (iges_attributes.c) ------------------------------------------------------- */

/* Colour of entity idx (DE colour number or 314); returns 0 when it has none. */
int iges_entity_color(iges_file *f, int idx, float rgb[3]);
/* Imports the faces of a 408 singular subfigure instance (its 308 definition's members, with
 * the instance's translation/scale and transforms applied). */
sc_status iges_subfigure_build(iges_file *f, int idx, sc_model *m);

#endif
