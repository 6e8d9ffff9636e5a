/* The volume model of an isogeometric analysis (thesis §4.2): a multi-patch set of trivariate
 * NURBS solids (eq. 4.1) plus named attribute fields Psi defined on the same basis as their patch.
 *
 * Invariants (checked by sc_volume_model_validate):
 *  - every patch geometry is an sc_nurbs_volume of dim 3;
 *  - a field lives on exactly one patch and shares that patch's basis exactly: same degrees, knot
 *    vectors, control point counts and weights (for rational geometry the field is rational with
 *    the geometry's weights, so that "control points a_ijk attached to the control points of the
 *    geometry are likewise evaluated", §4.2); its dim is the attribute dimension k (1 = scalar);
 *  - (field name, patch) pairs are unique; a field name may appear on any subset of patches;
 *  - interfaces and boundary sides refer to patch indices (not file ids) and sides 1..6 in G+Smo
 *    numbering (1 = u min, 2 = u max, 3 = v min, 4 = v max, 5 = w min, 6 = w max).
 * The model owns everything it points to. */
#ifndef SC_MODEL_VOLUME_H
#define SC_MODEL_VOLUME_H

#include "math/nurbs.h"

#include <stddef.h>

/* Most orientation/direction integers an interface record may carry after its four patch/side
 * numbers (G+Smo writes 1 or 2 for 3D patches; a few spare for other conventions). */
#define SC_VOLUME_IFACE_EXTRA 6

typedef struct sc_volume_patch {
    int id;               /* id in the source file (G+Smo `id`), kept for round trips */
    int rational;         /* 1 if the source declared weights (TensorNurbs3), else all weights 1 */
    sc_nurbs_volume geom; /* dim 3 */
} sc_volume_patch;

typedef struct sc_volume_field {
    char *name;
    int patch;         /* index into sc_volume_model.patches */
    sc_nurbs_volume f; /* dim = attribute dimension, basis = the patch's */
} sc_volume_field;

/* Two patch sides glued together; `extra` holds the orientation flags as the file gave them. */
typedef struct sc_volume_interface {
    int patch[2], side[2];
    int n_extra;
    int extra[SC_VOLUME_IFACE_EXTRA];
} sc_volume_interface;

typedef struct sc_volume_side {
    int patch, side;
} sc_volume_side;

typedef struct sc_volume_model {
    sc_volume_patch *patches;
    int n_patches;
    sc_volume_field *fields;
    int n_fields;
    sc_volume_interface *interfaces;
    int n_interfaces;
    sc_volume_side *boundary;
    int n_boundary;
    int has_topology; /* 1 when the source had a MultiPatch element (written back if so) */
    int topology_id;  /* its id, -1 if none */
    /* Notes about things read but not represented (e.g. a skipped surface geometry), one
     * NUL-terminated line each, for the CLI to print. */
    char **notes;
    int n_notes;
    size_t cap_patches, cap_fields, cap_interfaces, cap_boundary, cap_notes;
} sc_volume_model;

/* How sc_volume_field_reduce turns a k-vector into a scalar. */
typedef enum sc_volume_reduce {
    SC_VOLUME_REDUCE_MAGNITUDE = -1, /* Euclidean norm of the k components */
    /* 0..k-1: that component */
} sc_volume_reduce;

sc_status sc_volume_model_create(sc_volume_model **out, sc_error *err);
void sc_volume_model_destroy(sc_volume_model *m);

/* Appends a deep copy of geom (dim must be 3) as a new patch; *index (may be NULL) receives its
 * index. id < 0 means "use the index". */
sc_status sc_volume_model_add_patch(sc_volume_model *m, const sc_nurbs_volume *geom, int id, int rational,
                                    int *index, sc_error *err);
/* Appends a deep copy of f as field `name` on patch `patch`. The basis must match the patch
 * (checked here, error names patch and field); a field with the same name on that patch is
 * replaced. */
sc_status sc_volume_model_add_field(sc_volume_model *m, const char *name, int patch, const sc_nurbs_volume *f,
                                    sc_error *err);
sc_status sc_volume_model_add_interface(sc_volume_model *m, const sc_volume_interface *iface, sc_error *err);
sc_status sc_volume_model_add_boundary(sc_volume_model *m, int patch, int side, sc_error *err);
sc_status sc_volume_model_add_note(sc_volume_model *m, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Index of field `name` on `patch`, or -1. */
int sc_volume_model_find_field(const sc_volume_model *m, const char *name, int patch);
/* Distinct field names in first-appearance order: writes up to max pointers (owned by the model)
 * and returns how many distinct names exist. */
int sc_volume_model_field_names(const sc_volume_model *m, const char **names, int max);
/* Total number of Bézier cells = sum over patches of the non-empty knot spans' product. */
long sc_volume_model_cell_count(const sc_volume_model *m);
/* Number of non-empty knot spans of one direction of a volume. */
int sc_volume_span_count(const sc_nurbs_volume *v, int dir);

/* Checks everything the header promises. The error's entity is the patch index; the message
 * names the patch (and its file id), the field and the element (knot, control point, weight). */
sc_status sc_volume_model_validate(const sc_volume_model *m, sc_error *err);
/* Checks that f is defined on the basis of geom (degrees, knots, counts, weights), naming the
 * first mismatching element. */
sc_status sc_volume_basis_match(const sc_nurbs_volume *geom, const sc_nurbs_volume *f, sc_error *err);

/* Scalar (dim 1) field on the same basis: magnitude or one component of the control values.
 * The magnitude of the control values is not the magnitude of the interpolated vector, so the
 * reduced field is exact for components and an approximation (exact at the control points) for
 * the magnitude; callers that need the exact norm evaluate the vector field. */
sc_status sc_volume_field_reduce(const sc_nurbs_volume *f, int reduce, sc_nurbs_volume *out, sc_error *err);

/* Deep copy of a volume (the one missing from math/nurbs.h's copy family). */
sc_status sc_volume_nurbs_copy(sc_nurbs_volume *dst, const sc_nurbs_volume *src);

#endif
