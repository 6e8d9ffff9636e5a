/* Checked allocation. Sizes are validated against overflow so that an absurd count read from a
 * file becomes SC_ERR_NOMEM instead of a short buffer. All return NULL on failure; callers turn
 * that into an sc_error with context. */
#ifndef SC_CORE_ALLOC_H
#define SC_CORE_ALLOC_H

#include <stddef.h>

/* calloc(count, size) that fails (NULL) on overflow or when count*size exceeds SC_ALLOC_LIMIT. */
void *sc_calloc(size_t count, size_t size);
/* realloc to count*size bytes; on failure the old block is untouched and NULL is returned. */
void *sc_realloc_array(void *ptr, size_t count, size_t size);

/* No single allocation of the library may exceed this (a corrupt count must not allocate 100 GB). */
#define SC_ALLOC_LIMIT ((size_t)4 << 30)

/* Growable array helper: ensures *cap >= need, growing geometrically. Returns 0 on success. */
int sc_grow(void **ptr, size_t *cap, size_t need, size_t elem_size);

#endif
