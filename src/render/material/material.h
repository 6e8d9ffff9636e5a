/* The programmable material behind the public sc_material (include/splinecast/sc_material.h):
 * what material_json.c parses and material_splice.c / material_gpu.c use. */
#ifndef SC_RENDER_MATERIAL_MATERIAL_H
#define SC_RENDER_MATERIAL_MATERIAL_H

#include "splinecast/sc_material.h"

#include <stdbool.h>

enum {
    SC_MATERIAL_MAX_UNIFORMS = 32,
    SC_MATERIAL_MAX_SAMPLERS = 8, /* texture units SC_MATERIAL_FIRST_UNIT.. */
    SC_MATERIAL_NAME_MAX = 64
};

typedef enum sc_material_stage {
    SC_STAGE_DISPLACEMENT = 0,
    SC_STAGE_VISIBILITY,
    SC_STAGE_COUNT
} sc_material_stage;

typedef struct sc_material_uniform {
    char name[SC_MATERIAL_NAME_MAX];
    sc_uniform_type type;
    float value[4]; /* float/vecN; int and bool as value[0] */
    int line;       /* of its entry in the material file */
    /* sampler2D: RGBA8, rows bottom-up; a 1x1 white texel until an image is given. */
    int width, height;
    unsigned char *pixels;
    unsigned revision; /* grows with every new image (renderers re-upload) */
} sc_material_uniform;

/* One stage: the body of its function as GLSL lines, each with its line in the material file. */
typedef struct sc_material_source {
    char *text; /* lines joined by '\n', NUL-terminated; NULL = the stage is empty */
    int *lines;
    int line_count;
} sc_material_source;

struct sc_material {
    char name[SC_MATERIAL_NAME_MAX];
    char *file; /* what errors name */
    sc_material_uniform uniforms[SC_MATERIAL_MAX_UNIFORMS];
    int n_uniforms;
    sc_material_source stage[SC_STAGE_COUNT];
    bool writes_alpha; /* the visibility stage assigns sc_alpha (material_splice.c decides) */
};

/* The uniform called name, or NULL. */
sc_material_uniform *sc_material_find_uniform(const sc_material *m, const char *name);

#endif
