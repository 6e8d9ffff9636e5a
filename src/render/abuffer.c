#include "render/abuffer.h"

#include "core/alloc.h"
#include "core/error.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* SSBO bindings; the shaders get them as defines (sc_abuffer_defines). */
#define BINDING_PIXELS   0
#define BINDING_NODES    1
#define BINDING_COUNTERS 2
#define STR_(x)          #x
#define STR(x)           STR_(x)
enum {
    C_ALLOCATED,
    C_LOCK_TIMEOUTS,
    C_CAPACITY,
    C_TRUNCATED,
    C_WIDTH,
    C_HEIGHT,
    C_SATURATION,
    C_REJECTED,
    C_MISSED,
    C_COUNT
};

bool sc_abuffer_insert_link64(sc_abuffer_insert v)
{
    return v == SC_ABUFFER_INSERT_LOCK_FREE || v == SC_ABUFFER_INSERT_LOCK_FREE_ET ||
           v == SC_ABUFFER_INSERT_LOCK_FREE_MERGE2_ET;
}

bool sc_abuffer_insert_early_termination(sc_abuffer_insert v)
{
    return v == SC_ABUFFER_INSERT_CRITICAL_SECTION_ET || v == SC_ABUFFER_INSERT_LOCK_FREE_ET ||
           v == SC_ABUFFER_INSERT_LOCK_FREE_MERGE2_ET || v == SC_ABUFFER_INSERT_LOCK_FREE32_ET;
}

static sc_status alloc_nodes(sc_abuffer *ab, size_t capacity, sc_error *err)
{
    sc_gpu_buffer_destroy(&ab->nodes);
    sc_status st = sc_gpu_buffer_create(&ab->nodes, capacity * ab->record_bytes, NULL, err);
    if (st != SC_OK) {
        sc_error_prefix(err, "A-buffer pool of %zu fragments", capacity);
        return st;
    }
    ab->capacity = capacity;
    return SC_OK;
}

sc_status sc_abuffer_create(sc_abuffer *ab, const sc_abuffer_desc *desc, const sc_gpu_caps *caps,
                            sc_error *err)
{
    memset(ab, 0, sizeof *ab);
    if (desc->width <= 0 || desc->height <= 0 || desc->width > 16384 || desc->height > 16384)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "A-buffer size %d x %d", desc->width,
                            desc->height);
    if ((unsigned)desc->insert >= SC_ABUFFER_INSERT_COUNT)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "A-buffer strategy %d", (int)desc->insert);
    if (!sc_abuffer_insert_available(caps, desc->insert))
        return sc_error_set(
            err, SC_ERR_UNSUPPORTED, NULL, 0, -1,
            "A-buffer strategy %s needs 64-bit atomics (GL_NV_shader_atomic_int64), which "
            "this driver lacks; PreSortLF32 / PreSortLF32* are the lock-free ones on 32-bit atomics",
            sc_abuffer_insert_name(desc->insert));
    if (desc->saturation != 0.0f && !(desc->saturation > 0.0f && desc->saturation < 1.0f))
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "A-buffer saturation %g is not in (0, 1)",
                            (double)desc->saturation);
    bool link64 = sc_abuffer_insert_link64(desc->insert);
    ab->record_bytes = link64 ? 40 : sizeof(sc_abuffer_record);
    ab->head_bytes = link64 ? 24 : 16;
    ab->saturation = desc->saturation != 0.0f ? desc->saturation : SC_ABUFFER_SATURATION_DEFAULT;
    size_t pixels = (size_t)desc->width * (size_t)desc->height;
    /* Node indices are stored +1 in 32 bits, and the pool must fit one SSBO binding. */
    size_t hard = caps && caps->max_ssbo_size > 0 ? (size_t)caps->max_ssbo_size / ab->record_bytes
                                                  : ((size_t)1 << 27) / ab->record_bytes;
    if (hard > UINT32_MAX - 1)
        hard = UINT32_MAX - 1;
    ab->max_capacity = desc->max_budget && desc->max_budget < hard ? desc->max_budget : hard;
    size_t budget = desc->budget ? desc->budget : 4 * pixels;
    if (budget > ab->max_capacity)
        budget = ab->max_capacity;
    ab->width = desc->width, ab->height = desc->height, ab->insert = desc->insert;
    sc_status st = sc_gpu_buffer_create(&ab->pixels, pixels * ab->head_bytes, NULL, err);
    if (st == SC_OK)
        st = sc_gpu_buffer_create(&ab->counters, C_COUNT * sizeof(uint32_t), NULL, err);
    if (st == SC_OK)
        st = alloc_nodes(ab, budget, err);
    if (st != SC_OK)
        sc_abuffer_destroy(ab);
    return st;
}

void sc_abuffer_destroy(sc_abuffer *ab)
{
    if (!ab)
        return;
    sc_gpu_buffer_destroy(&ab->pixels);
    sc_gpu_buffer_destroy(&ab->nodes);
    sc_gpu_buffer_destroy(&ab->counters);
    memset(ab, 0, sizeof *ab);
}

sc_status sc_abuffer_clear(sc_abuffer *ab, sc_error *err)
{
    sc_gpu_buffer_fill_u32(&ab->pixels, 0);
    return sc_abuffer_reset_counters(ab, err);
}

sc_status sc_abuffer_reset_counters(sc_abuffer *ab, sc_error *err)
{
    uint32_t counters[C_COUNT] = {0, 0, (uint32_t)ab->capacity, 0, (uint32_t)ab->width, (uint32_t)ab->height};
    memcpy(&counters[C_SATURATION], &ab->saturation, sizeof(float));
    return sc_gpu_buffer_upload(&ab->counters, 0, sizeof counters, counters, err);
}

void sc_abuffer_bind(const sc_abuffer *ab)
{
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_PIXELS, ab->pixels.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_NODES, ab->nodes.id);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, BINDING_COUNTERS, ab->counters.id);
}

void sc_abuffer_defines(const sc_abuffer *ab, sc_shader_define out[SC_ABUFFER_DEFINE_COUNT])
{
    /* The values of sc_abuffer_insert, which shaders/common/abuffer.glsl names. */
    static const char *const variant[SC_ABUFFER_INSERT_COUNT] = {"0", "1", "2", "3", "4", "5", "6", "7", "8"};
    out[0] = (sc_shader_define){"SC_ABUFFER_BINDING_PIXELS", STR(BINDING_PIXELS)};
    out[1] = (sc_shader_define){"SC_ABUFFER_BINDING_NODES", STR(BINDING_NODES)};
    out[2] = (sc_shader_define){"SC_ABUFFER_BINDING_COUNTERS", STR(BINDING_COUNTERS)};
    out[3] = (sc_shader_define){"SC_ABUFFER_INSERT", variant[ab->insert]};
}

sc_status sc_abuffer_resolve(sc_abuffer *ab, bool *rerender, sc_error *err)
{
    *rerender = false;
    uint32_t c[C_COUNT];
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    sc_status st = sc_gpu_buffer_read(&ab->counters, 0, sizeof c, c, err);
    if (st != SC_OK)
        return st;
    if (c[C_LOCK_TIMEOUTS])
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1,
                            "%u A-buffer insertions timed out waiting for a pixel lock", c[C_LOCK_TIMEOUTS]);
    ab->last_needed = c[C_ALLOCATED];
    ab->last_rejected = c[C_REJECTED];
    ab->last_missed = c[C_MISSED];
    if (c[C_ALLOCATED] <= ab->capacity)
        return SC_OK;
    /* allocated counts every attempt, also those past the end: exactly what this frame needs.
     * (A counter that wrapped past 2^32 would need > 128 GB of records; the budget check below
     * refuses long before.) */
    size_t need = c[C_ALLOCATED];
    if (need > ab->max_capacity)
        return sc_error_set(err, SC_ERR_BUDGET, NULL, 0, -1,
                            "the frame needs %zu A-buffer fragments, the budget allows %zu", need,
                            ab->max_capacity);
    st = alloc_nodes(ab, need, err);
    if (st != SC_OK)
        return st;
    ab->grow_count++;
    *rerender = true;
    return SC_OK;
}

static sc_status read_counter(sc_abuffer *ab, int which, uint32_t *out, sc_error *err)
{
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    return sc_gpu_buffer_read(&ab->counters, (size_t)which * sizeof(uint32_t), sizeof *out, out, err);
}

sc_status sc_abuffer_read_truncated(sc_abuffer *ab, sc_error *err)
{
    return read_counter(ab, C_TRUNCATED, &ab->last_truncated, err);
}

sc_status sc_abuffer_read_missed(sc_abuffer *ab, sc_error *err)
{
    return read_counter(ab, C_MISSED, &ab->last_missed, err);
}

sc_status sc_abuffer_read_lists(const sc_abuffer *ab, uint32_t **heads, sc_abuffer_record **nodes,
                                size_t *node_count, sc_error *err)
{
    *heads = NULL, *nodes = NULL, *node_count = 0;
    if (sc_abuffer_insert_link64(ab->insert))
        return sc_error_set(err, SC_ERR_UNSUPPORTED, NULL, 0, -1, "reading back 64-bit A-buffer links");
    size_t pixels = (size_t)ab->width * (size_t)ab->height;
    size_t n = ab->last_needed < ab->capacity ? ab->last_needed : ab->capacity;
    uint32_t *raw = sc_calloc(pixels, ab->head_bytes);
    *heads = sc_calloc(pixels, sizeof(uint32_t));
    *nodes = sc_calloc(n ? n : 1, sizeof(sc_abuffer_record));
    if (!raw || !*heads || !*nodes) {
        free(raw), free(*heads), free(*nodes);
        *heads = NULL, *nodes = NULL;
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory reading the A-buffer back");
    }
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    sc_status st = sc_gpu_buffer_read(&ab->pixels, 0, pixels * ab->head_bytes, raw, err);
    if (st == SC_OK && n)
        st = sc_gpu_buffer_read(&ab->nodes, 0, n * sizeof(sc_abuffer_record), *nodes, err);
    for (size_t i = 0; i < pixels; ++i)
        (*heads)[i] = raw[i * (ab->head_bytes / sizeof(uint32_t))];
    free(raw);
    if (st != SC_OK) {
        free(*heads), free(*nodes);
        *heads = NULL, *nodes = NULL;
        return st;
    }
    *node_count = n;
    return SC_OK;
}
