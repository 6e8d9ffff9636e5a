/* What the renderer (src/api/renderer.c) and picking see of a scene (sc_scene.h): its objects
 * with their prepared, world-space data, materials and lights. Private to src/api. */
#ifndef SC_API_SCENE_OBJECT_H
#define SC_API_SCENE_OBJECT_H

#include "model/mesh.h"
#include "model/model.h"
#include "model/volume.h"
#include "render/shading.h"
#include "splinecast/sc_camera.h"
#include "splinecast/sc_scene.h"
#include "volume/cells.h"
#include "volume/faces.h"
#include "volume/hull.h"

typedef struct sc_scene_object {
    sc_object_id id;
    sc_object_kind kind;
    char *file, *field;  /* owned; desc.file / desc.field point here */
    sc_object_desc desc; /* transform already checked (identity instead of all zero) */
    double applied[16];  /* transform the geometry below is in (identity after import) */
    int dirty;           /* needs sc_scene_prepare */
    int prepare_count;
    unsigned revision;
    sc_box3 bounds;
    sc_model *model;            /* models: faces in world space (applied), Bézier patches extracted */
    float *file_colors;         /* models: 4 per face, the file's colour and has_color */
    sc_mesh mesh;               /* meshes: world positions */
    float *file_positions;      /* meshes: as read */
    sc_material *file_material; /* meshes: the file's base-colour texture (material_texture.h), or NULL */
    sc_volume_model *volume;    /* volumes: patch geometry in world space */
    sc_volume_cells *cells;     /* volumes, prepared: cells, faces, hulls of the field */
    sc_volume_faces *faces;
    sc_volume_hull *hulls;
} sc_scene_object;

/* The scene's objects in the order added; n receives their number. */
sc_scene_object *sc_scene_object_list(sc_scene *scene, int *n);
sc_scene_object *sc_scene_object_find(sc_scene *scene, sc_object_id id);
/* The material an object refers to, or NULL (its own colours). */
const sc_material_desc *sc_scene_material(const sc_scene *scene, sc_material_id id);
/* The roughness a material gives its surfaces: as given where roughness_set or not 0, else the
 * default 0.5 (sc_material_desc). */
float sc_scene_material_roughness(const sc_material_desc *m);
/* Makes the scene destroy m with itself (materials loaded from a scene file); on failure m is
 * destroyed at once. */
sc_status sc_scene_own_material(sc_scene *scene, sc_material *m, sc_error *err);
/* The lights in the camera's eye space (the default rig when there are none); out->lights points
 * into the scene, valid until the next call or change of its lights. */
sc_status sc_scene_light_rig(sc_scene *scene, const sc_camera *camera, sc_light_rig *out, sc_error *err);
/* A number no other scene of this process has had: a renderer recognises the scene it last
 * synchronised by it, not by its address, which a later scene may reuse after sc_scene_destroy. */
unsigned long long sc_scene_serial(const sc_scene *scene);

/* Counts revisions of lights and ambient, so that renderers know when the rig changed. */
unsigned sc_scene_light_revision(const sc_scene *scene);

#endif
