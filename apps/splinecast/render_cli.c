#include "render_cli.h"

#include "cli_util.h"

#include "splinecast/sc_camera.h"
#include "splinecast/sc_frame.h"
#include "splinecast/sc_gpu.h"
#include "splinecast/sc_model.h"
#include "splinecast/sc_output.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void sc_render_options_defaults(sc_render_options *o, const char *cmd)
{
    memset(o, 0, sizeof *o);
    o->cmd = cmd;
    o->width = o->height = 512;
    o->view = "iso";
    o->zoom = 1.0;
    o->alpha = 1.0;
}

const char *sc_render_options_help(void)
{
    return "  -o OUT.png               output image (required); OUT.json gets the sidecar\n"
           "  --size WxH               image size in pixels (default 512x512, or the camera file's)\n"
           "  --view NAME              iso|front|back|left|right|top|bottom (default iso)\n"
           "  --camera FILE.json       a camera file or any sidecar OUT.json a command wrote\n"
           "  --fit                    fit the view to the scene (default without --camera)\n"
           "  --zoom Z                 Z times closer to the target\n"
           "  --ortho                  orthographic projection\n"
           "  --buffers LIST           depth,normal,albedo,objectid,faceid,uv,field -> OUT.<name>.pfm\n"
           "  --aa MODE                none | coverage (default: trim edges and silhouettes) | fxaa |\n"
           "                           ss:K (K x K trim samples per pixel; silhouettes stay aliased) |\n"
           "                           ssaa:K (the whole image at K x the size, box-filtered)\n"
           "  --trim METHOD            kd (default) | double-binary | curve-list\n"
           "  --single-pass            no pre-tessellation: levels clamp at the hardware limit\n"
           "  --pixels-per-segment P   tessellation target (default 4)\n"
           "  --no-crack-fill          skip the 2.5D crack detection and fill\n"
           "  --abuffer NAME           A-buffer strategy: PreSortCS (default), 'PreSortCS*', PreSortLF32,\n"
           "                           'PreSortLF32*', PostSort, PostMerge16; with 64-bit atomics "
           "PreSortLF,\n"
           "                           'PreSortLF*', 'PreSortLFMerge2*' (docs/abuffer.md; info --gpu lists "
           "them)\n"
           "  --saturation X           early-termination threshold of the '*' strategies in (0, 1), default "
           "0.98\n"
           "  --light-grid MODE        light culling (thesis 5.5.3): conservative | multisample | fullscreen "
           "|\n"
           "                           off (every light shades every pixel); default the probe's (info "
           "--gpu)\n"
           "  --tonemap OP             none (default) | reinhard | aces: tone mapping of the linear "
           "radiance\n"
           "  --exposure X             radiance scale before tone mapping (default 1)\n"
           "  --outline                post pass: one-pixel lines at silhouettes and face borders (CAD "
           "look)\n"
           "  --field NAME             volumes: the field (default the first)\n"
           "  --iso V[,V...]           volumes: isovalues (up to 8)\n"
           "  --alpha A                volumes: isosurface opacity in (0, 1] (default 1)\n"
           "  --boundary MODE          volumes: off (default) | opaque | transparent\n"
           "  --backend B              volumes: auto (default: C on every core on a software renderer,\n"
           "                           else the GPU) | gpu | cpu; the same ray caster and image\n"
           "  --stereo LAYOUT          sbs | tb | anaglyph | pair (OUT.left.png, OUT.right.png): a stereo\n"
           "                           pair with off-axis eyes converging at the target (docs/warp.md)\n"
           "  --eye-separation D       stereo: model units between the eyes (default 1/30 of --convergence)\n"
           "  --convergence D          stereo: distance of zero disparity (default the target's)\n"
           "  --warp MODE              stereo: none (render both eyes, default) | cyclops | alternate\n"
           "  --grid NAME              warp grid: irregular (default) | partial-cross | cross | didyk\n"
           "  --fill NAME              warp holes: pyramid (default) | stretch | rubber-sheets | none\n"
           "  --transparency NAME      warped A-buffer: raycast (default) | opaque-depth | nearest-depth\n"
           "  --json                   print the sidecar JSON to stdout (errors as JSON)\n"
           "  --progress               progress on stderr also when it is not a terminal\n"
           "  --strict                 exit 3 when there were warnings\n";
}

static int parse_aa(const char *v, sc_renderer_desc *d)
{
    static const char *const names[] = {"coverage", "none", "fxaa"};
    for (int k = 0; k < 3; ++k)
        if (!strcmp(v, names[k])) {
            d->aa = (sc_antialias)k;
            return 0;
        }
    const int whole = !strncmp(v, "ssaa:", 5), skip = whole ? 5 : 3;
    char *end;
    long k = whole || !strncmp(v, "ss:", 3) ? strtol(v + skip, &end, 10) : 0;
    if (k < 2 || k > 8 || *end)
        return -1;
    d->aa = whole ? SC_ANTIALIAS_SSAA : SC_ANTIALIAS_SUPERSAMPLE;
    d->aa_samples = (int)k;
    return 0;
}

static int parse_buffers(const char *v, unsigned *out)
{
    char list[256];
    snprintf(list, sizeof list, "%s", v);
    for (char *save = NULL, *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        const sc_channel c = sc_channel_from_name(tok);
        if (c == SC_CHANNEL_COUNT)
            return -1;
        *out |= SC_OUTPUT_CHANNEL(c);
    }
    return 0;
}

/* The stereo options (--stereo, --eye-separation, --convergence, --warp, --grid, --fill,
 * --transparency): 1 when a
 * is one (*why set on a bad value v), else 0. */
static int parse_stereo(sc_render_options *o, const char *a, const char *v, const char **why)
{
    static const char *const names[] = {"--stereo", "--eye-separation", "--convergence",  "--warp",
                                        "--grid",   "--fill",           "--transparency", NULL};
    int known = 0;
    for (int k = 0; names[k] && !known; ++k)
        known = !strcmp(a, names[k]);
    if (!known)
        return 0;
    if (!v) {
        *why = "option needs a value";
        return 1;
    }
    if (strcmp(a, "--stereo") && !o->stereo_option)
        o->stereo_option = a;
    if (!strcmp(a, "--stereo")) {
        o->stereo = 1;
        if (sc_stereo_layout_parse(v, &o->stereo_layout, NULL) != SC_OK)
            *why = "--stereo: expected sbs, tb, anaglyph or pair";
    } else if (!strcmp(a, "--eye-separation") || !strcmp(a, "--convergence")) {
        double *x = a[2] == 'e' ? &o->stereo_desc.eye_separation : &o->stereo_desc.convergence;
        if (sc_cli_parse_double(v, x) || !(*x > 0) || *x > 1e30)
            *why = a[2] == 'e' ? "--eye-separation: expected a positive distance"
                               : "--convergence: expected a positive distance";
    } else if (!strcmp(a, "--warp")) {
        if (sc_stereo_warp_parse(v, &o->stereo_desc.warp, NULL) != SC_OK)
            *why = "--warp: expected none, cyclops or alternate";
    } else if (!strcmp(a, "--grid")) {
        if (sc_stereo_grid_parse(v, &o->stereo_desc.grid, NULL) != SC_OK)
            *why = "--grid: expected irregular, partial-cross, cross or didyk";
    } else if (!strcmp(a, "--transparency")) {
        if (sc_stereo_transparency_parse(v, &o->stereo_desc.transparency, NULL) != SC_OK)
            *why = "--transparency: expected raycast, opaque-depth or nearest-depth";
    } else if (sc_stereo_fill_parse(v, &o->stereo_desc.fill, NULL) != SC_OK)
        *why = "--fill: expected pyramid, stretch, rubber-sheets or none";
    return 1;
}

int sc_render_options_parse(sc_render_options *o, int argc, char **argv, int *i, void (*usage)(FILE *))
{
    const char *a = argv[*i], *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    static const char *const flags[] = {"--fit",           "--ortho",   "--single-pass",
                                        "--no-crack-fill", "--outline", NULL};
    static const char *const valued[] = {"-o",
                                         "--size",
                                         "--view",
                                         "--camera",
                                         "--zoom",
                                         "--buffers",
                                         "--aa",
                                         "--trim",
                                         "--pixels-per-segment",
                                         "--field",
                                         "--iso",
                                         "--alpha",
                                         "--boundary",
                                         "--abuffer",
                                         "--saturation",
                                         "--backend",
                                         "--light-grid",
                                         "--tonemap",
                                         "--exposure",
                                         NULL};
    for (int k = 0; flags[k]; ++k)
        if (!strcmp(a, flags[k])) {
            o->fit |= k == 0, o->ortho |= k == 1, o->renderer.single_pass |= k == 2,
                o->renderer.no_crack_fill |= k == 3, o->renderer.outline |= k == 4;
            return 1;
        }
    const char *why = NULL;
    if (parse_stereo(o, a, v, &why)) {
        *i += v != NULL;
        return why ? sc_cli_usage_error(o->cmd, why, v ? v : a, usage) : 1;
    }
    int known = 0;
    for (int k = 0; valued[k] && !known; ++k)
        known = !strcmp(a, valued[k]);
    if (!known)
        return 0;
    if (!v)
        return sc_cli_usage_error(o->cmd, "option needs a value", a, usage);
    *i += 1;
    if (!strcmp(a, "-o")) {
        const size_t n = strlen(v);
        o->output = v;
        if (n < 5 || strcasecmp(v + n - 4, ".png"))
            why = "-o wants a file name ending in .png (OUT.json and OUT.<channel>.pfm go beside it)";
    } else if (!strcmp(a, "--size")) {
        if (sc_cli_parse_size(v, &o->width, &o->height))
            why = "--size: expected WxH with 1..16384 each, e.g. 256x256";
        o->size_given = 1;
    } else if (!strcmp(a, "--view"))
        o->view = v;
    else if (!strcmp(a, "--camera"))
        o->camera_path = v;
    else if (!strcmp(a, "--zoom")) {
        if (sc_cli_parse_double(v, &o->zoom) || !(o->zoom > 0) || o->zoom > 1e9)
            why = "--zoom: expected a positive number";
    } else if (!strcmp(a, "--buffers")) {
        if (parse_buffers(v, &o->channels))
            why = "--buffers: expected names of depth, normal, albedo, objectid, faceid, uv, field";
    } else if (!strcmp(a, "--aa")) {
        if (parse_aa(v, &o->renderer))
            why = "--aa: expected none, coverage, fxaa, ss:K or ssaa:K (K 2..8)";
    } else if (!strcmp(a, "--trim")) {
        static const char *const names[] = {"kd", "double-binary", "curve-list"};
        why = "--trim: expected kd, double-binary or curve-list";
        for (int k = 0; k < 3; ++k)
            if (!strcmp(v, names[k]))
                o->renderer.trimming = (sc_trimming)k, why = NULL;
    } else if (!strcmp(a, "--pixels-per-segment")) {
        if (sc_cli_parse_double(v, &o->renderer.pixels_per_segment) ||
            !(o->renderer.pixels_per_segment >= 0.25) || o->renderer.pixels_per_segment > 1000)
            why = "--pixels-per-segment: expected 0.25..1000";
    } else if (!strcmp(a, "--abuffer")) {
        if (sc_abuffer_insert_parse(v, &o->renderer.abuffer, NULL) != SC_OK)
            why = "--abuffer: unknown strategy (see --help)";
    } else if (!strcmp(a, "--tonemap")) {
        static const char *const ops[] = {"none", "reinhard", "aces"};
        int op = -1;
        for (int k = 0; k < 3; ++k)
            if (!strcmp(v, ops[k]))
                op = k;
        if (op < 0)
            why = "--tonemap: expected none, reinhard or aces";
        else
            o->renderer.tonemap = (sc_tonemap)op;
    } else if (!strcmp(a, "--exposure")) {
        double x = 0;
        if (sc_cli_parse_double(v, &x) || !(x > 0 && x < 1e30))
            why = "--exposure: expected a positive number, e.g. 1.5";
        o->renderer.exposure = (float)x;
    } else if (!strcmp(a, "--light-grid")) {
        if (sc_light_raster_parse(v, &o->renderer.light_grid, NULL) != SC_OK)
            why = "--light-grid: expected auto, conservative, multisample, fullscreen or off";
    } else if (!strcmp(a, "--saturation")) {
        double x = 0;
        if (sc_cli_parse_double(v, &x) || !(x > 0 && x < 1))
            why = "--saturation: expected a number in (0, 1), e.g. 0.98";
        o->renderer.abuffer_saturation = (float)x;
    } else if (!strcmp(a, "--backend")) {
        static const char *const names[] = {"auto", "gpu", "cpu"};
        why = "--backend: expected gpu, cpu or auto";
        for (int k = 0; k < 3; ++k)
            if (!strcmp(v, names[k]))
                o->renderer.volume_backend = (sc_volume_backend)k, why = NULL;
    } else if (!strcmp(a, "--field"))
        o->field = v;
    else if (!strcmp(a, "--iso")) {
        o->n_isovalues = sc_cli_parse_list(v, o->isovalues, SC_SCENE_MAX_ISOVALUES);
        if (o->n_isovalues < 1)
            why = "--iso: expected up to 8 numbers separated by commas";
    } else if (!strcmp(a, "--alpha")) {
        if (sc_cli_parse_double(v, &o->alpha) || !(o->alpha > 0 && o->alpha <= 1))
            why = "--alpha: expected a number in (0, 1]";
    } else {
        static const char *const modes[] = {"off", "opaque", "transparent"};
        why = "--boundary: expected off, opaque or transparent";
        for (int k = 0; k < 3; ++k)
            if (!strcmp(v, modes[k]))
                o->boundary = (sc_volume_boundary)k, why = NULL;
    }
    return why ? sc_cli_usage_error(o->cmd, why, v, usage) : 1;
}

static int is_scene_file(const char *path)
{
    const size_t n = strlen(path);
    return n > 5 && !strcasecmp(path + n - 5, ".json");
}

/* The scene of the inputs; *has_camera when a scene file brought one (into cam). */
static sc_status load_scene(const sc_render_options *o, sc_scene *scene, sc_camera *cam, bool *has_camera,
                            sc_error *err)
{
    *has_camera = false;
    for (int i = 0; i < o->n_inputs; ++i) {
        bool cam_here = false;
        sc_status st;
        if (is_scene_file(o->inputs[i]))
            st = sc_scene_load_json(scene, o->inputs[i], cam, &cam_here, err);
        else {
            sc_object_desc d = {.file = o->inputs[i],
                                .field = o->field,
                                .n_isovalues = o->n_isovalues,
                                .alpha = (float)o->alpha,
                                .boundary = o->boundary};
            memcpy(d.isovalues, o->isovalues, sizeof d.isovalues);
            st = sc_scene_add(scene, &d, NULL, err);
        }
        if (st != SC_OK)
            return st;
        *has_camera |= cam_here;
    }
    return SC_OK;
}

/* The camera the options describe: a scene file's or --camera's, else the named view fitted
 * to the scene; --size overrides a file's size; --fit refits, --zoom moves closer. */
static sc_status make_camera(const sc_render_options *o, sc_scene *scene, sc_camera *cam, bool from_scene,
                             sc_error *err)
{
    sc_box3 box;
    sc_status st = sc_scene_bounds(scene, &box, err);
    sc_camera named;
    if (st == SC_OK)
        st = sc_camera_view(o->view, (sc_vec3){0, 0, 0}, 1, o->width, o->height, &named, err);
    if (st != SC_OK)
        return st;
    const int from_file = from_scene || o->camera_path;
    if (!from_file)
        *cam = named;
    if (o->camera_path && (st = sc_camera_load(o->camera_path, cam, err)) != SC_OK)
        return st;
    if (o->size_given || !from_file)
        cam->width = o->width, cam->height = o->height;
    if (o->ortho && (st = sc_camera_set_orthographic(cam, 0, err)) != SC_OK)
        return st;
    if (o->fit || !from_file)
        sc_camera_fit_bounds(cam, box);
    if (o->zoom != 1.0)
        sc_camera_zoom(cam, o->zoom);
    return SC_OK;
}

/* What a partial import left out of the image, as `info` reports it: per model the skipped
 * entities and faces, then each skip (sc_model_warning: file:line, entity, reason). */
static void warn_skipped(const sc_render_options *o, sc_scene *scene)
{
    sc_object_id ids[256];
    const int n = sc_scene_objects(scene, ids, 256);
    for (int i = 0; i < n && i < 256; ++i) {
        const sc_model *m = sc_scene_object_model(scene, ids[i]);
        sc_object_desc d;
        if (!m || !sc_model_warning_count(m) || sc_scene_object_desc(scene, ids[i], &d, NULL) != SC_OK)
            continue;
        sc_cli_warn(o->cmd, "%s: partial import: %d entities skipped (%d faces)", d.file,
                    sc_model_warning_count(m), sc_model_skipped_faces(m));
        for (int k = 0; k < sc_model_warning_count(m); ++k) {
            sc_error e;
            char buf[1024];
            sc_model_warning(m, k, &e);
            sc_error_format(&e, buf, sizeof buf);
            sc_cli_warn(o->cmd, "%s", buf);
        }
    }
}

/* Warnings a user wants before trusting the image: isovalues outside a field's range. */
static void warn_isovalues(const sc_render_options *o, sc_scene *scene)
{
    sc_object_id ids[256];
    const int n = sc_scene_objects(scene, ids, 256);
    for (int i = 0; i < n && i < 256; ++i) {
        sc_object_info info;
        sc_object_desc d;
        if (sc_scene_object_info(scene, ids[i], &info, NULL) != SC_OK || info.kind != SC_OBJECT_VOLUME ||
            sc_scene_object_desc(scene, ids[i], &d, NULL) != SC_OK)
            continue;
        for (int k = 0; k < d.n_isovalues; ++k)
            if (d.isovalues[k] < info.field_min || d.isovalues[k] > info.field_max)
                sc_cli_warn(o->cmd,
                            "%s: isovalue %g is outside the range [%g, %g] of field '%s': no isosurface",
                            d.file, d.isovalues[k], info.field_min, info.field_max, d.field);
    }
}

/* --stereo: the pair through sc_stereo_render, written in the layout; releases r, gpu, scene. */
static int render_stereo(const sc_render_options *o, sc_renderer *r, const sc_renderer_desc *rd,
                         sc_scene *scene, const sc_camera *cam, sc_gpu_context *gpu)
{
    sc_error err = {0};
    sc_stereo_pair pair = {0};
    char paths[2][1024];
    sc_status st = sc_stereo_render(r, rd, scene, cam, &o->stereo_desc, &pair, &err);
    if (st == SC_OK)
        st = sc_stereo_write(&pair, o->stereo_layout, o->output, paths, &err);
    if (st == SC_OK) {
        const sc_stereo_stats *s = &pair.stats;
        fprintf(stderr,
                "splinecast %s: stereo %dx%d per eye, shifts %d/%d px; render %.1f ms, grid %.1f ms "
                "(%zu cells), warp %.1f ms (%zu triangles), hole fill %.1f ms (%ld holes)\n  wrote %s%s%s\n",
                o->cmd, pair.width, pair.height, s->shift_px[0], s->shift_px[1], s->render_ms,
                s->preprocess_ms, s->cells, s->warp_ms, s->triangles, s->fill_ms, s->holes, paths[0],
                paths[1][0] ? " " : "", paths[1]);
    }
    sc_stereo_pair_free(&pair);
    sc_renderer_destroy(r);
    sc_gpu_context_destroy(gpu);
    sc_scene_destroy(scene);
    return st == SC_OK ? 0 : sc_cli_fail(o->cmd, &err);
}

int sc_render_run(const sc_render_options *o)
{
    sc_error err = {0};
    sc_scene *scene = NULL;
    sc_gpu_context *gpu = NULL;
    sc_renderer *r = NULL;
    const sc_frame *frame = NULL;
    sc_camera cam;
    bool scene_camera = false;
    int volumes = 0;
    const double t0 = sc_cli_now();
    sc_status st = sc_scene_create(
        &(sc_scene_desc){.progress = sc_cli_progress, .progress_user = (void *)o->cmd}, &scene, &err);
    if (st == SC_OK)
        st = load_scene(o, scene, &cam, &scene_camera, &err);
    if (st == SC_OK)
        st = make_camera(o, scene, &cam, scene_camera, &err);
    const double t_import = sc_cli_now();
    if (st == SC_OK) {
        sc_object_id ids[256];
        const int n = sc_scene_objects(scene, ids, 256);
        for (int i = 0; i < n && i < 256; ++i) {
            sc_object_info info;
            volumes +=
                sc_scene_object_info(scene, ids[i], &info, NULL) == SC_OK && info.kind == SC_OBJECT_VOLUME;
        }
        warn_skipped(o, scene);
        warn_isovalues(o, scene);
        if (sc_camera_check(&cam) & SC_CAMERA_WARN_UP_PARALLEL)
            sc_cli_warn(o->cmd,
                        "the camera's up vector is parallel to its view direction: the roll is arbitrary");
    }
    if (st == SC_OK)
        st = sc_gpu_context_create(&(sc_gpu_desc){.volumes = volumes > 0}, &gpu, &err);
    sc_renderer_desc rd = o->renderer;
    rd.width = cam.width, rd.height = cam.height;
    rd.progress = sc_cli_progress, rd.progress_user = (void *)o->cmd;
    if (st == SC_OK)
        st = sc_renderer_create(gpu, &rd, &r, &err);
    if (st == SC_OK && o->stereo)
        return sc_cli_exit(render_stereo(o, r, &rd, scene, &cam, gpu));
    if (st == SC_OK)
        st = sc_renderer_render(r, scene, &cam, &frame, &err);
    const double t_render = sc_cli_now();
    sc_cli_progress_end();
    if (st == SC_OK) {
        sc_frame_stats fs;
        sc_frame_get_stats(frame, &fs);
        if (fs.covered_pixels == 0 && fs.partial_fragments == 0)
            sc_cli_warn(o->cmd, "the camera sees nothing: every pixel is background");
    }
    sc_output_files files = {0};
    if (st == SC_OK) {
        char *warnings = sc_cli_warnings_json();
        char extra[4096];
        snprintf(extra, sizeof extra,
                 "{\"command\": \"%s\", \"import_s\": %.6f, \"render_s\": %.6f, \"warnings\": %s}", o->cmd,
                 t_import - t0, t_render - t_import, warnings ? warnings : "[]");
        free(warnings);
        st = sc_frame_write(frame,
                            &(sc_output_desc){.png = o->output, .channels = o->channels, .extra = extra},
                            &files, &err);
    }
    if (st == SC_OK) {
        fprintf(stderr,
                "splinecast %s: %dx%d in %.2f s (import and preprocessing %.2f s); GPU passes:", o->cmd,
                cam.width, cam.height, t_render - t_import, t_import - t0);
        for (int i = 0; i < sc_frame_pass_count(frame); ++i)
            fprintf(stderr, " %s %.1f ms", sc_frame_pass_name(frame, i), sc_frame_pass_ms(frame, i));
        fprintf(stderr, "\n  wrote");
        for (int i = 0; i < files.count; ++i)
            fprintf(stderr, " %s", files.paths[i]);
        fprintf(stderr, "\n");
        if (sc_cli_json()) {
            char *text = sc_frame_sidecar(frame, NULL);
            if (text)
                printf("%s\n", text);
            free(text);
        }
    }
    sc_renderer_destroy(r);
    sc_gpu_context_destroy(gpu);
    sc_scene_destroy(scene);
    return sc_cli_exit(st == SC_OK ? 0 : sc_cli_fail(o->cmd, &err));
}
