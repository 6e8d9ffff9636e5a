/* Subcommand table shared by main.c and the cmd_*.c files. Each run() gets argv starting at the
 * subcommand's name and returns the process exit status (0 ok, 1 failure, 2 usage). */
#ifndef SC_APPS_CMD_H
#define SC_APPS_CMD_H

#include <stddef.h>

typedef struct sc_cmd {
    const char *name;
    const char *help;
    int (*run)(int argc, char **argv);
} sc_cmd;

/* Runs the entry of `table` named argv[1] with argv shifted by one; prints the table as usage
 * for --help / -h (exit 0), no argument or an unknown name (exit 2). `prog` and `what` word the
 * messages ("splinecast", "command"). Shared by main.c and the bench dispatcher (cmd_bench.c). */
int sc_cmd_dispatch(const char *prog, const char *what, const sc_cmd *table, size_t n, int argc, char **argv);

/* The bench subcommands (cmd_bench_*.c) parse arguments into the descriptors of
 * splinecast/sc_bench.h; the benchmarks themselves are library code (src/bench/).
 * bench aa [FILE] [--size N] [--zoom Z] [--frames N] [--reference K] [--append FILE]: thesis
 * Table 3.4 (cmd_bench_aa.c); argv[0] is "aa". Dispatched by cmd_bench.c. */
int sc_bench_aa(int argc, char **argv);
int sc_bench_oit(int argc, char **argv);
int sc_bench_warp(int argc, char **argv);
int sc_cmd_info(int argc, char **argv);
/* info --gpu [--json]: GPU capabilities (cmd_info_gpu.c); argv[0] is "info". */
int sc_cmd_info_gpu(int argc, char **argv);
int sc_cmd_volume(int argc, char **argv);
int sc_cmd_render(int argc, char **argv);
int sc_cmd_demo(int argc, char **argv);
/* bench BENCHMARK ...: dispatches on argv[1] (cmd_bench.c) to the benchmarks below. */
int sc_cmd_bench(int argc, char **argv);
/* bench trim [--grid N] [--append FILE] [FILES...] (cmd_bench_trim.c); argv[0] is "trim". */
int sc_cmd_bench_trim(int argc, char **argv);
/* bench trim --gpu [--size N] [--append FILE.md] [MODEL...]: thesis Table 3.3 on the GPU
 * (cmd_bench_trim_gpu.c); the words "trim" and "--gpu" in argv are skipped, so the dispatcher
 * may pass its argv on as it is. */
int sc_bench_trim_gpu(int argc, char **argv);
/* iso FILE --field NAME --iso V[,V...] ... (cmd_iso.c): isosurfaces of a volume's field. */
int sc_cmd_iso(int argc, char **argv);
/* bench iso (cmd_bench_iso.c), dispatched by `bench`; argv[0] is "iso". */
int sc_bench_iso(int argc, char **argv);
/* bench scale [--faces N,...] [--holes H] [--size WxH] [--frames N] [--threads T] [--dir DIR]
 * [--keep] [--append FILE] (cmd_bench_scale.c), dispatched by `bench`; argv[0] is "scale". */
int sc_bench_scale(int argc, char **argv);

/* view FILE... [options] (cmd_view.c): the interactive viewer (apps/viewer). */
int sc_cmd_view(int argc, char **argv);

#endif
