/* sc_info_model (sc_info.h): what a trimmed model holds (the rows of thesis Tables 3.1 and 3.2)
 * and what preprocessing makes of it: every trim method's partition built and measured. */
#include "splinecast/sc_info.h"

#include "core/clock.h"
#include "core/error.h"
#include "io/text_file.h"
#include "model/model.h"
#include "splinecast/sc_model.h"
#include "trim/partition.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct info_result {
    sc_model_stats st;
    sc_trim_stats trim[SC_TRIM_METHOD_COUNT];
    size_t bytes[SC_TRIM_METHOD_COUNT];
    double import_s, preprocess_s;
} info_result;

/* {"degree": count} for the degrees present; the last bin is ">= SC_STATS_DEGREES-1". */
static cJSON *degree_object(const int *by_degree)
{
    cJSON *o = cJSON_CreateObject();
    for (int d = 0; d < SC_STATS_DEGREES; ++d)
        if (by_degree[d]) {
            char key[16];
            snprintf(key, sizeof key, d == SC_STATS_DEGREES - 1 ? "%d+" : "%d", d);
            cJSON_AddNumberToObject(o, key, by_degree[d]);
        }
    return o;
}

/* {"entities": n, "faces": lost, "warnings": [{"status", "message", "line", "entity"}...]}: what a
 * partial import skipped (sc_model_warning). */
static cJSON *skipped_object(const sc_model *m)
{
    cJSON *o = cJSON_CreateObject(), *w = cJSON_CreateArray();
    cJSON_AddNumberToObject(o, "entities", sc_model_warning_count(m));
    cJSON_AddNumberToObject(o, "faces", sc_model_skipped_faces(m));
    for (int i = 0; i < sc_model_warning_count(m); ++i) {
        sc_error e;
        sc_model_warning(m, i, &e);
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "status", sc_status_name(e.status));
        cJSON_AddStringToObject(x, "message", e.message);
        cJSON_AddNumberToObject(x, "line", e.line);
        cJSON_AddNumberToObject(x, "entity", e.entity);
        cJSON_AddItemToArray(w, x);
    }
    cJSON_AddItemToObject(o, "warnings", w);
    return o;
}

static void print_json(FILE *out, const sc_model *m, const info_result *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "faces", r->st.faces);
    cJSON_AddItemToObject(o, "surfaces_by_degree", degree_object(r->st.surfaces_by_degree));
    cJSON_AddNumberToObject(o, "trim_curves", r->st.trim_curves);
    cJSON_AddItemToObject(o, "trim_curves_by_degree", degree_object(r->st.trim_curves_by_degree));
    cJSON_AddNumberToObject(o, "loops", r->st.loops);
    cJSON_AddNumberToObject(o, "curve_sets", r->trim[SC_TRIM_KD].curve_sets);
    cJSON_AddNumberToObject(o, "kd_nodes", r->trim[SC_TRIM_KD].kd_nodes);
    cJSON *pb = cJSON_CreateObject();
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k)
        cJSON_AddNumberToObject(pb, sc_trim_method_name((sc_trim_method)k), (double)r->bytes[k]);
    cJSON_AddItemToObject(o, "partition_bytes", pb);
    cJSON_AddNumberToObject(o, "import_s", r->import_s);
    cJSON_AddNumberToObject(o, "preprocess_s", r->preprocess_s);
    cJSON_AddItemToObject(o, "skipped", skipped_object(m));
    char *s = cJSON_Print(o);
    if (s)
        fprintf(out, "%s\n", s);
    free(s);
    cJSON_Delete(o);
}

static void print_degrees(FILE *out, const char *title, const int *by_degree, int total)
{
    fprintf(out, "%-22s", title);
    for (int d = 0; d < SC_STATS_DEGREES; ++d)
        if (by_degree[d])
            fprintf(out, " %s%d: %d", d == SC_STATS_DEGREES - 1 ? ">=" : "", d, by_degree[d]);
    fprintf(out, "  (total %d)\n", total);
}

static void print_text(FILE *out, const char *path, const sc_model *m, const info_result *r)
{
    fprintf(out, "%s\n", path);
    fprintf(out, "%-22s %d (%d Bezier patches)\n", "faces", r->st.faces, r->st.patches);
    print_degrees(out, "surfaces by degree", r->st.surfaces_by_degree, r->st.faces);
    print_degrees(out, "trim curves by degree", r->st.trim_curves_by_degree, r->st.trim_curves);
    fprintf(out, "%-22s %d\n", "loops", r->st.loops);
    fprintf(out, "%-22s %d (from %d bi-monotonic segments)\n", "curve sets", r->trim[SC_TRIM_KD].curve_sets,
            r->trim[SC_TRIM_KD].segments);
    fprintf(out, "%-22s %d (%d leaves)\n", "kd-tree nodes", r->trim[SC_TRIM_KD].kd_nodes,
            r->trim[SC_TRIM_KD].kd_leaves);
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k)
        fprintf(out, "partition %-13s %zu bytes\n", sc_trim_method_name((sc_trim_method)k), r->bytes[k]);
    fprintf(out, "%-22s %.3f s\n%-22s %.3f s\n", "import", r->import_s, "preprocess (kd)", r->preprocess_s);
    fprintf(out, "%-22s %d entities (%d faces)\n", "skipped", sc_model_warning_count(m),
            sc_model_skipped_faces(m));
    for (int i = 0; i < sc_model_warning_count(m); ++i) {
        sc_error e;
        char buf[1024];
        sc_model_warning(m, i, &e);
        sc_error_format(&e, buf, sizeof buf);
        fprintf(out, "  %s\n", buf);
    }
}

/* Builds every method's partition of the model; the kd build is the preprocessing time. */
static sc_status preprocess(const sc_model *m, info_result *r, sc_error *err)
{
    for (int k = 0; k < SC_TRIM_METHOD_COUNT; ++k) {
        sc_trim_buffer b;
        sc_trim_buffer_init(&b, (sc_trim_method)k);
        double t0 = sc_clock_now();
        for (int f = 0; f < m->n_faces; ++f) {
            sc_error e = {0};
            if (sc_trim_buffer_add_face(&b, &m->faces[f], NULL, NULL, &e) != SC_OK) {
                if (!e.file[0])
                    snprintf(e.file, sizeof e.file, "%s", m->source);
                sc_trim_buffer_free(&b);
                if (err)
                    *err = e;
                return e.status;
            }
        }
        if (k == SC_TRIM_KD)
            r->preprocess_s = sc_clock_now() - t0;
        r->trim[k] = b.stats;
        r->bytes[k] = sc_trim_buffer_bytes(&b);
        sc_trim_buffer_free(&b);
    }
    return SC_OK;
}

sc_status sc_info_model(const char *path, const sc_load_desc *load, bool json, FILE *out, sc_error *err)
{
    info_result r = {0};
    sc_model *m = NULL;
    double t0 = sc_clock_now();
    sc_status st = sc_file_check_readable(path, err); /* "does not exist" before "unknown format" */
    if (st == SC_OK)
        st = sc_model_load(path, load, &m, err);
    if (st != SC_OK)
        return st;
    r.import_s = sc_clock_now() - t0;
    sc_model_compute_stats(m, &r.st);
    st = preprocess(m, &r, err);
    if (st == SC_OK) {
        if (json)
            print_json(out ? out : stdout, m, &r);
        else
            print_text(out ? out : stdout, path, m, &r);
    }
    sc_model_destroy(m);
    return st;
}
