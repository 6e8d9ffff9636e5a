/* VTK XML UnstructuredGrid (.vtu) with rational Bézier hexahedra (VTK_BEZIER_HEXAHEDRON = 79),
 * the form ParaView (>= 5.9) draws NURBS volumes in.
 *
 * Write: every patch and field is split into Bézier cells by knot insertion (thesis §4.4,
 * math/bezier.h); each cell gets its own (d0+1)(d1+1)(d2+1) points in VTK's Bézier hexahedron
 * order (sc_vtu_bezier_hex_index, docs/volume-formats.md), cell data HigherOrderDegrees (3
 * components) and PatchId, point data RationalWeights and one array per field name (a field
 * missing on a patch is NaN there).
 * Read: each cell becomes one single-cell Bézier patch (knots 0..0 1..1) whose control points
 * are gathered through the connectivity, so points shared between cells are duplicated per cell;
 * a point-data array becomes a field of every cell where it is not all NaN. Linear hexahedra
 * (type 12) are read as degree (1,1,1). Supported encodings: ascii and inline base64 "binary"
 * without compression; appended data and compressed files are rejected as unsupported. */
#ifndef SC_IO_VTU_H
#define SC_IO_VTU_H

#include "model/volume.h"

#define SC_VTK_HEXAHEDRON        12
#define SC_VTK_BEZIER_HEXAHEDRON 79

typedef struct sc_vtu_desc {
    int binary; /* 0: ascii (default); 1: inline base64 with a UInt32 byte-count header */
} sc_vtu_desc;

/* Index within a VTK Bézier/Lagrange hexahedron of the control point (i,j,k) of a cell of the
 * given degrees: 8 corners, then the 12 edges' interior points, then the 6 faces' interiors, then
 * the body (VTK's vtkHigherOrderHexahedron::PointIndexFromIJK convention). */
int sc_vtu_bezier_hex_index(int i, int j, int k, const int degree[3]);

/* desc may be NULL (ascii). */
sc_status sc_vtu_write(const char *path, const sc_volume_model *m, const sc_vtu_desc *desc, sc_error *err);
sc_status sc_vtu_read(const char *path, sc_volume_model **out, sc_error *err);

#endif
