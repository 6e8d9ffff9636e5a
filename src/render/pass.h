/* The frame pipeline (thesis §5.5): an ordered, configurable list of passes, each with a GPU
 * timer. A pass may ask for the frame to be restarted from the first pass — the A-buffer does
 * when its pool overflowed and was grown, so that no frame is ever silently truncated. */
#ifndef SC_RENDER_PASS_H
#define SC_RENDER_PASS_H

#include "splinecast/sc_status.h"

#include <stdbool.h>

/* Runs the pass. Setting *restart makes the pipeline start over from the first pass. */
typedef sc_status (*sc_pass_fn)(void *user, bool *restart, sc_error *err);

typedef struct sc_pass_desc {
    const char *name; /* unique within the pipeline, <= 31 characters */
    sc_pass_fn run;
    void *user;
    bool disabled; /* added but not run until enabled */
} sc_pass_desc;

typedef struct sc_pipeline sc_pipeline;

/* max_restarts: how often one frame may start over before it fails with SC_ERR_BUDGET. */
sc_status sc_pipeline_create(int max_restarts, sc_pipeline **pipeline, sc_error *err);
void sc_pipeline_destroy(sc_pipeline *pipeline);
/* Appends a pass (runs after those already added). */
sc_status sc_pipeline_add(sc_pipeline *pipeline, const sc_pass_desc *desc, sc_error *err);
sc_status sc_pipeline_set_enabled(sc_pipeline *pipeline, const char *name, bool enabled, sc_error *err);
/* A check run after the last pass of every run, before the GPU timers are read (which waits for
 * the frame's GPU work anyway, so a read-back here adds no stall of its own); like a pass it may
 * ask for a restart. NULL = none. */
void sc_pipeline_set_finish(sc_pipeline *pipeline, sc_pass_fn finish, void *user);
/* Runs the enabled passes in order (restarting as requested) and collects their GPU times. */
sc_status sc_pipeline_run(sc_pipeline *pipeline, sc_error *err);

int sc_pipeline_pass_count(const sc_pipeline *pipeline);
/* Name, enabled flag and GPU milliseconds of pass i in the last run (-1 if it did not run). */
const char *sc_pipeline_pass_name(const sc_pipeline *pipeline, int i);
bool sc_pipeline_pass_enabled(const sc_pipeline *pipeline, int i);
double sc_pipeline_pass_ms(const sc_pipeline *pipeline, int i);
/* How often the last run started over. */
int sc_pipeline_restarts(const sc_pipeline *pipeline);

#endif
