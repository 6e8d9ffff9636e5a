/* GPU isosurface test scenes: a volume's cells, faces and hulls, a camera fitted to it, and one
 * rendered frame with the iso renderer read back (G-buffer depth and ids). */
#ifndef SC_TEST_ISO_SCENE_H
#define SC_TEST_ISO_SCENE_H

#include "render/volume/iso_renderer.h"
#include "splinecast/sc_gpu.h"

typedef struct iso_scene {
    sc_volume_cells *cells;
    sc_volume_faces *faces;
    sc_volume_hull *hulls;
    sc_vec3 centre;
    double diag;
} iso_scene;

/* Takes ownership of cells; builds faces and hulls. */
sc_status iso_scene_init(iso_scene *s, sc_volume_cells *cells, sc_error *err);
void iso_scene_free(iso_scene *s);
/* Camera of named view `view`, fitted to the model's bounding sphere. */
sc_camera iso_scene_camera(const iso_scene *s, const char *view, int w, int h);

typedef struct iso_image {
    int w, h;
    float *depth; /* w*h, rows bottom-up (GL order), 0 = nothing */
    int *ids;     /* 2 per pixel */
    float *uv;    /* 2 per pixel */
    sc_iso_renderer_stats stats;
    unsigned abuffer_nodes; /* A-buffer records the frame needed */
} iso_image;

sc_status iso_scene_render(sc_gpu_context *gpu, const iso_scene *s, const sc_iso_renderer_desc *desc,
                           const sc_camera *cam, iso_image *out, sc_error *err);
void iso_image_free(iso_image *im);

#endif
