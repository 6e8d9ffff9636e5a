/* What every subcommand shares: the global flags (--json, --progress, --strict), error and
 * warning output (as JSON with --json), progress lines, option parsing. Public headers only. */
#ifndef SC_APPS_CLI_UTIL_H
#define SC_APPS_CLI_UTIL_H

#include "splinecast/sc_status.h"

#include <stdio.h>

/* Consumes a global flag (--json, --progress, --strict) wherever it appears; returns 1 if arg
 * was one. */
int sc_cli_common_option(const char *arg);
int sc_cli_json(void);
/* Whether --strict was given: warnings (skipped entities, isovalues out of range) become errors. */
int sc_cli_strict(void);
/* Monotonic wall-clock seconds. */
double sc_cli_now(void);
/* Prints the error ("splinecast CMD: file:line: message (entity N)", or a JSON object on stdout
 * with --json) and returns 1, the exit status of a failed command. */
int sc_cli_fail(const char *cmd, const sc_error *err);
/* A usage error: prints why (and the usage on stderr) and returns 2. arg may be NULL. */
int sc_cli_usage_error(const char *cmd, const char *why, const char *arg, void (*usage)(FILE *));
/* A warning on stderr ("splinecast CMD: warning: ..."); counted for sc_cli_exit. */
void sc_cli_warn(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The warnings so far, as a JSON array text for a sidecar (malloc'ed; "[]" when none). */
char *sc_cli_warnings_json(void);
/* rc, or 3 when rc is 0 but there were warnings and --strict was given. */
int sc_cli_exit(int rc);
/* An sc_progress_fn: "\rsplinecast: STAGE 42 %" on stderr for work that has run over 2 s, when
 * stderr is a terminal or --progress was given; user is the command name. */
void sc_cli_progress(void *user, const char *stage, long long done, long long total);
/* Ends a progress line if one was printed. */
void sc_cli_progress_end(void);
/* Parses "WxH" (e.g. 256x256) into w, h within 1..16384; returns 0 on success. */
int sc_cli_parse_size(const char *s, int *w, int *h);
/* Parses a finite double; returns 0 on success. */
int sc_cli_parse_double(const char *s, double *out);
/* Parses "a,b,c" into at most max finite doubles; returns the count, -1 on a bad value. */
int sc_cli_parse_list(const char *s, double *out, int max);
/* Parses a decimal integer within lo..hi; returns 0 on success. */
int sc_cli_parse_int(const char *s, int lo, int hi, int *out);
/* Standard error-stream is a terminal (progress reporting is enabled only then). */
int sc_cli_stderr_is_tty(void);

#endif
