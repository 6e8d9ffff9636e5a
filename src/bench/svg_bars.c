#include "bench/svg_bars.h"

#include <math.h>

static const char *const k_colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
enum { N_COLOURS = sizeof k_colours / sizeof k_colours[0] };

FILE *sc_svg_open(const char *path, double width, double height, FILE *log)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(log, "cannot write the plot %s\n", path);
        return NULL;
    }
    fprintf(f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" font-family=\"sans-serif\" "
            "font-size=\"11\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            width, height);
    return f;
}

void sc_svg_close(FILE *f)
{
    fprintf(f, "</svg>\n");
    fclose(f);
}

/* The axis maximum: the largest bar (or stack) rounded up to 1, 2 or 5 times a power of ten. */
static double axis_max(const sc_svg_bars *b)
{
    double top = 0;
    for (int g = 0; g < b->groups; ++g) {
        double sum = 0;
        for (int s = 0; s < b->series; ++s) {
            const double v = b->values[g * b->series + s];
            sum = b->stacked ? sum + v : fmax(sum, v);
        }
        top = fmax(top, sum);
    }
    if (!(top > 0))
        return 1;
    const double p = pow(10, floor(log10(top)));
    return top <= p ? p : top <= 2 * p ? 2 * p : top <= 5 * p ? 5 * p : 10 * p;
}

void sc_svg_bars_panel(FILE *f, double x, double y, double width, double height, const sc_svg_bars *b)
{
    const double L = 56, R = 8, T = 34 + 13.0 * b->series, B = 30;
    const double px = x + L, py = y + T, pw = width - L - R, ph = height - T - B, top = axis_max(b);
    fprintf(f, "<text x=\"%g\" y=\"%g\" font-weight=\"bold\">%s</text>\n", x + 4, y + 14, b->title);
    for (int s = 0; s < b->series; ++s)
        fprintf(f,
                "<rect x=\"%g\" y=\"%g\" width=\"10\" height=\"10\" fill=\"%s\"/><text x=\"%g\" "
                "y=\"%g\">%s</text>\n",
                px, y + 22 + 13.0 * s, k_colours[s % N_COLOURS], px + 14, y + 31 + 13.0 * s,
                b->series_names[s]);
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#444\"/>\n", px, py,
            pw, ph);
    for (int k = 0; k <= 4; ++k) {
        const double ty = py + ph - ph * k / 4.0;
        fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"end\">%g</text>\n", px - 4, ty + 4, top * k / 4.0);
        if (k > 0 && k < 4)
            fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#ddd\"/>\n", px, ty, px + pw,
                    ty);
    }
    fprintf(f, "<text x=\"%g\" y=\"%g\" transform=\"rotate(-90 %g %g)\" text-anchor=\"middle\">%s</text>\n",
            x + 12, py + ph / 2, x + 12, py + ph / 2, b->y_label);
    const double gw = pw / b->groups, bw = 0.8 * gw / (b->stacked ? 1 : b->series);
    for (int g = 0; g < b->groups; ++g) {
        const double gx = px + g * gw + 0.1 * gw;
        double base = 0;
        for (int s = 0; s < b->series; ++s) {
            const double v = b->values[g * b->series + s], hgt = ph * v / top;
            const double bx = b->stacked ? gx : gx + s * bw, by = py + ph - ph * base / top - hgt;
            fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n", bx, by,
                    bw, hgt, k_colours[s % N_COLOURS]);
            if (!b->stacked)
                fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"9\">%.3g</text>\n",
                        bx + bw / 2, by - 2, v);
            base = b->stacked ? base + v : 0;
        }
        if (b->group_notes && b->group_notes[g])
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"9\">%s</text>\n",
                    gx + 0.4 * gw, py + ph - ph * base / top - 3, b->group_notes[g]);
        fprintf(f, "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%s</text>\n", px + (g + 0.5) * gw,
                py + ph + 14, b->group_names[g]);
    }
}
