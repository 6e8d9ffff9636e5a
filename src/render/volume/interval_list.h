/* Per-pixel ray-interval lists with paged allocation (thesis §4.7), the storage of passes 1-3 of
 * the isosurface ray caster. The GPU side is shaders/volume/interval_list.glsl; the layout below
 * is the contract between them (docs/interval-lists.md).
 *
 * Allocation: an allocation grid of grid_x * grid_y counters; pixel (x, y) appends through counter
 * g = (x mod grid_x) + grid_x (y mod grid_y). Counter g's k-th page is page k G + g (G = grid
 * size), so addresses follow from the counter value without waiting for another fragment; pages of
 * page_size entries are interleaved by counter, and what counters with fewer requests leave empty
 * below the highest used page is the memory overhead of Fig. 4.8a. The budget is a page count; a
 * fragment whose page lies beyond it is dropped and counted, sc_ilist_finish reports how many
 * pages were needed (exactly: the counters count every request), and the caller grows the budget
 * and re-renders — a list is never silently truncated. SC_ILIST_ALLOC_GLOBAL replaces the
 * interleaving by a global page counter (see sc_ilist_alloc). */
#ifndef SC_RENDER_VOLUME_INTERVAL_LIST_H
#define SC_RENDER_VOLUME_INTERVAL_LIST_H

#include "gpu/buffer.h"
#include "splinecast/sc_status.h"

#include <stdbool.h>
#include <stdint.h>

/* Entry words (uint32) and meaning, as in interval_list.glsl. */
#define SC_ILIST_WORDS    6
#define SC_ILIST_END      0xffffffffu
#define SC_ILIST_BACK     0x80000000u /* bit of word 1: the fragment came from a back face */
#define SC_ILIST_MAX_FACE 0x7fffffffu

/* SSBO binding points used by the shaders. */
enum {
    SC_ILIST_BIND_ENTRIES = 0,
    SC_ILIST_BIND_HEADS,
    SC_ILIST_BIND_COUNTS,
    SC_ILIST_BIND_GRID,
    SC_ILIST_BIND_OVERFLOW
};

/* How a counter of the allocation grid gets its next page. */
typedef enum sc_ilist_alloc {
    /* Thesis Fig. 4.7: counter g's k-th page is page k G + g; wait-free and deterministic, memory
     * overhead grows when counters serve few pixels. */
    SC_ILIST_ALLOC_INTERLEAVED = 0,
    /* A global page counter hands out the next free page (compare-and-swap on the counter's
     * current page, a page that lost a race is parked for the counter's next request); overhead
     * at most one partial page per counter plus pages lost to races.
     * Page size <= 1023, at most 2^22 - 2 pages. */
    SC_ILIST_ALLOC_GLOBAL
} sc_ilist_alloc;

#define SC_ILIST_GLOBAL_MAX_PAGE_SIZE 1023
#define SC_ILIST_GLOBAL_MAX_PAGES     4194302u

typedef struct sc_ilist_desc {
    int width, height;     /* pixels, > 0 */
    int grid_x, grid_y;    /* allocation grid in counters; 0 = 64 (thesis Fig. 4.8), clamped to the image */
    int page_size;         /* entries per page, > 0; 0 = 4 */
    uint32_t budget_pages; /* initial budget; 0 = one page per pixel */
    uint32_t max_pages;    /* growth limit; 0 = whatever the largest SSBO allows */
    sc_ilist_alloc alloc;  /* page allocation; 0 = interleaved (thesis) */
} sc_ilist_desc;

/* One entry as the host sees it. */
typedef struct sc_ilist_entry {
    float depth;   /* eye-space depth (distance along the view direction) */
    uint32_t face; /* face id as given to pass 1 */
    bool back;     /* from a back face of the hull (the far end of the interval) */
    float uvw[3];  /* interpolated initial guess in the cell's parameter space */
} sc_ilist_entry;

/* Per-pixel lists on the host in compressed-row form: pixel p = y*width + x (y up, GL window
 * order) holds entries[offsets[p] .. offsets[p+1]) in list order (after pass 2: ascending depth). */
typedef struct sc_ilist_host {
    int width, height;
    uint32_t *offsets; /* width*height + 1 */
    sc_ilist_entry *entries;
} sc_ilist_host;

/* Memory use of one pass (Fig. 4.8a): allocated = every entry up to the highest page any counter
 * reached (interleaved) or every page handed out (global), used = entries written. */
typedef struct sc_ilist_stats {
    uint64_t fragments;         /* entries requested (= written when nothing overflowed) */
    uint64_t dropped;           /* overflow counter read back: fragments beyond the budget */
    uint32_t pages_needed;      /* budget that holds every request */
    uint32_t pages_touched;     /* pages holding at least one entry */
    uint32_t pages_lost;        /* global allocation: pages taken but never used (races) */
    uint64_t allocated_entries; /* pages_needed * page_size */
    double overhead;            /* allocated / used - 1 */
    size_t bytes;               /* GPU memory of the structure at its current budget */
} sc_ilist_stats;

typedef struct sc_ilist sc_ilist;

sc_status sc_ilist_create(const sc_ilist_desc *desc, sc_ilist **out, sc_error *err);
void sc_ilist_destroy(sc_ilist *list);
/* Empties all lists (heads, counts, allocation counters, overflow counter). */
void sc_ilist_clear(sc_ilist *list);
/* Binds the buffers and sets the ilist_* uniforms of `program` (which includes interval_list.glsl). */
void sc_ilist_bind(const sc_ilist *list, unsigned program);
/* After a pass: reads the counters back and fills stats. *overflowed tells whether any fragment
 * was dropped; then the budget has been grown to stats->pages_needed (global allocation: plus
 * 1/16 and one page per counter, since races make the need vary between runs; SC_ERR_BUDGET if
 * that exceeds max_pages), the lists are empty and the caller must render again. */
sc_status sc_ilist_finish(sc_ilist *list, sc_ilist_stats *stats, bool *overflowed, sc_error *err);
/* Current budget in pages. */
uint32_t sc_ilist_budget(const sc_ilist *list);
void sc_ilist_size(const sc_ilist *list, int *width, int *height);
/* Reads every list back (following the links from the head). */
sc_status sc_ilist_read(const sc_ilist *list, sc_ilist_host *out, sc_error *err);
void sc_ilist_host_free(sc_ilist_host *host);

#endif
