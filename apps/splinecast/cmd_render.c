/* splinecast render FILE...|scene.json -o OUT.png — trimmed NURBS models (IGES), meshes (STL)
 * and NURBS volumes with --field/--iso in one image (render_cli.c); and splinecast demo, which
 * renders the bundled samples into a folder it creates. */
#include "apps_cmd.h"
#include "cli_util.h"
#include "render_cli.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static void usage(FILE *f)
{
    fprintf(f,
            "usage: splinecast render FILE...|SCENE.json -o OUT.png [options]\n\n"
            "FILE: .igs/.iges (trimmed NURBS), .stl (mesh), .xml/.vtu (NURBS volume; --field, --iso);\n"
            "SCENE.json: objects, materials, lights and camera (docs/scene.md).\n"
            "Writes OUT.png, OUT.json (camera, matrices, timings, counts) and OUT.<channel>.pfm.\n\n%s",
            sc_render_options_help());
}

/* Parses render's arguments into o; returns -1 to go on, else the exit status. */
static int parse(sc_render_options *o, int argc, char **argv, void (*use)(FILE *))
{
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            use(stdout);
            return 0;
        }
        if (sc_cli_common_option(argv[i]))
            continue;
        const int r = sc_render_options_parse(o, argc, argv, &i, use);
        if (r == 2)
            return 2;
        if (r == 1)
            continue;
        if (argv[i][0] == '-')
            return sc_cli_usage_error(o->cmd, "unknown option", argv[i], use);
        if (o->n_inputs == SC_CLI_MAX_INPUTS)
            return sc_cli_usage_error(o->cmd, "too many input files", argv[i], use);
        o->inputs[o->n_inputs++] = argv[i];
    }
    if (!o->n_inputs)
        return sc_cli_usage_error(o->cmd, "an input FILE is required", NULL, use);
    if (!o->output)
        return sc_cli_usage_error(o->cmd, "-o OUT.png is required", NULL, use);
    if (o->stereo_option && !o->stereo) /* it would be ignored: say so rather than draw one view */
        return sc_cli_usage_error(o->cmd, "a stereo option without --stereo LAYOUT", o->stereo_option, use);
    return -1;
}

int sc_cmd_render(int argc, char **argv)
{
    sc_render_options o;
    sc_render_options_defaults(&o, "render");
    const int r = parse(&o, argc, argv, usage);
    return r >= 0 ? r : sc_render_run(&o);
}

/* iso FILE --field NAME --iso V[,V...]: render of one volume with the volume options required. */
static void iso_usage(FILE *f)
{
    fprintf(f,
            "usage: splinecast iso FILE --field NAME --iso V[,V...] -o OUT.png [options]\n\n"
            "Isosurfaces of a NURBS-volume field (.xml G+Smo, .vtu), GPU ray casting (thesis ch. 4);\n"
            "the same outputs and options as `splinecast render`:\n\n%s",
            sc_render_options_help());
}

int sc_cmd_iso(int argc, char **argv)
{
    sc_render_options o;
    sc_render_options_defaults(&o, "iso");
    const int r = parse(&o, argc, argv, iso_usage);
    if (r >= 0)
        return r;
    if (o.n_inputs != 1 || !o.field || !o.n_isovalues)
        return sc_cli_usage_error("iso", "one FILE, --field and --iso are required", NULL, iso_usage);
    return sc_render_run(&o);
}

static void demo_usage(FILE *f)
{
    fprintf(f, "usage: splinecast demo [-o OUT.png] [--size WxH]\n\n"
               "Renders the bundled samples (samples/bracket.igs, 4 trimmed NURBS faces) to OUT.png\n"
               "(default out/demo.png), creating its folder.\n");
}

/* mkdir -p of the folder part of path. */
static int make_folder_of(const char *path)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (!slash)
        return 0;
    *slash = '\0';
    for (char *p = dir + 1; *p; ++p)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(dir, 0777) && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(dir, 0777) && errno != EEXIST ? -1 : 0;
}

/* The bundled sample, found from the working directory (make demo runs in the repository) or
 * from the source tree the binary was built from. */
int sc_cmd_demo(int argc, char **argv)
{
    sc_render_options o;
    sc_render_options_defaults(&o, "demo");
    o.output = "out/demo.png";
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            return demo_usage(stdout), 0;
        if (sc_cli_common_option(argv[i]))
            continue;
        const int r = sc_render_options_parse(&o, argc, argv, &i, demo_usage);
        if (r == 2)
            return 2;
        if (r == 0)
            return sc_cli_usage_error("demo", "unknown argument", argv[i], demo_usage);
    }
    static char sample[1024] = "samples/bracket.igs";
    FILE *f = fopen(sample, "rb");
    if (!f)
        snprintf(sample, sizeof sample, "%s/samples/bracket.igs", SC_SOURCE_DIR);
    else
        fclose(f);
    if (make_folder_of(o.output)) {
        fprintf(stderr, "splinecast demo: cannot create the folder of %s: %s\n", o.output, strerror(errno));
        return 1;
    }
    fprintf(stderr, "splinecast demo: rendering the bundled sample %s (4 trimmed NURBS faces) at %dx%d\n",
            sample, o.width, o.height);
    o.inputs[o.n_inputs++] = sample;
    return sc_render_run(&o);
}
