/* Surface-estimation quadtrees of a depth buffer (thesis §6.5.1): the node layout shared by the
 * Didyk min/max baseline (quadtree_didyk.c), the cross-kernel and partial cross-kernel
 * reductions (cross_kernel.c), their GLSL mirror (quadtree_gpu.c, shaders/warp/quadtree.comp.glsl)
 * and the grid builder (warp_grid.c).
 *
 * Depth is stored as inverse eye depth w = 1/z (0 = background, a plane at infinity): w is an
 * affine function of the pixel position on every plane, so the collinearity test of eq. 6.1 is
 * exact for planes seen in perspective, and the disparity of a stereo warp is linear in w
 * (disparity = a + k w, k in pixels per unit of w). All tolerances are in disparity pixels
 * through k, so one tree serves both eyes of a cyclops warp (same |k|).
 *
 * The pyramid has one level per power of two: level 0 is the pixels, level l has
 * ceil(W / 2^l) x ceil(H / 2^l) nodes covering 2^l x 2^l pixels each (clipped at the image
 * border), up to the tile level (32 x 32 pixels = level 5). */
#ifndef SC_RENDER_WARP_QUADTREE_H
#define SC_RENDER_WARP_QUADTREE_H

#include <stddef.h>
#include <stdint.h>

enum {
    SC_WARP_TILE_LEVEL = 5, /* 32 x 32 pixel tiles */
    SC_WARP_LEVELS = SC_WARP_TILE_LEVEL + 1
};

/* Neighbour directions of the 8 connectedness bits (§6.5.1.2); bit d of a node's flags is set
 * when the node is connected to its neighbour in direction d. */
enum {
    SC_WARP_LEFT = 0,
    SC_WARP_RIGHT,
    SC_WARP_UP,
    SC_WARP_DOWN,
    SC_WARP_UP_LEFT,
    SC_WARP_UP_RIGHT,
    SC_WARP_DOWN_LEFT,
    SC_WARP_DOWN_RIGHT,
    SC_WARP_DIRECTIONS
};
extern const int sc_warp_dx[SC_WARP_DIRECTIONS], sc_warp_dy[SC_WARP_DIRECTIONS];

enum {
    SC_WARP_LINKS = 0xffu,     /* the 8 connectedness bits */
    SC_WARP_SURFACE = 1u << 8, /* every pixel below forms one connected, almost flat surface */
    SC_WARP_CROSS_OK = 1u << 9 /* level 0: both collinearity tests of the pixel's cross pass */
};

typedef enum sc_warp_reduction {
    SC_WARP_REDUCTION_PARTIAL_CROSS = 0, /* §6.5.1.2 (default) */
    SC_WARP_REDUCTION_CROSS,             /* §6.5.1.1 */
    SC_WARP_REDUCTION_DIDYK,             /* min/max disparity, Didyk et al. [37] (baseline) */
    SC_WARP_REDUCTION_COUNT
} sc_warp_reduction;

/* One quadtree node; the same 16 bytes in the GLSL buffer (std430). */
typedef struct sc_warp_node {
    uint32_t flags;   /* SC_WARP_* bits */
    float error;      /* largest |second difference| of w among the passed tests below (eq. 6.1) */
    float wmin, wmax; /* range of w below (Didyk's disparity range is k (wmax - wmin)) */
} sc_warp_node;

/* Parameters of the reductions. */
typedef struct sc_warp_params {
    float k;           /* disparity pixels per unit of w (|f_px * eye offset|); > 0 */
    float epsilon;     /* collinearity tolerance of eq. 6.2 in disparity pixels; 0 = 0.5 */
    float didyk_range; /* Didyk: a node is one cell while its disparity range k (wmax - wmin) is at
                          most this many pixels; 0 = 1 */
} sc_warp_params;

/* The pyramid: levels[l] points into nodes; level l is dims[l][0] x dims[l][1], row-major. */
typedef struct sc_warp_pyramid {
    int width, height;
    int dims[SC_WARP_LEVELS][2];
    size_t offset[SC_WARP_LEVELS]; /* first node of each level in nodes */
    size_t count;                  /* nodes of all levels */
    sc_warp_node *nodes;
} sc_warp_pyramid;

/* Sizes the levels and allocates the nodes (zeroed). Returns 0, or -1 when out of memory. */
int sc_warp_pyramid_init(sc_warp_pyramid *p, int width, int height);
void sc_warp_pyramid_free(sc_warp_pyramid *p);
static inline sc_warp_node *sc_warp_node_at(const sc_warp_pyramid *p, int level, int x, int y)
{
    return p->nodes + p->offset[level] + (size_t)y * (size_t)p->dims[level][0] + (size_t)x;
}

/* Level 0 from the inverse depths w (width x height, top row first): per pixel the collinearity
 * tests of eq. 6.1-6.2 along its row and column (CROSS_OK), the 8 connectedness bits, the error
 * and the range. A pixel is linked to its neighbour q = p + d when p-d, p, q or p, q, q+d are
 * collinear (a test reaching outside the image passes: it extrapolates linearly). */
void sc_warp_connectedness(const float *w, const sc_warp_params *params, sc_warp_pyramid *p);
/* One level up, level l -> l + 1 (l + 1 <= SC_WARP_TILE_LEVEL), with the rule of the reduction:
 * every node combines its (up to 4, fewer at the border) children c[TL, TR, BL, BR] (NULL where
 * the image ends). error, wmin and wmax are the max/min/max over the children; the flags come
 * from the reduction's rule below. */
void sc_warp_reduce_level(sc_warp_pyramid *p, int level, sc_warp_reduction reduction,
                          const sc_warp_params *params);
enum { SC_WARP_TL = 0, SC_WARP_TR, SC_WARP_BL, SC_WARP_BR };
/* Didyk et al.: SURFACE while the disparity range is within params->didyk_range. */
uint32_t sc_warp_merge_didyk(const sc_warp_node *n, const sc_warp_params *params);
/* Cross kernel (§6.5.1.1): SURFACE when every child is (pixels: CROSS_OK). */
uint32_t sc_warp_merge_cross(const sc_warp_node *const c[4], int child_level);
/* Partial cross kernel (§6.5.1.2): SURFACE when every child is and the children are linked to
 * each other (straight and diagonal); the node's links are the AND of its children's on that
 * side (diagonals: the corner child's). */
uint32_t sc_warp_merge_partial(const sc_warp_node *const c[4]);
/* Level 0 and every level up to the tiles. */
void sc_warp_build_quadtree(const float *w, const sc_warp_params *params, sc_warp_reduction reduction,
                            sc_warp_pyramid *p);
/* The default of a zero epsilon / didyk_range. */
float sc_warp_epsilon(const sc_warp_params *params);
float sc_warp_didyk_range(const sc_warp_params *params);

#endif
