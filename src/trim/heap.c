#include "trim/heap.h"

#include "core/alloc.h"

#include <stdlib.h>

sc_status sc_heap_push(sc_heap *h, sc_heap_entry x)
{
    if (sc_grow((void **)&h->e, &h->cap, h->n + 1, sizeof(sc_heap_entry)) != 0)
        return SC_ERR_NOMEM;
    size_t i = h->n++;
    while (i > 0 && h->e[(i - 1) / 2].key < x.key) {
        h->e[i] = h->e[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h->e[i] = x;
    return SC_OK;
}

int sc_heap_pop(sc_heap *h, sc_heap_entry *out)
{
    if (h->n == 0)
        return 0;
    *out = h->e[0];
    sc_heap_entry last = h->e[--h->n];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= h->n)
            break;
        if (c + 1 < h->n && h->e[c + 1].key > h->e[c].key)
            ++c;
        if (!(h->e[c].key > last.key))
            break;
        h->e[i] = h->e[c];
        i = c;
    }
    if (h->n > 0)
        h->e[i] = last;
    return 1;
}

void sc_heap_free(sc_heap *h)
{
    free(h->e);
    h->e = NULL;
    h->n = h->cap = 0;
}
