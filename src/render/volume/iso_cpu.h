/* The C backend of the isosurface ray caster: passes 1-3 for every pixel of a frame on the CPU,
 * with all cores (thesis ch. 4 on llvmpipe-class machines, where the GPU pass 3 is a software
 * rasteriser anyway). The kernel is the pass-3 C reference (volume/raycast_cpu.h, the code the
 * GLSL mirrors); the interval lists of passes 1-2 are the exact ray-hull intervals of the hulls
 * binned into 8 x 8 screen tiles (hull_tiles.h) instead of rasterised hull depths.
 *
 * Threads take whole image rows from a shared counter and write only their rows; rows are
 * joined in order afterwards, so the result is bit-identical for any thread count. */
#ifndef SC_RENDER_VOLUME_ISO_CPU_H
#define SC_RENDER_VOLUME_ISO_CPU_H

#include "render/camera.h"
#include "volume/raycast_cpu.h"

#include <stddef.h>

/* Called after each finished row with the fraction of rows done (0..1], from one thread at a
 * time (not necessarily the caller's). */
typedef void (*sc_iso_progress_fn)(void *user, double fraction);

typedef struct sc_iso_cpu_desc {
    const sc_camera *camera; /* required; its width x height is the image */
    const sc_iso_layer *layers;
    int n_layers;
    sc_raycast_boundary boundary;
    double pixel;                /* pixel footprint in world units (sc_iso_renderer_pixel) */
    double range_min, range_max; /* transfer-function range the colour value s is taken in */
    sc_face_method face_method;  /* comparison variants, as in sc_raycast_desc */
    sc_iso_method iso_method;
    double equidistant_step;     /* 0 = one pixel */
    int threads;                 /* 0 = the online cores */
    int no_footprint;            /* 1: trace every pixel, also those outside the isosurfaces'
                                    footprint (render/volume/iso_footprint.h; for comparisons) */
    sc_iso_progress_fn progress; /* may be NULL */
    void *progress_user;
} sc_iso_cpu_desc;

/* One pixel's opaque hit; rows bottom-up (GL order), as the G-buffer. Layout = the std430 struct
 * `CpuPixel` of shaders/volume/iso_cpu_write.comp.glsl. */
typedef struct sc_iso_cpu_pixel {
    float depth;     /* linear eye depth of the opaque hit, 0 = none */
    int kind;        /* 1 isosurface, 2 boundary */
    int id;          /* cell of an isosurface hit, face of a boundary hit */
    float colour;    /* transfer-function coordinate in [0, 1] */
    float normal[3]; /* eye space, unit */
    float uv[2];     /* cell parameters u, v */
    int first;       /* transparent records first .. first + count - 1, ascending depth */
    int count;
    int pad;
} sc_iso_cpu_pixel;

/* A semi-transparent hit in front of the pixel's opaque one (`CpuRecord` in the shader). */
typedef struct sc_iso_cpu_record {
    float depth, colour, normal[3], uv[2];
    int layer; /* index of desc->layers, -1 the transparent boundary */
    int id;    /* cell (layer >= 0) or boundary face */
} sc_iso_cpu_record;

typedef struct sc_iso_cpu_image {
    int width, height;
    sc_iso_cpu_pixel *pixels;   /* width * height */
    sc_iso_cpu_record *records; /* n_records */
    size_t n_records;
    long point_evals; /* over all rays (face sampling, segment tests, isosurface search) */
    long rays;        /* pixels traced (inside the footprint, their ray meeting a hull) */
    int threads;      /* how many ran */
} sc_iso_cpu_image;

/* Renders into out (freed with sc_iso_cpu_image_free). SC_ERR_INVALID for a missing camera or
 * layers, SC_ERR_NOMEM. */
sc_status sc_iso_cpu_render(const sc_volume_cells *cells, const sc_volume_faces *faces,
                            const sc_volume_hull *hulls, const sc_iso_cpu_desc *desc, sc_iso_cpu_image *out,
                            sc_error *err);
void sc_iso_cpu_image_free(sc_iso_cpu_image *im);

/* The number of online cores (at least 1). */
int sc_iso_cpu_cores(void);

#endif
