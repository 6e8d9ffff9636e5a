/* The viewer's main loop. One frame is rendered whenever something changed — an action that
 * moved the camera or changed a setting, a resize — and the loop sleeps in glfwWaitEvents
 * otherwise. A script replays its events one at a time through the same path; the frame-rate
 * bench orbits once around the scene, one frame per step. */
#include "view_app.h"

#include "view_controls.h"
#include "view_hud.h"
#include "view_script.h"
#include "view_window.h"

#include "splinecast/sc_camera.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_output.h"
#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"
#include "splinecast/sc_stereo.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct view_app {
    const sc_view_desc *desc;
    sc_gpu_context *gpu;
    sc_view_window win;
    sc_view_controls ctl;
    sc_scene *scene;
    sc_object_id volume;    /* the first volume object with isosurfaces, 0 if none */
    bool volumes;           /* the scene has a volume (the GPU context is told) */
    sc_camera scene_camera; /* a scene file's camera, when has_scene_camera */
    bool has_scene_camera;
    sc_renderer *renderer;
    const sc_frame *frame; /* the last rendered frame (stereo: the centre view's) */
    sc_stereo_pair pair;   /* stereo: the last pair (screenshots compose it again) */
    bool eye_sized;        /* stereo left the renderer at an eye's size, not the window's */
    sc_view_hud hud;
    char name[256];
    int shots; /* screenshot / camera files written by keys */
    bool quit;
    double first_frame_s;
} view_app;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int fail(const sc_error *err)
{
    char buf[1024];
    sc_error_format(err, buf, sizeof buf);
    fprintf(stderr, "splinecast view: %s\n", buf[0] ? buf : sc_status_name(err->status));
    return 1;
}

/* out_dir/view-N.EXT into path for the next N whose PNG and camera file do not exist (bounded);
 * returns path, or NULL with err set. */
static const char *next_name(view_app *app, const char *ext, char *path, size_t cap, sc_error *err)
{
    const char *dir = app->desc->out_dir ? app->desc->out_dir : ".";
    for (int tries = 0; tries < 100000; ++tries) {
        int n = ++app->shots;
        char png[1024], cam[1024];
        snprintf(png, sizeof png, "%s/view-%d.png", dir, n);
        snprintf(cam, sizeof cam, "%s/view-%d.camera.json", dir, n);
        FILE *a = fopen(png, "rb"), *b = fopen(cam, "rb");
        if (a)
            fclose(a);
        if (b)
            fclose(b);
        if (!a && !b) {
            snprintf(path, cap, "%s/view-%d%s", dir, n, ext);
            return path;
        }
    }
    *err = (sc_error){.status = SC_ERR_IO, .entity = -1};
    snprintf(err->file, sizeof err->file, "%s", dir);
    snprintf(err->message, sizeof err->message, "no free view-N.png name left");
    return NULL;
}

static bool write_text(const char *path, const char *text, sc_error *err)
{
    FILE *f = fopen(path, "wb");
    bool ok = f && fputs(text, f) >= 0 && fputc('\n', f) != EOF;
    if (f && fclose(f) != 0)
        ok = false;
    if (!ok && err) {
        *err = (sc_error){.status = SC_ERR_IO, .entity = -1};
        snprintf(err->file, sizeof err->file, "%s", path);
        snprintf(err->message, sizeof err->message, "cannot write: %s", strerror(errno));
    }
    return ok;
}

static sc_status save_camera(view_app *app, const char *path, sc_error *err)
{
    char auto_path[1024];
    if (!path && !(path = next_name(app, ".camera.json", auto_path, sizeof auto_path, err)))
        return SC_ERR_IO;
    char *json = sc_camera_to_json(&app->ctl.camera);
    if (!json) {
        *err =
            (sc_error){.status = SC_ERR_NOMEM, .entity = -1, .message = "out of memory for the camera JSON"};
        return SC_ERR_NOMEM;
    }
    bool ok = write_text(path, json, err);
    free(json);
    if (!ok)
        return SC_ERR_IO;
    printf("camera: wrote %s\n", path);
    return SC_OK;
}

static void print_help(void)
{
    printf("keys: drag orbit | right/shift drag pan | middle drag, wheel, +/- zoom | click pick | arrows "
           "orbit,\n"
           "      shift+arrows pan | f fit | 0-6 iso/front/back/left/right/top/bottom | a AA | t trim |\n"
           "      [ ] isovalue (ctrl+wheel) | i next isovalue | , . opacity (shift+wheel) | s screenshot |\n"
           "      c save camera | v stereo off/anaglyph/side by side | e shift+e eye separation "
           "wider/narrower |\n"
           "      h help | q quit (docs/viewer.md)\n");
}

/* The renderer settings the controls describe, at the window's framebuffer size. */
static sc_renderer_desc renderer_desc(const view_app *app, int width, int height)
{
    static const sc_antialias aa[] = {SC_ANTIALIAS_COVERAGE, SC_ANTIALIAS_NONE, SC_ANTIALIAS_FXAA,
                                      SC_ANTIALIAS_SUPERSAMPLE};
    static const sc_trimming trim[] = {SC_TRIMMING_KD, SC_TRIMMING_DOUBLE_BINARY, SC_TRIMMING_CURVE_LIST};
    return (sc_renderer_desc){.width = width,
                              .height = height,
                              .aa = aa[app->ctl.aa],
                              .aa_samples = app->ctl.aa == 3 ? 4 : 0,
                              .trimming = trim[app->ctl.trim],
                              .target = SC_TARGET_WINDOW};
}

static int index_of(const char *name, const char *const *names)
{
    for (int i = 0; name && names[i]; ++i)
        if (!strcmp(name, names[i]))
            return i;
    return 0;
}

static bool is_scene_file(const char *path)
{
    const size_t n = strlen(path);
    return n > 5 && !strcmp(path + n - 5, ".json");
}

/* Imports every input into the scene — model files with the command line's volume options, scene
 * files (docs/scene.md) as they describe; a scene file's camera becomes the start camera. The
 * first volume with isovalues becomes the one the sliders move. */
static sc_status load_scene(view_app *app, sc_error *err)
{
    const sc_view_desc *d = app->desc;
    sc_status st = sc_scene_create(&(sc_scene_desc){0}, &app->scene, err);
    for (int i = 0; st == SC_OK && i < d->input_count; ++i) {
        if (is_scene_file(d->inputs[i])) {
            bool has_camera = false;
            st = sc_scene_load_json(app->scene, d->inputs[i], &app->scene_camera, &has_camera, err);
            app->has_scene_camera |= has_camera;
            continue;
        }
        sc_object_desc od = {.file = d->inputs[i], .field = d->field, .alpha = (float)d->alpha};
        for (int k = 0; k < d->iso_count && k < SC_SCENE_MAX_ISOVALUES; ++k)
            od.isovalues[k] = d->iso[k];
        od.n_isovalues = d->iso_count < SC_SCENE_MAX_ISOVALUES ? d->iso_count : SC_SCENE_MAX_ISOVALUES;
        st = sc_scene_add(app->scene, &od, NULL, err);
    }
    sc_object_id ids[256];
    const int n = st == SC_OK ? sc_scene_objects(app->scene, ids, 256) : 0;
    for (int i = 0; st == SC_OK && i < n && i < 256; ++i) {
        sc_object_info info;
        sc_object_desc od;
        st = sc_scene_object_info(app->scene, ids[i], &info, err);
        if (st == SC_OK)
            st = sc_scene_object_desc(app->scene, ids[i], &od, err);
        if (st != SC_OK)
            break;
        app->volumes |= info.kind == SC_OBJECT_VOLUME;
        if (info.kind == SC_OBJECT_MODEL)
            app->ctl.surfaces = true;
        if (info.kind == SC_OBJECT_VOLUME && !app->volume && od.n_isovalues > 0) {
            app->volume = ids[i];
            app->ctl.iso_count = od.n_isovalues;
            for (int k = 0; k < od.n_isovalues; ++k)
                app->ctl.iso[k] = od.isovalues[k];
            app->ctl.field_min = info.field_min, app->ctl.field_max = info.field_max;
            app->ctl.alpha = od.alpha > 0 ? od.alpha : 1;
        }
    }
    if (st == SC_OK)
        st = sc_scene_bounds(app->scene, &app->ctl.bounds, err);
    const char *slash = strrchr(d->inputs[0], '/');
    snprintf(app->name, sizeof app->name, "%s%s", slash ? slash + 1 : d->inputs[0],
             d->input_count > 1 ? " + ..." : "");
    return st;
}

/* Pushes the sliders' isovalues and opacity into the volume object (no re-preprocessing). */
static sc_status update_volume(view_app *app, sc_error *err)
{
    sc_object_desc od;
    sc_status st = sc_scene_object_desc(app->scene, app->volume, &od, err);
    if (st != SC_OK)
        return st;
    /* od.field points into the scene, which the update may replace: pass a copy. */
    char field[256] = "";
    if (od.field)
        snprintf(field, sizeof field, "%s", od.field);
    od.field = od.field ? field : NULL;
    od.file = NULL;
    for (int k = 0; k < app->ctl.iso_count; ++k)
        od.isovalues[k] = app->ctl.iso[k];
    od.alpha = (float)app->ctl.alpha;
    return sc_scene_update(app->scene, app->volume, &od, err);
}

/* Renders, shows the frame in the window and updates the status line. */
static sc_stereo_layout stereo_layout(const view_app *app)
{
    return app->ctl.stereo == 2 ? SC_STEREO_SIDE_BY_SIDE : SC_STEREO_ANAGLYPH;
}

static double eye_separation(const view_app *app)
{
    const sc_camera *c = &app->ctl.camera;
    const double d = sqrt(pow(c->target.x - c->eye.x, 2) + pow(c->target.y - c->eye.y, 2) +
                          pow(c->target.z - c->eye.z, 2));
    return (app->ctl.eye_separation > 0 ? app->ctl.eye_separation : 1.0 / 30) * d;
}

/* Live stereo: the centre view rendered once and warped to both eyes (cyclops, docs/warp.md),
 * composed as the mode says and drawn into the window (each eye half as wide side by side). */
static sc_status render_stereo(view_app *app, sc_error *err)
{
    int fw, fh;
    glfwGetFramebufferSize(app->win.glfw, &fw, &fh);
    sc_camera cam = app->ctl.camera;
    cam.width = stereo_layout(app) == SC_STEREO_SIDE_BY_SIDE ? (fw > 1 ? fw / 2 : 1) : fw;
    cam.height = fh;
    const sc_renderer_desc rd = renderer_desc(app, cam.width, cam.height);
    const sc_stereo_desc sd = {.eye_separation = eye_separation(app), .warp = SC_STEREO_WARP_CYCLOPS};
    sc_stereo_pair_free(&app->pair);
    app->eye_sized = true;
    sc_status st = sc_stereo_render(app->renderer, &rd, app->scene, &cam, &sd, &app->pair, err);
    int w = 0, h = 0;
    uint8_t *img = st == SC_OK ? sc_stereo_compose(&app->pair, stereo_layout(app), &w, &h) : NULL;
    if (st == SC_OK && !img) {
        *err = (sc_error){
            .status = SC_ERR_NOMEM, .entity = -1, .message = "out of memory composing the stereo pair"};
        st = SC_ERR_NOMEM;
    }
    if (st == SC_OK)
        st = sc_gpu_present_rgba8(app->gpu, img, w, h, err);
    free(img);
    return st;
}

static sc_status render(view_app *app, sc_error *err)
{
    double t0 = now();
    const sc_frame *frame = NULL;
    sc_status st = SC_OK;
    if (app->ctl.stereo)
        st = render_stereo(app, err);
    else {
        if (app->eye_sized) { /* back from stereo: the window's size again */
            int fw, fh;
            glfwGetFramebufferSize(app->win.glfw, &fw, &fh);
            const sc_renderer_desc rd = renderer_desc(app, fw, fh);
            st = sc_renderer_configure(app->renderer, &rd, err);
            app->eye_sized = false;
        }
        if (st == SC_OK)
            st = sc_renderer_render(app->renderer, app->scene, &app->ctl.camera, &frame, err);
    }
    if (st != SC_OK)
        return st;
    app->frame = frame; /* stereo: none (its renders were eyes' and wider) */
    sc_gpu_context_swap(app->gpu);
    sc_view_hud *h = &app->hud;
    h->name = app->name;
    h->frame_ms = 1000 * (now() - t0);
    h->pass_count = 0;
    for (int i = 0; frame && i < sc_frame_pass_count(frame) && h->pass_count < SC_VIEW_HUD_MAX_PASSES;
         ++i, ++h->pass_count) {
        h->pass_name[i] = sc_frame_pass_name(frame, i);
        h->pass_ms[i] = sc_frame_pass_ms(frame, i);
    }
    h->aa = app->ctl.surfaces ? sc_view_aa_names[app->ctl.aa] : NULL;
    h->trim = app->ctl.surfaces ? sc_view_trim_names[app->ctl.trim] : NULL;
    h->iso = app->ctl.iso_count > 0;
    h->iso_index = app->ctl.iso_selected, h->iso_count = app->ctl.iso_count;
    h->iso_value = h->iso ? app->ctl.iso[app->ctl.iso_selected] : 0;
    h->alpha = app->ctl.alpha;
    h->stereo = app->ctl.stereo ? sc_view_stereo_names[app->ctl.stereo] : NULL;
    h->eye_separation = eye_separation(app);
    char title[1024];
    sc_view_hud_format(h, title, sizeof title);
    glfwSetWindowTitle(app->win.glfw, title);
    if (app->desc->script) /* a replay has no one to read the title: log it */
        printf("frame: %s\n", title);
    if (app->first_frame_s == 0)
        app->first_frame_s = now() - app->desc->launch_s;
    return SC_OK;
}

/* Window coordinates (GLFW's screen units) -> framebuffer pixel. */
static void to_pixel(const view_app *app, double x, double y, int *px, int *py)
{
    int ww, wh, fw, fh;
    glfwGetWindowSize(app->win.glfw, &ww, &wh);
    glfwGetFramebufferSize(app->win.glfw, &fw, &fh);
    *px = (int)floor(x * (ww > 0 ? (double)fw / ww : 1));
    *py = (int)floor(y * (wh > 0 ? (double)fh / wh : 1));
}

static sc_status pick(view_app *app, double x, double y, sc_error *err)
{
    int px, py;
    to_pixel(app, x, y, &px, &py);
    if (!app->frame) {
        printf("pick %d %d: not in stereo mode\n", px, py);
        return SC_OK;
    }
    int w, h;
    sc_frame_size(app->frame, &w, &h);
    if (px < 0 || py < 0 || px >= w || py >= h) {
        printf("pick %d %d: outside the window\n", px, py);
        return SC_OK;
    }
    sc_pick p;
    sc_status st = sc_frame_pick(app->frame, px, py, &p, err);
    if (st != SC_OK)
        return st;
    char line[512];
    if (!p.hit)
        snprintf(line, sizeof line, "pick %d %d: background", px, py);
    else {
        int n = snprintf(line, sizeof line,
                         "pick %d %d: object %u face %d uv %.9g %.9g position %.9g %.9g %.9g depth %.9g", px,
                         py, p.object, p.face, p.u, p.v, p.position.x, p.position.y, p.position.z, p.depth);
        if (p.has_field && n > 0 && (size_t)n < sizeof line)
            snprintf(line + n, sizeof line - (size_t)n, " field %.9g", p.field);
    }
    printf("%s\n", line);
    fflush(stdout);
    return SC_OK;
}

/* The frame as PNG + sidecar, exactly as `render -o PATH` writes them. */
static sc_status screenshot(view_app *app, const char *path, sc_error *err)
{
    char auto_path[1024];
    if (!path && !(path = next_name(app, ".png", auto_path, sizeof auto_path, err)))
        return SC_ERR_IO;
    if (!app->frame) { /* stereo: the composed pair, as `render --stereo` writes it */
        char paths[2][1024];
        const sc_status st = sc_stereo_write(&app->pair, stereo_layout(app), path, paths, err);
        if (st == SC_OK)
            printf("screenshot: wrote %s (stereo %s, eye separation %.9g)\n", paths[0],
                   sc_view_stereo_names[app->ctl.stereo], eye_separation(app));
        fflush(stdout);
        return st;
    }
    sc_output_files files;
    sc_status st = sc_frame_write(app->frame, &(sc_output_desc){.png = path}, &files, err);
    if (st == SC_OK) {
        printf("screenshot: wrote");
        for (int i = 0; i < files.count; ++i)
            printf(" %s", files.paths[i]);
        printf("\n");
        fflush(stdout);
    }
    return st;
}

/* Centres every see-through lens of the scene (a material program with a vec2 uniform "centre",
 * materials/lens.json, or "lens_pos", materials/fig54.json) at window pixel (x, y); uniforms
 * take effect in the next frame without recompiling. *moved: some material took it. */
static void move_lens(view_app *app, double x, double y, bool *moved)
{
    int ww, wh;
    glfwGetWindowSize(app->win.glfw, &ww, &wh);
    if (ww <= 0 || wh <= 0)
        return;
    const float centre[2] = {(float)(x / ww), (float)(1.0 - y / wh)}; /* [0,1]^2 of the viewport, y up */
    sc_object_id ids[256];
    const int n = sc_scene_objects(app->scene, ids, 256);
    for (int i = 0; i < n && i < 256; ++i) {
        sc_object_desc od;
        sc_material_desc md;
        sc_error e = {0};
        if (sc_scene_object_desc(app->scene, ids[i], &od, &e) != SC_OK || !od.material ||
            sc_scene_material_desc(app->scene, od.material, &md, &e) != SC_OK || !md.program)
            continue;
        /* A material without such a uniform refuses the value: not a lens. */
        if (sc_material_set(md.program, "centre", centre, 2, &e) == SC_OK ||
            sc_material_set(md.program, "lens_pos", centre, 2, &e) == SC_OK)
            *moved = true;
    }
}

/* Does one action; sets *changed to the SC_VIEW_CHANGED_* bits it caused. */
static sc_status act(view_app *app, const sc_view_action *a, unsigned *changed, sc_error *err)
{
    unsigned c = sc_view_controls_apply(&app->ctl, a);
    *changed |= c;
    sc_status st = SC_OK;
    if (c & SC_VIEW_CHANGED_VOLUME)
        st = update_volume(app, err);
    if (st == SC_OK && (c & SC_VIEW_CHANGED_SURFACE)) {
        int w, h;
        glfwGetFramebufferSize(app->win.glfw, &w, &h);
        app->eye_sized = false;
        sc_renderer_desc rd = renderer_desc(app, w, h);
        st = sc_renderer_configure(app->renderer, &rd, err);
    }
    if (st != SC_OK)
        return st;
    /* Picks and screenshots see the image of every action before them. */
    if ((a->kind == SC_VIEW_ACT_PICK || a->kind == SC_VIEW_ACT_SCREENSHOT) && *changed) {
        st = render(app, err);
        *changed = 0;
    }
    if (st != SC_OK)
        return st;
    switch (a->kind) {
    case SC_VIEW_ACT_PICK: return pick(app, a->a, a->b, err);
    case SC_VIEW_ACT_SCREENSHOT: return screenshot(app, a->path, err);
    case SC_VIEW_ACT_SAVE_CAMERA: return save_camera(app, a->path, err);
    case SC_VIEW_ACT_HELP: print_help(); return SC_OK;
    case SC_VIEW_ACT_QUIT: app->quit = true; return SC_OK;
    case SC_VIEW_ACT_LENS: {
        bool moved = false;
        move_lens(app, a->a, a->b, &moved);
        if (moved)
            *changed |= SC_VIEW_CHANGED_CAMERA; /* draw again */
        return SC_OK;
    }
    default: return SC_OK;
    }
}

/* Follows a framebuffer resize: the renderer and the camera take the new size. */
static sc_status resize(view_app *app, unsigned *changed, sc_error *err)
{
    int fw, fh;
    glfwGetFramebufferSize(app->win.glfw, &fw, &fh);
    const int w = app->ctl.camera.width, h = app->ctl.camera.height; /* the window's last size */
    if (fw <= 0 || fh <= 0)
        return SC_OK; /* minimised */
    if (fw == w && fh == h) {
        *changed |= SC_VIEW_CHANGED_CAMERA; /* exposed: draw again */
        return SC_OK;
    }
    app->ctl.camera.width = fw, app->ctl.camera.height = fh;
    sc_renderer_desc rd = renderer_desc(app, fw, fh);
    *changed |= SC_VIEW_CHANGED_CAMERA;
    return sc_renderer_configure(app->renderer, &rd, err);
}

static sc_status run_actions(view_app *app, sc_error *err)
{
    sc_view_action items[SC_VIEW_ACTIONS_MAX];
    unsigned changed = 0;
    sc_status st = SC_OK;
    if (app->win.resized) {
        app->win.resized = false;
        st = resize(app, &changed, err);
    }
    int n = sc_view_actions_take(&app->win.actions, items);
    for (int i = 0; i < n && st == SC_OK && !app->quit; ++i)
        st = act(app, &items[i], &changed, err);
    if (app->win.actions.dropped) {
        fprintf(stderr, "splinecast view: %d input events dropped (queue full)\n", app->win.actions.dropped);
        app->win.actions.dropped = 0;
    }
    if (st == SC_OK && changed && !app->quit)
        st = render(app, err);
    return st;
}

static void sleep_ms(double ms)
{
    struct timespec ts = {.tv_sec = (time_t)(ms / 1000), .tv_nsec = (long)(fmod(ms, 1000) * 1e6)};
    while (nanosleep(&ts, &ts) == -1 && errno == EINTR)
        ;
}

static sc_status run_script(view_app *app, const sc_view_script *s, sc_error *err)
{
    for (int i = 0; i < s->count && !app->quit; ++i) {
        const sc_view_script_event *ev = &s->events[i];
        glfwPollEvents(); /* keep the window responsive; its own input is ignored while replaying */
        app->win.actions.count = 0;
        if (ev->op == SC_VIEW_SCRIPT_WAIT) {
            sleep_ms(ev->wait_ms);
            continue;
        }
        int ww, wh;
        glfwGetWindowSize(app->win.glfw, &ww, &wh);
        sc_view_script_actions(ev, &app->win.cfg, wh, &app->win.actions);
        sc_status st = run_actions(app, err);
        if (st != SC_OK) {
            char where[300];
            snprintf(where, sizeof where, "%s", app->desc->script);
            if (err && !err->file[0]) {
                snprintf(err->file, sizeof err->file, "%s", where);
                err->line = ev->line;
            }
            return st;
        }
    }
    return SC_OK;
}

/* One full turn in n frames, each after a yaw step: every frame re-renders the scene. */
static sc_status run_bench(view_app *app, sc_error *err)
{
    int n = app->desc->bench_frames;
    double total = 0, worst = 0, best = 1e30;
    for (int i = 0; i < n; ++i) {
        sc_view_actions_push(&app->win.actions, (sc_view_action){.kind = SC_VIEW_ACT_ORBIT, .a = 360.0 / n});
        double t0 = now();
        sc_status st = run_actions(app, err);
        if (st != SC_OK)
            return st;
        double dt = now() - t0;
        total += dt, worst = fmax(worst, dt), best = fmin(best, dt);
        glfwPollEvents();
    }
    const int w = app->ctl.camera.width, h = app->ctl.camera.height;
    char table[2048];
    snprintf(table, sizeof table,
             "| model | size | frames | fps (mean) | frame ms mean / min / max | first frame s |\n"
             "|---|---|---|---|---|---|\n"
             "| %s | %dx%d | %d | %.2f | %.0f / %.0f / %.0f | %.2f |\n",
             app->name, w, h, n, n / total, 1000 * total / n, 1000 * best, 1000 * worst, app->first_frame_s);
    printf("%s", table);
    return SC_OK;
}

static sc_status start(view_app *app, sc_error *err)
{
    const sc_view_desc *d = app->desc;
    int w = d->width > 0 ? d->width : 1280, h = d->height > 0 ? d->height : 720;
    sc_status st = load_scene(app, err);
    if (st != SC_OK)
        return st;
    sc_view_input_cfg cfg;
    sc_view_input_defaults(&cfg);
    st = sc_view_window_open(&app->win, w, h, app->name, &cfg, app->volumes, &app->gpu, err);
    if (st != SC_OK)
        return st;
    glfwGetFramebufferSize(app->win.glfw, &w, &h);
    app->ctl.aa = index_of(d->aa, sc_view_aa_names);
    app->ctl.trim = index_of(d->trim, sc_view_trim_names);
    app->ctl.camera.width = w, app->ctl.camera.height = h;
    if (!sc_view_controls_view(&app->ctl, d->view ? d->view : "iso"))
        return sc_camera_view(d->view, (sc_vec3){0, 0, 0}, 1, w, h, &app->ctl.camera,
                              err); /* names the error */
    /* --camera wins over a scene file's camera, as in `render`. */
    const char *camera_from = d->camera_path          ? d->camera_path
                              : app->has_scene_camera ? "the scene's camera"
                                                      : NULL;
    if (d->camera_path) {
        st = sc_camera_load(d->camera_path, &app->ctl.camera, err);
        if (st != SC_OK)
            return st;
    } else if (app->has_scene_camera)
        app->ctl.camera = app->scene_camera;
    if (camera_from) {
        if (app->ctl.camera.width != w || app->ctl.camera.height != h)
            fprintf(stderr,
                    "splinecast view: %s is for %dx%d, the window is %dx%d: the aspect follows the window\n",
                    camera_from, app->ctl.camera.width, app->ctl.camera.height, w, h);
        app->ctl.camera.width = w, app->ctl.camera.height = h;
    }
    sc_renderer_desc rd = renderer_desc(app, w, h);
    st = sc_renderer_create(app->gpu, &rd, &app->renderer, err);
    if (st == SC_OK)
        st = render(app, err);
    if (st == SC_OK)
        fprintf(stderr, "splinecast view: %s %dx%d, first frame after %.2f s\n", app->name, w, h,
                app->first_frame_s);
    app->win.resized = false;
    return st;
}

int sc_view_run(const sc_view_desc *desc)
{
    view_app app = {.desc = desc};
    sc_error err = {0};
    sc_view_script script = {0};
    sc_status st = desc->script ? sc_view_script_load(desc->script, &script, &err) : SC_OK;
    if (st == SC_OK)
        st = start(&app, &err);
    if (st == SC_OK && desc->script)
        st = run_script(&app, &script, &err);
    else if (st == SC_OK && desc->bench_frames > 0)
        st = run_bench(&app, &err);
    else if (st == SC_OK) {
        print_help();
        while (st == SC_OK && !app.quit) {
            sc_view_window_wait(&app.win);
            st = run_actions(&app, &err);
        }
    }
    sc_view_script_free(&script);
    sc_stereo_pair_free(&app.pair);
    sc_renderer_destroy(app.renderer);
    sc_scene_destroy(app.scene);
    sc_gpu_context_destroy(app.gpu);
    sc_view_window_close(&app.win);
    return st == SC_OK ? 0 : fail(&err);
}
