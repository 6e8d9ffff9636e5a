/* Status codes and the error record every fallible Splinecast function can fill.
 *
 * Every function that can fail returns sc_status and takes an optional sc_error * (may be NULL).
 * The error says *where* the input is wrong — file, line, entity (IGES directory-entry number,
 * volume patch, ...) — because that is what a user needs to fix it. The library never exits or
 * aborts on bad input. */
#ifndef SPLINECAST_SC_STATUS_H
#define SPLINECAST_SC_STATUS_H

#include "splinecast/sc_export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sc_status {
    SC_OK = 0,
    SC_ERR_IO,          /* file could not be opened, read or written */
    SC_ERR_PARSE,       /* input is malformed (see file/line/entity) */
    SC_ERR_UNSUPPORTED, /* valid input using something Splinecast does not implement */
    SC_ERR_INVALID,     /* absurd parameter or geometrically invalid data (NaN, bad knots) */
    SC_ERR_NOMEM,       /* allocation failed or a size limit was exceeded */
    SC_ERR_GPU,         /* no suitable GL context, missing feature, shader error */
    SC_ERR_BUDGET       /* a GPU budget overflowed and could not be grown */
} sc_status;

/* Where and why something failed. Zero-initialise; functions fill it only on failure. */
typedef struct sc_error {
    sc_status status;
    char message[512];
    char file[256]; /* input file (or shader file) the error refers to; "" if none */
    int line;       /* 1-based line in that file; 0 if unknown */
    int entity;     /* entity / patch / element index; -1 if none */
} sc_error;

/* A short, stable name for a status ("ok", "parse error", ...). Never NULL. */
SC_API const char *sc_status_name(sc_status status);

/* Writes "file:line: message (entity N)" — the form the CLI prints — into buf. */
SC_API void sc_error_format(const sc_error *err, char *buf, int size);
/* Prints "prog: " and that form (the status name when the record is empty) as one line on
 * stderr and returns 1, a program's exit status for it:
 *   if (sc_scene_add(scene, &desc, &id, &err) != SC_OK)
 *       return sc_error_report("myapp", &err); */
SC_API int sc_error_report(const char *prog, const sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
