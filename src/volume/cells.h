/* Bézier cells of a NURBS-volume model (thesis §4.2, §4.4): every patch's geometry and one scalar
 * attribute field, both on the patch basis, are converted to rational Bézier form per knot span
 * (knot insertion); each cell keeps its attribute bounds and geometric AABB.
 *
 * Attribute bounds come from the convex-hull property: with positive weights a rational Bézier
 * function is a convex combination of its Euclidean coefficients, so min/max of the cell's field
 * coefficients bound every value in the cell. A vector field is reduced to a scalar by the caller
 * (sc_volume_field_reduce in model/volume.h) before it reaches this module. */
#ifndef SC_VOLUME_CELLS_H
#define SC_VOLUME_CELLS_H

#include "math/bezier.h"
#include "math/vec.h"
#include "model/volume.h"
#include "volume/cell_eval.h"

typedef struct sc_volume_cell {
    sc_bezier_volume geom;     /* dim 3; cell-local parameters uvw in [0,1]^3 */
    sc_bezier_volume attr;     /* dim 1, same degrees and weights as geom */
    int patch;                 /* index of the source patch */
    int span[3];               /* index of the non-empty knot span in u, v, w within the patch */
    double attr_min, attr_max; /* bounds of the field in the cell (convex hull of coefficients) */
    sc_box3 aabb;              /* of the Euclidean control points, hence of the cell */
    double size;               /* aabb diagonal: S in t_max = S / 2n (§4.6.5) */
    int degree_max;            /* n in t_max = S / 2n */
} sc_volume_cell;

typedef struct sc_volume_cells {
    sc_volume_cell *cells;
    int n_cells;
    double attr_min, attr_max; /* over all cells */
    sc_box3 aabb;              /* over all cells */
} sc_volume_cells;

/* Extracts the cells of n_patches patches: geom[p] (dim 3) and field[p] (dim 1, same basis,
 * checked). Cells are ordered patch by patch, within a patch w, v, u (u fastest). SC_ERR_INVALID
 * names the patch in err->entity. */
sc_status sc_volume_cells_build(const sc_nurbs_volume *geom, const sc_nurbs_volume *field, int n_patches,
                                sc_volume_cells **out, sc_error *err);
/* The same from a volume model: field `name` must exist on every patch; `reduce` is
 * SC_VOLUME_REDUCE_MAGNITUDE or a component index (ignored for scalar fields). */
sc_status sc_volume_cells_from_model(const sc_volume_model *m, const char *name, int reduce,
                                     sc_volume_cells **out, sc_error *err);
void sc_volume_cells_destroy(sc_volume_cells *c);

/* Attribute value (and its uvw gradient, may be NULL) of a cell at cell-local uvw. */
static inline double sc_volume_cell_attr(const sc_volume_cell *c, const double uvw[3], double grad[3])
{
    double v;
    sc_volume_bezier_eval(&c->attr, uvw, &v, grad);
    return v;
}

#endif
