// Per-pixel ray-interval lists with paged allocation (thesis §4.7), mirrored by
// src/render/volume/interval_list.c (layout constants) and interval_list_ref.c (contents).
//
// Entry = 6 words: [0] eye depth (float bits), [1] face id | back-face flag << 31,
// [2] index of the pixel's previous entry (ILIST_END ends the list), [3..5] initial guess uvw.
// The allocation grid has G = grid.x * grid.y counters; pixel (x, y) uses counter
// g = (x mod grid.x) + grid.x * (y mod grid.y), so neighbouring fragments hit different counters
// (the contention argument of §4.7). Counter g's k-th page is page k*G + g (the interleaving of
// Fig. 4.7, stride sx*sy*sp entries): an address follows from the counter value alone, so no
// fragment ever waits for another to publish a new page. ilist_take_global is the alternative
// with a global page counter (memory overhead bounded by one page per counter).
#define ILIST_WORDS 6u
#define ILIST_END 0xffffffffu
#define ILIST_BACK 0x80000000u

layout(std430, binding = 0) buffer IlistEntries { uint ilist_entry[]; };
layout(std430, binding = 1) buffer IlistHeads { uint ilist_head[]; };
layout(std430, binding = 2) buffer IlistCounts { uint ilist_count[]; };
layout(std430, binding = 3) buffer IlistGrid { uint ilist_grid_counter[]; };
// [0] fragments dropped because their page lies beyond the budget; with global allocation also
// [1] the global page counter and [2] pages lost to allocation races. The grid buffer has 2G
// words: G counters, then (global allocation) G parked pages.
layout(std430, binding = 4) buffer IlistOverflow { uint ilist_overflow[]; };

#define ILIST_FILL_BITS 10u
#define ILIST_FILL_MASK 1023u
#define ILIST_GLOBAL_PAGES 4194303u // (1 << (32 - ILIST_FILL_BITS)) - 1

uniform uvec2 ilist_grid;      // allocation grid size (counters in x, y)
uniform uint ilist_page_size;  // entries per page
uniform uint ilist_capacity;   // budget in pages
uniform uint ilist_width;      // pixels per row
uniform uint ilist_alloc;      // 0 = interleaved pages (thesis), 1 = global page counter

uint ilist_pixel(uvec2 p) { return p.y * ilist_width + p.x; }

// Interleaved allocation (thesis, Fig. 4.7): counter g's k-th page is page k*G + g, so the entry
// follows from the counter value alone. Returns ILIST_END beyond the budget.
uint ilist_take_interleaved(uint g)
{
    uint G = ilist_grid.x * ilist_grid.y;
    uint n = atomicAdd(ilist_grid_counter[g], 1u);
    uint k = n / ilist_page_size;
    // The first test keeps k*G from wrapping around 32 bits on absurd request counts.
    if (k >= (ilist_capacity + G - 1u) / G || k * G + g >= ilist_capacity)
        return ILIST_END;
    return (k * G + g) * ilist_page_size + n % ilist_page_size;
}

// Global allocation: counter g holds (page + 1) << ILIST_FILL_BITS | fill of its current page.
// A fragment claims a slot by compare-and-swap; when the page is full it takes a new page (a page
// parked at counter g, else one from the global counter) and installs it. A lost race keeps the
// page for the next try; if a slot frees up meanwhile, the page is parked in word G + g (page + 1)
// for the counter's next page request, and only when that word is taken is it lost (counted).
// Lock-free: a failed swap means another fragment succeeded. Pages beyond the budget are
// installed too, so the global counter ends at the pages needed; their fragments are dropped.
uint ilist_take_global(uint g)
{
    uint park = ilist_grid.x * ilist_grid.y + g;
    uint spare = ILIST_END;
    for (;;) {
        uint s = atomicOr(ilist_grid_counter[g], 0u);
        uint fill = s & ILIST_FILL_MASK, page1 = s >> ILIST_FILL_BITS;
        uint e = ILIST_END;
        bool done = false;
        if (page1 != 0u && fill < ilist_page_size) {
            if (atomicCompSwap(ilist_grid_counter[g], s, s + 1u) == s) {
                e = (page1 - 1u) * ilist_page_size + fill;
                done = true;
            }
        } else {
            if (spare == ILIST_END)
                spare = atomicExchange(ilist_grid_counter[park], 0u) - 1u; // 0 - 1 = ILIST_END
            if (spare == ILIST_END)
                spare = atomicAdd(ilist_overflow[1], 1u);
            if (spare >= ILIST_GLOBAL_PAGES)
                return ILIST_END; // unrepresentable: the host reports the need as over budget
            if (atomicCompSwap(ilist_grid_counter[g], s, ((spare + 1u) << ILIST_FILL_BITS) | 1u) == s) {
                e = spare * ilist_page_size;
                spare = ILIST_END;
                done = true;
            }
        }
        if (done) {
            if (spare != ILIST_END && atomicCompSwap(ilist_grid_counter[park], 0u, spare + 1u) != 0u)
                atomicAdd(ilist_overflow[2], 1u);
            return e / ilist_page_size >= ilist_capacity ? ILIST_END : e;
        }
    }
}

// Appends one fragment to pixel p's list; returns false (and counts it) when its page is
// outside the budget, so the caller can grow the budget and re-run instead of truncating.
bool ilist_append(uvec2 p, float depth, uint face, bool back, vec3 uvw)
{
    uint g = (p.x % ilist_grid.x) + ilist_grid.x * (p.y % ilist_grid.y);
    uint e = ilist_alloc == 0u ? ilist_take_interleaved(g) : ilist_take_global(g);
    if (e == ILIST_END) {
        atomicAdd(ilist_overflow[0], 1u);
        return false;
    }
    uint pix = ilist_pixel(p);
    uint w = e * ILIST_WORDS;
    ilist_entry[w + 0u] = floatBitsToUint(depth);
    ilist_entry[w + 1u] = face | (back ? ILIST_BACK : 0u);
    ilist_entry[w + 3u] = floatBitsToUint(uvw.x);
    ilist_entry[w + 4u] = floatBitsToUint(uvw.y);
    ilist_entry[w + 5u] = floatBitsToUint(uvw.z);
    ilist_entry[w + 2u] = atomicExchange(ilist_head[pix], e);
    atomicAdd(ilist_count[pix], 1u);
    return true;
}
