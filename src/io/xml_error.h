/* The one place that turns a libxml2 parse failure into an sc_error (file, line, libxml2's
 * message), shared by the XML-based readers (G+Smo, VTU). */
#ifndef SC_IO_XML_ERROR_H
#define SC_IO_XML_ERROR_H

#include "splinecast/sc_status.h"

#include <libxml/parser.h>

/* Fills err from the context's last error and returns SC_ERR_PARSE (SC_ERR_IO when libxml2 could
 * not read the input). */
sc_status sc_xml_parse_error(xmlParserCtxt *ctx, const char *file, sc_error *err);

/* Options both readers use: no network, no libxml2 output on stderr, line numbers above 65535. */
#define SC_XML_PARSE_OPTIONS (XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_BIG_LINES)

#endif
