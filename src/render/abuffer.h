/* The A-buffer (thesis §2.2.3, §5.5.2, §5.6): per-pixel linked lists of fragment records in SSBOs.
 *
 *   pixels   uvec2 per pixel: (head node + 1, lock); 0 = empty list / unlocked, so a clear is a
 *            zero fill
 *   nodes    the pool: `capacity` fixed 32-byte records {depth, next + 1, albedo|alpha, normal,
 *            roughness|metalness, object id, face id, uv} (shaders/common/abuffer.glsl)
 *   counters {allocated, lock timeouts, capacity, truncated, width, height}
 *
 * Every insertion takes a node with atomicAdd(allocated); one past capacity is not written but
 * still counted, so after the frame `allocated` is exactly the number of nodes the frame needed.
 * sc_abuffer_resolve grows the pool to that and asks for the frame to be rendered again — an
 * image is never silently truncated. Insertion variants are selected by the define
 * SC_ABUFFER_INSERT (see sc_abuffer_insert in sc_gpu.h); lock-free needs 64-bit atomics. */
#ifndef SC_RENDER_ABUFFER_H
#define SC_RENDER_ABUFFER_H

#include "gpu/buffer.h"
#include "gpu/shader_lib.h"
#include "splinecast/sc_gpu.h"

#include <stdbool.h>
#include <stdint.h>

enum { SC_ABUFFER_RECORD_BYTES = 32, SC_ABUFFER_DEFINE_COUNT = 4 };

typedef struct sc_abuffer_desc {
    int width, height;
    size_t budget;            /* initial pool size in fragments; default 4 per pixel */
    size_t max_budget;        /* growth limit in fragments; default what the largest SSBO holds */
    sc_abuffer_insert insert; /* default critical section (always available) */
} sc_abuffer_desc;

typedef struct sc_abuffer {
    int width, height;
    sc_abuffer_insert insert;
    size_t capacity, max_capacity; /* fragments */
    sc_gpu_buffer pixels, nodes, counters;
    int grow_count;          /* how often the pool grew since creation */
    uint32_t last_needed;    /* nodes the last resolved frame needed */
    uint32_t last_truncated; /* fragments the compositor could not hold (post-sort only) */
} sc_abuffer;

sc_status sc_abuffer_create(sc_abuffer *ab, const sc_abuffer_desc *desc, const sc_gpu_caps *caps,
                            sc_error *err);
void sc_abuffer_destroy(sc_abuffer *ab);
/* Empties all lists and resets the counters (start of the geometry pass). */
sc_status sc_abuffer_clear(sc_abuffer *ab, sc_error *err);
/* Binds the three SSBOs at the binding points named by the defines. */
void sc_abuffer_bind(const sc_abuffer *ab);
/* The #defines every shader that includes common/abuffer.glsl needs (bindings and variant). */
void sc_abuffer_defines(const sc_abuffer *ab, sc_shader_define out[SC_ABUFFER_DEFINE_COUNT]);
/* After the geometry pass: if the pool overflowed, grows it to what the frame needed and sets
 * *rerender. SC_ERR_BUDGET if that exceeds max_budget; SC_ERR_GPU if an insertion lock timed out. */
sc_status sc_abuffer_resolve(sc_abuffer *ab, bool *rerender, sc_error *err);
/* After compositing: reads how many fragments the post-sort compositor had to drop. */
sc_status sc_abuffer_read_truncated(sc_abuffer *ab, sc_error *err);

#endif
