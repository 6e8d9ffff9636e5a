/* Reports on model files, as `splinecast info` and `splinecast volume info` print them, and the
 * one volume edit the CLI offers (a field from an expression).
 *
 *   sc_info_model("part.igs", NULL, false, stdout, &err);
 *   sc_info_volume("beam.xml", true, stdout, &err);   // JSON
 *
 * Reports go to out (NULL = stdout). Errors name the file; a missing file says so. */
#ifndef SPLINECAST_SC_INFO_H
#define SPLINECAST_SC_INFO_H

#include "splinecast/sc_export.h"
#include "splinecast/sc_model.h"
#include "splinecast/sc_status.h"

#include <stdbool.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A trimmed model (IGES, STEP): faces, patches, surfaces and trim curves by degree, loops, curve
 * sets, kd-tree nodes, partition bytes of every trim method (thesis Tables 3.1-3.3), import and
 * preprocessing times, and the entities a partial import skipped. load: the import options (NULL =
 * defaults; strict makes the first skipped entity the error). json: one JSON object instead of text. */
SC_API sc_status sc_info_model(const char *path, const sc_load_desc *load, bool json, FILE *out,
                               sc_error *err);
/* A volume (.xml G+Smo, .vtu): patches with degrees and cells, the bounding box, interfaces,
 * every field with its components and range (sampled and bounds of the coefficients). */
SC_API sc_status sc_info_volume(const char *path, bool json, FILE *out, sc_error *err);
/* Reads in, adds field `name` = expr(x, y, z, u, v, w) interpolated at the Greville points of
 * every patch, writes out (.xml or .vtu; binary: base64 VTU arrays). A bad expression is
 * SC_ERR_PARSE with entity = the 1-based column of the error. */
SC_API sc_status sc_volume_add_field(const char *in, const char *out, const char *name, const char *expr,
                                     bool binary, sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
