/* Building a face's trim loops from the curves a CAD file gives for its boundary, independent
 * of the file format (IGES and STEP readers share it): parameter-space curves of model-space
 * edges (exact on planes, fitted with sc_pcurve_fit_loosened elsewhere, with a bounded loosening
 * of the tolerance) and loop closing — orientation by model-space distances, unwrapping across seams,
 * bridging along poles, snapping and bridging of small gaps (model/model.h invariants).
 *
 *   sc_loop_builder b;
 *   sc_loop_builder_init(&b, &surface, tol);          // or sc_loop_builder_init_plane
 *   for each loop: curves[i] = sc_loop_pcurve(&b, edge3d[i]) or a given pcurve;
 *                  sc_loop_finish(&b, curves, n, outer, &face, err);
 *   sc_loop_builder_take_surface(&b, &face.surface, err);   // a plane gets its patch here
 *
 * A plane has no natural patch: while loops are built its frame coordinates are the (u,v)
 * parameters, and the patch is fitted to the box of the loops at the end. */
#ifndef SC_MODEL_LOOP_BUILD_H
#define SC_MODEL_LOOP_BUILD_H

#include "math/nurbs.h"
#include "model/model.h"

/* A gap larger than this fraction of the domain diagonal is not repaired: the loop is wrong. */
#define SC_LOOP_MAX_GAP_FRACTION 1e-2

typedef struct sc_loop_builder {
    sc_nurbs_surface s; /* owned; for a plane a provisional patch until take_surface */
    int plane;
    double origin[3], ex[3], ey[3]; /* plane: P(u,v) = origin + u ex + v ey */
    double tol;                     /* model-space tolerance */
    double tol_uv;                  /* the same in the parameter domain */
    int n_bridged;                  /* gaps closed by a line (counted over all loops) */
    int loosened_fits;              /* pcurves that met only a looser tolerance */
    double period[2];               /* internal: periods of the loop being closed (0 = open) */
    /* Model-space distance by which the file's own vertices lie off the ends of the next loop's
     * curves (0: none; set by the reader before sc_loop_finish): a gap at most twice that is
     * the file's vertex tolerance, not a missing edge, and is bridged whatever its size in the
     * domain. */
    double vertex_slack;
    /* How the next loop runs in the (u,v) plane, as the file says (set by the reader before
     * sc_loop_finish): +1 counterclockwise (the face to its left, seen against
     * dS/du x dS/dv), -1 clockwise, 0 unknown. Decides only where the file leaves the choice
     * free: which side of a seam a loop runs that meets it only at poles (a sphere's lune). */
    int orientation;
} sc_loop_builder;

/* Takes ownership of *s (zeroed). tol > 0 in model units. */
void sc_loop_builder_init(sc_loop_builder *b, sc_nurbs_surface *s, double tol);
/* A plane through origin with orthonormal (or sheared) frame ex, ey. */
sc_status sc_loop_builder_init_plane(sc_loop_builder *b, const double origin[3], const double ex[3],
                                     const double ey[3], double tol);
void sc_loop_builder_free(sc_loop_builder *b);

/* Parameter-space curve of model-space curve c3 (dim 3) on the builder's surface: exact for a
 * plane (affine image of the control points); otherwise sc_pcurve_fit_loosened from tol, loosened
 * at most four times up to 1e4 x tol for exports whose curves are only near their surface.
 * Every try is bounded; a non-finite tolerance ends the retries. err gets the fit's message. */
sc_status sc_loop_pcurve(sc_loop_builder *b, const sc_nurbs_curve *c3, sc_nurbs_curve *out, sc_error *err);

/* Orients and closes curves[0..n-1] (dim 2, in the surface's domain, consumed: the array's
 * curves are moved out or freed) into a loop of face; a loop crossing the seam of a closed
 * surface also gets its copy one period over (even-odd rule). SC_ERR_INVALID for a gap
 * larger than SC_LOOP_MAX_GAP_FRACTION of the domain diagonal (err says where), unless it runs
 * along a pole or along an iso-parameter line (u or v equal at both ends: an edge the export
 * left out along a boundary or ruling of the surface) or is within 2 x b->vertex_slack in model
 * space, which is bridged whatever its length in the domain. */
sc_status sc_loop_finish(sc_loop_builder *b, sc_nurbs_curve *curves, int n, int outer, sc_face *face,
                         sc_error *err);

/* Moves the surface into *out; for a plane builds the patch over the box of face's loops
 * (+1 % margin), SC_ERR_INVALID when the face has no bounded loop. */
sc_status sc_loop_builder_take_surface(sc_loop_builder *b, const sc_face *face, sc_nurbs_surface *out,
                                       sc_error *err);

#endif
