/* Writes G-buffer channels to files for inspection (`--buffers`): float channels as PFM (depth:
 * 1 channel; normal: 3; uv: 3 with b = 0), 8-bit ones as PNG (albedo: RGB; material: roughness,
 * metalness, 0), ids as PNG with one distinct colour per face id (black where there is none). */
#ifndef SC_RENDER_GBUFFER_SAVE_H
#define SC_RENDER_GBUFFER_SAVE_H

#include "render/gbuffer.h"

sc_status sc_gbuffer_save(const sc_gbuffer *gb, sc_gbuffer_channel channel, const char *path, sc_error *err);

#endif
