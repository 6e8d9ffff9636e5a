#include "trim/bernstein.h"

void sc_bernstein_split(const double *c, int n, int k, double t, double *left, double *right)
{
    /* right starts as the coefficients and is reduced in place; the first point of each level
     * is the next left coefficient. */
    for (int i = 0; i < (n + 1) * k; ++i)
        right[i] = c[i];
    for (int j = 0; j < k; ++j)
        left[j] = right[j];
    for (int r = 1; r <= n; ++r) {
        for (int i = 0; i <= n - r; ++i)
            for (int j = 0; j < k; ++j)
                right[i * k + j] = (1 - t) * right[i * k + j] + t * right[(i + 1) * k + j];
        for (int j = 0; j < k; ++j)
            left[r * k + j] = right[j];
    }
}

/* Binomial coefficient as double; exact for the small arguments used here (n <= 62). */
static double binom(int n, int k)
{
    double b = 1;
    for (int i = 1; i <= k; ++i)
        b = b * (n - k + i) / i;
    return b;
}

void sc_bernstein_rational_deriv_numerator(const double *pw, int degree, int dim, int comp, double *out)
{
    const int d = degree, st = dim + 1, m = 2 * d - 1;
    /* X'W - XW' with X' = d * sum dX_i B_i^{d-1}, likewise W'. The product of Bernstein forms of
     * degrees d-1 and d has coefficients sum_{i+j=k} C(d-1,i) C(d,j) / C(2d-1,k) a_i b_j. */
    for (int k = 0; k <= m; ++k)
        out[k] = 0;
    for (int i = 0; i < d; ++i) {
        double dx = d * (pw[(i + 1) * st + comp] - pw[i * st + comp]);
        double dw = d * (pw[(i + 1) * st + dim] - pw[i * st + dim]);
        for (int j = 0; j <= d; ++j) {
            double f = binom(d - 1, i) * binom(d, j) / binom(m, i + j);
            out[i + j] += f * (dx * pw[j * st + dim] - dw * pw[j * st + comp]);
        }
    }
}
