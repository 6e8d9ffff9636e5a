/* Point inversion (P&T §6.1): Newton's method on f(u,v) = |S(u,v) - P|^2 / 2 with the exact
 * Hessian (second derivatives from math/nurbs_deriv.h), falling back to damped Gauss–Newton
 * where the Hessian is not positive definite (far from the surface, saddle regions) or singular
 * (at a pole dS/du = 0). Every step is line-searched so the distance never grows, which keeps
 * the iteration inside the basin it started in — what curve continuation needs. */
#include "model/fit.h"

#include "math/nurbs_deriv.h"

#include <string.h>

#define MAX_NEWTON 64
/* Bound of the backtracking: each cut is by 0.1 to 0.5, and it stops below a 1e-13 step. */
#define MAX_HALVINGS 40
/* Coarse start grid: points per direction, per control point, within bounds. */
#define GRID_PER_CTRL 4
#define GRID_MIN      8
#define GRID_MAX      64

typedef struct domain {
    double lo[2], hi[2];
    int closed[2];
} domain;

/* Into the domain: wrapped by the period across a seam, clamped otherwise. */
static double to_domain(const domain *dm, int d, double x)
{
    double lo = dm->lo[d], hi = dm->hi[d];
    if (dm->closed[d] && (x < lo || x > hi)) {
        double per = hi - lo, r = fmod(x - lo, per);
        x = lo + (r < 0 ? r + per : r);
    }
    return x < lo ? lo : (x > hi ? hi : x);
}

static double dist_at(const sc_nurbs_surface *s, const double uv[2], const double p[3])
{
    double q[3];
    sc_nurbs_surface_eval(s, uv[0], uv[1], q);
    return sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) +
                (q[2] - p[2]) * (q[2] - p[2]));
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Best point of a (g+1) x (g+1) parameter grid; with off_poles, of its points off the poles
 * (collapsed boundaries, where the other parameter is arbitrary). */
static void grid_start(const sc_nurbs_surface *s, const sc_surface_topology *topo, int off_poles,
                       const domain *dm, const double p[3], double uv[2])
{
    int gu = GRID_PER_CTRL * s->n_u, gv = GRID_PER_CTRL * s->n_v;
    gu = gu < GRID_MIN ? GRID_MIN : (gu > GRID_MAX ? GRID_MAX : gu);
    gv = gv < GRID_MIN ? GRID_MIN : (gv > GRID_MAX ? GRID_MAX : gv);
    double best = INFINITY;
    uv[0] = dm->lo[0], uv[1] = dm->lo[1]; /* kept only where no distance is finite */
    for (int j = 0; j <= gv; ++j)
        for (int i = 0; i <= gu; ++i) {
            if (off_poles && ((i == 0 && topo->degenerate[0]) || (i == gu && topo->degenerate[1]) ||
                              (j == 0 && topo->degenerate[2]) || (j == gv && topo->degenerate[3])))
                continue;
            double c[2] = {dm->lo[0] + (dm->hi[0] - dm->lo[0]) * i / gu,
                           dm->lo[1] + (dm->hi[1] - dm->lo[1]) * j / gv};
            double d = dist_at(s, c, p);
            if (d < best)
                best = d, uv[0] = c[0], uv[1] = c[1];
        }
}

/* Newton step delta solving H delta = -g (returns 2), or the damped Gauss–Newton step when H is
 * not positive definite (returns 1). Returns 0 when no descent direction exists (zero
 * Jacobian). A parameter with fixed[k] set stays where it is (delta[k] = 0) and the step solves
 * for the other one alone. Writes the slope g . delta of |S - p|^2 / 2 along the step. */
static int newton_step(double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3], const double p[3],
                       const int fixed[2], double delta[2], double *slope)
{
    double r[3] = {D[0][0][0] - p[0], D[0][0][1] - p[1], D[0][0][2] - p[2]};
    const double *Su = D[1][0], *Sv = D[0][1];
    double g[2] = {dot3(r, Su), dot3(r, Sv)};
    double J00 = dot3(Su, Su), J01 = dot3(Su, Sv), J11 = dot3(Sv, Sv);
    double H00 = J00 + dot3(r, D[2][0]), H01 = J01 + dot3(r, D[1][1]), H11 = J11 + dot3(r, D[0][2]);
    if (fixed[0] && fixed[1])
        return 0;
    if (fixed[0] || fixed[1]) {
        /* One free parameter: H01 drops out, and "definite" is the sign of one entry. */
        int k = fixed[0] ? 1 : 0;
        double h = k ? H11 : H00, j = k ? J11 : J00;
        int newton = h > 1e-12 * j;
        double a = newton ? h : j * (1 + 1e-9);
        delta[k] = -g[k] / a, delta[1 - k] = 0;
        *slope = g[k] * delta[k];
        return isfinite(delta[k]) && a > 0 ? 1 + newton : 0;
    }
    double det = H00 * H11 - H01 * H01;
    int newton = H00 > 0 && det > 1e-12 * H00 * H11;
    if (!newton) {
        /* J^T J is positive semi-definite; the damping makes it definite at a pole (J00 = 0)
         * while changing a regular step only at rounding level. */
        double lambda = 1e-9 * (J00 + J11);
        if (!(lambda > 0))
            return 0;
        H00 = J00 + lambda, H01 = J01, H11 = J11 + lambda;
        det = H00 * H11 - H01 * H01;
    }
    delta[0] = -(H11 * g[0] - H01 * g[1]) / det;
    delta[1] = -(H00 * g[1] - H01 * g[0]) / det;
    *slope = g[0] * delta[0] + g[1] * delta[1];
    return isfinite(delta[0]) && isfinite(delta[1]) ? 1 + newton : 0;
}

/* Parameters held at a bound of an open direction because the distance falls outwards there
 * (the gradient points inwards): the minimum is constrained, and a step in that parameter would
 * only be clamped back. Without this, the clamped step is not the Newton step of the free
 * parameter, and the line search cut it to a few 1e-5 per iteration (a fuzzed curve along the
 * edge v = v0 of its surface: 75 % of the inversions ended in a failed search of 40 halvings). */
static void active_bounds(double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3], const double p[3],
                          const domain *dm, const double cur[2], int fixed[2])
{
    double r[3] = {D[0][0][0] - p[0], D[0][0][1] - p[1], D[0][0][2] - p[2]};
    const double g[2] = {dot3(r, D[1][0]), dot3(r, D[0][1])};
    for (int k = 0; k < 2; ++k)
        fixed[k] = !dm->closed[k] && ((cur[k] <= dm->lo[k] && g[k] > 0) || (cur[k] >= dm->hi[k] && g[k] < 0));
}

/* Line-searched Newton from cur (updated) towards the foot point of p; returns the distance.
 * The line search backtracks by quadratic interpolation of the squared distance (Nocedal &
 * Wright §3.5; the factor kept within [0.1, 0.5]) and starts each iteration at twice the step
 * the previous one accepted: where one full step overshoots (beyond a crease of the surface, far
 * from the foot point) the next one does too, and halving from 1 every time cost about 12
 * surface evaluations per iteration there. A full step is still tried first after any
 * accepted full step, so convergence near the foot point stays quadratic. */
static double newton(const sc_nurbs_surface *s, const domain *dm, const double p[3], double cur[2])
{
    double d = dist_at(s, cur, p), p_norm = sqrt(dot3(p, p)), alpha = 1, flat_step = INFINITY;
    for (int it = 0; it < MAX_NEWTON && d > 0; ++it) {
        double D[SC_NURBS_MAX_DERIV + 1][SC_NURBS_MAX_DERIV + 1][3], delta[2], slope;
        int fixed[2];
        sc_nurbs_surface_derivs(s, cur[0], cur[1], 2, D);
        active_bounds(D, p, dm, cur, fixed);
        int kind = newton_step(D, p, fixed, delta, &slope);
        if (!kind)
            break;
        /* A trial step below this fraction of the domain moves S by rounding only. */
        const double reach = fmax(fabs(delta[0]) / (dm->hi[0] - dm->lo[0] + fabs(cur[0])),
                                  fabs(delta[1]) / (dm->hi[1] - dm->lo[1] + fabs(cur[1])));
        double next[2], dn = d;
        int accepted = 0;
        alpha = fmin(1, 2 * alpha);
        for (int h = 0; h < MAX_HALVINGS && !accepted; ++h) {
            next[0] = to_domain(dm, 0, cur[0] + alpha * delta[0]);
            next[1] = to_domain(dm, 1, cur[1] + alpha * delta[1]);
            dn = dist_at(s, next, p);
            /* Near the minimum the distance is flat to second order, so it stops resolving the
             * foot point at about sqrt(eps); a full Newton step that keeps the distance within
             * rounding is taken anyway, and converges quadratically. */
            accepted = dn < d || (alpha == 1 && kind == 2 && dn <= d + 1e-14 * (d + p_norm));
            if (accepted)
                break;
            if (alpha * reach < 1e-13)
                break;
            /* Minimiser of the quadratic through f(0), f'(0) = slope and f(alpha), f = dist^2/2. */
            double excess = 0.5 * (dn * dn - d * d) - slope * alpha;
            double shrink = excess > 0 ? -slope * alpha / (2 * excess) : 0.5;
            alpha *= fmin(0.5, fmax(0.1, shrink));
        }
        if (!accepted)
            break; /* at a (possibly constrained) minimum up to rounding */
        /* Converged when the step no longer moves the parameters beyond rounding, or when it
         * no longer changes the distance beyond rounding while moving the parameters by no more
         * than 1e-9 of the domain: off the surface (d > 0) the foot point is only resolved to
         * that level, and the full-step rule above would otherwise let the iterate wander in
         * rounding noise until MAX_NEWTON (on exported curves a few model-tolerances off their
         * surface, 56 of 64 iterations were such noise). */
        double step = fmax(fabs(next[0] - cur[0]) / (dm->hi[0] - dm->lo[0] + fabs(cur[0])),
                           fabs(next[1] - cur[1]) / (dm->hi[1] - dm->lo[1] + fabs(cur[1])));
        const int level = d - dn <= 1e-14 * (d + p_norm), flat = level && step <= 1e-9;
        /* A step that does not lower the distance beyond rounding is taken for the quadratic
         * convergence of full steps, so the next such step is far shorter; one that is not is
         * an oscillation (across a knot line where the surface is only C0, with the minimum on
         * it: 64 iterations between two points 3e-8 apart on a fuzzed face), and the better
         * point is kept. */
        if (level) {
            if (step > 0.5 * flat_step) {
                if (dn < d)
                    cur[0] = next[0], cur[1] = next[1], d = dn;
                break;
            }
            flat_step = step;
        } else {
            flat_step = INFINITY;
        }
        cur[0] = next[0], cur[1] = next[1], d = dn;
        if (!(step > 1e-15) || flat)
            break;
    }
    return d;
}

sc_status sc_surface_invert_topo(const sc_nurbs_surface *s, const sc_surface_topology *topo,
                                 const double p[3], const double *guess, double uv[2], double *dist)
{
    if (!s || !s->ctrl || !p || !uv || !isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
        return SC_ERR_INVALID;
    if (guess && (!isfinite(guess[0]) || !isfinite(guess[1])))
        return SC_ERR_INVALID;
    domain dm;
    sc_nurbs_surface_domain(s, &dm.lo[0], &dm.hi[0], &dm.lo[1], &dm.hi[1]);
    dm.closed[0] = topo->closed[0], dm.closed[1] = topo->closed[1];
    double cur[2] = {0, 0};
    if (guess)
        cur[0] = to_domain(&dm, 0, guess[0]), cur[1] = to_domain(&dm, 1, guess[1]);
    else
        grid_start(s, topo, 0, &dm, p, cur);
    double d = newton(s, &dm, p, cur);
    /* Stuck on a pole away from the point: there dS along the free parameter vanishes, and
     * Newton cannot turn it towards the point (bug25045_ick_0433.stp: samples of a cone's
     * ruling near the apex stayed at the apex, 0.22 away at 8 % of the edge). Newton again
     * from the best grid point off the poles; the nearer result is kept. */
    int on_pole = (cur[0] == dm.lo[0] && topo->degenerate[0]) ||
                  (cur[0] == dm.hi[0] && topo->degenerate[1]) ||
                  (cur[1] == dm.lo[1] && topo->degenerate[2]) || (cur[1] == dm.hi[1] && topo->degenerate[3]);
    if (on_pole && d > topo->eps) {
        double alt[2];
        grid_start(s, topo, 1, &dm, p, alt);
        double d2 = newton(s, &dm, p, alt);
        if (d2 < d)
            cur[0] = alt[0], cur[1] = alt[1], d = d2;
    }
    uv[0] = cur[0], uv[1] = cur[1];
    if (dist)
        *dist = d;
    return isfinite(d) ? SC_OK : SC_ERR_INVALID;
}

sc_status sc_surface_invert(const sc_nurbs_surface *s, const double p[3], const double *guess, double uv[2],
                            double *dist)
{
    if (!s || !s->ctrl)
        return SC_ERR_INVALID;
    sc_surface_topology topo;
    sc_surface_detect_topology(s, &topo);
    return sc_surface_invert_topo(s, &topo, p, guess, uv, dist);
}
