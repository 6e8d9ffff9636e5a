/* Bar-chart panels for the benches' SVG plots (bench warp's Fig. 6.12/6.13 and 6.15): grouped or
 * stacked bars with a linear axis from 0, a legend and the values' labels. */
#ifndef SC_BENCH_SVG_BARS_H
#define SC_BENCH_SVG_BARS_H

#include <stdio.h>

typedef struct sc_svg_bars {
    const char *title, *y_label;
    int groups, series;              /* bars: groups x series */
    const char *const *group_names;  /* along the x axis */
    const char *const *series_names; /* the legend */
    const double *values;            /* values[g * series + s], >= 0 */
    const char *const *group_notes;  /* optional text above each group (NULL = none) */
    int stacked;                     /* 1: a group's series stacked in one bar; 0: side by side */
} sc_svg_bars;

/* Creates the SVG document `path` of width x height pixels; NULL (and a line on log) when it
 * cannot be written. */
FILE *sc_svg_open(const char *path, double width, double height, FILE *log);
/* One panel with its top-left corner at (x, y), width x height pixels. */
void sc_svg_bars_panel(FILE *f, double x, double y, double width, double height, const sc_svg_bars *b);
/* Ends the document and closes it. */
void sc_svg_close(FILE *f);

#endif
