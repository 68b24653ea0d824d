#include "digest.h"
#include <math.h>
#include <stdint.h>

/* Rainflow counting, ASTM E1049-85 section 5.4.4 (emaspec.physics.rainflow: the module docstring
 * states the rule, the state and the residues kept open across flights). The arithmetic is the
 * numba kernels' it replaces, operation for operation: the same bits. */

/* state slots (emaspec.physics.rainflow.S_*) */
enum { S_N = 0, S_FIRST = 1, S_X = 2, S_D = 3, S_SIZE = 4, S_FLOOR = 5 };

/* The kernels never write past the arrays given: a push past the stack's room or a cycle past the
 * out arrays' stops the count with one of these (the wrapper raises; the callers size both). */
#define EM_FULL_OUT (-1)
#define EM_FULL_STACK (-2)

/* Python's min(a, b) on ints */
static inline int64_t min_i64(int64_t a, int64_t b) { return (b < a) ? b : a; }

/* Push reversal p on the stack of *size points (*floor of them frozen; room for room) and count
 * what the standard's three-point rule counts (X the range of the last two points, Y of the two
 * before: X < Y reads on; three points count Y as a half cycle and drop the starting point; more
 * count Y as a full cycle and drop its two points); with hold, the half cycle's step 5 freezes the
 * starting point instead. Cycles go to out_*[k...] (room for cap); returns the new k, or EM_FULL_*. */
static inline int64_t push(double p, double *stack, int64_t room, int64_t *size, int64_t *floor_, int64_t hold,
                           double *out_r, double *out_m, double *out_c, int64_t k, int64_t cap) {
    int64_t s = *size, f = *floor_;
    if (s < 0 || s >= room) return EM_FULL_STACK;
    stack[s] = p;
    s += 1;
    while (s - f >= 3) {
        double x1 = stack[s - 3];
        double x2 = stack[s - 2];
        double x3 = stack[s - 1];
        double big_y = fabs(x2 - x1);
        if (fabs(x3 - x2) < big_y) break;
        if (s - f == 3) {
            if (hold) {
                f += 1; /* Y holds the starting point: kept for the next flight's points */
                continue;
            }
            if (k >= cap) return EM_FULL_OUT;
            out_r[k] = big_y;
            out_m[k] = 0.5 * (x1 + x2);
            out_c[k] = 0.5;
            stack[0] = x2;
            stack[1] = x3;
            s = 2;
        } else {
            if (k >= cap) return EM_FULL_OUT;
            out_r[k] = big_y;
            out_m[k] = 0.5 * (x1 + x2);
            out_c[k] = 1.0;
            stack[s - 3] = x3;
            s -= 2;
        }
        k += 1;
    }
    *size = s;
    *floor_ = f;
    return k;
}

/* emaspec.physics.rainflow._feed: n_values samples into the count (reversals: a change of the
 * first difference's sign, plateaus skipped, the first sample one), each reversal pushed by the
 * three-point rule; the cycles counted go to out_* (room for cap) and their number is returned.
 * The stack (room points) needs state[S_SIZE] + n_values + 1. The state is read into locals once
 * and written back at the end; on EM_FULL_* it is left as it was (the stack and out_* written). */
int64_t em_rainflow_feed(const double *values, int64_t n_values, double *stack, int64_t room, double *state,
                         int64_t hold, double *out_r, double *out_m, double *out_c, int64_t cap) {
    int64_t k = 0;
    double n = state[S_N];
    double x = state[S_X];
    double d = state[S_D];
    int64_t size = (int64_t)state[S_SIZE];
    int64_t floor_ = (int64_t)state[S_FLOOR];
    int64_t i = 0;
    double first = state[S_FIRST];
    if (n == 0.0 && n_values > 0) {
        first = values[0];
        n = 1.0;
        i = 1;
    }
    if (n == 1.0 && i < n_values) {
        /* the first sample is a reversal; the direction is that of the first step */
        double y = values[i];
        x = y;
        d = y - first;
        k = push(first, stack, room, &size, &floor_, hold, out_r, out_m, out_c, k, cap);
        if (k < 0) return k;
        n = 2.0;
        i += 1;
    }
    for (int64_t j = i; j < n_values; j++) {
        double y = values[j];
        if (y != x) {
            double step = y - x;
            if (d * step < 0.0) {
                k = push(x, stack, room, &size, &floor_, hold, out_r, out_m, out_c, k, cap);
                if (k < 0) return k;
            }
            x = y;
            d = step;
        }
    }
    n += (double)(n_values - i);
    state[S_N] = n;
    state[S_FIRST] = first;
    state[S_X] = x;
    state[S_D] = d;
    state[S_SIZE] = (double)size;
    state[S_FLOOR] = (double)floor_;
    return k;
}

/* emaspec.physics.rainflow._finish: the record's last sample as a reversal (the standard's end);
 * then, unless hold, every range left on the stack as a half cycle (its step 6). Returns the
 * number of cycles written to out_* (room for cap; state[S_SIZE] + 2 always do), or EM_FULL_*. */
int64_t em_rainflow_finish(double *stack, int64_t room, double *state, int64_t hold, double *out_r, double *out_m,
                           double *out_c, int64_t cap) {
    int64_t k = 0;
    int64_t size = (int64_t)state[S_SIZE];
    int64_t floor_ = (int64_t)state[S_FLOOR];
    if (state[S_N] >= 2.0) {
        k = push(state[S_X], stack, room, &size, &floor_, hold, out_r, out_m, out_c, k, cap);
    } else if (state[S_N] == 1.0) { /* one sample: its residue is that point (the next record's joint) */
        k = push(state[S_FIRST], stack, room, &size, &floor_, hold, out_r, out_m, out_c, k, cap);
    }
    if (k < 0) return k;
    if (!hold && k + size - 1 > cap) return EM_FULL_OUT;
    state[S_FLOOR] = (double)floor_;
    if (hold) {
        state[S_SIZE] = (double)size;
        return k;
    }
    for (int64_t i = 0; i < size - 1; i++) {
        out_r[k] = fabs(stack[i] - stack[i + 1]);
        out_m[k] = 0.5 * (stack[i] + stack[i + 1]);
        out_c[k] = 0.5;
        k += 1;
    }
    state[S_SIZE] = (double)min_i64(size, 1);
    return k;
}
