/* G+Smo XML volume files (the IGA library's native format) <-> sc_volume_model.
 *
 * Read: every <Geometry type="TensorBSpline3"|"TensorNurbs3"> becomes a patch, except those
 * tagged field="NAME" patch="ID", which become attribute fields of patch ID (Splinecast's
 * convention, docs/volume-formats.md; G+Smo ignores the extra attributes). <MultiPatch> gives the
 * interfaces and boundary sides. Other geometry types (curves, surfaces) are skipped with a note
 * in model->notes; a file without any trivariate geometry is rejected.
 * Write: the same format, numbers with 17 significant digits so that read(write(m)) == m exactly.
 * Errors carry the file, the XML line (libxml2 node lines plus newlines inside the text), the patch
 * index as entity, and a message naming the patch id and the element that is wrong. */
#ifndef SC_IO_GISMO_XML_H
#define SC_IO_GISMO_XML_H

#include "model/volume.h"

#include <stddef.h>

sc_status sc_gismo_xml_read(const char *path, sc_volume_model **out, sc_error *err);
/* Same, from memory; `name` is used as the file name in errors. */
sc_status sc_gismo_xml_read_memory(const char *data, size_t size, const char *name, sc_volume_model **out,
                                   sc_error *err);
sc_status sc_gismo_xml_write(const char *path, const sc_volume_model *m, sc_error *err);

#endif
