#include "render/pass.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/timer.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct pass {
    char name[32];
    sc_pass_fn run;
    void *user;
    bool enabled;
    double ms;
} pass;

struct sc_pipeline {
    pass *passes;
    size_t count, capacity;
    sc_gpu_timer *timer; /* one slot per pass; recreated when passes are added */
    int timer_slots;
    int max_restarts, restarts;
    sc_pass_fn finish; /* sc_pipeline_set_finish */
    void *finish_user;
};

sc_status sc_pipeline_create(int max_restarts, sc_pipeline **out, sc_error *err)
{
    *out = sc_calloc(1, sizeof **out);
    if (!*out)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a pipeline");
    (*out)->max_restarts = max_restarts < 0 ? 0 : max_restarts;
    return SC_OK;
}

void sc_pipeline_destroy(sc_pipeline *p)
{
    if (!p)
        return;
    sc_gpu_timer_destroy(p->timer);
    free(p->passes);
    free(p);
}

static int find(const sc_pipeline *p, const char *name)
{
    for (size_t i = 0; i < p->count; ++i)
        if (!strcmp(p->passes[i].name, name))
            return (int)i;
    return -1;
}

sc_status sc_pipeline_add(sc_pipeline *p, const sc_pass_desc *d, sc_error *err)
{
    if (!d->name || !d->name[0] || strlen(d->name) >= sizeof p->passes[0].name || !d->run)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "a pass needs a name (< 32 characters) and a run function");
    if (find(p, d->name) >= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "pass '%s' added twice", d->name);
    if (sc_grow((void **)&p->passes, &p->capacity, p->count + 1, sizeof(pass)))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory adding pass '%s'", d->name);
    pass *q = &p->passes[p->count++];
    memset(q, 0, sizeof *q);
    snprintf(q->name, sizeof q->name, "%s", d->name);
    q->run = d->run, q->user = d->user, q->enabled = !d->disabled, q->ms = -1;
    return SC_OK;
}

sc_status sc_pipeline_set_enabled(sc_pipeline *p, const char *name, bool enabled, sc_error *err)
{
    int i = find(p, name);
    if (i < 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no pass '%s'", name);
    p->passes[i].enabled = enabled;
    return SC_OK;
}

void sc_pipeline_set_finish(sc_pipeline *p, sc_pass_fn finish, void *user)
{
    p->finish = finish, p->finish_user = user;
}

sc_status sc_pipeline_run(sc_pipeline *p, sc_error *err)
{
    if ((size_t)p->timer_slots < p->count) {
        sc_gpu_timer_destroy(p->timer);
        p->timer = NULL, p->timer_slots = 0;
        sc_status st = sc_gpu_timer_create((int)p->count, &p->timer, err);
        if (st != SC_OK)
            return st;
        p->timer_slots = (int)p->count;
    }
    p->restarts = 0;
    for (;;) {
        bool restart = false;
        size_t i = 0;
        for (; i < p->count && !restart; ++i) {
            pass *q = &p->passes[i];
            q->ms = -1;
            if (!q->enabled)
                continue;
            sc_gpu_timer_begin(p->timer, (int)i);
            sc_status st = q->run(q->user, &restart, err);
            sc_gpu_timer_end(p->timer, (int)i);
            if (st != SC_OK) {
                sc_error_prefix(err, "pass '%s'", q->name);
                return st;
            }
        }
        const char *asked = i ? p->passes[i - 1].name : "";
        if (!restart && p->finish) {
            sc_status st = p->finish(p->finish_user, &restart, err);
            if (st != SC_OK)
                return st;
            asked = "(frame end check)";
        }
        if (!restart) {
            /* Read the timers only now: waiting after each pass would serialise CPU and GPU. */
            for (size_t k = 0; k < p->count; ++k)
                if (p->passes[k].enabled)
                    p->passes[k].ms = sc_gpu_timer_ms(p->timer, (int)k);
            return SC_OK;
        }
        if (p->restarts++ >= p->max_restarts)
            return sc_error_set(err, SC_ERR_BUDGET, NULL, 0, -1,
                                "frame restarted %d times (pass '%s' keeps asking)", p->restarts - 1, asked);
    }
}

int sc_pipeline_pass_count(const sc_pipeline *p)
{
    return (int)p->count;
}
const char *sc_pipeline_pass_name(const sc_pipeline *p, int i)
{
    return i >= 0 && (size_t)i < p->count ? p->passes[i].name : NULL;
}
bool sc_pipeline_pass_enabled(const sc_pipeline *p, int i)
{
    return i >= 0 && (size_t)i < p->count && p->passes[i].enabled;
}
double sc_pipeline_pass_ms(const sc_pipeline *p, int i)
{
    return i >= 0 && (size_t)i < p->count ? p->passes[i].ms : -1;
}
int sc_pipeline_restarts(const sc_pipeline *p)
{
    return p->restarts;
}
