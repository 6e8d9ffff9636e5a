#include "cli_util.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { MAX_WARNINGS = 32 };

static struct {
    int json, progress, strict;
    int n_warnings;
    char warnings[MAX_WARNINGS][256];
    double start;
    int progress_shown;
} g_cli;

double sc_cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sc_cli_common_option(const char *arg)
{
    if (!g_cli.start)
        g_cli.start = sc_cli_now();
    if (!strcmp(arg, "--json"))
        return g_cli.json = 1;
    if (!strcmp(arg, "--progress"))
        return g_cli.progress = 1;
    if (!strcmp(arg, "--strict"))
        return g_cli.strict = 1;
    return 0;
}

int sc_cli_json(void)
{
    return g_cli.json;
}

int sc_cli_strict(void)
{
    return g_cli.strict;
}

/* s as a JSON string body (quotes and control characters escaped) into out. */
static void json_escape(const char *s, char *out, size_t cap)
{
    size_t k = 0;
    for (; *s && k + 7 < cap; ++s) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            out[k++] = '\\', out[k++] = (char)c;
        else if (c < 0x20)
            k += (size_t)snprintf(out + k, cap - k, "\\u%04x", c);
        else
            out[k++] = (char)c;
    }
    out[k] = '\0';
}

int sc_cli_fail(const char *cmd, const sc_error *err)
{
    sc_cli_progress_end();
    if (g_cli.json) {
        char msg[1100], file[600];
        json_escape(err->message, msg, sizeof msg);
        json_escape(err->file, file, sizeof file);
        printf("{\"error\": {\"command\": \"%s\", \"status\": \"%s\", \"message\": \"%s\", \"file\": \"%s\", "
               "\"line\": %d, \"entity\": %d}}\n",
               cmd, sc_status_name(err->status), msg, file, err->line, err->entity);
        return 1;
    }
    char buf[1024];
    sc_error_format(err, buf, sizeof buf);
    fprintf(stderr, "splinecast %s: %s\n", cmd, buf[0] ? buf : sc_status_name(err->status));
    return 1;
}

int sc_cli_usage_error(const char *cmd, const char *why, const char *arg, void (*usage)(FILE *))
{
    if (g_cli.json) {
        char a[600] = "";
        if (arg)
            json_escape(arg, a, sizeof a);
        printf("{\"error\": {\"command\": \"%s\", \"status\": \"usage\", \"message\": \"%s%s%s\"}}\n", cmd,
               why, arg ? ": " : "", a);
    } else
        fprintf(stderr, "splinecast %s: %s%s%s%s\n", cmd, why, arg ? " '" : "", arg ? arg : "",
                arg ? "'" : "");
    if (usage)
        usage(stderr);
    return 2;
}

void sc_cli_warn(const char *cmd, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    sc_cli_progress_end();
    fprintf(stderr, "splinecast %s: warning: %s\n", cmd, msg);
    if (g_cli.n_warnings < MAX_WARNINGS)
        snprintf(g_cli.warnings[g_cli.n_warnings], sizeof g_cli.warnings[0], "%s", msg);
    g_cli.n_warnings++;
}

char *sc_cli_warnings_json(void)
{
    const int n = g_cli.n_warnings < MAX_WARNINGS ? g_cli.n_warnings : MAX_WARNINGS;
    char *out = malloc((size_t)n * 600 + 3);
    if (!out)
        return NULL;
    size_t k = 0;
    out[k++] = '[';
    for (int i = 0; i < n; ++i) {
        char e[560];
        json_escape(g_cli.warnings[i], e, sizeof e);
        k += (size_t)sprintf(out + k, "%s\"%s\"", i ? ", " : "", e);
    }
    out[k++] = ']';
    out[k] = '\0';
    return out;
}

int sc_cli_exit(int rc)
{
    return rc == 0 && g_cli.strict && g_cli.n_warnings ? 3 : rc;
}

void sc_cli_progress(void *user, const char *stage, long long done, long long total)
{
    if (!(g_cli.progress || isatty(2)) || sc_cli_now() - g_cli.start < 2.0)
        return;
    if (total > 0)
        fprintf(stderr, "\rsplinecast %s: %-10s %3.0f %%", (const char *)user, stage,
                100.0 * (double)done / (double)total);
    else
        fprintf(stderr, "\rsplinecast %s: %-10s ...  ", (const char *)user, stage);
    fflush(stderr);
    g_cli.progress_shown = 1;
}

void sc_cli_progress_end(void)
{
    if (g_cli.progress_shown)
        fputc('\n', stderr);
    g_cli.progress_shown = 0;
}

int sc_cli_parse_size(const char *s, int *w, int *h)
{
    char *end;
    long a = strtol(s, &end, 10);
    if (end == s || (*end != 'x' && *end != 'X'))
        return -1;
    const char *t = end + 1;
    long b = strtol(t, &end, 10);
    if (end == t || *end || a < 1 || b < 1 || a > 16384 || b > 16384)
        return -1;
    *w = (int)a, *h = (int)b;
    return 0;
}

int sc_cli_parse_double(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int sc_cli_parse_list(const char *s, double *out, int max)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", s);
    int n = 0;
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == max || sc_cli_parse_double(tok, &out[n]))
            return -1;
        ++n;
    }
    return n;
}

int sc_cli_parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}
