#include "io/xml_escape.h"

void sc_xml_fputs_escaped(FILE *f, const char *s)
{
    for (; *s; ++s)
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
}
