/* Input mapping of the viewer: keys, mouse buttons and the wheel -> viewer actions, as pure
 * functions so that a window's events and a replayed script take the same path and tests can
 * check the mapping without a window (docs/viewer.md lists the bindings).
 *
 * Camera actions are expressed in the units of the public camera helpers (sc_camera.h): orbit
 * angles in degrees, pan in pixels, zoom as a distance factor. */
#ifndef SC_VIEW_INPUT_H
#define SC_VIEW_INPUT_H

#include <stdbool.h>

/* Keys the viewer binds. Printable keys are their lower-case ASCII code (GLFW's US-layout
 * names: 'a'..'z', '0'..'9', '[', ']', ',', '.', '-', '=', '/'); the others follow. */
typedef enum sc_view_key {
    SC_VIEW_KEY_NONE = 0,
    SC_VIEW_KEY_LEFT = 256,
    SC_VIEW_KEY_RIGHT,
    SC_VIEW_KEY_UP,
    SC_VIEW_KEY_DOWN,
    SC_VIEW_KEY_PAGE_UP,
    SC_VIEW_KEY_PAGE_DOWN,
    SC_VIEW_KEY_HOME,
    SC_VIEW_KEY_ESCAPE,
    SC_VIEW_KEY_F1,
    SC_VIEW_KEY_F12
} sc_view_key;

enum { SC_VIEW_MOD_SHIFT = 1, SC_VIEW_MOD_CTRL = 2, SC_VIEW_MOD_ALT = 4 };

typedef enum sc_view_button {
    SC_VIEW_BUTTON_LEFT = 0,
    SC_VIEW_BUTTON_RIGHT,
    SC_VIEW_BUTTON_MIDDLE
} sc_view_button;

typedef enum sc_view_action_kind {
    SC_VIEW_ACT_NONE = 0,
    SC_VIEW_ACT_ORBIT,       /* a, b = turn of the scene in degrees as dragged: right, down */
    SC_VIEW_ACT_PAN,         /* a, b = move of the scene right / down, window pixels */
    SC_VIEW_ACT_DOLLY,       /* a = factor the eye-target distance is divided by (> 1 = closer) */
    SC_VIEW_ACT_FIT,         /* fit the view to the scene bounds */
    SC_VIEW_ACT_VIEW,        /* view = named view ("iso", "front", ...), fitted */
    SC_VIEW_ACT_CYCLE_AA,    /* next anti-aliasing mode */
    SC_VIEW_ACT_CYCLE_TRIM,  /* next trimming method */
    SC_VIEW_ACT_ISO_STEP,    /* a = steps of the selected isovalue (1 step = 1 % of the field range) */
    SC_VIEW_ACT_ISO_SELECT,  /* select the next isovalue */
    SC_VIEW_ACT_ALPHA_STEP,  /* a = change of the isosurface opacity */
    SC_VIEW_ACT_PICK,        /* a, b = window pixel (x right, y down) */
    SC_VIEW_ACT_SCREENSHOT,  /* PNG + sidecar (the render sidecar) */
    SC_VIEW_ACT_SAVE_CAMERA, /* camera JSON (render --camera reads it) */
    SC_VIEW_ACT_HELP,        /* print the bindings */
    SC_VIEW_ACT_QUIT,
    SC_VIEW_ACT_LENS,          /* a, b = cursor window pixel (x right, y down), no button down: see-through
                                  lens materials (a vec2 uniform "centre" or "lens_pos") centre there */
    SC_VIEW_ACT_CYCLE_STEREO,  /* next stereo mode: off, anaglyph, side by side (docs/warp.md) */
    SC_VIEW_ACT_EYE_SEPARATION /* a = factor of the eye separation (> 1 = wider) */
} sc_view_action_kind;

typedef struct sc_view_action {
    sc_view_action_kind kind;
    double a, b;
    const char *view; /* SC_VIEW_ACT_VIEW: a static string */
    const char *path; /* SCREENSHOT, SAVE_CAMERA: where (the caller keeps it alive); NULL = next free name */
} sc_view_action;

/* Step sizes of the bindings (defaults: sc_view_input_defaults). */
typedef struct sc_view_input_cfg {
    double orbit_per_height; /* degrees of orbit for a drag across the window height (180) */
    double key_orbit;        /* degrees per arrow key press (15) */
    double key_pan;          /* window-height fraction per shift+arrow (0.1) */
    double dolly_per_notch;  /* distance factor per wheel notch or +/- key (1.1) */
    double click_slop;       /* a press and release closer than this many pixels is a click (3) */
    double alpha_step;       /* opacity per key press or wheel notch (0.05) */
} sc_view_input_cfg;

void sc_view_input_defaults(sc_view_input_cfg *cfg);

/* The action of a key press (or repeat) in a window `height` pixels high; kind NONE for an
 * unbound key. */
sc_view_action sc_view_map_key(const sc_view_input_cfg *cfg, int key, unsigned mods, int height);
/* The action of DY wheel notches (> 0 = away from the user). */
sc_view_action sc_view_map_wheel(const sc_view_input_cfg *cfg, double dy, unsigned mods);

/* Mouse state: a press starts a drag; moves while pressed orbit (left), pan (right, or left with
 * shift) or dolly (middle); a release that moved less than click_slop in all is a pick. */
typedef struct sc_view_mouse {
    bool down;
    sc_view_button button;
    unsigned mods;
    double x, y; /* last position */
    double press_x, press_y;
    double travel; /* largest distance from the press point so far */
    int height;    /* window height in pixels, set by the caller (> 0) */
} sc_view_mouse;

void sc_view_mouse_press(sc_view_mouse *m, sc_view_button b, unsigned mods, double x, double y);
sc_view_action sc_view_mouse_move(sc_view_mouse *m, const sc_view_input_cfg *cfg, double x, double y);
sc_view_action sc_view_mouse_release(sc_view_mouse *m, const sc_view_input_cfg *cfg, double x, double y);

/* Key names of the script format and the docs: "a", "[", "left", "page_up", "escape", "f1",
 * "plus" (= '='), "minus", ... Returns the key, or SC_VIEW_KEY_NONE for an unknown name. */
int sc_view_key_from_name(const char *name);

#endif
