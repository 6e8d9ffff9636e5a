/* The scene: the objects a renderer draws, each a trimmed-NURBS model (IGES), a triangle mesh
 * (STL) or a NURBS volume with a field and isovalues (G+Smo XML, VTU), with a 4x4 transform, a
 * visibility flag and a material; and up to SC_SCENE_MAX_LIGHTS point, spot and directional lights.
 *
 *   sc_scene *scene = NULL;
 *   sc_object_id part = 0, beam = 0;
 *   sc_scene_create(&(sc_scene_desc){0}, &scene, &err);
 *   sc_scene_add(scene, &(sc_object_desc){ .file = "bracket.igs" }, &part, &err);
 *   sc_scene_add(scene, &(sc_object_desc){ .file = "beam.xml", .field = "von_mises",
 *                                          .isovalues = {8, 20}, .n_isovalues = 2, .alpha = 0.5 }, &beam,
 * &err); sc_scene_prepare(scene, &err);      // preprocessing; renderers call it too
 *   ...
 *   sc_scene_destroy(scene);
 *
 * Import happens in sc_scene_add. Preprocessing — the transform applied to the geometry,
 * Bézier extraction, and for volumes the cells, faces and hull proxies of thesis §4.3–4.4 — is
 * its own step, sc_scene_prepare, and is cached per object: changing one object's transform
 * re-prepares only that object; isovalues, opacity, boundary mode, material and visibility
 * re-prepare nothing (a renderer only re-uploads what changed). Not thread-safe; one scene may be
 * drawn by several renderers of the same thread. */
#ifndef SPLINECAST_SC_SCENE_H
#define SPLINECAST_SC_SCENE_H

#include "splinecast/sc_camera.h"
#include "splinecast/sc_export.h"
#include "splinecast/sc_material.h"
#include "splinecast/sc_model.h"
#include "splinecast/sc_progress.h"
#include "splinecast/sc_status.h"
#include "splinecast/sc_vec.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    SC_SCENE_MAX_ISOVALUES = 8, /* isosurfaces per volume object */
    SC_SCENE_MAX_LIGHTS = 65536 /* lights; the light grid has one bit-field layer per 32 visible ones */
};

typedef struct sc_scene sc_scene;
/* Handles of objects, materials and lights: > 0, unique within a scene, never reused. 0 = none. */
typedef unsigned sc_object_id;
typedef unsigned sc_material_id;
typedef unsigned sc_light_id;

typedef enum sc_object_kind {
    SC_OBJECT_MODEL = 0, /* trimmed NURBS B-rep: .igs, .iges */
    SC_OBJECT_MESH,      /* triangle mesh: .stl */
    SC_OBJECT_VOLUME     /* NURBS volume with fields: .xml (G+Smo), .vtu (VTK Bézier cells) */
} sc_object_kind;

typedef enum sc_volume_boundary {
    SC_BOUNDARY_OFF = 0,    /* the volume's outer boundary is not drawn */
    SC_BOUNDARY_OPAQUE,     /* drawn opaque, coloured by the field */
    SC_BOUNDARY_TRANSPARENT /* drawn with boundary_alpha */
} sc_volume_boundary;

/* A material for a range of a model's faces (thesis §5.5.1: materials per object and per face):
 * faces first..last (0-based, in the model's order — the G-buffer's face ids, `info` lists them),
 * overriding the object's material there; a later entry wins where ranges overlap. Its colour,
 * alpha, roughness and metalness apply (colour all zero: the file's colour); a material with a
 * program is refused here (SC_ERR_UNSUPPORTED): programs are compiled per object. */
typedef struct sc_face_material {
    int first, last;
    sc_material_id material;
} sc_face_material;
enum { SC_SCENE_MAX_FACE_MATERIALS = 16 };

typedef struct sc_object_desc {
    const char *file; /* required by sc_scene_add; the extension selects the kind */
    /* Row-major model-to-world transform, affine (last row 0 0 0 1, invertible); all zero =
     * identity. Applied exactly to the control points (NURBS are affine-invariant). */
    double transform[16];
    bool hidden;             /* zero = visible */
    sc_material_id material; /* 0: the file's colours (models), grey (meshes), the field's colour
                                map (volumes) */
    /* Models only: per-face materials, n_face_materials of them. */
    sc_face_material face_materials[SC_SCENE_MAX_FACE_MATERIALS];
    int n_face_materials;
    /* Volumes only. */
    const char *field;                        /* field name; NULL = the file's first field */
    double isovalues[SC_SCENE_MAX_ISOVALUES]; /* n_isovalues of them (0 = only the boundary) */
    int n_isovalues;
    float alpha;                 /* opacity of the isosurfaces, (0, 1]; 0 = 1 (opaque) */
    sc_volume_boundary boundary; /* zero = off */
    float boundary_alpha;        /* SC_BOUNDARY_TRANSPARENT; 0 = 0.3 */
} sc_object_desc;

/* What an object is and what preprocessing made of it. */
typedef struct sc_object_info {
    sc_object_kind kind;
    sc_box3 bounds;              /* world bounds after the transform (models: of the trimmed faces) */
    int faces;                   /* models: faces; meshes: triangles; volumes: boundary + inner faces */
    int patches;                 /* models: Bézier patches; volumes: NURBS patches */
    int cells;                   /* volumes: Bézier cells */
    double field_min, field_max; /* volumes: range of the selected field (over its coefficients) */
    int prepare_count;           /* times this object was preprocessed (the cache at work) */
    unsigned revision;           /* grows with every change a renderer has to upload */
} sc_object_info;

typedef struct sc_material_desc {
    float color[3];  /* linear RGB albedo; all zero with alpha 0 = the default mid grey */
    float alpha;     /* opacity (0, 1]; 0 = 1 */
    float roughness; /* 0..1; 0 = 0.5 unless roughness_set */
    float metalness; /* 0..1 */
    /* true: roughness is taken as given, 0 included (a perfect mirror); false (zero-initialised):
     * a roughness of 0 means "unset" and takes the default 0.5. A scene file's "roughness" key
     * sets it. */
    bool roughness_set;
    /* A programmable material (sc_material.h) whose stages run after the values above, or NULL.
     * With one and color all zero, models keep their files' colours as the default albedo. The
     * scene does not own it: keep it alive while the scene uses it (sc_scene_load_json's
     * materials from files are the scene's own). */
    sc_material *program;
} sc_material_desc;

typedef enum sc_light_space {
    SC_LIGHT_CAMERA = 0, /* position and direction fixed to the camera (x right, y up, z towards the
                            viewer; the eye at the origin) */
    SC_LIGHT_WORLD       /* position and direction in world coordinates */
} sc_light_space;

typedef enum sc_light_type {
    SC_LIGHT_DIRECTIONAL = 0, /* parallel light from direction; lights every tile of the light grid */
    SC_LIGHT_POINT,           /* at position, falling off to zero at range */
    SC_LIGHT_SPOT             /* at position, shining along direction inside a cone, up to range */
} sc_light_type;

/* Zero-initialised fields take the defaults after the comments. Point and spot lights fall off
 * with the inverse square of the distance, windowed to reach exactly zero at range (Karis 2013),
 * so that the light grid may cull them exactly; intensity is then what a white Lambert surface
 * facing the light reflects at unit distance. */
typedef struct sc_light_desc {
    sc_light_space space;
    /* Directional: towards the light, zero = (0, 0, 1); spot: the cone's axis, the way it
     * shines, zero = (0, 0, -1). Need not be unit. */
    sc_vec3 direction;
    float intensity;    /* directional: a white Lambert surface facing the light reflects this; 0 = 0.6 */
    sc_light_type type; /* zero = directional */
    float color[3];     /* linear RGB; all zero = white (1, 1, 1) */
    sc_vec3 position;   /* point, spot */
    float range;        /* point, spot: distance where the light reaches zero, model units; 0 = 10 */
    /* Spot: full intensity inside inner_deg of the axis, zero outside outer_deg (half-angles,
     * 0 < inner <= outer < 90); 0 = 20 and 30. */
    float inner_deg, outer_deg;
} sc_light_desc;

typedef struct sc_scene_desc {
    sc_progress_fn progress; /* import and preprocessing; NULL = silent */
    void *progress_user;
} sc_scene_desc;

SC_API sc_status sc_scene_create(const sc_scene_desc *desc, sc_scene **out, sc_error *err);
/* Accepts NULL. */
SC_API void sc_scene_destroy(sc_scene *scene);

/* Imports desc->file and adds the object (not yet prepared). Errors name the file and, for
 * bad input, line and entity; a volume without the requested field is SC_ERR_INVALID naming the
 * fields it has. */
SC_API sc_status sc_scene_add(sc_scene *scene, const sc_object_desc *desc, sc_object_id *id, sc_error *err);
SC_API sc_status sc_scene_remove(sc_scene *scene, sc_object_id id, sc_error *err);
/* Replaces an object's description; desc->file must be NULL or the file it was added from.
 * Re-prepares it only when the transform or the field changed. */
SC_API sc_status sc_scene_update(sc_scene *scene, sc_object_id id, const sc_object_desc *desc, sc_error *err);
/* The object's current description (file and field point into the scene; valid until the next
 * change of the object). */
SC_API sc_status sc_scene_object_desc(const sc_scene *scene, sc_object_id id, sc_object_desc *out,
                                      sc_error *err);
/* Kind, bounds and counts; prepares the object first if needed. */
SC_API sc_status sc_scene_object_info(sc_scene *scene, sc_object_id id, sc_object_info *out, sc_error *err);
/* The imported model of a model object (SC_OBJECT_MODEL), for what sc_model.h reports about it
 * (sc_model_warning: the entities a partial import skipped); NULL for another kind or an
 * unknown id. Owned by the scene, valid until the object is removed. */
SC_API const sc_model *sc_scene_object_model(const sc_scene *scene, sc_object_id id);
/* The objects' ids in the order added; returns how many there are (writes at most max). */
SC_API int sc_scene_objects(const sc_scene *scene, sc_object_id *ids, int max);

/* Preprocesses every object that needs it (progress: stage "preprocess", objects done/total). */
SC_API sc_status sc_scene_prepare(sc_scene *scene, sc_error *err);
/* World bounds of the visible objects (empty box when there are none); prepares them first. */
SC_API sc_status sc_scene_bounds(sc_scene *scene, sc_box3 *out, sc_error *err);

SC_API sc_status sc_scene_add_material(sc_scene *scene, const sc_material_desc *desc, sc_material_id *id,
                                       sc_error *err);
SC_API sc_status sc_scene_update_material(sc_scene *scene, sc_material_id id, const sc_material_desc *desc,
                                          sc_error *err);
/* The material's current description (its program, if any, is the one the scene file loaded or
 * the caller gave: uniforms set on it show in the next frame). */
SC_API sc_status sc_scene_material_desc(const sc_scene *scene, sc_material_id id, sc_material_desc *out,
                                        sc_error *err);

/* Without lights the scene is lit by the default camera rig (headlight, key, fill: three
 * directional lights). A bad field is SC_ERR_INVALID naming it. */
SC_API sc_status sc_scene_add_light(sc_scene *scene, const sc_light_desc *desc, sc_light_id *id,
                                    sc_error *err);
SC_API sc_status sc_scene_remove_light(sc_scene *scene, sc_light_id id, sc_error *err);
/* Ambient term added to every lit surface; default 0.06. */
SC_API void sc_scene_set_ambient(sc_scene *scene, float ambient);

/* Adds what a scene file (docs/scene.md) describes: objects (file paths relative to the scene
 * file's folder), materials, lights, ambient; and its camera into *camera when it has one
 * (*has_camera says so; both may be NULL). Unknown keys are SC_ERR_PARSE naming the key and where
 * ("objects[1].colour"). On failure the objects already added stay in the scene. */
SC_API sc_status sc_scene_load_json(sc_scene *scene, const char *path, sc_camera *camera, bool *has_camera,
                                    sc_error *err);

#ifdef __cplusplus
}
#endif
#endif
