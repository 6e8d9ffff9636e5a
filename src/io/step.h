/* STEP (ISO 10303-21 exchange files of AP203 / AP214 / AP242) import: B-rep faces with their
 * surfaces as exact rational NURBS (analytic ones included) and trim loops in each surface's
 * parameter domain, placed by the assembly structure, with units and colours (src/io/README.md). */
#ifndef SC_IO_STEP_H
#define SC_IO_STEP_H

#include "model/model.h"

/* What an import measured; filled when sc_step_options.stats is set. */
typedef struct sc_step_stats {
    int entities;                /* instances in the DATA sections */
    int faces;                   /* faces imported (every placement of a part counts) */
    int skipped_faces;           /* faces that could not be converted (not strict) */
    sc_error first_skip;         /* why the first skipped face was skipped */
    int bridged_gaps;            /* trim-loop gaps above the tolerance closed by a line segment */
    int loosened_fits;           /* trim curves that met only a looser tolerance than trim_tolerance */
    int duplicate_ids;           /* instances whose #id was defined before (the first one is used) */
    int skipped_instances;       /* unreadable instances skipped by the parser (not strict) */
    sc_error first_bad_instance; /* why the first one was skipped */
    int instances;               /* placements of parts (1 for a file without assembly) */
    int file_pcurves;            /* edge uses trimmed by the file's PCURVE (mapped to the NURBS) */
    int projected_pcurves;       /* edge uses whose trim curve was projected (no usable PCURVE) */
    double tolerance;            /* trim tolerance used (model units) */
} sc_step_stats;

typedef struct sc_step_options {
    double trim_tolerance; /* model units; 0 = 1e-6 * model size */
    int strict;            /* 1: a face that cannot be converted fails the import */
    sc_step_stats *stats;  /* optional */
} sc_step_options;

/* Reads path into out (initialised here; freed by the caller with sc_model_free, also on
 * failure). opt may be NULL (not strict). On failure err names the file, the line of the
 * instance and the entity (#id). Without strict, faces that fail are skipped and counted. */
sc_status sc_step_read(const char *path, const sc_step_options *opt, sc_model *out, sc_error *err);

#endif
