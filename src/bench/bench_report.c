/* sc_bench_append (sc_bench.h): the results log every bench writes to. */
#include "splinecast/sc_bench.h"

#include "core/error.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* The CPU model as /proc/cpuinfo names it ("model name"), or "unknown CPU". */
static void cpu_model(char *out, size_t cap)
{
    snprintf(out, cap, "unknown CPU");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        const char *colon = strchr(line, ':');
        if (strncmp(line, "model name", 10) || !colon)
            continue;
        colon += 1 + (colon[1] == ' ');
        snprintf(out, cap, "%.*s", (int)strcspn(colon, "\n"), colon);
        break;
    }
    fclose(f);
}

/* The process's own command line as it was started (/proc/self/cmdline: NUL-separated arguments),
 * an argument with a space in quotes; false when it cannot be read (not Linux). */
static bool own_command_line(FILE *f)
{
    FILE *in = fopen("/proc/self/cmdline", "rb");
    if (!in)
        return false;
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, in);
    fclose(in);
    if (n == 0)
        return false;
    buf[n] = '\0';
    for (size_t i = 0; i < n; i += strlen(buf + i) + 1) {
        const char *arg = buf + i;
        const char *quote = strchr(arg, ' ') ? "'" : "";
        fprintf(f, "%s%s%s%s", i ? " " : "", quote, arg, quote);
    }
    return true;
}

sc_status sc_bench_append(const char *path, const char *title, const char *table, int argc, char *const *argv,
                          sc_error *err)
{
    FILE *probe = fopen(path, "r");
    int exists = probe != NULL;
    if (probe)
        fclose(probe);
    FILE *f = fopen(path, "a");
    if (!f)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "cannot append the benchmark results");
    if (!exists)
        fprintf(f, "# Splinecast benchmark results\n\n"
                   "Appended by `splinecast bench ... --append bench/RESULTS.md` (`make bench`). Each entry\n"
                   "names the machine, date and command; compare ratios within one entry, absolute times\n"
                   "only between entries of the same machine.\n");
    char cpu[256], date[64];
    cpu_model(cpu, sizeof cpu);
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", &tm);
    fprintf(f, "\n## %s\n\n- machine: %s, %ld cores\n- date: %s\n- command: `", title, cpu,
            sysconf(_SC_NPROCESSORS_ONLN), date);
    for (int i = 0; i < argc; ++i)
        fprintf(f, "%s%s", i ? " " : "", argv[i]);
    if (argc <= 0 && !own_command_line(f))
        fputs("(unknown)", f);
    fprintf(f, "`\n\n%s", table);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return sc_error_set(err, SC_ERR_IO, path, 0, -1, "writing the benchmark results failed");
    return SC_OK;
}
