#include "io/xml_error.h"

#include "core/error.h"

#include <stdio.h>
#include <string.h>

sc_status sc_xml_parse_error(xmlParserCtxt *ctx, const char *file, sc_error *err)
{
    const xmlError *e = xmlCtxtGetLastError(ctx);
    char msg[400] = "not well-formed XML";
    if (e && e->message) {
        snprintf(msg, sizeof msg, "XML: %s", e->message);
        size_t n = strlen(msg);
        while (n && (msg[n - 1] == '\n' || msg[n - 1] == ' '))
            msg[--n] = '\0';
    }
    return sc_error_set(err, e && e->domain == XML_FROM_IO ? SC_ERR_IO : SC_ERR_PARSE, file, e ? e->line : 0,
                        -1, "%s", msg);
}
