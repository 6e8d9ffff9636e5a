#include "gpu/timer.h"

#include "core/alloc.h"
#include "core/error.h"

#include <epoxy/gl.h>

#include <stdlib.h>

/* Each slot is a pair of GL_TIMESTAMP queries (glQueryCounter) rather than one GL_TIME_ELAPSED
 * query: on llvmpipe 22.3 an elapsed-time query around a pass that only clears came back as an
 * absolute time (2.6e12 ns) in the first frame, while timestamps bracket any command stream.
 * Timestamps also nest, so passes may time their own sub-steps. */
struct sc_gpu_timer {
    int slots;
    GLuint *queries; /* 2 per slot: begin, end */
    bool *pending;
};

sc_status sc_gpu_timer_create(int slots, sc_gpu_timer **out, sc_error *err)
{
    *out = NULL;
    if (slots <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "timer needs at least one slot");
    sc_gpu_timer *t = sc_calloc(1, sizeof *t);
    if (t) {
        t->queries = sc_calloc(2 * (size_t)slots, sizeof *t->queries);
        t->pending = sc_calloc((size_t)slots, sizeof *t->pending);
    }
    if (!t || !t->queries || !t->pending) {
        sc_gpu_timer_destroy(t);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for GPU timers");
    }
    t->slots = slots;
    glCreateQueries(GL_TIMESTAMP, 2 * slots, t->queries);
    *out = t;
    return SC_OK;
}

void sc_gpu_timer_destroy(sc_gpu_timer *t)
{
    if (!t)
        return;
    if (t->queries && t->slots)
        glDeleteQueries(2 * t->slots, t->queries);
    free(t->queries);
    free(t->pending);
    free(t);
}

void sc_gpu_timer_begin(sc_gpu_timer *t, int slot)
{
    if (t && slot >= 0 && slot < t->slots)
        glQueryCounter(t->queries[2 * slot], GL_TIMESTAMP);
}

void sc_gpu_timer_end(sc_gpu_timer *t, int slot)
{
    if (t && slot >= 0 && slot < t->slots) {
        glQueryCounter(t->queries[2 * slot + 1], GL_TIMESTAMP);
        t->pending[slot] = true;
    }
}

double sc_gpu_timer_ms(sc_gpu_timer *t, int slot)
{
    if (!t || slot < 0 || slot >= t->slots || !t->pending[slot])
        return -1.0;
    GLuint64 begin = 0, end = 0;
    glGetQueryObjectui64v(t->queries[2 * slot], GL_QUERY_RESULT, &begin);
    glGetQueryObjectui64v(t->queries[2 * slot + 1], GL_QUERY_RESULT, &end);
    t->pending[slot] = false;
    return end >= begin ? (double)(end - begin) * 1e-6 : 0.0;
}
