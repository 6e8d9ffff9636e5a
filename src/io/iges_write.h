/* IGES 5.3 writer for surface models: each face becomes a 144 trimmed surface of a 128 rational
 * B-spline surface whose trim loops are 142 curves on the surface, each a 102 composite of 126
 * rational B-spline curves in the surface's parameter space (z = 0). Colours become 314 entities
 * referenced from the directory-entry colour field.
 *
 * Choices where the model has more or less than IGES:
 *  - 142 is written with CPTR = 0 and preference 1 (parameter space): the model holds only the
 *    pcurves, and the 3D image of a pcurve on a NURBS surface is not a NURBS curve of bounded
 *    degree in general. The specification permits CPTR = 0.
 *  - 144 has one outer loop: the first loop flagged `outer` (or, if none is, the first loop) is
 *    the outer boundary (N1 = 1), every other loop an inner one. A face without loops is written
 *    with N1 = 0 (outer boundary = domain boundary). Readers that classify by even-odd, as
 *    Splinecast does, get back the same inside.
 *  - sc_face.reversed has no place in a 144 and is not written.
 *  - reals are written with the fewest digits (15..17) that read back to the same double, with a
 *    D exponent where one is needed, so a reader using strtod gets the bits back exactly. */
#ifndef SC_IO_IGES_WRITE_H
#define SC_IO_IGES_WRITE_H

#include "model/model.h"
#include "splinecast/sc_status.h"

/* Options; a zero-initialised desc (or NULL) gives the defaults. Strings are truncated to 60
 * characters so that every Hollerith string fits one global-section record. */
typedef struct sc_iges_write_desc {
    const char *product;      /* G3/G12 product identification; NULL: the file's base name */
    const char *author;       /* G21; NULL: "" */
    const char *organization; /* G22; NULL: "" */
    const char *start_text;   /* start section text (may contain '\n'); NULL: a one-line default */
    /* G18/G25 date and time "YYYYMMDD.HHNNSS" (15 characters); NULL: the current UTC time. Set it
     * to get byte-identical files from identical models. */
    const char *timestamp;
    double min_resolution; /* G19, in model units; <= 0: 1e-10 * max(max coordinate, 1) */
} sc_iges_write_desc;

/* Writes the model to `path`. Fails with SC_ERR_INVALID (entity = face index) when a face's
 * surface or trim curves are invalid (sc_nurbs_*_validate), a trim curve is not 2D, a loop is
 * empty, a colour is outside [0,1], or m->unit_mm is none of the IGES units (G14 flags 1..11);
 * with SC_ERR_IO when the file cannot be written; SC_ERR_NOMEM when memory runs out;
 * SC_ERR_UNSUPPORTED when a section would pass 9 999 999 records (7-digit sequence numbers). The whole
 * file is formatted in memory first: an invalid model or a lack of memory leaves `path` untouched,
 * a failed write removes the partial file. */
sc_status sc_iges_write(const sc_model *m, const char *path, const sc_iges_write_desc *d, sc_error *err);

#endif
