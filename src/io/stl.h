/* STL reader, binary and ASCII. Each facet becomes three unshared vertices (STL has no topology;
 * the mesh renderer takes flat face normals from the triangle itself, so the file's normals are
 * ignored). Errors name the line (ASCII) or the facet (binary, as entity). */
#ifndef SC_IO_STL_H
#define SC_IO_STL_H

#include "model/mesh.h"

sc_status sc_stl_read(const char *path, sc_mesh *mesh, sc_error *err);
/* Parses an STL held in memory; name is used in errors. */
sc_status sc_stl_parse(const char *data, size_t size, const char *name, sc_mesh *mesh, sc_error *err);

#endif
