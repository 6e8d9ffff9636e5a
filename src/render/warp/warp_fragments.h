/* The A-buffer of a source view as the warp reads it (thesis §6.5.2, §6.6.3): per pixel the
 * transparent and partially covered fragments, shaded in the source view as the compositor
 * shades them, nearest first, each extruded in depth into a box so that adjacent fragments of one
 * surface form a watertight shell for the rays of the target view.
 *
 * The grid warp moves the opaque layer — the G-buffer's shaded surface (or the background) without
 * the fragments in front of it. The compositor does not keep that layer, so where fragments lie
 * in front of it it is shaded again in C from the read-back G-buffer. */
#ifndef SC_RENDER_WARP_FRAGMENTS_H
#define SC_RENDER_WARP_FRAGMENTS_H

#include "render/abuffer_reference.h"
#include "render/frame.h"
#include "render/shading.h"

#include <stdbool.h>
#include <stdint.h>

/* A surface point's shading inputs (the G-buffer's or an A-buffer record's) and its colour in
 * the source view; depth 0 = background. A target view adds the difference of its own shading to
 * the colour the source had there (sc_warp_fragments_view), so that what the compositor did
 * besides shading (FXAA, merged partial coverage) stays. */
typedef struct sc_warp_surface {
    float depth; /* eye depth */
    float normal[3];
    float roughness, metalness;
    float albedo[3];
    float src_shade[3]; /* linear, shaded in the source view */
} sc_warp_surface;

typedef struct sc_warp_fragment {
    float w;      /* 1 / eye depth */
    float extent; /* the box is [w - extent, w + extent] */
    float rgb[3]; /* linear, as seen from the view warped to (sc_warp_fragments_view); as read:
                     the source view's */
    float alpha;
    int object_id, face_id;
    float src_rgb[3];   /* rgb in the source view (partial fragments of one surface merged) */
    sc_warp_surface in; /* of the surface's nearest record */
} sc_warp_fragment;

typedef struct sc_warp_fragments {
    int width, height;
    uint32_t *first; /* width * height + 1: pixel i (top row first) owns frags[first[i] .. first[i + 1]) */
    sc_warp_fragment *frags; /* per pixel by decreasing w (front to back) */
    float *opaque;           /* 3 per pixel: the opaque layer (linear), where a pixel has fragments */
    size_t count;
    sc_abuffer_blend_rule rule; /* the compositor's termination rule */
    sc_warp_surface *surface;   /* per pixel; NULL when the frame was unlit (nothing to shade again) */
    sc_light *lights;           /* the source frame's lights (eye space), owned */
    sc_light_rig rig;           /* of lights */
} sc_warp_fragments;

/* Front-to-back blending state of one pixel (eq. 5.1) under the compositor's termination rule. */
typedef struct sc_warp_blend {
    float acc[3], transmittance;
    bool saturated, done;
} sc_warp_blend;

/* Reads the frame's A-buffer after a render, shades every fragment in C (render/shading.h with
 * the frame's lights), merges consecutive partial fragments of one surface as the compositor does
 * (coverage max(a1, a2)) and extrudes them (sc_warp_fragments_extrude). An empty set when the
 * frame used no A-buffer. SC_ERR_UNSUPPORTED for 64-bit-link strategies. */
sc_status sc_warp_fragments_read(const sc_frame *frame, sc_warp_fragments *out, sc_error *err);
/* Sets every fragment's extent to the largest |w difference| to the fragment of the same surface
 * (object and face, within SC_ABUFFER_SAME_SURFACE relative depth) in the 4-neighbour pixels: a
 * ray crossing the surface between two pixel centres then meets a box, and a box reaches the
 * centres of its neighbours, so the next pixel's fragment of that surface lies inside it. */
void sc_warp_fragments_extrude(sc_warp_fragments *f);
/* Keeps columns [x0, x0 + width) (the crop of an eye rendered wider). -1 when out of memory. */
int sc_warp_fragments_crop(sc_warp_fragments *f, int x0, int width);
/* b = a deep copy of a (every array, the lights too). -1 when out of memory (b is then empty). */
int sc_warp_fragments_copy(const sc_warp_fragments *a, sc_warp_fragments *b);
void sc_warp_fragments_free(sc_warp_fragments *f);

/* Blends one more fragment (straight colour, alpha); sets b->done when nothing behind shows. */
void sc_warp_blend_add(sc_warp_blend *b, const float rgb[3], float alpha, sc_abuffer_blend_rule rule);
/* sRGB 8-bit -> linear (IEC 61966-2-1), the inverse of sc_srgb_encode. */
float sc_warp_srgb_decode(uint8_t v);
/* b's colour over back (linear), sRGB-encoded into out[0..2]. */
void sc_warp_blend_finish(const sc_warp_blend *b, const float back[3], uint8_t out[3]);

/* The opaque layer from the final image (sRGB RGBA8, in place): pixels with fragments in front of
 * the opaque depth (depth: eye depth, 0 = background) take f->opaque. */
void sc_warp_fragments_opaque_layer(const sc_warp_fragments *f, const float *depth, uint8_t *rgba);
/* Baseline of Fig. 6.7d: depth[i] becomes the nearest of the opaque depth and the fragments. */
void sc_warp_fragments_nearest_depth(const sc_warp_fragments *f, float *depth);

#endif
