// A-buffer: per-pixel linked lists of fixed fragment records (thesis §5.5.2, §5.6); the C side
// (src/render/abuffer.c) owns the buffers and sets the SC_ABUFFER_* defines.
//
// Node indices are stored +1 so that 0 means "none" and a cleared buffer is all zeros.

#define SC_ABUFFER_INSERT_CRITICAL_SECTION 0
#define SC_ABUFFER_INSERT_POST_SORT 1
#define SC_ABUFFER_INSERT_LOCK_FREE 2

// Spins before an insertion gives up and is counted as a lock timeout (reported as an error,
// never silently lost). Uncontended on llvmpipe, where a tile belongs to one thread.
#define SC_ABUFFER_MAX_SPIN 1048576u

struct sc_fragment_record {
    float depth;       // linear eye depth, as the G-buffer's
    uint next;         // next node + 1, 0 = end of list
    uint albedo_alpha; // packUnorm4x8(albedo, alpha)
    uint normal;       // packSnorm2x16(octahedral eye-space normal)
    uint material;     // packUnorm4x8(roughness, metalness, 0, 0)
    int object_id;
    int face_id;
    uint uv;           // packHalf2x16(u, v)
};

layout(std430, binding = SC_ABUFFER_BINDING_PIXELS) coherent buffer sc_abuffer_pixels {
    uvec2 sc_pixels[]; // (head + 1, lock)
};
layout(std430, binding = SC_ABUFFER_BINDING_NODES) coherent buffer sc_abuffer_nodes {
    sc_fragment_record sc_nodes[];
};
layout(std430, binding = SC_ABUFFER_BINDING_COUNTERS) coherent buffer sc_abuffer_counters {
    uint sc_allocated;     // nodes requested this frame (may exceed capacity: then re-rendered)
    uint sc_lock_timeouts;
    uint sc_capacity;
    uint sc_truncated;     // fragments the post-sort compositor could not hold
    uint sc_abuffer_width;
    uint sc_abuffer_height;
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
// composited colour never depends on the order in which fragments arrived.
bool sc_fragment_before(sc_fragment_record a, sc_fragment_record b)
{
    if (a.depth != b.depth)
        return a.depth < b.depth;
    if (a.object_id != b.object_id)
        return a.object_id < b.object_id;
    return a.face_id < b.face_id;
}

uint sc_abuffer_pixel(ivec2 p) { return uint(p.y) * sc_abuffer_width + uint(p.x); }

void sc_abuffer_insert(ivec2 pixel, sc_fragment_record rec)
{
    uint node = atomicAdd(sc_allocated, 1u);
    if (node >= sc_capacity)
        return; // counted: the frame is re-rendered with a pool of sc_allocated nodes
    uint pix = sc_abuffer_pixel(pixel);
#if SC_ABUFFER_INSERT == SC_ABUFFER_INSERT_CRITICAL_SECTION
    // "CS": insertion sort under a per-pixel lock. The loop keeps the lock holder and the
    // waiting invocations in one iteration, which is what makes a spin lock safe on SIMD GPUs.
    sc_nodes[node] = rec;
    bool done = false;
    for (uint spin = 0u; !done && spin < SC_ABUFFER_MAX_SPIN; ++spin) {
        if (atomicCompSwap(sc_pixels[pix].y, 0u, 1u) == 0u) {
            uint prev = 0u;
            uint cur = sc_pixels[pix].x;
            while (cur != 0u && sc_fragment_before(sc_nodes[cur - 1u], rec)) {
                prev = cur;
                cur = sc_nodes[cur - 1u].next;
            }
            sc_nodes[node].next = cur;
            if (prev == 0u)
                sc_pixels[pix].x = node + 1u;
            else
                sc_nodes[prev - 1u].next = node + 1u;
            memoryBarrierBuffer();
            atomicExchange(sc_pixels[pix].y, 0u);
            done = true;
        }
    }
    if (!done)
        atomicAdd(sc_lock_timeouts, 1u);
#elif SC_ABUFFER_INSERT == SC_ABUFFER_INSERT_POST_SORT
    // "PostSort": push in arrival order; the compositor sorts.
    rec.next = atomicExchange(sc_pixels[pix].x, node + 1u);
    sc_nodes[node] = rec;
#else
#error "lock-free A-buffer insertion needs GL_NV_shader_atomic_int64 and is not implemented yet"
#endif
}
