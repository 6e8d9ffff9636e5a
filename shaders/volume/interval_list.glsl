// Per-pixel ray-interval lists with paged allocation (thesis §4.7), mirrored by
// src/render/volume/interval_list.c (layout constants) and interval_list_ref.c (contents).
//
// Entry = 6 words: [0] eye depth (float bits), [1] face id | back-face flag << 31,
// [2] index of the pixel's previous entry (ILIST_END ends the list), [3..5] initial guess uvw.
// The allocation grid has G = grid.x * grid.y counters; pixel (x, y) uses counter
// g = (x mod grid.x) + grid.x * (y mod grid.y), so neighbouring fragments hit different counters
// (the contention argument of §4.7). Counter g's k-th page is page k*G + g (the interleaving of
// Fig. 4.7, stride sx*sy*sp entries): an address follows from the counter value alone, so no
// fragment ever waits for another to publish a new page.
#define ILIST_WORDS 6u
#define ILIST_END 0xffffffffu
#define ILIST_BACK 0x80000000u

layout(std430, binding = 0) buffer IlistEntries { uint ilist_entry[]; };
layout(std430, binding = 1) buffer IlistHeads { uint ilist_head[]; };
layout(std430, binding = 2) buffer IlistCounts { uint ilist_count[]; };
layout(std430, binding = 3) buffer IlistGrid { uint ilist_grid_counter[]; };
// [0] fragments dropped because their page lies beyond the budget.
layout(std430, binding = 4) buffer IlistOverflow { uint ilist_overflow[]; };

uniform uvec2 ilist_grid;      // allocation grid size (counters in x, y)
uniform uint ilist_page_size;  // entries per page
uniform uint ilist_capacity;   // budget in pages
uniform uint ilist_width;      // pixels per row

uint ilist_pixel(uvec2 p) { return p.y * ilist_width + p.x; }

// Appends one fragment to pixel p's list; returns false (and counts it) when its page is
// outside the budget, so the caller can grow the budget and re-run instead of truncating.
bool ilist_append(uvec2 p, float depth, uint face, bool back, vec3 uvw)
{
    uint g = (p.x % ilist_grid.x) + ilist_grid.x * (p.y % ilist_grid.y);
    uint G = ilist_grid.x * ilist_grid.y;
    uint k = atomicAdd(ilist_grid_counter[g], 1u) ;
    uint n = k;
    k /= ilist_page_size;
    // The first test keeps k*G from wrapping around 32 bits on absurd request counts.
    uint page = k * G + g;
    if (k >= (ilist_capacity + G - 1u) / G || page >= ilist_capacity) {
        atomicAdd(ilist_overflow[0], 1u);
        return false;
    }
    uint e = page * ilist_page_size + n % ilist_page_size;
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
