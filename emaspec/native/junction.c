#include "digest.h"
#include <math.h>
#include <stdint.h>

/* The power module's junction temperature and its thermal cycles (emaspec.physics.junction: the
 * module docstring states the losses, the Foster network, the rainflow of (T_j, t) reversals and
 * the lifetime models). The arithmetic is the numba kernels' it replaces, operation for
 * operation: the same bits. */

/* state slots (emaspec.physics.junction.J_*) */
enum { J_N = 0, J_X = 1, J_T = 2, J_D = 3, J_SIZE = 4, J_FLOOR = 5, J_DAMAGE = 6, J_TMAX = 7, J_TMIN = 8 };

/* The kernels never write past the arrays given: a cycle past the out array's row or a push past
 * the stack's room stops the count with one of these (the wrapper raises; the callers size both).
 * A cycle of no life (N_f = 0), or a lifetime model's division by a zero temperature, stops it as
 * numba's kernel stopped on Python's ZeroDivisionError (the wrapper raises it). */
#define EM_FULL_OUT (-1)
#define EM_FULL_STACK (-2)
#define EM_ZERO_LIFE (-3)

/* Python's max(a, b) and min(a, b) on floats: the first argument unless the second compares
 * greater (smaller); the same choice for NaN and signed zeros. */
static inline double max_f64(double a, double b) { return (b > a) ? b : a; }
static inline double min_f64(double a, double b) { return (b < a) ? b : a; }

/* N_f [-] of one cycle by the model of c (JunctionModel.constants): CIPS 2008
 * c1 dT^c2 exp(c3 / T_min) min(t_on, cips_max)^c4, LESIT c1 dT^c2 exp(c3 / T_mean), Coffin-Manson
 * c1 dT^c2; infinite for no swing. cips_max is CIPS 2008's heating-time edge (CIPS_HEATING[1],
 * passed by the wrapper). A division by a zero temperature sets *zero (Python's ZeroDivisionError,
 * as the numba kernel raised) and gives 0. */
static inline double life(const double *c, double swing, double mean, double low, double t_on, double cips_max,
                          int *zero) {
    if (swing <= 0.0) return INFINITY;
    if (c[0] == 0.0) {
        if (low == 0.0) {
            *zero = 1;
            return 0.0;
        }
        return c[1] * pow(swing, c[2]) * exp(c[3] / low) * pow(min_f64(t_on, cips_max), c[4]);
    }
    if (c[0] == 1.0) {
        if (mean == 0.0) {
            *zero = 1;
            return 0.0;
        }
        return c[1] * pow(swing, c[2]) * exp(c[3] / mean);
    }
    return c[1] * pow(swing, c[2]);
}

/* Push reversal (p, tp) on the stack sv, st of *size points (*floor of them frozen; room for room)
 * and count what the ASTM E1049 three-point rule closes (X the swing of the last two points, Y of
 * the two before: X < Y reads on; three points freeze the starting point, emaspec.physics.rainflow's
 * hold; more count Y as a full cycle and drop its two points). Cycle k goes to out[r * stride + k]
 * (r: swing, mean, t_on, count 1), its damage 1 / N_f to state[J_DAMAGE]. Returns the new k, or
 * EM_FULL_* / EM_ZERO_LIFE. */
static inline int64_t push(double p, double tp, double *sv, double *st, int64_t room, int64_t *size, int64_t *floor_,
                           const double *c, double cips_max, double *out, int64_t stride, int64_t k, double *state) {
    int64_t s = *size, f = *floor_;
    if (s < 0 || s >= room) return EM_FULL_STACK;
    sv[s] = p;
    st[s] = tp;
    s += 1;
    while (s - f >= 3) {
        double x1 = sv[s - 3], x2 = sv[s - 2], x3 = sv[s - 1];
        double y = fabs(x2 - x1);
        if (fabs(x3 - x2) < y) break;
        if (s - f == 3) {
            f += 1;
            continue;
        }
        double t_on = fabs(st[s - 2] - st[s - 3]);
        double mean = 0.5 * (x1 + x2);
        double low = min_f64(x1, x2);
        int zero = 0;
        double n_f = life(c, y, mean, low, t_on, cips_max, &zero);
        if (zero || n_f == 0.0) return EM_ZERO_LIFE;
        if (k >= stride) return EM_FULL_OUT;
        state[J_DAMAGE] += 1.0 / n_f;
        out[k] = y;
        out[stride + k] = mean;
        out[2 * stride + k] = t_on;
        out[3 * stride + k] = 1.0;
        k += 1;
        sv[s - 3] = x3;
        st[s - 3] = st[s - 1];
        s -= 2;
    }
    *size = s;
    *floor_ = f;
    return k;
}

/* emaspec.physics.junction.life: N_f of one cycle (the formula of life above); *zero set to 1 on a
 * division by a zero temperature (the wrapper raises ZeroDivisionError), else left. */
double em_junction_life(const double *c, double swing, double mean, double low, double t_on, double cips_max,
                        int64_t *zero) {
    int z = 0;
    double n_f = life(c, swing, mean, low, t_on, cips_max, &z);
    if (z) *zero = 1;
    return n_f;
}

/* emaspec.physics.junction._push_last: the record's last point (p, tp) pushed as a reversal by the
 * three-point rule (push). size_floor holds the stack's size and floor, in and out; returns the
 * cycles written to out (row stride stride), or EM_FULL_* / EM_ZERO_LIFE. */
int64_t em_junction_push_last(double p, double tp, double *sv, double *st, int64_t room, int64_t *size_floor,
                              const double *c, double cips_max, double *out, int64_t stride, double *state) {
    int64_t size = size_floor[0], floor_ = size_floor[1];
    int64_t k = push(p, tp, sv, st, room, &size, &floor_, c, cips_max, out, stride, 0, state);
    if (k < 0) return k;
    size_floor[0] = size;
    size_floor[1] = floor_;
    return k;
}

/* emaspec.physics.junction._feed: n samples of the output load and acceleration into the junction
 * temperature (current m0 |F| + m1 |a|; losses m2 I + m3 I^2 + m4 I; each Foster cell ZOH
 * T_q <- T_q decay_q + R_q P (1 - decay_q); T_j = m5 + sum T_q at (k0 + j + 1) dt, k0 the samples
 * before this chunk, a double) and its reversals (plateaus skipped, the rest point the first one)
 * into the three-point rule (push). Cycles go to out (4 rows of stride), their number returned.
 * The state is read into locals once and written back at the end; on an error it is left as it was
 * (the cells, stack, out and damage written, as numba's exception left them). */
int64_t em_junction_feed(const double *load, const double *accel, int64_t n_samples, double k0, double dt,
                         const double *m, const double *res, const double *decay, double *cells, int64_t n_cells,
                         const double *c, double cips_max, double *sv, double *st, int64_t room, double *state,
                         double *out, int64_t stride) {
    int64_t k = 0;
    double n = state[J_N];
    double x = state[J_X];
    double tx = state[J_T];
    double d = state[J_D];
    int64_t size = (int64_t)state[J_SIZE];
    int64_t floor_ = (int64_t)state[J_FLOOR];
    double tmax = state[J_TMAX];
    double tmin = state[J_TMIN];
    for (int64_t j = 0; j < n_samples; j++) {
        double i = m[0] * fabs(load[j]) + m[1] * fabs(accel[j]);
        double p = m[2] * i + m[3] * i * i + m[4] * i;
        double y = m[5];
        for (int64_t q = 0; q < n_cells; q++) {
            cells[q] = cells[q] * decay[q] + res[q] * p * (1.0 - decay[q]);
            y += cells[q];
        }
        double ty = (k0 + (double)j + 1.0) * dt;
        tmax = max_f64(tmax, y);
        tmin = min_f64(tmin, y);
        if (n == 1.0) { /* the first point (the rest point) is a reversal */
            k = push(x, tx, sv, st, room, &size, &floor_, c, cips_max, out, stride, k, state);
            if (k < 0) return k;
            d = y - x;
            x = y;
            tx = ty;
            n = 2.0;
            continue;
        }
        if (y != x) { /* a plateau is no reversal: the candidate keeps its first sample's time */
            double step = y - x;
            if (d * step < 0.0) {
                k = push(x, tx, sv, st, room, &size, &floor_, c, cips_max, out, stride, k, state);
                if (k < 0) return k;
            }
            x = y;
            tx = ty;
            d = step;
        }
    }
    state[J_N] = n;
    state[J_X] = x;
    state[J_T] = tx;
    state[J_D] = d;
    state[J_SIZE] = (double)size;
    state[J_FLOOR] = (double)floor_;
    state[J_TMAX] = tmax;
    state[J_TMIN] = tmin;
    return k;
}

/* emaspec.physics.junction._closed: n residue points (values, times; joined in order, n >= 1) as
 * samples into an empty count: the reversals taken again (a joint that is no reversal goes), each
 * pushed by the three-point rule (push), the last point too. Cycles go to out (4 rows of stride),
 * damage to state[J_DAMAGE]; the stack left is sv, st[:*size_out] (room for n + 2 points given by
 * the wrapper). Returns the cycles written, or EM_FULL_* / EM_ZERO_LIFE. */
int64_t em_junction_closed(const double *values, const double *times, int64_t n_values, const double *c,
                           double cips_max, double *state, double *out, int64_t stride, double *sv, double *st,
                           int64_t room, int64_t *size_out) {
    int64_t k = 0, size = 0, floor_ = 0;
    *size_out = 0;
    if (n_values < 1) return 0;
    double x = values[0], tx = times[0], d = 0.0;
    int first = 1;
    for (int64_t j = 1; j < n_values; j++) {
        double y = values[j];
        if (y == x) continue;
        double step = y - x;
        if (first) {
            k = push(x, tx, sv, st, room, &size, &floor_, c, cips_max, out, stride, k, state);
            if (k < 0) return k;
            first = 0;
        } else if (d * step < 0.0) {
            k = push(x, tx, sv, st, room, &size, &floor_, c, cips_max, out, stride, k, state);
            if (k < 0) return k;
        }
        x = y;
        tx = times[j];
        d = step;
    }
    k = push(x, tx, sv, st, room, &size, &floor_, c, cips_max, out, stride, k, state);
    if (k < 0) return k;
    *size_out = size;
    return k;
}
