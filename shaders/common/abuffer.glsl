// A-buffer: per-pixel linked lists of fixed fragment records (thesis §5.5.2, §5.6, Table 5.1); the
// C side (src/render/abuffer.c) owns the buffers and sets the SC_ABUFFER_* defines. Layouts and
// bytes per record: docs/abuffer.md.
//
// SC_ABUFFER_INSERT selects one of the strategies of §5.6 (values = sc_abuffer_insert in
// include/splinecast/sc_gpu.h):
//   PreSortCS(*)        sorted insertion under a per-pixel spin lock
//   PreSortLF(*)        lock-free sorted insertion with 64-bit CAS on (depth bits, node) links
//   PreSortLFMerge2*    PreSortLF* into two lists per pixel, merged when composited
//   PreSortLF32(*)      lock-free sorted insertion with 32-bit CAS on node links (every GPU)
//   PostSort            unsorted push; the compositor sorts in a fixed local array
//   PostMerge16         unsorted push; the compositor merge-sorts in place, runs of 16
// "*" = early termination: a fragment behind a saturated prefix (accumulated opacity >=
// sc_saturation) is not inserted; sc_abuffer_insert returns false and the caller writes it to
// the G-buffer (Fig. 5.6), and its depth becomes the pixel's cull depth, against which later
// fragments are rejected before any list traversal (manual conservative Z-culling, §5.5.2).
//
// Node indices are stored +1 so that 0 means "none" and a cleared buffer is all zeros.

#define SC_ABUFFER_PRESORT_CS 0
#define SC_ABUFFER_POST_SORT 1
#define SC_ABUFFER_PRESORT_LF 2
#define SC_ABUFFER_PRESORT_CS_ET 3
#define SC_ABUFFER_PRESORT_LF_ET 4
#define SC_ABUFFER_PRESORT_LF_MERGE2_ET 5
#define SC_ABUFFER_POST_MERGE16 6
#define SC_ABUFFER_PRESORT_LF32 7
#define SC_ABUFFER_PRESORT_LF32_ET 8

#if SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF || SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF_ET ||     \
    SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF_MERGE2_ET
#define SC_ABUFFER_LINK64 1
#else
#define SC_ABUFFER_LINK64 0
#endif
#define SC_ABUFFER_LOCK_FREE                                                                             \
    (SC_ABUFFER_LINK64 || SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF32 ||                                \
     SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF32_ET)
#define SC_ABUFFER_EARLY_TERMINATION                                                                     \
    (SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_CS_ET || SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF_ET ||   \
     SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF_MERGE2_ET || SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF32_ET)
#define SC_ABUFFER_POST                                                                                  \
    (SC_ABUFFER_INSERT == SC_ABUFFER_POST_SORT || SC_ABUFFER_INSERT == SC_ABUFFER_POST_MERGE16)
#if SC_ABUFFER_INSERT == SC_ABUFFER_PRESORT_LF_MERGE2_ET
#define SC_ABUFFER_LISTS 2
#else
#define SC_ABUFFER_LISTS 1
#endif

#if SC_ABUFFER_LINK64
// Only compiled where the capability probe found GL_NV_shader_atomic_int64 (sc_abuffer_create
// refuses these strategies elsewhere), so these are never seen by Mesa llvmpipe.
#extension GL_ARB_gpu_shader_int64 : require
#extension GL_NV_shader_atomic_int64 : require
// A link is (floatBitsToUint(depth of the node) << 32) | (node + 1): positive floats order like
// their bit patterns, so the traversal compares links without reading the nodes they point to,
// which is what the 64-bit atomics buy over PreSortLF32 [73].
#define sc_link uint64_t
#define SC_LINK_NODE(l) uint((l) & 0xffffffffUL)
#else
#define sc_link uint
#define SC_LINK_NODE(l) (l)
#endif

// Spins (lock waits, CAS retries) before an insertion gives up and is counted as a lock timeout
// (reported as an error, never silently lost). Uncontended on llvmpipe, where a tile belongs to
// one thread.
#define SC_ABUFFER_MAX_SPIN 1048576u

struct sc_fragment_record {
    sc_link next;      // next node + 1 (LF: the link above), 0 = end of list
    float depth;       // linear eye depth, as the G-buffer's
    uint albedo_alpha; // packUnorm4x8(albedo, alpha)
    uint normal;       // packSnorm2x16(octahedral eye-space normal)
    uint material;     // packUnorm4x8(roughness, metalness, 0, 0)
    int object_id;
    int face_id;
    uint uv; // packHalf2x16(u, v)
};

struct sc_pixel_head {
    sc_link head[2]; // first node of each list; [1] only with PreSortLFMerge2*
    uint lock;       // PreSortCS(*): 1 while an invocation edits the list
    uint cull;       // ~floatBitsToUint(depth) of the nearest fragment known to be behind a
                     // saturated prefix or opaque; 0 = none (early termination only)
};

layout(std430, binding = SC_ABUFFER_BINDING_PIXELS) coherent buffer sc_abuffer_pixels {
    sc_pixel_head sc_pixels[];
};
layout(std430, binding = SC_ABUFFER_BINDING_NODES) coherent buffer sc_abuffer_nodes {
    sc_fragment_record sc_nodes[];
};
layout(std430, binding = SC_ABUFFER_BINDING_COUNTERS) coherent buffer sc_abuffer_counters {
    uint sc_allocated; // nodes requested this frame (may exceed capacity: then re-rendered)
    uint sc_lock_timeouts;
    uint sc_capacity;
    uint sc_truncated; // fragments the PostSort compositor could not hold
    uint sc_abuffer_width;
    uint sc_abuffer_height;
    float sc_saturation; // early-termination threshold on the accumulated opacity (default 0.98)
    uint sc_rejected;    // fragments early termination or the cull depth kept out of the lists
    uint sc_speculation_missed; // transparent fragments an opaque-speculative program met (then
                                // the frame is drawn again with the A-buffer path)
};

vec2 sc_oct_encode(vec3 n)
{
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 p = n.xy;
    if (n.z < 0.0)
        p = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return p;
}

vec3 sc_oct_decode(vec2 p)
{
    vec3 n = vec3(p, 1.0 - abs(p.x) - abs(p.y));
    if (n.z < 0.0)
        n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return normalize(n);
}

// Total order of the fragments of one pixel: by depth, ties by (object, face), so that the
// composited colour never depends on the order in which fragments arrived. The C reference
// (src/render/abuffer_reference.c) sorts by the same key.
bool sc_fragment_before(sc_fragment_record a, sc_fragment_record b)
{
    if (a.depth != b.depth)
        return a.depth < b.depth;
    if (a.object_id != b.object_id)
        return a.object_id < b.object_id;
    return a.face_id < b.face_id;
}

uint sc_abuffer_pixel(ivec2 p) { return uint(p.y) * sc_abuffer_width + uint(p.x); }

float sc_fragment_alpha(uint node) { return unpackUnorm4x8(sc_nodes[node].albedo_alpha).a; }

// A fragment this far away is hidden: behind a saturated prefix or an opaque fragment.
bool sc_abuffer_culled(uint pix, float depth)
{
    uint cull = sc_pixels[pix].cull;
    return cull != 0u && depth > uintBitsToFloat(~cull);
}

// Records that everything behind depth is hidden (Fig. 5.6: the saturated fragment "writes depth").
void sc_abuffer_cull_behind(uint pix, float depth) { atomicMax(sc_pixels[pix].cull, ~floatBitsToUint(depth)); }

#if SC_ABUFFER_EARLY_TERMINATION
// After an insertion: from the new node (`at` = node + 1, `transmittance` left in front of it)
// walks on until the prefix saturates; the fragment after that point ends the pixel in the
// compositor (it is blended as opaque), so everything behind it is hidden and the cull depth
// moves there. Without this only a fragment that *failed* insertion lowered the cull depth, so
// in a pixel whose front filled up late (the hairball: ~17 fragments in random depth order) the
// fragments behind kept walking the list up to the saturation point before being rejected.
// Lock-free strategies walk a list others may insert into: a node missed is in front of one
// seen, so the prefix seen is a subset of the true one and the cull depth found is never nearer
// than the true saturation point's (conservative). Bounded by the pool's capacity.
void sc_abuffer_cull_after_saturation(uint pix, uint at, float transmittance)
{
    uint cur = at;
    for (uint k = 0u; cur != 0u && k < sc_capacity; ++k) {
        transmittance *= 1.0 - sc_fragment_alpha(cur - 1u);
        uint next = uint(SC_LINK_NODE(sc_nodes[cur - 1u].next));
        if (1.0 - transmittance >= sc_saturation) {
            if (next != 0u)
                sc_abuffer_cull_behind(pix, sc_nodes[next - 1u].depth);
            return;
        }
        cur = next;
    }
}
#endif

#if SC_ABUFFER_LOCK_FREE
// The link a traversal stands on: at == 0 is the head of list `list`, else the `next` field of
// node at - 1. GLSL has no pointers to buffer variables, so loads and CAS branch on it.
sc_link sc_link_load(uint pix, uint list, uint at)
{
    return at == 0u ? sc_pixels[pix].head[list] : sc_nodes[at - 1u].next;
}

sc_link sc_link_cas(uint pix, uint list, uint at, sc_link expected, sc_link desired)
{
    if (at == 0u)
        return atomicCompSwap(sc_pixels[pix].head[list], expected, desired);
    return atomicCompSwap(sc_nodes[at - 1u].next, expected, desired);
}

// Whether the node behind link l goes before rec. PreSortLF32 reads the node: its 32-bit link
// holds only the index. Why not a packed 32-bit key of quantised depth and index, which would
// save that read: the index needs ceil(log2(capacity)) bits — 22 for 16 fragments per pixel at
// 512 x 512 — leaving 10 bits of depth, 1024 levels over the depth range, so distinct layers
// closer than range/1024 (a glass pane's two faces, coplanar CAD faces) would be ordered by
// arrival instead of depth: a visible, order-dependent error. With the index alone the order is
// exact (the full float depth and the tie key of sc_fragment_before), for one extra read per
// step that the traversal's cache line usually holds already.
bool sc_link_before(sc_link l, sc_fragment_record rec)
{
#if SC_ABUFFER_LINK64
    uint hi = uint(l >> 32), mine = floatBitsToUint(rec.depth);
    if (hi != mine)
        return hi < mine;
#endif
    return sc_fragment_before(sc_nodes[SC_LINK_NODE(l) - 1u], rec);
}
#endif

// Inserts rec into pixel's list. Returns false only for early-termination strategies when the
// pixel is saturated in front of rec: the caller then writes rec to the G-buffer (Fig. 5.6).
// Fragments past the pool's capacity are counted and dropped: the frame is re-rendered with a
// pool of sc_allocated nodes (sc_abuffer_resolve).
bool sc_abuffer_insert(ivec2 pixel, sc_fragment_record rec)
{
    uint pix = sc_abuffer_pixel(pixel);
#if SC_ABUFFER_EARLY_TERMINATION
    if (sc_abuffer_culled(pix, rec.depth)) {
        atomicAdd(sc_rejected, 1u);
        return true; // behind what the G-buffer holds: invisible, nothing to write
    }
#endif
#if SC_ABUFFER_POST
    // PostSort, PostMerge16 [151]: push in arrival order; the compositor sorts.
    uint node = atomicAdd(sc_allocated, 1u);
    if (node >= sc_capacity)
        return true;
    rec.next = atomicExchange(sc_pixels[pix].head[0], node + 1u);
    sc_nodes[node] = rec;
    return true;
#elif SC_ABUFFER_LOCK_FREE
    // Lock-free sorted insertion (Harris-style list without deletion): walk to the first link
    // whose node does not go before rec, point the new node at it and swing the link to the new
    // node with one CAS. A failed CAS means another invocation linked a node exactly there;
    // the walk resumes from the same link, so no node in front of it is passed twice.
#if SC_ABUFFER_LISTS == 2
    // Two lists halve the walk; which one by a hash of the primitive, so that the choice needs
    // no allocation (rejected fragments take no node) and spreads one object's faces.
    uint list = uint(rec.object_id * 31 + rec.face_id) & 1u;
#else
    uint list = 0u;
#endif
    uint at = 0u, node = 0xffffffffu;
    float transmittance = 1.0;
    sc_link mine = 0u;
    for (uint spin = 0u; spin < SC_ABUFFER_MAX_SPIN; ++spin) {
        sc_link cur = sc_link_load(pix, list, at);
        while (cur != 0u && sc_link_before(cur, rec)) {
#if SC_ABUFFER_EARLY_TERMINATION
            transmittance *= 1.0 - sc_fragment_alpha(SC_LINK_NODE(cur) - 1u);
            if (1.0 - transmittance >= sc_saturation) {
                sc_abuffer_cull_behind(pix, rec.depth);
                atomicAdd(sc_rejected, 1u);
                return false; // saturated in front of rec (a node taken on a retry stays unused)
            }
#endif
            at = SC_LINK_NODE(cur);
            cur = sc_link_load(pix, list, at);
        }
        if (node == 0xffffffffu) {
            node = atomicAdd(sc_allocated, 1u);
            if (node >= sc_capacity)
                return true;
#if SC_ABUFFER_LINK64
            mine = (uint64_t(floatBitsToUint(rec.depth)) << 32) | uint64_t(node + 1u);
#else
            mine = node + 1u;
#endif
            rec.next = cur;
            sc_nodes[node] = rec;
        } else {
            sc_nodes[node].next = cur;
        }
        memoryBarrierBuffer(); // the record before the link that publishes it
        if (sc_link_cas(pix, list, at, cur, mine) == cur) {
#if SC_ABUFFER_EARLY_TERMINATION
            sc_abuffer_cull_after_saturation(pix, node + 1u, transmittance);
#endif
            return true;
        }
    }
    atomicAdd(sc_lock_timeouts, 1u);
    return true;
#else
    // PreSortCS(*) [142]: insertion sort under a per-pixel lock. The loop keeps the lock holder
    // and the waiting invocations in one iteration, which is what makes a spin lock safe on SIMD
    // GPUs. The node is taken inside the lock, after the saturation test, so rejected fragments
    // cost no memory.
    bool inserted = true;
    bool done = false;
    for (uint spin = 0u; !done && spin < SC_ABUFFER_MAX_SPIN; ++spin) {
        if (atomicCompSwap(sc_pixels[pix].lock, 0u, 1u) == 0u) {
            uint prev = 0u;
            uint cur = sc_pixels[pix].head[0];
            float transmittance = 1.0;
            while (cur != 0u && sc_fragment_before(sc_nodes[cur - 1u], rec)) {
#if SC_ABUFFER_EARLY_TERMINATION
                transmittance *= 1.0 - sc_fragment_alpha(cur - 1u);
                if (1.0 - transmittance >= sc_saturation) {
                    inserted = false;
                    break;
                }
#endif
                prev = cur;
                cur = sc_nodes[cur - 1u].next;
            }
            uint node = inserted ? atomicAdd(sc_allocated, 1u) : 0xffffffffu;
            if (node < sc_capacity) {
                rec.next = cur;
                sc_nodes[node] = rec;
                if (prev == 0u)
                    sc_pixels[pix].head[0] = node + 1u;
                else
                    sc_nodes[prev - 1u].next = node + 1u;
#if SC_ABUFFER_EARLY_TERMINATION
                sc_abuffer_cull_after_saturation(pix, node + 1u, transmittance);
#endif
            }
            memoryBarrierBuffer();
            atomicExchange(sc_pixels[pix].lock, 0u);
            done = true;
        }
    }
    if (!done)
        atomicAdd(sc_lock_timeouts, 1u);
#if SC_ABUFFER_EARLY_TERMINATION
    if (!inserted) {
        sc_abuffer_cull_behind(pix, rec.depth);
        atomicAdd(sc_rejected, 1u);
    }
#endif
    return inserted;
#endif
}
