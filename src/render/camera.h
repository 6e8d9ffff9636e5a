/* The camera of `splinecast render` / `iso`: a pinhole camera in model units, its view and
 * projection matrices, named views fitted to a bounding sphere, and the JSON form that the
 * sidecar file writes and `--camera` reads back. */
#ifndef SC_RENDER_CAMERA_H
#define SC_RENDER_CAMERA_H

#include "math/vec.h"
#include "splinecast/sc_status.h"

typedef struct sc_camera {
    sc_vec3 eye, target, up;
    double fov_y_deg;
    double near_plane, far_plane;
    int width, height;
} sc_camera;

/* Named views: "iso", "front", "back", "left", "right", "top", "bottom". */
sc_status sc_camera_view(const char *name, sc_vec3 center, double radius, int width, int height,
                         sc_camera *out, sc_error *err);
/* Moves the eye along the view direction so that a sphere (center, radius) fills the view;
 * sets near/far to enclose it. */
void sc_camera_fit(sc_camera *c, sc_vec3 center, double radius);
/* Zoom by factor z > 1 towards the target (distance / z); near/far follow. */
void sc_camera_zoom(sc_camera *c, double z);

/* Row-major 4x4 matrices (as the sidecar JSON stores them). */
void sc_camera_view_matrix(const sc_camera *c, double m[16]);
void sc_camera_projection_matrix(const sc_camera *c, double m[16]);
/* Column-major float MVP for GL, for positions recentred by `origin` (patch buffers subtract
 * the model centre before converting to float). */
void sc_camera_gl_matrices(const sc_camera *c, const double origin[3], float model_view[16], float mvp[16]);
/* Pixel coordinates (x right, y down, pixel centres at +0.5) and eye depth of a model point;
 * returns 0 when the point is behind the eye. */
int sc_camera_project(const sc_camera *c, sc_vec3 p, double *px, double *py, double *depth);
/* The primary ray through pixel coordinates (px, py): origin (eye) and unit direction. */
void sc_camera_ray(const sc_camera *c, double px, double py, sc_vec3 *origin, sc_vec3 *dir);

/* JSON {eye:[..], target:[..], up:[..], fov_y_deg, near, far, width, height}. to_json returns
 * a malloc'ed string; from_json fills every field present (others keep their value). */
char *sc_camera_to_json(const sc_camera *c);
sc_status sc_camera_from_json(const char *text, const char *path, sc_camera *c, sc_error *err);

#endif
