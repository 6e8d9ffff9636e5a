/* The A-buffer (thesis §2.2.3, §5.5.2, §5.6): per-pixel linked lists of fragment records in SSBOs.
 *
 *   pixels   one head record per pixel: {list heads[2], lock, cull depth}, 16 bytes (24 with
 *            64-bit links); all zero = empty lists, unlocked, nothing culled
 *   nodes    the pool: `capacity` fixed records {next, depth, albedo|alpha, normal,
 *            roughness|metalness, object id, face id, uv}, 32 bytes (40 with 64-bit links)
 *   counters {allocated, lock timeouts, capacity, truncated, width, height, saturation, rejected,
 *            speculation missed}
 * (shaders/common/abuffer.glsl; docs/abuffer.md).
 *
 * Every insertion takes a node with atomicAdd(allocated); one past capacity is not written but
 * still counted, so after the frame `allocated` is exactly the number of nodes the frame needed.
 * sc_abuffer_resolve grows the pool to that and asks for the frame to be rendered again — an
 * image is never silently truncated. The strategy (sc_abuffer_insert in sc_gpu.h) is the define
 * SC_ABUFFER_INSERT; the 64-bit lock-free ones are refused where the driver lacks 64-bit atomics. */
#ifndef SC_RENDER_ABUFFER_H
#define SC_RENDER_ABUFFER_H

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "splinecast/sc_gpu.h"

#include <stdbool.h>
#include <stdint.h>

enum { SC_ABUFFER_DEFINE_COUNT = 4 };

/* Default early-termination threshold on a pixel's accumulated opacity (§5.6: 98 %). */
#define SC_ABUFFER_SATURATION_DEFAULT 0.98f

typedef struct sc_abuffer_desc {
    int width, height;
    size_t budget;            /* initial pool size in fragments; default 4 per pixel */
    size_t max_budget;        /* growth limit in fragments; default what the largest SSBO holds */
    sc_abuffer_insert insert; /* default critical section (always available) */
    float saturation;         /* early-termination threshold in (0, 1); 0 = the default */
} sc_abuffer_desc;

/* One node record as the 32-bit-link strategies store it (std430 of sc_fragment_record), for
 * reading the pool back (tests, the C reference). */
typedef struct sc_abuffer_record {
    uint32_t next; /* node + 1, 0 = end */
    float depth;
    uint32_t albedo_alpha; /* packUnorm4x8 */
    uint32_t normal, material;
    int32_t object_id, face_id;
    uint32_t uv;
} sc_abuffer_record;

typedef struct sc_abuffer {
    int width, height;
    sc_abuffer_insert insert;
    float saturation;
    size_t record_bytes, head_bytes; /* per fragment, per pixel */
    size_t capacity, max_capacity;   /* fragments */
    sc_gpu_buffer pixels, nodes, counters;
    int grow_count;          /* how often the pool grew since creation */
    uint32_t last_needed;    /* nodes the last resolved frame needed */
    uint32_t last_truncated; /* fragments the compositor could not hold (PostSort only) */
    uint32_t last_rejected;  /* fragments early termination / the cull depth kept out */
    uint32_t last_missed;    /* transparent fragments of opaque-speculative programs (frame.c) */
} sc_abuffer;

sc_status sc_abuffer_create(sc_abuffer *ab, const sc_abuffer_desc *desc, const sc_gpu_caps *caps,
                            sc_error *err);
void sc_abuffer_destroy(sc_abuffer *ab);
/* Empties all lists and resets the counters (start of the geometry pass). */
sc_status sc_abuffer_clear(sc_abuffer *ab, sc_error *err);
/* Resets only the counters: for a frame that finds the lists still empty (src/render/frame.c). */
sc_status sc_abuffer_reset_counters(sc_abuffer *ab, sc_error *err);
/* Binds the three SSBOs at the binding points named by the defines. */
void sc_abuffer_bind(const sc_abuffer *ab);
/* The #defines every shader that includes common/abuffer.glsl needs (bindings and variant). */
void sc_abuffer_defines(const sc_abuffer *ab, sc_shader_define out[SC_ABUFFER_DEFINE_COUNT]);
/* After the geometry pass: if the pool overflowed, grows it to what the frame needed and sets
 * *rerender. SC_ERR_BUDGET if that exceeds max_budget; SC_ERR_GPU if an insertion lock timed out. */
sc_status sc_abuffer_resolve(sc_abuffer *ab, bool *rerender, sc_error *err);
/* After compositing: reads how many fragments the PostSort compositor had to drop. */
sc_status sc_abuffer_read_truncated(sc_abuffer *ab, sc_error *err);
/* Reads only last_missed (a frame that drew no A-buffer program needs no other counter). */
sc_status sc_abuffer_read_missed(sc_abuffer *ab, sc_error *err);
/* Reads the lists back after a frame: heads[pixel] = first node + 1, nodes[0 .. *node_count)
 * with *node_count = min(last_needed, capacity). 32-bit-link strategies only (SC_ERR_UNSUPPORTED
 * otherwise). Arrays malloc'ed, caller frees. */
sc_status sc_abuffer_read_lists(const sc_abuffer *ab, uint32_t **heads, sc_abuffer_record **nodes,
                                size_t *node_count, sc_error *err);
/* Whether the strategy uses 64-bit links (PreSortLF, PreSortLF*, PreSortLFMerge2*). */
bool sc_abuffer_insert_link64(sc_abuffer_insert insert);
/* Whether the strategy terminates early at the saturation threshold (the "*" ones). */
bool sc_abuffer_insert_early_termination(sc_abuffer_insert insert);

#endif
