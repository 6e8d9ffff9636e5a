/* Exposure and tone mapping of linear radiance (thesis §5.5.5), C reference of
 * shaders/render/tonemap.glsl (same names, same formulas). The composite pass applies it to each
 * pixel's blended radiance just before the sRGB encoding: the colour target is 8-bit sRGB, so
 * the operator must see the linear value. */
#ifndef SC_RENDER_TONEMAP_H
#define SC_RENDER_TONEMAP_H

#include "splinecast/sc_renderer.h"

/* One channel: the operator of c * exposure (SC_TONEMAP_NONE: unchanged; the encoding clamps). */
double sc_tonemap_apply(sc_tonemap op, double exposure, double c);
/* "none", "reinhard", "aces"; NULL if out of range. */
const char *sc_tonemap_name(sc_tonemap op);

#endif
