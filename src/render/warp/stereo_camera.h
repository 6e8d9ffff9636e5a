/* Stereo eye cameras with off-axis frusta, and the combined warp matrix between two views
 * (thesis §6.6.1).
 *
 * An eye is the centre camera moved by `offset` model units along its right axis (parallel
 * view axes), its image shifted by sigma = f_px * offset / convergence pixels so that the plane at
 * the convergence distance has zero disparity: px = cx + f X / z + sigma. The public renderer
 * draws symmetric frusta only, so an eye is rendered |sigma| pixels wider on each side and
 * cropped; sigma is rounded to whole pixels for that, which moves the convergence plane by less
 * than half a pixel of disparity (the cameras report the sigma they used). */
#ifndef SC_RENDER_WARP_STEREO_CAMERA_H
#define SC_RENDER_WARP_STEREO_CAMERA_H

#include "splinecast/sc_camera.h"

/* A view of the warp: a perspective camera and its image shift (pixels). */
typedef struct sc_stereo_view {
    sc_camera camera; /* width x height = the output image */
    double shift;     /* sigma */
} sc_stereo_view;

/* Focal length in pixels of a perspective camera. */
double sc_stereo_focal_px(const sc_camera *c);
/* The eye view at offset (model units, + = right) converging at distance convergence. */
void sc_stereo_eye_view(const sc_camera *centre, double offset, double convergence, sc_stereo_view *out);
/* The symmetric camera to render an eye with (wider by 2 |sigma|) and the column of it where the
 * eye's image starts. */
void sc_stereo_wide_camera(const sc_stereo_view *eye, sc_camera *wide, int *crop_x);
/* E (row-major, rigid) taking a point of `from`'s eye space to `to`'s. */
void sc_stereo_eye_transform(const sc_stereo_view *from, const sc_stereo_view *to, double E[16]);
/* The eye-space point of view v seen at pixel position (px, py) (pixel centres at + 0.5) at eye
 * depth `depth`. */
sc_vec3 sc_stereo_eye_point(const sc_stereo_view *v, double px, double py, double depth);
/* M (row-major) with o = M (px, py, 1, w) of `from`: px' = o0 / o2, py' = o1 / o2, w' = o3 / o2 in `to`. */
void sc_stereo_warp_matrix(const sc_stereo_view *from, const sc_stereo_view *to, double M[16]);
/* Disparity pixels per unit of w of the warp M at the image centre (cx, cy) (the k of the
 * reductions), and the unit direction in which nearer points move (the epipolar direction). */
double sc_stereo_disparity_scale(const double M[16], double cx, double cy, double dir[2]);

#endif
