/* Deferred shading of the warp in the target view: the frame is deferred-shaded, so the warp
 * keeps each surface's shading inputs — the G-buffer's opaque surface per pixel and every
 * A-buffer fragment's normal, albedo, roughness and metalness (warp_fragments.h) — and shades
 * them again as the target eye sees them before the grid warp and the ray casting move them.
 * View-dependent terms (the glass's GGX highlights) then sit where the rendered eye has them
 * instead of moving with the surface like the source view's (thesis §6.6.3 warps shaded
 * colours; its Sponza windows are lit without sharp highlights). Nothing is rendered again: the
 * inputs are the source frame's, at the source's pixels and depths. */
#ifndef SC_RENDER_WARP_FRAGMENTS_VIEW_H
#define SC_RENDER_WARP_FRAGMENTS_VIEW_H

#include "render/warp/stereo_camera.h"
#include "render/warp/warp_fragments.h"

/* The source image of the warp into `to`: out = layer (sRGB RGBA8, the opaque layer of `from`,
 * top row first) where a pixel's surface is shaded as `to` sees it (colour + to's shading - the
 * source's, in linear light), and every fragment's rgb = src_rgb + to's shading - the source's.
 * rig: the lights in to's eye space; NULL = f->rig (lights fixed to the camera, as the default
 * rig's). Without shading inputs (an unlit frame) out = layer and rgb = src_rgb. layer and out
 * may be the same. */
void sc_warp_fragments_view(sc_warp_fragments *f, const sc_stereo_view *from, const sc_stereo_view *to,
                            const sc_light_rig *rig, const uint8_t *layer, uint8_t *out);

#endif
