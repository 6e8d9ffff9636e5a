/* sc_frame_write (sc_output.h): PNG, channel PFMs and the JSON sidecar of a frame — the one
 * writer behind every command's output files. */
#include "api/renderer_state.h"

#include "core/alloc.h"
#include "core/error.h"
#include "io/json_exact.h"
#include "io/pfm_write.h"
#include "io/png_write.h"
#include "render/frame.h"
#include "splinecast/sc_output.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sc_output_path(const char *png, const char *suffix, char *out, int size)
{
    size_t n = strlen(png);
    if (n > 4 && !strcmp(png + n - 4, ".png"))
        n -= 4;
    snprintf(out, (size_t)size, "%.*s%s", (int)n, png, suffix);
}

char *sc_frame_sidecar(const sc_frame *f, const char *extra)
{
    sc_camera image_cam = *sc_frame_camera(f), *cam = &image_cam;
    sc_frame_size(f, &image_cam.width, &image_cam.height); /* the image's, also when supersampled */
    cJSON *root = cJSON_CreateObject();
    char *cam_text = sc_camera_to_json(cam);
    /* raw, so that the camera's exact numbers are not re-printed by cJSON */
    cJSON_AddItemToObject(root, "camera", cJSON_CreateRaw(cam_text ? cam_text : "null"));
    free(cam_text);
    double v[16], p[16];
    sc_camera_view_matrix(cam, v);
    sc_camera_projection_matrix(cam, p);
    cJSON_AddItemToObject(root, "view_matrix", sc_json_exact_array(v, 16));
    cJSON_AddItemToObject(root, "projection_matrix", sc_json_exact_array(p, 16));
    cJSON *passes = cJSON_AddArrayToObject(root, "passes");
    for (int i = 0; i < sc_frame_pass_count(f); ++i) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "name", sc_frame_pass_name(f, i));
        cJSON_AddNumberToObject(e, "gpu_ms", sc_frame_pass_ms(f, i));
        cJSON_AddItemToArray(passes, e);
    }
    sc_frame_stats fs;
    sc_frame_get_stats(f, &fs);
    cJSON_AddNumberToObject(root, "restarts", fs.restarts);
    const sc_abuffer *ab = sc_frame_abuffer(f);
    cJSON *abj = cJSON_AddObjectToObject(root, "abuffer");
    cJSON_AddNumberToObject(abj, "fragments", ab->last_needed);
    cJSON_AddNumberToObject(abj, "capacity", (double)ab->capacity);
    cJSON_AddNumberToObject(abj, "grows", ab->grow_count);
    cJSON *fr = cJSON_AddObjectToObject(root, "fragments");
    cJSON_AddNumberToObject(fr, "covered_pixels", (double)fs.covered_pixels);
    cJSON_AddNumberToObject(fr, "partial", (double)fs.partial_fragments);
    cJSON_AddNumberToObject(fr, "cracks_filled", fs.cracks_filled);
    const sc_renderer *r = sc_frame_owner(f);
    if (r)
        cJSON_AddItemToObject(root, "objects", sc_renderer_objects_json(r));
    cJSON *x = extra ? cJSON_Parse(extra) : NULL; /* not valid JSON: left out rather than corrupt */
    if (x)
        cJSON_AddItemToObject(root, "extra", x);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}

static sc_status write_channel(const sc_frame *f, sc_channel ch, const char *path, sc_error *err)
{
    int w, h;
    sc_frame_size(f, &w, &h);
    const size_t n = (size_t)w * (size_t)h;
    const int comps = sc_channel_components(ch), out_comps = comps == 1 ? 1 : 3; /* PFM: 1 or 3 */
    float *data = sc_calloc(n, (size_t)comps * sizeof(float)), *pfm = sc_calloc(n, 3 * sizeof(float));
    sc_status st = data && pfm ? sc_frame_read_channel(f, ch, data, n * (size_t)comps, err)
                               : sc_error_set(err, SC_ERR_NOMEM, path, 0, -1, "out of memory");
    for (size_t i = 0; st == SC_OK && i < n; ++i)
        for (int k = 0; k < out_comps; ++k)
            pfm[(size_t)out_comps * i + (size_t)k] = k < comps ? data[(size_t)comps * i + (size_t)k] : 0.0f;
    if (st == SC_OK)
        st = sc_pfm_write(path, w, h, out_comps, pfm, false, err);
    free(data);
    free(pfm);
    return st;
}

static void note(sc_output_files *w, const char *path)
{
    if (w && w->count < SC_OUTPUT_MAX_FILES)
        snprintf(w->paths[w->count++], SC_OUTPUT_PATH_MAX, "%s", path);
}

sc_status sc_frame_write(const sc_frame *f, const sc_output_desc *d, sc_output_files *written, sc_error *err)
{
    if (written)
        written->count = 0;
    const size_t len = d && d->png ? strlen(d->png) : 0;
    if (!f || len < 5 || strcmp(d->png + len - 4, ".png"))
        return sc_error_set(err, SC_ERR_INVALID, d && d->png ? d->png : NULL, 0, -1,
                            "output must be a .png file name (the sidecar and channels go beside it)");
    if (len + 16 >= SC_OUTPUT_PATH_MAX)
        return sc_error_set(err, SC_ERR_INVALID, d->png, 0, -1, "output path too long");
    int w, h;
    sc_frame_size(f, &w, &h);
    uint8_t *rgba = sc_calloc((size_t)w * (size_t)h, 4);
    sc_status st = rgba ? sc_frame_read_rgba8(f, rgba, 4 * (size_t)w * (size_t)h, err)
                        : sc_error_set(err, SC_ERR_NOMEM, d->png, 0, -1, "out of memory for the image");
    if (st == SC_OK)
        st = sc_png_write(d->png, w, h, 4, rgba, false, err);
    free(rgba);
    if (st == SC_OK)
        note(written, d->png);
    char path[SC_OUTPUT_PATH_MAX];
    for (int c = 0; st == SC_OK && c < SC_CHANNEL_COUNT; ++c) {
        if (!(d->channels & SC_OUTPUT_CHANNEL(c)))
            continue;
        char suffix[32];
        snprintf(suffix, sizeof suffix, ".%s.pfm", sc_channel_name((sc_channel)c));
        sc_output_path(d->png, suffix, path, sizeof path);
        st = write_channel(f, (sc_channel)c, path, err);
        if (st == SC_OK)
            note(written, path);
    }
    if (st != SC_OK || d->no_sidecar)
        return st;
    char *text = sc_frame_sidecar(f, d->extra);
    sc_output_path(d->png, ".json", path, sizeof path);
    FILE *out = text ? fopen(path, "w") : NULL;
    const int ok = out && fputs(text, out) >= 0 && fputc('\n', out) >= 0;
    if (out && fclose(out) != 0)
        st = sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot write the sidecar");
    else if (!ok)
        st = sc_error_set(err, text ? SC_ERR_IO : SC_ERR_NOMEM, path, 0, -1, "cannot write the sidecar");
    free(text);
    if (st == SC_OK)
        note(written, path);
    return st;
}
