/* Pass 2 of the isosurface ray caster (thesis §4.6.2): sorts every pixel's interval list by
 * ascending eye depth in a compute shader (shaders/volume/pass2_sort.comp.glsl).
 *
 * Result, as pass 3 reads it: the list stays in the interval-list buffers; the head of pixel p is
 * its nearest entry and every entry's link (word 2) points to the next farther one, SC_ILIST_END
 * after the farthest; counts are unchanged. Entries at equal depth come in no particular order. */
#ifndef SC_RENDER_VOLUME_PASS2_H
#define SC_RENDER_VOLUME_PASS2_H

#include "render/volume/interval_list.h"

typedef enum sc_ilist_sort {
    SC_ILIST_SORT_AUTO = 0,  /* local insertion up to SC_ILIST_LOCAL_CAP entries, merge beyond */
    SC_ILIST_SORT_BUBBLE,    /* the thesis's in-place bubble sort over the linked list */
    SC_ILIST_SORT_INSERTION, /* gather into private arrays, insertion sort, write back (short lists;
                                longer ones fall back to merge) */
    SC_ILIST_SORT_MERGE      /* bottom-up merge sort relinking the list, any length */
} sc_ilist_sort;

/* Longest list the local-array sort holds (ILIST_LOCAL_CAP in the shader). */
#define SC_ILIST_LOCAL_CAP 32

typedef struct sc_pass2 sc_pass2;
sc_status sc_pass2_create(sc_pass2 **out, sc_error *err);
void sc_pass2_destroy(sc_pass2 *pass);
sc_status sc_pass2_sort(sc_pass2 *pass, sc_ilist *list, sc_ilist_sort method, sc_error *err);

#endif
