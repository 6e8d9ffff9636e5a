#include "core/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *sc_status_name(sc_status status)
{
    switch (status) {
    case SC_OK: return "ok";
    case SC_ERR_IO: return "i/o error";
    case SC_ERR_PARSE: return "parse error";
    case SC_ERR_UNSUPPORTED: return "unsupported";
    case SC_ERR_INVALID: return "invalid input";
    case SC_ERR_NOMEM: return "out of memory";
    case SC_ERR_GPU: return "gpu error";
    case SC_ERR_BUDGET: return "gpu budget exhausted";
    }
    return "unknown status";
}

sc_status sc_error_set(sc_error *err, sc_status status, const char *file, int line, int entity,
                       const char *fmt, ...)
{
    if (!err)
        return status;
    err->status = status;
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    err->line = line;
    err->entity = entity;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return status;
}

void sc_error_prefix(sc_error *err, const char *fmt, ...)
{
    if (!err)
        return;
    char prefix[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    char old[sizeof err->message];
    memcpy(old, err->message, sizeof old);
    snprintf(err->message, sizeof err->message, "%s: %s", prefix, old);
}

void sc_error_format(const sc_error *err, char *buf, int size)
{
    if (!buf || size <= 0)
        return;
    if (!err) {
        buf[0] = '\0';
        return;
    }
    char where[320] = "";
    if (err->file[0] && err->line > 0)
        snprintf(where, sizeof where, "%s:%d: ", err->file, err->line);
    else if (err->file[0])
        snprintf(where, sizeof where, "%s: ", err->file);
    if (err->entity >= 0)
        snprintf(buf, (size_t)size, "%s%s (entity %d)", where, err->message, err->entity);
    else
        snprintf(buf, (size_t)size, "%s%s", where, err->message);
}

int sc_error_report(const char *prog, const sc_error *err)
{
    char line[1024];
    sc_error_format(err, line, sizeof line);
    fprintf(stderr, "%s: %s\n", prog ? prog : "splinecast",
            line[0] ? line : sc_status_name(err ? err->status : SC_OK));
    return 1;
}
