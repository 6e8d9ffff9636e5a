/* What every `splinecast bench` subcommand shares: appending a result table to a Markdown log
 * (bench/RESULTS.md) together with what is needed to compare it later — the machine (CPU model
 * and cores), the date and the exact command. */
#ifndef SC_APPS_BENCH_REPORT_H
#define SC_APPS_BENCH_REPORT_H

/* Appends "## title", machine, date, command (argv of the subcommand, argv[0] = its name) and
 * `table` (Markdown) to path, creating the file with a short header if missing. Returns 0, or
 * -1 with a message on stderr. */
int sc_bench_append(const char *path, const char *title, const char *table, int argc, char **argv);

#endif
