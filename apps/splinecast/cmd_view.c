/* splinecast view FILE...|scene.json [options] — the interactive viewer (apps/viewer,
 * docs/viewer.md). This file only parses the command line. Built without GLFW (SC_HAVE_VIEWER
 * undefined), the command says so. */
#include "apps_cmd.h"

#include <stdio.h>

#ifndef SC_HAVE_VIEWER
int sc_cmd_view(int argc, char **argv)
{
    (void)argc, (void)argv;
    fprintf(stderr, "splinecast view: this splinecast was built without the viewer (GLFW 3 was not found "
                    "when it was configured, or -DSC_VIEWER=OFF); install libglfw3-dev and reconfigure\n");
    return 2;
}
#else
#include "cli_util.h"

#include "view_app.h"
#include "view_controls.h"

#include <stdlib.h>
#include <string.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: splinecast view FILE...|scene.json [options]\n"
               "  models (IGES, STL/OBJ/PLY/glTF meshes, G+Smo XML or VTU volumes) and scene files\n"
               "  (docs/scene.md), all in one scene\n\n"
               "  --size WxH               window size in pixels (default 1280x720)\n"
               "  --camera FILE.json       start camera: a render sidecar or a saved camera\n"
               "  --view NAME              start view: iso (default), front, back, left, right, top, bottom\n"
               "  --aa MODE                coverage (default) | none | fxaa | ss:4\n"
               "  --trim METHOD            kd (default) | double-binary | curve-list\n"
               "  --field NAME             volumes: the field shown (default the first)\n"
               "  --iso V[,V...]           volumes: isovalues (up to 8)\n"
               "  --alpha A                volumes: isosurface opacity (0, 1], default 1\n"
               "  --script FILE            replay the input events of FILE, then exit\n"
               "  --bench-frames N         render N frames orbiting once around, print the frame rate\n"
               "                           and the time to the first frame, exit\n"
               "  --out-dir DIR            where the s and c keys write (default .)\n\n"
               "Keys, mouse and the script format: docs/viewer.md ('h' in the window lists the keys).\n");
}

static bool in_list(const char *v, const char *const *names)
{
    for (int i = 0; names[i]; ++i)
        if (!strcmp(v, names[i]))
            return true;
    return false;
}

/* "8,20.5" -> values; false for an empty, malformed or too long list. */
static bool parse_values(const char *s, double *out, int max, int *n)
{
    *n = 0;
    for (const char *p = s;;) {
        if (*n == max)
            return false;
        char buf[64];
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof buf)
            return false;
        memcpy(buf, p, len);
        buf[len] = '\0';
        if (sc_cli_parse_double(buf, &out[*n]))
            return false;
        ++*n;
        if (!p[len])
            return true;
        p += len + 1;
    }
}

int sc_cmd_view(int argc, char **argv)
{
    double launch = sc_cli_now();
    static const char *inputs[64];
    double iso[SC_VIEW_MAX_ISO];
    sc_view_desc d = {.inputs = inputs, .iso = iso, .launch_s = launch};
    for (int i = 1; i < argc; ++i) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        bool bad = false;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            usage(stdout);
            return 0;
        } else if (o[0] != '-') {
            if (d.input_count == (int)(sizeof inputs / sizeof inputs[0])) {
                fprintf(stderr, "splinecast view: more than %d files\n", d.input_count);
                return 2;
            }
            inputs[d.input_count++] = o;
            continue;
        } else if (!v) {
            bad = true;
        } else if (!strcmp(o, "--size"))
            bad = sc_cli_parse_size(v, &d.width, &d.height) != 0;
        else if (!strcmp(o, "--camera"))
            d.camera_path = v;
        else if (!strcmp(o, "--view"))
            d.view = v;
        else if (!strcmp(o, "--aa"))
            bad = !in_list(v, sc_view_aa_names), d.aa = v;
        else if (!strcmp(o, "--trim"))
            bad = !in_list(v, sc_view_trim_names), d.trim = v;
        else if (!strcmp(o, "--field"))
            d.field = v;
        else if (!strcmp(o, "--iso"))
            bad = !parse_values(v, iso, 8, &d.iso_count);
        else if (!strcmp(o, "--alpha"))
            bad = sc_cli_parse_double(v, &d.alpha) || !(d.alpha > 0 && d.alpha <= 1);
        else if (!strcmp(o, "--script"))
            d.script = v;
        else if (!strcmp(o, "--bench-frames")) {
            char *end;
            long n = strtol(v, &end, 10);
            bad = *end || n < 1 || n > 100000;
            d.bench_frames = (int)n;
        } else if (!strcmp(o, "--out-dir"))
            d.out_dir = v;
        else {
            fprintf(stderr, "splinecast view: unknown option '%s'\n", o);
            usage(stderr);
            return 2;
        }
        if (bad) {
            fprintf(stderr, "splinecast view: %s: bad or missing value (see splinecast view --help)\n", o);
            return 2;
        }
        ++i;
    }
    if (d.input_count == 0) {
        usage(stderr);
        return 2;
    }
    if (d.script && d.bench_frames) {
        fprintf(stderr, "splinecast view: --script and --bench-frames exclude each other\n");
        return 2;
    }
    return sc_view_run(&d);
}
#endif
