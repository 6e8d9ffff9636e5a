#include "gpu/timer.h"

#include "core/alloc.h"
#include "core/error.h"

#include <epoxy/gl.h>

#include <stdlib.h>

struct sc_gpu_timer {
    int slots;
    GLuint *queries;
    bool *pending;
};

sc_status sc_gpu_timer_create(int slots, sc_gpu_timer **out, sc_error *err)
{
    *out = NULL;
    if (slots <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "timer needs at least one slot");
    sc_gpu_timer *t = sc_calloc(1, sizeof *t);
    if (t) {
        t->queries = sc_calloc((size_t)slots, sizeof *t->queries);
        t->pending = sc_calloc((size_t)slots, sizeof *t->pending);
    }
    if (!t || !t->queries || !t->pending) {
        sc_gpu_timer_destroy(t);
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for GPU timers");
    }
    t->slots = slots;
    glCreateQueries(GL_TIME_ELAPSED, slots, t->queries);
    *out = t;
    return SC_OK;
}

void sc_gpu_timer_destroy(sc_gpu_timer *t)
{
    if (!t)
        return;
    if (t->queries && t->slots)
        glDeleteQueries(t->slots, t->queries);
    free(t->queries);
    free(t->pending);
    free(t);
}

void sc_gpu_timer_begin(sc_gpu_timer *t, int slot)
{
    if (t && slot >= 0 && slot < t->slots)
        glBeginQuery(GL_TIME_ELAPSED, t->queries[slot]);
}

void sc_gpu_timer_end(sc_gpu_timer *t, int slot)
{
    if (t && slot >= 0 && slot < t->slots) {
        glEndQuery(GL_TIME_ELAPSED);
        t->pending[slot] = true;
    }
}

double sc_gpu_timer_ms(sc_gpu_timer *t, int slot)
{
    if (!t || slot < 0 || slot >= t->slots || !t->pending[slot])
        return -1.0;
    GLuint64 ns = 0;
    glGetQueryObjectui64v(t->queries[slot], GL_QUERY_RESULT, &ns);
    t->pending[slot] = false;
    return (double)ns * 1e-6;
}
