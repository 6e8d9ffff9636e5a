/* Internal helpers for filling sc_error. */
#ifndef SC_CORE_ERROR_H
#define SC_CORE_ERROR_H

#include "splinecast/sc_status.h"

#if defined(__GNUC__)
#define SC_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define SC_PRINTF(a, b)
#endif

/* Fills err (if non-NULL) and returns status, so callers can write
 *   return sc_error_set(err, SC_ERR_PARSE, path, line, de, "bad knot vector");
 * file may be NULL. */
sc_status sc_error_set(sc_error *err, sc_status status, const char *file, int line, int entity,
                       const char *fmt, ...) SC_PRINTF(6, 7);

/* Prefixes an existing message with context ("face 12: ..."), keeping status/file/line/entity. */
void sc_error_prefix(sc_error *err, const char *fmt, ...) SC_PRINTF(2, 3);

#endif
