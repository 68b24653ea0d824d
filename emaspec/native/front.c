#include "digest.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* The O(n) prefilters of the Pareto fronts of a large mission (emaspec.physics.front_kernel: the
 * wrappers there say the test). The arithmetic and the order of the numba kernels these replace. */

#define EM_ZERO_DIVISION (-1) /* a division by zero: the wrapper raises ZeroDivisionError, as numba did */
#define EM_NO_MEMORY (-2)     /* the scratch could not be allocated: the wrapper raises MemoryError */

/* Python's max(a, b) and min(a, b): b only where b > a (b < a), a NaN b keeps a */
static inline double max_f(double a, double b) { return (b > a) ? b : a; }
static inline double min_f(double a, double b) { return (b < a) ? b : a; }

/* int(q) of a bin coordinate q >= 0, at most bins: min(int(q), bins) for every q numba defined; a NaN
 * (an infinite point: numba's cast was undefined there, its index out of the arrays) goes to bins. */
static inline int64_t bin_of(double q, int64_t bins) {
    if (!(q < (double)bins)) return bins;
    return q > -1.0 ? (int64_t)q : 0; /* q >= 0: x is never below its range's low end */
}

static void *scratch(int64_t count, size_t size) { return malloc((size_t)(count > 0 ? count : 1) * size); }

/* front_kernel.candidates: keep[i] = 0 for a point (x_i, y_i) some other point dominates by the binned
 * test (bins of x over [min x, max x], each bin's largest y and its largest x, the largest y of the
 * bins strictly above). n >= 1, bins >= 0. Returns 0, EM_ZERO_DIVISION or EM_NO_MEMORY. */
int64_t em_candidates(const double *x, const double *y, int64_t n, int64_t bins, uint8_t *keep) {
    /* numba's x.min() and x.max(): the first NaN if any, else the first extreme */
    double lo = x[0], hi = x[0];
    if (!isnan(lo)) {
        for (int64_t i = 1; i < n; i++) {
            if (isnan(x[i])) {
                lo = x[i];
                break;
            }
            if (x[i] < lo) lo = x[i];
        }
        for (int64_t i = 1; i < n; i++) {
            if (isnan(x[i])) {
                hi = x[i];
                break;
            }
            if (x[i] > hi) hi = x[i];
        }
    }
    double width = 1.0;
    if (hi > lo) {
        if (bins == 0) return EM_ZERO_DIVISION;
        width = (hi - lo) / (double)bins;
    }
    double *best = scratch(bins + 1, sizeof(double));
    double *best_x = scratch(bins + 1, sizeof(double)); /* the largest x among the points of the bin's largest y */
    double *above = scratch(bins + 1, sizeof(double));  /* the largest y in the bins strictly above */
    int64_t *idx = scratch(n, sizeof(int64_t));
    int64_t status = 0;
    if (best == NULL || best_x == NULL || above == NULL || idx == NULL) {
        status = EM_NO_MEMORY;
        goto done;
    }
    for (int64_t b = 0; b <= bins; b++) best[b] = best_x[b] = -INFINITY;
    for (int64_t i = 0; i < n; i++) {
        if (width == 0.0) {
            status = EM_ZERO_DIVISION;
            goto done;
        }
        int64_t b = bin_of((x[i] - lo) / width, bins);
        idx[i] = b;
        if (y[i] > best[b] || (y[i] == best[b] && x[i] > best_x[b])) {
            best[b] = y[i];
            best_x[b] = x[i];
        }
    }
    double run = -INFINITY;
    for (int64_t b = bins; b >= 0; b--) {
        above[b] = run;
        if (best[b] > run) run = best[b];
    }
    for (int64_t i = 0; i < n; i++) {
        int64_t b = idx[i];
        keep[i] = y[i] >= above[b] && (x[i] > best_x[b] || (x[i] == best_x[b] && y[i] == best[b]));
    }
done:
    free(best);
    free(best_x);
    free(above);
    free(idx);
    return status;
}

/* front_kernel.quadrant_candidates: the test of em_candidates for each of the m fronts k over its sign
 * quadrant q = 2 [a < 0] + [F < 0] (4: a NaN, in none), fronts first[q] .. first[q + 1] - 1 of q, the
 * point of front k (signs[k][0] |a|, signs[k][1] |F|), bins over its quadrant's range of that x. Into
 * index the points kept for some front, into bits the set of those fronts (bit k); returns their
 * count, or EM_NO_MEMORY. first has 6 entries, signs m x 2 (C order) with signs[k][0] = +-1. */
int64_t em_quadrant_candidates(const double *a, const double *f, int64_t n, int64_t bins, const int64_t *first,
                               const double *signs, int64_t m, int64_t *index, int64_t *bits) {
    int64_t width = bins + 1;
    uint8_t *quadrant = scratch(n, 1);
    double *lo = scratch(m, sizeof(double));
    double *scale = scratch(m, sizeof(double)); /* bins per unit of x */
    double *best = scratch(m * width, sizeof(double));
    double *best_x = scratch(m * width, sizeof(double));
    double *above = scratch(m * width, sizeof(double));
    int64_t count = 0;
    if (quadrant == NULL || lo == NULL || scale == NULL || best == NULL || best_x == NULL || above == NULL) {
        count = EM_NO_MEMORY;
        goto done;
    }
    double qlo[5], qhi[5];
    for (int q = 0; q < 5; q++) {
        qlo[q] = INFINITY;
        qhi[q] = -INFINITY;
    }
    for (int64_t i = 0; i < n; i++) {
        double ai = a[i];
        double fi = f[i];
        int q = (ai < 0.0 ? 2 : 0) + (fi < 0.0 ? 1 : 0);
        if (ai != ai || fi != fi) q = 4; /* a NaN: in no quadrant (as the masks of front_indices) */
        quadrant[i] = (uint8_t)q;
        double x = fabs(ai);
        qlo[q] = min_f(qlo[q], x);
        qhi[q] = max_f(qhi[q], x);
    }
    for (int64_t k = 0; k < m; k++) lo[k] = scale[k] = 0.0;
    for (int q = 0; q < 4; q++) {
        for (int64_t k = first[q]; k < first[q + 1]; k++) {
            lo[k] = signs[2 * k] > 0.0 ? qlo[q] : -qhi[q];
            if (qhi[q] > qlo[q]) scale[k] = (double)bins / (qhi[q] - qlo[q]);
        }
    }
    for (int64_t j = 0; j < m * width; j++) best[j] = best_x[j] = -INFINITY;
    for (int64_t i = 0; i < n; i++) {
        int q = quadrant[i];
        double ax = fabs(a[i]);
        double fy = fabs(f[i]);
        for (int64_t k = first[q]; k < first[q + 1]; k++) {
            double x = signs[2 * k] * ax;
            double y = signs[2 * k + 1] * fy;
            int64_t b = k * width + bin_of((x - lo[k]) * scale[k], bins);
            if (y > best[b] || (y == best[b] && x > best_x[b])) {
                best[b] = y;
                best_x[b] = x;
            }
        }
    }
    for (int64_t k = 0; k < m; k++) {
        double run = -INFINITY;
        for (int64_t b = bins; b >= 0; b--) {
            above[k * width + b] = run;
            run = max_f(run, best[k * width + b]);
        }
    }
    for (int64_t i = 0; i < n; i++) {
        int q = quadrant[i];
        double ax = fabs(a[i]);
        double fy = fabs(f[i]);
        int64_t mask = 0;
        for (int64_t k = first[q]; k < first[q + 1]; k++) {
            double x = signs[2 * k] * ax;
            double y = signs[2 * k + 1] * fy;
            int64_t b = k * width + bin_of((x - lo[k]) * scale[k], bins);
            if (y >= above[b] && (x > best_x[b] || (x == best_x[b] && y == best[b]))) mask |= (int64_t)1 << k;
        }
        if (mask) {
            index[count] = i;
            bits[count] = mask;
            count += 1;
        }
    }
done:
    free(quadrant);
    free(lo);
    free(scale);
    free(best);
    free(best_x);
    free(above);
    return count;
}
