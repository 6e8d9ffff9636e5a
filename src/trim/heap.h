/* A small binary max-heap of (key, id) pairs: the priority queue of the curve set optimisation
 * (thesis §3.5.2). Stale entries are the caller's business (e.g. a version stamp per id), which
 * keeps the heap free of a decrease-key operation. */
#ifndef SC_TRIM_HEAP_H
#define SC_TRIM_HEAP_H

#include "splinecast/sc_status.h"

#include <stddef.h>

typedef struct sc_heap_entry {
    double key;
    int id;
    int stamp;
} sc_heap_entry;

typedef struct sc_heap {
    sc_heap_entry *e;
    size_t n, cap;
} sc_heap;

/* Returns SC_ERR_NOMEM when the heap cannot grow (the heap is unchanged then). */
sc_status sc_heap_push(sc_heap *h, sc_heap_entry x);
/* Removes the entry with the largest key into *out; returns 0 when empty. */
int sc_heap_pop(sc_heap *h, sc_heap_entry *out);
void sc_heap_free(sc_heap *h);

#endif
