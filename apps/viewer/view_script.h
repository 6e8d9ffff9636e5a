/* The `splinecast view --script FILE` format: one input event per line, replayed through the
 * same input mapping as the window's own events (docs/viewer.md "Script format").
 *
 *   # comment                      blank lines and text after '#' are ignored
 *   key NAME                       a key press; NAME as in docs/viewer.md, modifiers "shift+",
 *                                  "ctrl+", "alt+" in front (e.g. "shift+left", "ctrl+]")
 *   drag BUTTON X0 Y0 X1 Y1 [N]    press BUTTON (left|right|middle, modifiers as for keys) at
 *                                  (X0,Y0), move in N steps (default 8) to (X1,Y1), release;
 *                                  window pixels, y down
 *   wheel DY [ctrl|shift]          scroll DY notches (may be fractional; > 0 = away from the
 *                                  user: zoom in); ctrl = isovalue slider, shift = opacity
 *   pick X Y                       a click without movement at (X,Y): prints the pick line
 *   hover X Y                      the cursor moves to (X,Y) with no button down (the lens)
 *   screenshot PATH.png            the image as PNG + PATH.json sidecar (the render sidecar)
 *   camera PATH.json               the camera as JSON (render --camera reads it)
 *   wait MS                        pause MS milliseconds (0..60000)
 *
 * The replay ends after the last line; the viewer then exits. */
#ifndef SC_VIEW_SCRIPT_H
#define SC_VIEW_SCRIPT_H

#include "view_actions.h"

#include "splinecast/sc_status.h"

typedef enum sc_view_script_op {
    SC_VIEW_SCRIPT_KEY = 0,
    SC_VIEW_SCRIPT_DRAG,
    SC_VIEW_SCRIPT_WHEEL,
    SC_VIEW_SCRIPT_PICK,
    SC_VIEW_SCRIPT_SCREENSHOT,
    SC_VIEW_SCRIPT_CAMERA,
    SC_VIEW_SCRIPT_WAIT,
    SC_VIEW_SCRIPT_HOVER
} sc_view_script_op;

typedef struct sc_view_script_event {
    sc_view_script_op op;
    int line;              /* 1-based line of the script it came from */
    sc_view_key key;       /* KEY */
    unsigned mods;         /* KEY: SC_VIEW_MOD_* */
    sc_view_button button; /* DRAG */
    double x0, y0, x1, y1; /* DRAG from/to; WHEEL, PICK and HOVER use x0, y0 */
    int steps;             /* DRAG motion events, >= 1 */
    double wheel;          /* WHEEL notches */
    int wheel_at;          /* WHEEL: x0, y0 were given */
    double wait_ms;        /* WAIT */
    char *path;            /* SCREENSHOT, CAMERA (malloc'ed) */
} sc_view_script_event;

typedef struct sc_view_script {
    sc_view_script_event *events;
    int count;
} sc_view_script;

/* Parses script text; `name` is the file name errors are reported against (err->file, ->line).
 * On failure *out is left empty. */
sc_status sc_view_script_parse(const char *text, const char *name, sc_view_script *out, sc_error *err);
/* Reads and parses a file. */
sc_status sc_view_script_load(const char *path, sc_view_script *out, sc_error *err);
/* The actions of one KEY, DRAG, WHEEL or PICK event, through the same mouse and key mapping as
 * the window's events (a pick is a press and release in place, a drag a press, `steps` moves and
 * a release); window_height scales drags as the window's does. SCREENSHOT and CAMERA become
 * their actions with ev->path; WAIT adds nothing (the caller pauses). */
void sc_view_script_actions(const sc_view_script_event *ev, const sc_view_input_cfg *cfg, int window_height,
                            sc_view_actions *q);
/* Accepts an empty (zeroed) script. */
void sc_view_script_free(sc_view_script *s);

#endif
