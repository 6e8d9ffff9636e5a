#include "core/alloc.h"

#include <stdint.h>
#include <stdlib.h>

void *sc_calloc(size_t count, size_t size)
{
    if (count == 0 || size == 0)
        return calloc(1, 1);
    if (count > SC_ALLOC_LIMIT / size)
        return NULL;
    return calloc(count, size);
}

void *sc_realloc_array(void *ptr, size_t count, size_t size)
{
    if (size != 0 && count > SC_ALLOC_LIMIT / size)
        return NULL;
    size_t bytes = count * size;
    return realloc(ptr, bytes ? bytes : 1);
}

int sc_grow(void **ptr, size_t *cap, size_t need, size_t elem_size)
{
    if (need <= *cap)
        return 0;
    size_t ncap = *cap ? *cap : 8;
    while (ncap < need) {
        if (ncap > SIZE_MAX / 2)
            return -1;
        ncap *= 2;
    }
    void *p = sc_realloc_array(*ptr, ncap, elem_size);
    if (!p)
        return -1;
    *ptr = p;
    *cap = ncap;
    return 0;
}
