/* What the viewer's actions change: the camera (public sc_camera helpers), the surface
 * settings (anti-aliasing mode, trimming method) and the volume settings (isovalues, opacity).
 * Applying an action says which of them changed, so the caller re-renders only then and
 * rebuilds only what the change needs (thesis §4.6.1.1: a new isovalue only changes which
 * cells the culling keeps; no preprocessing is redone). */
#ifndef SC_VIEW_CONTROLS_H
#define SC_VIEW_CONTROLS_H

#include "view_input.h"

#include "splinecast/sc_camera.h"

enum { SC_VIEW_MAX_ISO = 16 };

/* What an action changed (bit flags). */
enum {
    SC_VIEW_CHANGED_CAMERA = 1,
    SC_VIEW_CHANGED_SURFACE = 2, /* aa or trim: the surface objects' renderer settings */
    SC_VIEW_CHANGED_VOLUME = 4,  /* isovalues or opacity: the volume objects' uniforms */
    SC_VIEW_CHANGED_STEREO = 8   /* stereo mode or eye separation */
};

typedef struct sc_view_controls {
    sc_camera camera;
    sc_box3 bounds; /* the scene's, for fit and named views */
    int aa, trim;   /* indices into sc_view_aa_names / sc_view_trim_names */
    bool surfaces;  /* the scene has trimmed models: aa/trim apply */
    int iso_count;  /* 0 when the scene has no isosurfaces */
    double iso[SC_VIEW_MAX_ISO];
    int iso_selected;
    double field_min, field_max; /* the field's range: slider limits and step (1 % of it) */
    double alpha;                /* isosurface opacity in [0.05, 1] */
    int stereo;                  /* index into sc_view_stereo_names: 0 = off */
    double eye_separation;       /* stereo: fraction of the eye-target distance; 0 = 1/30 (the
                                    sc_stereo default) */
} sc_view_controls;

/* The modes `a` and `t` cycle through, NULL-terminated; the first is the default. */
extern const char *const sc_view_aa_names[];
extern const char *const sc_view_trim_names[];
/* The stereo modes `v` cycles through: "off", "anaglyph", "sbs" (each eye warped from the centre
 * view, sc_stereo.h). */
extern const char *const sc_view_stereo_names[];

/* Applies a camera or settings action; returns SC_VIEW_CHANGED_* bits (0 for actions that are
 * not about camera or settings: pick, screenshot, ...). A named view keeps the window size. */
unsigned sc_view_controls_apply(sc_view_controls *c, const sc_view_action *a);
/* Fits the camera to the bounds from the named view (e.g. "iso"); false for an unknown name. */
bool sc_view_controls_view(sc_view_controls *c, const char *name);

#endif
