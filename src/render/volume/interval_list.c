#include "render/volume/interval_list.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"

#include <epoxy/gl.h>

#include <stdlib.h>
#include <string.h>

struct sc_ilist {
    int width, height, grid_x, grid_y, page_size;
    sc_ilist_alloc alloc;
    uint32_t budget, max_pages;
    sc_gpu_buffer entries, heads, counts, grid, overflow;
};

static size_t page_bytes(const sc_ilist *l)
{
    return (size_t)l->page_size * SC_ILIST_WORDS * sizeof(uint32_t);
}

/* (Re)allocates the entry buffer for `pages` pages. */
static sc_status alloc_entries(sc_ilist *l, uint32_t pages, sc_error *err)
{
    sc_gpu_buffer_destroy(&l->entries);
    sc_status st = sc_gpu_buffer_create(&l->entries, (size_t)pages * page_bytes(l), NULL, err);
    if (st != SC_OK) {
        sc_error_prefix(err, "interval list budget of %u pages", pages);
        return st;
    }
    l->budget = pages;
    return SC_OK;
}

sc_status sc_ilist_create(const sc_ilist_desc *d, sc_ilist **out, sc_error *err)
{
    *out = NULL;
    int max_page = d->alloc == SC_ILIST_ALLOC_GLOBAL ? SC_ILIST_GLOBAL_MAX_PAGE_SIZE : 4096;
    if (d->width <= 0 || d->height <= 0 || d->grid_x < 0 || d->grid_y < 0 || d->page_size < 0 ||
        d->page_size > max_page || (unsigned)d->alloc > SC_ILIST_ALLOC_GLOBAL)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "interval list %dx%d, grid %dx%d, page size %d is invalid", d->width, d->height,
                            d->grid_x, d->grid_y, d->page_size);
    sc_ilist *l = sc_calloc(1, sizeof *l);
    if (!l)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for an interval list");
    l->width = d->width;
    l->height = d->height;
    l->grid_x = d->grid_x ? d->grid_x : 64;
    l->grid_y = d->grid_y ? d->grid_y : 64;
    /* More counters than pixels would only add empty interleaved pages. */
    if (l->grid_x > l->width)
        l->grid_x = l->width;
    if (l->grid_y > l->height)
        l->grid_y = l->height;
    l->page_size = d->page_size ? d->page_size : 4;
    l->alloc = d->alloc;
    /* Entry indices are 32-bit with SC_ILIST_END reserved, and one buffer must fit an SSBO. */
    GLint64 max_ssbo = 0;
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_ssbo);
    uint64_t limit = (uint64_t)max_ssbo / page_bytes(l);
    if (limit > (uint64_t)(SC_ILIST_END - 1) / (uint64_t)l->page_size)
        limit = (uint64_t)(SC_ILIST_END - 1) / (uint64_t)l->page_size;
    if (l->alloc == SC_ILIST_ALLOC_GLOBAL && limit > SC_ILIST_GLOBAL_MAX_PAGES)
        limit = SC_ILIST_GLOBAL_MAX_PAGES; /* the page id shares a word with the fill count */
    l->max_pages = d->max_pages && d->max_pages < limit ? d->max_pages : (uint32_t)limit;
    size_t pixels = (size_t)l->width * (size_t)l->height;
    uint64_t budget = d->budget_pages ? d->budget_pages : pixels;
    if (budget > l->max_pages)
        budget = l->max_pages;
    sc_status st = SC_OK;
    if (pixels > SC_ILIST_END / 2)
        st = sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "interval list of %zu pixels is too large",
                          pixels);
    if (st == SC_OK)
        st = alloc_entries(l, (uint32_t)budget, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&l->heads, pixels * sizeof(uint32_t), NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&l->counts, pixels * sizeof(uint32_t), NULL, err);
    /* G allocation counters, then G parked pages (global allocation) */
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&l->grid, 2 * (size_t)l->grid_x * (size_t)l->grid_y * sizeof(uint32_t),
                                  NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&l->overflow, 4 * sizeof(uint32_t), NULL, err);
    if (st != SC_OK) {
        sc_ilist_destroy(l);
        return st;
    }
    sc_ilist_clear(l);
    *out = l;
    return SC_OK;
}

void sc_ilist_destroy(sc_ilist *l)
{
    if (!l)
        return;
    sc_gpu_buffer_destroy(&l->entries);
    sc_gpu_buffer_destroy(&l->heads);
    sc_gpu_buffer_destroy(&l->counts);
    sc_gpu_buffer_destroy(&l->grid);
    sc_gpu_buffer_destroy(&l->overflow);
    free(l);
}

void sc_ilist_clear(sc_ilist *l)
{
    /* Entries need no clearing: only what a head or a link reaches is ever read. */
    sc_gpu_buffer_fill_u32(&l->heads, SC_ILIST_END);
    sc_gpu_buffer_fill_u32(&l->counts, 0);
    sc_gpu_buffer_fill_u32(&l->grid, 0);
    sc_gpu_buffer_fill_u32(&l->overflow, 0);
}

uint32_t sc_ilist_budget(const sc_ilist *l)
{
    return l->budget;
}

void sc_ilist_size(const sc_ilist *l, int *width, int *height)
{
    *width = l->width;
    *height = l->height;
}

void sc_ilist_bind(const sc_ilist *l, unsigned program)
{
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_ILIST_BIND_ENTRIES, l->entries.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_ILIST_BIND_HEADS, l->heads.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_ILIST_BIND_COUNTS, l->counts.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_ILIST_BIND_GRID, l->grid.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SC_ILIST_BIND_OVERFLOW, l->overflow.id);
    glProgramUniform2ui(program, glGetUniformLocation(program, "ilist_grid"), (GLuint)l->grid_x,
                        (GLuint)l->grid_y);
    glProgramUniform1ui(program, glGetUniformLocation(program, "ilist_page_size"), (GLuint)l->page_size);
    glProgramUniform1ui(program, glGetUniformLocation(program, "ilist_capacity"), l->budget);
    glProgramUniform1ui(program, glGetUniformLocation(program, "ilist_width"), (GLuint)l->width);
    glProgramUniform1ui(program, glGetUniformLocation(program, "ilist_alloc"), (GLuint)l->alloc);
}

/* Interleaved pages: counter g's requests fill pages g, g+G, g+2G, ...; its last one is
 * ((n-1)/P) G + g, so the need is exact. */
static sc_status interleaved_stats(sc_ilist *l, sc_ilist_stats *s, sc_error *err)
{
    size_t G = (size_t)l->grid_x * (size_t)l->grid_y;
    uint32_t *n = sc_calloc(G, sizeof *n); /* the first G words: request counts */
    if (!n)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading allocation counters");
    sc_status st = sc_gpu_buffer_read(&l->grid, 0, G * sizeof *n, n, err);
    uint64_t needed = 0, touched = 0, used = 0, P = (uint64_t)l->page_size;
    for (size_t g = 0; st == SC_OK && g < G; ++g) {
        if (!n[g])
            continue;
        used += n[g];
        touched += (n[g] + P - 1) / P;
        uint64_t last = (uint64_t)(n[g] - 1) / P * G + g + 1;
        if (last > needed)
            needed = last;
    }
    free(n);
    s->fragments = used;
    s->pages_touched = touched > UINT32_MAX ? UINT32_MAX : (uint32_t)touched;
    s->pages_needed = needed > UINT32_MAX ? UINT32_MAX : (uint32_t)needed;
    return st;
}

/* Global page counter: the pages handed out are the need; requests = stored + dropped; pages
 * still parked at the end of the pass count as lost. */
static sc_status global_stats(sc_ilist *l, const uint32_t ov[3], sc_ilist_stats *s, sc_error *err)
{
    size_t pixels = (size_t)l->width * (size_t)l->height, G = (size_t)l->grid_x * (size_t)l->grid_y;
    uint32_t *c = sc_calloc(pixels + G, sizeof *c);
    if (!c)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading list counts");
    sc_status st = sc_gpu_buffer_read(&l->counts, 0, pixels * sizeof *c, c, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_read(&l->grid, G * sizeof *c, G * sizeof *c, c + pixels, err);
    uint64_t used = ov[0], lost = ov[2];
    for (size_t p = 0; st == SC_OK && p < pixels; ++p)
        used += c[p];
    for (size_t g = 0; st == SC_OK && g < G; ++g)
        lost += c[pixels + g] != 0;
    free(c);
    s->fragments = used;
    s->pages_needed = ov[1];
    s->pages_lost = lost > ov[1] ? ov[1] : (uint32_t)lost;
    s->pages_touched = ov[1] - s->pages_lost;
    return st;
}

sc_status sc_ilist_finish(sc_ilist *l, sc_ilist_stats *s, bool *overflowed, sc_error *err)
{
    memset(s, 0, sizeof *s);
    *overflowed = false;
    uint32_t ov[3] = {0, 0, 0};
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    sc_status st = sc_gpu_buffer_read(&l->overflow, 0, sizeof ov, ov, err);
    if (st == SC_OK)
        st = l->alloc == SC_ILIST_ALLOC_GLOBAL ? global_stats(l, ov, s, err) : interleaved_stats(l, s, err);
    if (st != SC_OK)
        return st;
    uint64_t P = (uint64_t)l->page_size, needed = s->pages_needed;
    s->dropped = ov[0];
    s->allocated_entries = needed * P;
    s->overhead = s->fragments ? (double)s->allocated_entries / (double)s->fragments - 1.0 : 0.0;
    if (s->dropped) {
        *overflowed = true;
        if (s->pages_needed > l->max_pages)
            return sc_error_set(err, SC_ERR_BUDGET, NULL, 0, -1,
                                "interval lists need %u pages of %d entries, more than the limit of %u",
                                s->pages_needed, l->page_size, l->max_pages);
        if (l->alloc == SC_ILIST_ALLOC_GLOBAL)
            needed += needed / 16 + (uint64_t)l->grid_x * (uint64_t)l->grid_y;
        if (needed > l->max_pages)
            needed = l->max_pages; /* the margin may be cut, the need itself fits */
        st = alloc_entries(l, (uint32_t)needed, err);
        sc_ilist_clear(l); /* the dropped lists point into the old buffer */
    }
    s->bytes = l->entries.size + l->heads.size + l->counts.size + l->grid.size + l->overflow.size;
    return st;
}

sc_status sc_ilist_read(const sc_ilist *l, sc_ilist_host *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    size_t pixels = (size_t)l->width * (size_t)l->height;
    size_t words = l->entries.size / sizeof(uint32_t);
    uint32_t *heads = sc_calloc(pixels, sizeof *heads), *counts = sc_calloc(pixels, sizeof *counts);
    uint32_t *e = sc_calloc(words, sizeof *e);
    out->offsets = sc_calloc(pixels + 1, sizeof *out->offsets);
    sc_status st = SC_OK;
    if (!heads || !counts || !e || !out->offsets)
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading interval lists");
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    if (st == SC_OK)
        st = sc_gpu_buffer_read(&l->heads, 0, pixels * sizeof *heads, heads, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_read(&l->counts, 0, pixels * sizeof *counts, counts, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_read(&l->entries, 0, words * sizeof *e, e, err);
    uint64_t total = 0;
    for (size_t p = 0; st == SC_OK && p < pixels; ++p)
        total += counts[p];
    if (st == SC_OK && total * SC_ILIST_WORDS > words)
        st = sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "interval list counts (%llu) exceed the buffer",
                          (unsigned long long)total);
    if (st == SC_OK && !(out->entries = sc_calloc(total ? total : 1, sizeof *out->entries)))
        st = sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading interval lists");
    size_t k = 0;
    for (size_t p = 0; st == SC_OK && p < pixels; ++p) {
        out->offsets[p] = (uint32_t)k;
        uint32_t at = heads[p];
        /* The count bounds the walk, so a corrupt link cannot loop forever. */
        for (uint32_t i = 0; i < counts[p]; ++i) {
            if (at == SC_ILIST_END || (size_t)at * SC_ILIST_WORDS >= words) {
                st = sc_error_set(err, SC_ERR_GPU, NULL, 0, (int)p,
                                  "pixel %zu: list ends after %u of %u entries", p, i, counts[p]);
                break;
            }
            const uint32_t *w = e + (size_t)at * SC_ILIST_WORDS;
            sc_ilist_entry *o = &out->entries[k++];
            memcpy(&o->depth, &w[0], sizeof(float));
            o->face = w[1] & SC_ILIST_MAX_FACE;
            o->back = (w[1] & SC_ILIST_BACK) != 0;
            memcpy(o->uvw, &w[3], 3 * sizeof(float));
            at = w[2];
        }
    }
    if (st == SC_OK) {
        out->offsets[pixels] = (uint32_t)k;
        out->width = l->width;
        out->height = l->height;
    } else {
        sc_ilist_host_free(out);
    }
    free(heads);
    free(counts);
    free(e);
    return st;
}

void sc_ilist_host_free(sc_ilist_host *h)
{
    if (!h)
        return;
    free(h->offsets);
    free(h->entries);
    memset(h, 0, sizeof *h);
}
