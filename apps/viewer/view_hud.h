/* The viewer's status line — window title and, on changes, stdout: what is shown, frame rate,
 * per-pass GPU times and the current settings. A window title needs no font or overlay pass,
 * so the rendered image stays exactly what `render` draws. */
#ifndef SC_VIEW_HUD_H
#define SC_VIEW_HUD_H

#include <stdbool.h>
#include <stddef.h>

enum { SC_VIEW_HUD_MAX_PASSES = 16 };

typedef struct sc_view_hud {
    const char *name; /* what is shown (file or scene) */
    double frame_ms;  /* wall time of the last frame, render to swap */
    int pass_count;
    const char *pass_name[SC_VIEW_HUD_MAX_PASSES];
    double pass_ms[SC_VIEW_HUD_MAX_PASSES]; /* GPU time of each pass of the last frame */
    const char *aa, *trim;                  /* surface settings; NULL when the scene has no trimmed model */
    bool iso;                               /* the scene has an isosurface */
    double iso_value, alpha;
    int iso_index, iso_count; /* the selected isovalue of how many */
    const char *stereo;       /* stereo mode; NULL = off */
    double eye_separation;    /* stereo: model units */
} sc_view_hud;

/* "NAME | 3.2 fps (312 ms) | geometry 280.1 ms, composite 5.0 ms | aa coverage, trim kd | iso
 * 1/2 = 8 alpha 0.50 | stereo anaglyph, eye separation 0.12" into buf (always NUL-terminated, truncated to
 * cap). */
void sc_view_hud_format(const sc_view_hud *h, char *buf, size_t cap);

#endif
