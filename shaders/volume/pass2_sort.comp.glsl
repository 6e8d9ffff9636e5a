#version 450
// Pass 2 (thesis §4.6.2): sorts every pixel's interval list by ascending eye depth, in place.
// Output (what pass 3 reads): ilist_head[pixel] is the nearest entry, each entry's word 2 links
// to the next farther one, ILIST_END ends the list; ilist_count[pixel] is unchanged.
// Three sorts, chosen by u_mode (0 = by length, 1 = bubble, 2 = local insertion, 3 = merge):
// - bubble: the thesis's choice; swaps payloads of neighbouring nodes, no extra storage.
// - local insertion: gathers a list of at most ILIST_LOCAL_CAP entries into private arrays,
//   sorts there and writes the payloads back along the unchanged links (one pass over memory).
// - merge: bottom-up merge sort that relinks the list, O(n log n) for lists of any length.
// Loops leave with explicit `if (...) break;` (no index guarded by && in a loop condition:
// Mesa miscompiles that pattern).
layout(local_size_x = 8, local_size_y = 8) in;
#include "volume/interval_list.glsl"

#ifndef ILIST_LOCAL_CAP
#define ILIST_LOCAL_CAP 32u
#endif
uniform uint u_mode;
uniform uint u_height;

float key(uint e) { return uintBitsToFloat(ilist_entry[e * ILIST_WORDS]); }
uint next_of(uint e) { return ilist_entry[e * ILIST_WORDS + 2u]; }
void set_next(uint e, uint n) { ilist_entry[e * ILIST_WORDS + 2u] = n; }

void swap_payload(uint a, uint b)
{
    uint wa = a * ILIST_WORDS, wb = b * ILIST_WORDS;
    for (uint k = 0u; k < ILIST_WORDS; ++k) {
        if (k == 2u)
            continue; // the link stays with the node
        uint t = ilist_entry[wa + k];
        ilist_entry[wa + k] = ilist_entry[wb + k];
        ilist_entry[wb + k] = t;
    }
}

void sort_bubble(uint head, uint n)
{
    // After pass i the i largest payloads sit at the tail, so each pass walks one node less.
    for (uint pass = 0u; pass + 1u < n; ++pass) {
        bool swapped = false;
        uint a = head;
        for (uint i = 0u; i + 1u + pass < n; ++i) {
            uint b = next_of(a);
            if (key(b) < key(a)) {
                swap_payload(a, b);
                swapped = true;
            }
            a = b;
        }
        if (!swapped)
            break;
    }
}

void sort_insertion(uint head, uint n)
{
    uint node[ILIST_LOCAL_CAP];
    float d[ILIST_LOCAL_CAP];
    uint f[ILIST_LOCAL_CAP];
    vec3 g[ILIST_LOCAL_CAP];
    uint e = head;
    for (uint i = 0u; i < n; ++i) {
        uint w = e * ILIST_WORDS;
        node[i] = e;
        d[i] = uintBitsToFloat(ilist_entry[w]);
        f[i] = ilist_entry[w + 1u];
        g[i] = vec3(uintBitsToFloat(ilist_entry[w + 3u]), uintBitsToFloat(ilist_entry[w + 4u]),
                    uintBitsToFloat(ilist_entry[w + 5u]));
        e = next_of(e);
    }
    for (uint i = 1u; i < n; ++i) {
        float dk = d[i];
        uint fk = f[i];
        vec3 gk = g[i];
        uint j = i;
        for (;;) {
            if (j == 0u)
                break;
            if (!(dk < d[j - 1u]))
                break;
            d[j] = d[j - 1u];
            f[j] = f[j - 1u];
            g[j] = g[j - 1u];
            --j;
        }
        d[j] = dk;
        f[j] = fk;
        g[j] = gk;
    }
    for (uint i = 0u; i < n; ++i) {
        uint w = node[i] * ILIST_WORDS;
        ilist_entry[w] = floatBitsToUint(d[i]);
        ilist_entry[w + 1u] = f[i];
        ilist_entry[w + 3u] = floatBitsToUint(g[i].x);
        ilist_entry[w + 4u] = floatBitsToUint(g[i].y);
        ilist_entry[w + 5u] = floatBitsToUint(g[i].z);
    }
}

// Bottom-up merge sort of a singly linked list: runs of `width` are merged pairwise, the width
// doubles until one run remains. Ties keep the earlier run first (stable). Returns the new head.
uint sort_merge(uint head, uint n)
{
    for (uint width = 1u; width < n; width *= 2u) {
        uint p = head, tail = ILIST_END;
        head = ILIST_END;
        for (;;) {
            if (p == ILIST_END)
                break;
            uint a = p, alen = 0u;
            for (;;) {
                if (alen == width || p == ILIST_END)
                    break;
                p = next_of(p);
                ++alen;
            }
            uint b = p, blen = 0u;
            for (;;) {
                if (blen == width || p == ILIST_END)
                    break;
                p = next_of(p);
                ++blen;
            }
            for (;;) {
                if (alen == 0u && blen == 0u)
                    break;
                uint take;
                bool from_b = alen == 0u;
                if (alen != 0u && blen != 0u)
                    from_b = key(b) < key(a);
                if (from_b) {
                    take = b;
                    b = next_of(b);
                    --blen;
                } else {
                    take = a;
                    a = next_of(a);
                    --alen;
                }
                if (tail == ILIST_END)
                    head = take;
                else
                    set_next(tail, take);
                tail = take;
            }
        }
        set_next(tail, ILIST_END);
    }
    return head;
}

void main()
{
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= ilist_width || p.y >= u_height)
        return;
    uint pix = ilist_pixel(p);
    uint n = ilist_count[pix];
    if (n < 2u)
        return;
    uint head = ilist_head[pix];
    uint mode = u_mode;
    if (mode == 0u)
        mode = n <= ILIST_LOCAL_CAP ? 2u : 3u;
    if (mode == 2u && n > ILIST_LOCAL_CAP)
        mode = 3u; // the private arrays cannot hold it
    if (mode == 1u)
        sort_bubble(head, n);
    else if (mode == 2u)
        sort_insertion(head, n);
    else
        ilist_head[pix] = sort_merge(head, n);
}
