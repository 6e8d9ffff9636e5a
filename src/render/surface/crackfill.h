/* 2.5D crack detection and 3x3 image-space fill after Claux et al. [30], as the compositing
 * pass of thesis §3.6.3 uses it; C reference of shaders/surface/crackfill.comp.glsl.
 *
 * Trimmed B-rep models are not watertight (§2.1.3): between two faces that share an edge, a
 * pixel may see through a gap narrower than a pixel to the background or to a far surface. In
 * the depth image such a pixel is "behind" a continuous surface around it: two opposite
 * neighbours (horizontal, vertical or diagonal pair of the 3x3 kernel) are covered, have
 * similar depths (they lie on one locally continuous surface), and the pixel itself is empty or
 * markedly farther. The fill copies the attributes of the nearer neighbour of the best pair and
 * takes the pair's mean depth, moved towards the viewer by the model's object-space tolerance so
 * that A-buffer fragments of the same geometry (adjacent trimmed patches) do not also draw over
 * it. Only one-pixel gaps are detected — the 3x3 kernel's reach. A crack whose chosen neighbour
 * is itself a crack is left unfilled. */
#ifndef SC_RENDER_SURFACE_CRACKFILL_H
#define SC_RENDER_SURFACE_CRACKFILL_H

typedef struct sc_crackfill_desc {
    double similar;   /* |d_a - d_b| <= similar * d: neighbours on one surface (default 0.02) */
    double gap;       /* d_p >= (1 + gap) * max(d_a, d_b): pixel sees behind them (default 0.02) */
    double tolerance; /* object-space tolerance: the fill is moved this much closer (model units) */
} sc_crackfill_desc;

/* depth: linear eye depth, 0 = background (as the G-buffer stores it). For every pixel detected
 * as a crack, source[i] is set to the pixel index whose attributes fill it and depth_out[i] to
 * the fill depth; other pixels get source[i] = -1 and depth_out[i] = depth[i]. Returns the number
 * of filled pixels. depth_out must not alias depth. */
int sc_crackfill(const float *depth, int width, int height, const sc_crackfill_desc *d, float *depth_out,
                 int *source);

#endif
