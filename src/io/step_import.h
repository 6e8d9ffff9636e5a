/* State of one STEP import (step.c) shared by the converters: geometry (step_geometry.c:
 * points, placements, curves, surfaces as exact rational NURBS), topology (step_topology.c:
 * B-rep faces, loops, edges, shells) and the product structure (step_assembly.c: units,
 * colours, assemblies and their transforms). */
#ifndef SC_IO_STEP_IMPORT_H
#define SC_IO_STEP_IMPORT_H

#include "io/step_file.h"
#include "math/curve_list.h"
#include "math/nurbs.h"
#include "model/model.h"

/* Entity types the converters look at; their interned indices are resolved once per file
 * (step_reader.t[], -1 when the file has none). */
/* clang-format off: one entity type per line (the formatter does not converge on this list) */
#define STEP_TYPES(X)                                                                                        \
    X(CARTESIAN_POINT)                                                                                       \
    X(DIRECTION)                                                                                             \
    X(VECTOR)                                                                                                \
    X(AXIS1_PLACEMENT)                                                                                       \
    X(AXIS2_PLACEMENT_2D)                                                                                    \
    X(AXIS2_PLACEMENT_3D)                                                                                    \
    X(LINE)                                                                                                  \
    X(CIRCLE)                                                                                                \
    X(ELLIPSE)                                                                                               \
    X(PARABOLA)                                                                                              \
    X(HYPERBOLA)                                                                                             \
    X(POLYLINE)                                                                                              \
    X(B_SPLINE_CURVE)                                                                                        \
    X(B_SPLINE_CURVE_WITH_KNOTS)                                                                             \
    X(BEZIER_CURVE)                                                                                          \
    X(QUASI_UNIFORM_CURVE)                                                                                   \
    X(UNIFORM_CURVE)                                                                                         \
    X(RATIONAL_B_SPLINE_CURVE)                                                                               \
    X(TRIMMED_CURVE)                                                                                         \
    X(COMPOSITE_CURVE)                                                                                       \
    X(COMPOSITE_CURVE_SEGMENT)                                                                               \
    X(SURFACE_CURVE)                                                                                         \
    X(SEAM_CURVE)                                                                                            \
    X(INTERSECTION_CURVE)                                                                                    \
    X(BOUNDED_SURFACE_CURVE)                                                                                 \
    X(PCURVE)                                                                                                \
    X(DEFINITIONAL_REPRESENTATION)                                                                           \
    X(PLANE)                                                                                                 \
    X(CYLINDRICAL_SURFACE)                                                                                   \
    X(CONICAL_SURFACE)                                                                                       \
    X(SPHERICAL_SURFACE)                                                                                     \
    X(TOROIDAL_SURFACE)                                                                                      \
    X(DEGENERATE_TOROIDAL_SURFACE)                                                                           \
    X(SURFACE_OF_REVOLUTION)                                                                                 \
    X(SURFACE_OF_LINEAR_EXTRUSION)                                                                           \
    X(B_SPLINE_SURFACE)                                                                                      \
    X(B_SPLINE_SURFACE_WITH_KNOTS)                                                                           \
    X(BEZIER_SURFACE)                                                                                        \
    X(QUASI_UNIFORM_SURFACE)                                                                                 \
    X(UNIFORM_SURFACE)                                                                                       \
    X(RATIONAL_B_SPLINE_SURFACE)                                                                             \
    X(RECTANGULAR_TRIMMED_SURFACE)                                                                           \
    X(OFFSET_SURFACE)                                                                                        \
    X(VERTEX_POINT)                                                                                          \
    X(EDGE_CURVE)                                                                                            \
    X(ORIENTED_EDGE)                                                                                         \
    X(EDGE_LOOP)                                                                                             \
    X(VERTEX_LOOP)                                                                                           \
    X(POLY_LOOP)                                                                                             \
    X(FACE_BOUND)                                                                                            \
    X(FACE_OUTER_BOUND)                                                                                      \
    X(ADVANCED_FACE)                                                                                         \
    X(FACE_SURFACE)                                                                                          \
    X(ORIENTED_FACE)                                                                                         \
    X(CLOSED_SHELL)                                                                                          \
    X(OPEN_SHELL)                                                                                            \
    X(ORIENTED_CLOSED_SHELL)                                                                                 \
    X(ORIENTED_OPEN_SHELL)                                                                                   \
    X(MANIFOLD_SOLID_BREP)                                                                                   \
    X(BREP_WITH_VOIDS)                                                                                       \
    X(SHELL_BASED_SURFACE_MODEL)                                                                             \
    X(FACETED_BREP)                                                                                          \
    X(REPRESENTATION_ITEM)                                                                                   \
    X(NAMED_UNIT)                                                                                            \
    X(LENGTH_UNIT)                                                                                           \
    X(PLANE_ANGLE_UNIT)                                                                                      \
    X(SI_UNIT)                                                                                               \
    X(CONVERSION_BASED_UNIT)                                                                                 \
    X(LENGTH_MEASURE_WITH_UNIT)                                                                              \
    X(PLANE_ANGLE_MEASURE_WITH_UNIT)                                                                         \
    X(GLOBAL_UNIT_ASSIGNED_CONTEXT)                                                                          \
    X(STYLED_ITEM)                                                                                           \
    X(OVER_RIDING_STYLED_ITEM)                                                                               \
    X(PRESENTATION_STYLE_ASSIGNMENT)                                                                         \
    X(SURFACE_STYLE_USAGE)                                                                                   \
    X(SURFACE_SIDE_STYLE)                                                                                    \
    X(SURFACE_STYLE_FILL_AREA)                                                                               \
    X(FILL_AREA_STYLE)                                                                                       \
    X(FILL_AREA_STYLE_COLOUR)                                                                                \
    X(COLOUR_RGB)                                                                                            \
    X(DRAUGHTING_PRE_DEFINED_COLOUR)                                                                         \
    X(SURFACE_STYLE_RENDERING)                                                                               \
    X(SURFACE_STYLE_RENDERING_WITH_PROPERTIES)                                                               \
    X(SHAPE_REPRESENTATION)                                                                                  \
    X(ADVANCED_BREP_SHAPE_REPRESENTATION)                                                                    \
    X(MANIFOLD_SURFACE_SHAPE_REPRESENTATION)                                                                 \
    X(SHAPE_DEFINITION_REPRESENTATION)                                                                       \
    X(SHAPE_REPRESENTATION_RELATIONSHIP)                                                                     \
    X(REPRESENTATION_RELATIONSHIP)                                                                           \
    X(REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION)                                                       \
    X(CONTEXT_DEPENDENT_SHAPE_REPRESENTATION)                                                                \
    X(ITEM_DEFINED_TRANSFORMATION)                                                                           \
    X(MAPPED_ITEM)                                                                                           \
    X(REPRESENTATION_MAP)                                                                                    \
    X(PRODUCT_DEFINITION_SHAPE)                                                                              \
    X(PRODUCT_DEFINITION)                                                                                    \
    X(PRODUCT_DEFINITION_WITH_ASSOCIATED_DOCUMENTS)                                                          \
    X(PRODUCT_DEFINITION_FORMATION)                                                                          \
    X(PRODUCT_DEFINITION_FORMATION_WITH_SPECIFIED_SOURCE)                                                    \
    X(PRODUCT)                                                                                               \
    X(NEXT_ASSEMBLY_USAGE_OCCURRENCE)                                                                        \
    X(REPRESENTATION)                                                                                        \
    X(GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION)                                                    \
    X(GEOMETRIC_SET)                                                                                         \
    X(GEOMETRIC_CURVE_SET)                                                                                   \
    X(CURVE_BOUNDED_SURFACE)                                                                                 \
    X(BOUNDARY_CURVE)                                                                                        \
    X(OUTER_BOUNDARY_CURVE)                                                                                  \
    X(COMPOSITE_CURVE_ON_SURFACE)
/* clang-format on */

#define STEP_TYPE_ENUM(name) STEP_T_##name,
typedef enum step_type { STEP_TYPES(STEP_TYPE_ENUM) STEP_T_COUNT } step_type;
#undef STEP_TYPE_ENUM

/* A list of NURBS curves (pieces of one edge or loop, in order). */
typedef sc_curve_list step_curves;

typedef struct step_reader {
    step_file *f;
    int t[STEP_T_COUNT];
    double tol;         /* model-space trim tolerance */
    double angle_scale; /* radians per plane-angle unit of the file */
    int n_bridged, loosened_fits;
    int file_pcurves, projected_pcurves; /* edge uses trimmed by the file's PCURVE / by projection */
} step_reader;

/* Whether entity idx has a part of type t (a simple instance of it or a complex one with it). */
int step_has(const step_reader *r, int idx, step_type t);
/* Parameters of idx's part of type t, -1 when it has none. */
int step_params_of(const step_reader *r, int idx, step_type t);

/* --- geometry (step_geometry.c) ----------------------------------------------------------- */

sc_status step_point(step_reader *r, int idx, double p[3]);
/* A unit direction (DIRECTION; normalised). */
sc_status step_direction(step_reader *r, int idx, double d[3]);
/* AXIS2_PLACEMENT_3D / _2D: origin and the right-handed orthonormal frame x, y, z. */
sc_status step_placement(step_reader *r, int idx, double o[3], double x[3], double y[3], double z[3]);

/* The model-space pieces of curve idx from point p0 to point p1 along the curve (sense 1) or
 * from p1 back to p0 against it (sense 0, the pieces are reversed); p0/p1 NULL: the whole
 * bounded curve. p0 == p1 on a closed curve is the whole curve starting there. */
sc_status step_curve(step_reader *r, int idx, int depth, const double *p0, const double *p1, int sense,
                     step_curves *out);

/* How a STEP surface's own parameters (the ones its PCURVEs use, ISO 10303-42 §4.4.4) map to
 * those of its NURBS. Per direction either the same (B-splines; the height along a cylinder's
 * or cone's axis) or an angle: the file's value times `scale` (the plane-angle unit) in
 * radians, laid on sc_nurbs_arc segments of `step` radians from `a0` (a NURBS circle is not
 * parametrised by angle inside a segment; step_uv_map_apply inverts that exactly). */
typedef struct step_uv_map {
    int arc[2];
    double a0[2], step[2], scale[2];
    double period[2]; /* of the file's parameter (0: not periodic) */
} step_uv_map;

/* NURBS parameters of the file's (u, v); an angle outside the arc's range continues
 * periodically (u + one turn maps to u's image + one period), so curves stay continuous. */
void step_uv_map_apply(const step_uv_map *m, const double file_uv[2], double uv[2]);

/* Parameter of the point of model-space curve c nearest to p (dense samples refined by a
 * golden-section search); dist gets the distance. */
double step_closest_param(const sc_nurbs_curve *c, const double p[3], double *dist);

/* The parameter-space pieces of 2D curve idx (a PCURVE's curve: LINE, B-spline, POLYLINE) on
 * NURBS surface s, whose parameters are the file's mapped by map, cut at the model-space
 * vertices p0, p1 like step_curve (found through s) and mapped into s's parameters (exactly for
 * lines along a parameter direction, else fitted within tol_uv). A line in a periodic
 * direction is cut to at most one turn. SC_ERR_INVALID when the curve misses a vertex by more
 * than 100 x the tolerance or the mapped curve cannot be fitted. */
sc_status step_pcurve(step_reader *r, int idx, const sc_nurbs_surface *s, const step_uv_map *map,
                      double tol_uv, const double *p0, const double *p1, int sense, step_curves *out);

/* A surface converted: a plane frame (the patch is made later over the face's loops) or a
 * NURBS surface parametrised like the STEP surface's normal: dS/du x dS/dv is STEP's normal.
 * file_uv: the file's parameter curves apply to s through map (B-splines, cylinders, cones,
 * spheres, tori); elsewhere trim curves are projected. */
typedef struct step_surface {
    int plane;
    double origin[3], ex[3], ey[3];
    sc_nurbs_surface s;
    int file_uv;
    step_uv_map map;
} step_surface;

/* Converts surface idx. Unbounded analytic surfaces (cylinders, cones, extrusions) are cut to
 * the extent of `bound` (the face's model-space edge pieces, whose control points bound them). */
sc_status step_surface_build(step_reader *r, int idx, int depth, const step_curves *bound, step_surface *out);
void step_surface_free(step_surface *s);

/* --- units and colours (step_context.c) ------------------------------------------------- */

/* The file's length unit in millimetres and (into r->angle_scale) its plane angle unit in
 * radians; 1 mm and 1 rad where the file names none. */
void step_units(step_reader *r, double *unit_mm);
/* Colour of every styled item: (*rgb)[entity] = r, g, b, flag (flag 1 = has a colour); NULL when
 * the file has no styled items. Caller frees. */
sc_status step_colours(step_reader *r, float (**rgb)[4]);

/* --- assemblies (step_assembly.c) ------------------------------------------------------- */

/* Called for each placement of a representation group: its member representations, the
 * placement (3x4, to model space), the product name ("" for roots and mapped items) and the
 * index the caller gave the enclosing visit (-1 for roots); *self is what children get. */
typedef sc_status (*step_visit_fn)(void *ctx, const int *reps, int n_reps, const double m[12],
                                   const char *name, int parent, int *self);
/* Walks every placement from the roots of the product structure. *n_roots counts the roots. */
sc_status step_assembly_walk(step_reader *r, step_visit_fn fn, void *ctx, int *n_roots);
/* Items list node of a representation and its length (-1 if it is not one). */
int step_rep_items(step_reader *r, int rep, int *count);

/* --- topology (step_topology.c) --------------------------------------------------------- */

/* Carries parameter curves out->c[first..] in a surface's own parameters into its NURBS's
 * (step_pcurve does this for edges; exact for lines along a parameter, else fitted). */
sc_status step_map_pieces(step_reader *r, int idx, const step_uv_map *map, double tol_uv, step_curves *out,
                          int first);

/* Whether idx is a B-spline surface (a bounded one: of any B-spline subtype). */
int step_is_bspline_surface(const step_reader *r, int idx);

/* Converts face idx (ADVANCED_FACE, FACE_SURFACE, CURVE_BOUNDED_SURFACE, or a bare B-spline
 * surface, whose domain is the face) into *face (its own coordinates). */
sc_status step_face_build(step_reader *r, int idx, int reversed, sc_face *face);

#endif
