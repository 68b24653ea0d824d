#include "digest.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* The fused per-sample pass of a reduction, the 3-bar kinematics and the adaptation's change
 * sums (emaspec.reduction.kernel: the wrappers there say the physics and the layouts). Each
 * line is the arithmetic of the numba kernels these replace, in their order: the same bits. */

#define ROWS 6
#define BINNED 4
#define R_CUBE 4
#define R_SPEED 5
#define C_HAS 0
#define C_T 1
#define C_X 2
#define C_CODE 3
#define C_F2 4
#define C_R 5
#define E_F 0
#define E_V 4
#define E_A 8
#define E_XMIN 12
#define E_XMAX 13
#define EXTREMES_SIZE 14
#define HEAT_SIZE 5

/* 2**-1.5, emaspec.physics.fatigue.UNLOADED_SHARE: the relieved side loses 0.354 |F| */
static const double UNLOADED_SHARE = 0x1.6a09e667f3bcdp-2;

#define EM_ZERO_DIVISION (-1) /* a division by zero: the wrapper raises ZeroDivisionError, as numba did */

/* Python's max(a, b): b only where b > a (a NaN b keeps a) */
static inline double max_f(double a, double b) { return (b > a) ? b : a; }

/* kernel._power: the paper's small integer exponents by multiplication (emaspec.physics.fatigue._power) */
static inline double power(double x, double p) {
    if (p == 1.0) return x;
    if (p == 2.0) return x * x;
    if (p == 3.0) return x * x * x;
    if (p == 4.0) return x * x * x * x;
    return pow(x, p);
}

/* kernel._bin: shifted bin of c, 0 below edges[0], m for edges[m-1] <= c < edges[m], n + 1 above, the
 * last edge in bin n; EM_ZERO_DIVISION where numba divided by zero (a NaN c over equal edges). */
static inline int64_t bin_of(double c, const double *edges, int64_t size) {
    int64_t n = size - 1;
    if (c < edges[0]) return 0;
    if (c >= edges[n]) return c == edges[n] ? n : n + 1;
    if (n == 0) return EM_ZERO_DIVISION;
    double width = (edges[n] - edges[0]) / (double)n;
    if (width == 0.0) return EM_ZERO_DIVISION;
    double q = (c - edges[0]) / width; /* uniform edges: the right bin, give or take rounding */
    /* int(q) as numba's, clamped to n - 1; a NaN c (undefined in numba's cast) goes to n - 1 too */
    int64_t k = (q < (double)n) ? (int64_t)q : n - 1;
    if (k > n - 1) k = n - 1;
    while (k > 0 && c < edges[k]) k -= 1;
    while (k < n - 1 && c >= edges[k + 1]) k += 1;
    return k + 1;
}

/* kernel._split: an interval from coordinate ca (bin ba) to cb (bin bb != ba) into row ``out`` of
 * bins, split exactly at the edges it crosses; each piece the integral of the linear rate. */
static inline void split(double *out, double ca, double cb, int64_t ba, int64_t bb, const double *edges,
                         double hdt, double ra, double rb, double whole) {
    int64_t step = bb > ba ? 1 : -1;
    int64_t left = ba;
    int64_t count = bb > ba ? bb - ba : ba - bb;
    for (int64_t u = 0; u < count; u++) {
        int64_t entered = left + step;
        double edge = step > 0 ? edges[left] : edges[entered]; /* shifted bin m spans [edges[m-1], edges[m]] */
        double lam = (edge - ca) / (cb - ca); /* cb != ca: their bins differ */
        lam = lam < 0.0 ? 0.0 : (lam > 1.0 ? 1.0 : lam); /* rounding only */
        double g = hdt * lam * (2.0 * ra + lam * (rb - ra));
        out[left] += g;
        out[entered] -= g;
        left = entered;
    }
    out[bb] += whole;
}

/* kernel.accumulate: one chunk into the partial results. Damage rates r = F_s^j |V|^k of both laws on
 * both sides through the linear contact law (paper eq 17-18), their trapezoids binned over time and
 * stroke, |F|^3 |V| and |V|, extremes, per-phase sums and maxima, the trapezoids of F^2 into thermal
 * blocks (paper eq 20-22). by_time is BINNED x n_time_cols, by_stroke BINNED x n_stroke_cols,
 * phase_damage ROWS x phases, phase_max 3 x phases, all C order. Returns the number of thermal
 * blocks completed, or EM_ZERO_DIVISION (the state then as numba left it when it raised). */
int64_t em_accumulate(const double *t, const double *x, const double *v, const double *a, const double *f,
                      const int64_t *code, int64_t n, double t_first, const double *laws, const double *time_edges,
                      int64_t n_time_edges, const double *stroke_edges, int64_t n_stroke_edges, double *carry,
                      double *total, double *by_time, int64_t n_time_cols, double *by_stroke, int64_t n_stroke_cols,
                      double *phase_time, double *phase_damage, double *phase_max, int64_t phases, double *extremes,
                      double *heat, double *blocks) {
    /* the state a sample updates, in locals (no store through a pointer that might alias the samples:
     * kept in registers), written back at the end, or where a division by zero stops the pass */
    double cr[C_R + ROWS], tot[ROWS], ext[EXTREMES_SIZE], ht[HEAT_SIZE];
    memcpy(cr, carry, sizeof cr);
    memcpy(tot, total, sizeof tot);
    memcpy(ext, extremes, sizeof ext);
    memcpy(ht, heat, sizeof ht);
    int64_t status = 0;
    int64_t pbt = -1, pbs = -1; /* the previous sample's bins, once known (the same as binning it again) */
    double preload = laws[0];
    int64_t per_block = (int64_t)ht[0];
    int64_t nb = 0;
    double r[ROWS];
    for (int64_t i = 0; i < n; i++) {
        double fi = f[i];
        double vi = v[i];
        double ai = a[i];
        double xi = x[i];
        double ti = t[i] - t_first;
        int64_t ci = code[i];
        /* contact loads and damage rates */
        double af = fabs(fi);
        double relieved = af * (-UNLOADED_SHARE) + preload;
        if (relieved < 0.0) relieved = 0.0;
        double plus = fi > 0.0 ? fi : 0.0;
        double minus = plus - fi;
        plus += relieved;
        minus += relieved;
        double av = fabs(vi);
        for (int law = 0; law < 2; law++) {
            double j = laws[1 + 2 * law];
            double k = laws[2 + 2 * law];
            double rp = power(plus, j);
            double rm = power(minus, j);
            if (k != 0.0) {
                double s = power(av, k);
                rp *= s;
                rm *= s;
            }
            r[2 * law] = rp;
            r[2 * law + 1] = rm;
        }
        r[R_CUBE] = af * af * af * av;
        r[R_SPEED] = av;
        /* the interval from the previous sample */
        int64_t bt = bin_of(ti, time_edges, n_time_edges);
        if (bt < 0) { status = EM_ZERO_DIVISION; goto done; }
        int64_t bs = bin_of(xi, stroke_edges, n_stroke_edges);
        if (bs < 0) { status = EM_ZERO_DIVISION; goto done; }
        if (cr[C_HAS] != 0.0) {
            double t0 = cr[C_T];
            double x0 = cr[C_X];
            double dt = ti - t0;
            double hdt = 0.5 * dt;
            int64_t bt0 = pbt >= 0 ? pbt : bin_of(t0, time_edges, n_time_edges);
            if (bt0 < 0) { status = EM_ZERO_DIVISION; goto done; }
            int64_t bs0 = pbs >= 0 ? pbs : bin_of(x0, stroke_edges, n_stroke_edges);
            if (bs0 < 0) { status = EM_ZERO_DIVISION; goto done; }
            int64_t c0 = (int64_t)cr[C_CODE];
            if (c0 >= 0) phase_time[c0] += dt;
            for (int row = 0; row < ROWS; row++) {
                double ra = cr[C_R + row];
                double rb = r[row];
                double c = (ra + rb) * hdt;
                tot[row] += c;
                if (c0 >= 0) phase_damage[row * phases + c0] += c;
                if (row >= BINNED) continue;
                double *time_row = by_time + row * n_time_cols;
                double *stroke_row = by_stroke + row * n_stroke_cols;
                if (bt == bt0)
                    time_row[bt] += c;
                else
                    split(time_row, t0, ti, bt0, bt, time_edges, hdt, ra, rb, c);
                if (bs == bs0)
                    stroke_row[bs] += c;
                else
                    split(stroke_row, x0, xi, bs0, bs, stroke_edges, hdt, ra, rb, c);
            }
        }
        double sq = fi * fi;
        if (cr[C_HAS] != 0.0) {
            /* square-load blocks: the trapezoid of the interval ending here, in sampling steps */
            ht[1] += 0.5 * (cr[C_F2] + sq);
            ht[2] += 1.0;
            if (ht[2] == (double)per_block) {
                if (per_block == 0) { status = EM_ZERO_DIVISION; goto done; }
                blocks[nb] = ht[1] / (double)per_block;
                nb += 1;
                ht[1] = 0.0;
                ht[2] = 0.0;
            }
        }
        pbt = bt;
        pbs = bs;
        cr[C_HAS] = 1.0;
        cr[C_T] = ti;
        cr[C_X] = xi;
        for (int row = 0; row < ROWS; row++) cr[C_R + row] = r[row];
        cr[C_CODE] = (double)ci;
        cr[C_F2] = sq;
        /* extremes (the first of equal maxima) and per-phase maxima */
        double aa = fabs(ai);
        if (af > ext[E_F]) {
            ext[E_F] = af;
            ext[E_F + 1] = t[i];
            ext[E_F + 2] = xi;
            ext[E_F + 3] = (double)ci;
        }
        if (av > ext[E_V]) {
            ext[E_V] = av;
            ext[E_V + 1] = t[i];
            ext[E_V + 2] = xi;
            ext[E_V + 3] = (double)ci;
        }
        if (aa > ext[E_A]) {
            ext[E_A] = aa;
            ext[E_A + 1] = t[i];
            ext[E_A + 2] = xi;
            ext[E_A + 3] = (double)ci;
        }
        if (xi < ext[E_XMIN]) ext[E_XMIN] = xi;
        if (xi > ext[E_XMAX]) ext[E_XMAX] = xi;
        if (ci >= 0) {
            if (af > phase_max[ci]) phase_max[ci] = af;
            if (av > phase_max[phases + ci]) phase_max[phases + ci] = av;
            if (aa > phase_max[2 * phases + ci]) phase_max[2 * phases + ci] = aa;
        }
        ht[3] += sq;
    }
    ht[4] += (double)n;
    status = nb;
done:
    memcpy(carry, cr, sizeof cr);
    memcpy(total, tot, sizeof tot);
    memcpy(extremes, ext, sizeof ext);
    memcpy(heat, ht, sizeof ht);
    return status;
}

/* kernel.three_bar: hinge -> actuator through the exact 3-bar (paper 4.3, C at the origin):
 * B = R (cos phi, sin phi), phi = arm_angle + beta, d = B - A, L = |d|, lam = (b_x d_y - b_y d_x) / L,
 * lam' = (R^2 - d.B - lam^2) / L; x = L - L(0), V = lam w, a = lam beta'' + lam' w^2, F = T / lam.
 * Returns 0, or EM_ZERO_DIVISION where numba raised (L = 0 before sample i's outputs, lam = 0 after
 * its x, V, a). */
int64_t em_three_bar(const double *beta, const double *rate, const double *acc, const double *moment, int64_t n,
                     double arm, double arm_angle, double ax, double ay, double zero, double *out_x, double *out_v,
                     double *out_a, double *out_f) {
    double r2 = arm * arm;
    for (int64_t i = 0; i < n; i++) {
        double phi = arm_angle + beta[i];
        double bx = arm * cos(phi);
        double by = arm * sin(phi);
        double dx = bx - ax;
        double dy = by - ay;
        double length = sqrt(dx * dx + dy * dy);
        if (length == 0.0) return EM_ZERO_DIVISION;
        double lam = (bx * dy - by * dx) / length;
        double slope = (r2 - (dx * bx + dy * by) - lam * lam) / length;
        double w = rate[i];
        out_x[i] = length - zero;
        out_v[i] = lam * w;
        out_a[i] = lam * acc[i] + slope * w * w;
        if (lam == 0.0) return EM_ZERO_DIVISION;
        out_f[i] = moment[i] / lam;
    }
    return 0;
}

/* kernel.change_sums: into out (added in, maxima kept) sum dx^2, sum df^2, sum x^2, sum F^2, max |dx|,
 * max |df|, dx = after_x - before_x, df = after_f - before_f, summed in order. */
void em_change_sums(const double *before_x, const double *after_x, const double *before_f, const double *after_f,
                    int64_t n, double *out) {
    double sdx = 0.0, sdf = 0.0, sx = 0.0, sf = 0.0;
    double mdx = out[4], mdf = out[5];
    for (int64_t i = 0; i < n; i++) {
        double dx = after_x[i] - before_x[i];
        double df = after_f[i] - before_f[i];
        sdx += dx * dx;
        sdf += df * df;
        sx += before_x[i] * before_x[i];
        sf += before_f[i] * before_f[i];
        mdx = max_f(mdx, fabs(dx));
        mdf = max_f(mdf, fabs(df));
    }
    out[0] += sdx;
    out[1] += sdf;
    out[2] += sx;
    out[3] += sf;
    out[4] = mdx;
    out[5] = mdf;
}
