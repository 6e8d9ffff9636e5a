/* Writing text into XML attribute values (field names chosen by users end up in both the G+Smo
 * and the VTU writer). */
#ifndef SC_IO_XML_ESCAPE_H
#define SC_IO_XML_ESCAPE_H

#include <stdio.h>

/* Writes s with & < > " replaced by their entities, safe inside a double-quoted attribute. */
void sc_xml_fputs_escaped(FILE *f, const char *s);

#endif
