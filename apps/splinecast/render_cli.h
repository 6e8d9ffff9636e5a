/* `splinecast render` and `splinecast iso` (and `demo`): one option set, one run on the public
 * API (scene -> renderer -> frame -> sc_frame_write), one output convention. */
#ifndef SC_APPS_RENDER_CLI_H
#define SC_APPS_RENDER_CLI_H

#include "splinecast/sc_renderer.h"
#include "splinecast/sc_scene.h"
#include "splinecast/sc_stereo.h"

#include <stdio.h>

enum { SC_CLI_MAX_INPUTS = 32 };

typedef struct sc_render_options {
    const char *cmd; /* "render" or "iso": names messages */
    const char *inputs[SC_CLI_MAX_INPUTS];
    int n_inputs;
    const char *output; /* -o OUT.png */
    int width, height;  /* --size WxH */
    int size_given;
    const char *camera_path;   /* --camera: a camera file or any sidecar */
    const char *view;          /* --view NAME, default iso */
    int fit, ortho;            /* --fit, --ortho */
    double zoom;               /* --zoom Z, default 1 */
    unsigned channels;         /* --buffers LIST -> SC_OUTPUT_CHANNEL bits */
    sc_renderer_desc renderer; /* --aa, --trim, --single-pass, --pixels-per-segment, --no-crack-fill */
    /* applied to every volume input */
    const char *field;                        /* --field NAME */
    double isovalues[SC_SCENE_MAX_ISOVALUES]; /* --iso V[,V...] */
    int n_isovalues;
    double alpha;                /* --alpha A */
    sc_volume_boundary boundary; /* --boundary MODE */
    /* --stereo LAYOUT (and --eye-separation, --convergence, --warp, --grid, --fill) */
    int stereo;
    const char *stereo_option; /* the first of the others given: an error without --stereo */
    sc_stereo_layout stereo_layout;
    sc_stereo_desc stereo_desc;
} sc_render_options;

void sc_render_options_defaults(sc_render_options *o, const char *cmd);
/* Consumes the option at argv[*i] (and its value), advancing *i. Returns 1 when it was one,
 * 0 when it is not an option of render/iso, 2 after printing a usage error. */
int sc_render_options_parse(sc_render_options *o, int argc, char **argv, int *i, void (*usage)(FILE *));
/* Usage lines of the options. */
const char *sc_render_options_help(void);
/* Loads the inputs, renders, writes OUT.png, OUT.json, OUT.<channel>.pfm; prints the "wrote"
 * line, warnings, and the sidecar with --json. Returns the exit status. */
int sc_render_run(const sc_render_options *o);

#endif
