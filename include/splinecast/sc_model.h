/* Loading CAD models (trimmed NURBS surfaces) from files.
 *
 *   sc_error err = {0};
 *   sc_model *m = NULL;
 *   if (sc_model_load("part.igs", &(sc_load_desc){0}, &m, &err) != SC_OK) { ... }
 *   ...
 *   sc_model_destroy(m);
 *
 * The format follows from the extension (case-insensitive): .igs/.iges is IGES 5.3; .stp/.step
 * is STEP (ISO 10303-21, AP203/AP214/AP242; faces that cannot be converted are skipped).
 * Not thread-safe per model; distinct loads may run concurrently. */
#ifndef SPLINECAST_SC_MODEL_H
#define SPLINECAST_SC_MODEL_H

#include "splinecast/sc_export.h"

#include "splinecast/sc_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sc_model sc_model;

typedef struct sc_load_desc {
    double trim_tolerance; /* model units; 0 = 1e-6 * model size. Trim loops are closed within it and
                              model-space trim curves are fitted to it. */
    int strict;            /* 0: partial import — an entity that cannot be read or is not supported
                              is skipped with a warning (sc_model_warning) and the rest loads;
                              1: the first such entity fails the load */
} sc_load_desc;

/* Loads path into a new model (faces with Bézier patches extracted). desc may be NULL (defaults).
 * On failure *out is NULL and err (may be NULL) names file, line and entity. */
SC_API sc_status sc_model_load(const char *path, const sc_load_desc *desc, sc_model **out, sc_error *err);

/* Warnings of a partial import: one per skipped entity. sc_model_warning fills *out with
 * warning i (0 <= i < count): status and message (the reason, naming the entity that failed),
 * file, line and entity of the skipped face, shell or subfigure (IGES DE number, STEP #id);
 * SC_ERR_INVALID for i out of range. */
SC_API int sc_model_warning_count(const sc_model *m);
SC_API sc_status sc_model_warning(const sc_model *m, int i, sc_error *out);
/* Faces lost with the skipped entities (a skipped face counts 1; a shell whose own record is
 * unreadable counts 0, its faces being unknown). */
SC_API int sc_model_skipped_faces(const sc_model *m);

/* Frees a model from sc_model_load; NULL is allowed. */
SC_API void sc_model_destroy(sc_model *m);

#ifdef __cplusplus
}
#endif
#endif
