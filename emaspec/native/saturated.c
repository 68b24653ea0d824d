/* The saturated second-order model's kernels (emaspec.physics.saturated_kernel).
 *
 * The arithmetic is that of the numba kernels these replace, operation for operation and in
 * the same order (no reassociation, no contraction: the build's -ffp-contract=off), so the
 * results are the same to the last bit. Python's max(a, b) is (b > a) ? b : a and min(a, b)
 * is (b < a) ? b : a (what they give for NaN and signed zeros); (v / wn) ** 2 is q * q, as
 * numba squares by multiplication.
 */
#include "digest.h"

#include <math.h>
#include <stdint.h>

/* the RK4 step is the hot loop: inlined into each kernel (as numba's inline="always"), never called */
#if defined(__GNUC__)
#define EM_INLINE static inline __attribute__((always_inline))
#else
#define EM_INLINE static inline
#endif

static inline double py_max(double a, double b) { return (b > a) ? b : a; }

static inline double py_min(double a, double b) { return (b < a) ? b : a; }

/* The former numba _rk4 (described in saturated_kernel, above _run): one classical RK4 step
 * of length h [s] from (*x_io, *v_io), the demand d0, dm, d4 at its start, middle, end, of the
 * loop v_ref = kp (x* - x) limited to +-vm, a = kv (v_ref - v) limited to +-am. Writes the new
 * state and the largest |v_ref| and |a| asked at a stage before the limits. */
EM_INLINE void rk4(double *x_io, double *v_io, double d0, double dm, double d4, double h, double kp, double kv,
                   double vm, double am, double *ask_v_out, double *ask_a_out)
{
    const double x = *x_io;
    const double v = *v_io;
    const double h2 = h / 2.0;
    const double h6 = h / 6.0;
    double r = kp * (d0 - x);
    double ask_v = fabs(r);
    r = r > vm ? vm : (r < -vm ? -vm : r);
    double a1 = kv * (r - v);
    double ask_a = fabs(a1);
    a1 = a1 > am ? am : (a1 < -am ? -am : a1);
    const double v2 = v + h2 * a1;
    r = kp * (dm - x - h2 * v);
    ask_v = py_max(ask_v, fabs(r));
    r = r > vm ? vm : (r < -vm ? -vm : r);
    double a2 = kv * (r - v2);
    ask_a = py_max(ask_a, fabs(a2));
    a2 = a2 > am ? am : (a2 < -am ? -am : a2);
    const double v3 = v + h2 * a2;
    r = kp * (dm - x - h2 * v2);
    ask_v = py_max(ask_v, fabs(r));
    r = r > vm ? vm : (r < -vm ? -vm : r);
    double a3 = kv * (r - v3);
    ask_a = py_max(ask_a, fabs(a3));
    a3 = a3 > am ? am : (a3 < -am ? -am : a3);
    const double v4 = v + h * a3;
    r = kp * (d4 - x - h * v3);
    ask_v = py_max(ask_v, fabs(r));
    r = r > vm ? vm : (r < -vm ? -vm : r);
    double a4 = kv * (r - v4);
    ask_a = py_max(ask_a, fabs(a4));
    a4 = a4 > am ? am : (a4 < -am ? -am : a4);
    *x_io = x + h6 * (v + 2.0 * v2 + 2.0 * v3 + v4);
    *v_io = v + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    *ask_v_out = ask_v;
    *ask_a_out = ask_a;
}

/* saturated_kernel._run: the filter of n demand samples in sub RK4 substeps each (sub >= 1;
 * the wrapper raises on 0); out_x, out_v, out_a get n samples, state[0..1] the final (x, v). */
void em_run(const double *demand, int64_t n, double prev, double x, double v, double dt, int64_t sub, double kp,
            double kv, double vm, double am, double *out_x, double *out_v, double *out_a, double *state)
{
    const double h = dt / (double)sub;
    const double fsub = (double)sub;
    double d_prev = prev;
    double ask_v, ask_a;
    for (int64_t i = 0; i < n; i++) {
        const double d_next = demand[i];
        for (int64_t s = 0; s < sub; s++) {
            /* the demand is linear over the sample interval: its value at the substep's start, middle, end */
            const double d0 = d_prev + (d_next - d_prev) * ((double)s / fsub);
            const double dm = d_prev + (d_next - d_prev) * (((double)s + 0.5) / fsub);
            const double d4 = d_prev + (d_next - d_prev) * (((double)s + 1.0) / fsub);
            rk4(&x, &v, d0, dm, d4, h, kp, kv, vm, am, &ask_v, &ask_a);
        }
        /* the acceleration the loop asks at the new state, for the analyses */
        double r = kp * (d_next - x);
        r = r > vm ? vm : (r < -vm ? -vm : r);
        double a = kv * (r - v);
        a = a > am ? am : (a < -am ? -am : a);
        out_x[i] = x;
        out_v[i] = v;
        out_a[i] = a;
        d_prev = d_next;
    }
    state[0] = x;
    state[1] = v;
}

/* What em_step gives, in the order of _step's tuple (read by one struct.unpack_from "=q3d3q5d"). */
typedef struct {
    int64_t last_out;
    double e0, e1, peak;
    int64_t n, saturated, proven;
    double peak_v, peak_a, r_before, r_least, reach;
} em_step_out;
_Static_assert(sizeof(em_step_out) == 12 * 8, "em_step_out: twelve 8-byte fields, no padding");

/* saturated_kernel._step: a held step from rest with its metrics on the fly and the stopping
 * rule (the proof is the wrapper's docstring); writes *out. Returns 1 where the numba kernel
 * raised ZeroDivisionError (a step of size 0 or wn 0 with n_max >= 1: both divisions are
 * reached at the first sample; *out is then not written), 0 otherwise. */
int64_t em_step(double x_from, double x_to, double dt, int64_t n_max, double wn, double kp, double kv, double vm,
                double am, double t_limit, double overshoot_limit, int64_t stop_on_fail, em_step_out *out)
{
    const double size = x_to - x_from;
    const double band = 0.05 * fabs(size);
    if (n_max >= 1 && (size == 0.0 || wn == 0.0))
        return 1;
    double x = x_from;
    double v = 0.0;
    int64_t last_out = fabs(x - x_to) > band ? 0 : -1;
    double e0 = fabs(x - x_to) - band;
    double e1 = 0.0;
    double peak = 0.0;
    int64_t saturated = 0;
    double peak_v = 0.0;
    double peak_a = 0.0;
    double r_least = INFINITY;
    double r_before = INFINITY;
    double reach = INFINITY;
    int64_t n = n_max;
    int64_t proven = 0;
    for (int64_t i = 1; i < n_max + 1; i++) {
        double ask_v, ask_a;
        rk4(&x, &v, x_to, x_to, x_to, dt, kp, kv, vm, am, &ask_v, &ask_a);
        peak_v = py_max(peak_v, ask_v);
        peak_a = py_max(peak_a, ask_a);
        int change = 0;
        if (ask_v > vm || ask_a > am) {
            saturated = 1;
            change = 1;
        }
        const double err = x - x_to;
        const double dist = fabs(err) - band;
        if (last_out == i - 1) {
            e1 = dist;
            change = 1;
        }
        if (dist > 0.0) {
            last_out = i;
            e0 = dist;
            change = 1;
        }
        const double q = err / size;
        if (q > peak) {
            peak = q;
            change = 1;
        }
        if (change)
            r_before = r_least;
        const double w = v / wn;
        reach = sqrt(err * err + w * w) * (1.0 + 1e-9);
        if (reach < band && reach <= py_max(peak, 1e-9) * fabs(size)) {
            r_least = py_min(r_least, reach);
            if (kp * reach <= vm && kv * (kp + wn) * reach <= am) {
                n = i;
                proven = 1;
                break;
            }
        }
        if (stop_on_fail && last_out == i && (double)i * dt > t_limit + dt) {
            if (overshoot_limit < 0.0 || peak > overshoot_limit + 1e-6) {
                n = i;
                break;
            }
        }
    }
    out->last_out = last_out;
    out->e0 = e0;
    out->e1 = e1;
    out->peak = peak;
    out->n = n;
    out->saturated = saturated;
    out->proven = proven;
    out->peak_v = peak_v;
    out->peak_a = peak_a;
    out->r_before = r_before;
    out->r_least = r_least;
    out->reach = reach;
    return 0;
}

/* saturated_kernel._sine: RK4 under amplitude sin(omega t) over n steps from (x, v), the
 * first-harmonic sums over the last n_avg; table is (n + 1, 4) row-major (read in mode 2,
 * written in mode 1, untouched in mode 0). Writes out[0..3] = s, c, peak_v, peak_a. */
void em_sine(double amplitude, double omega, int64_t n, int64_t n_avg, double dt, double x, double v, double kp,
             double kv, double vm, double am, double *table, int64_t mode, double *out)
{
    const int64_t start = n - n_avg;
    double s = 0.0;
    double c = 0.0;
    double peak_v = 0.0;
    double peak_a = 0.0;
    for (int64_t i = 0; i < n + 1; i++) {
        if (i >= start) {
            const double w = (i == start || i == n) ? 0.5 : 1.0;
            double sin_t, cos_t;
            if (mode == 2) {
                sin_t = table[i * 4 + 0];
                cos_t = table[i * 4 + 3];
            } else {
                const double t = (double)i * dt;
                sin_t = sin(omega * t);
                cos_t = cos(omega * t);
                if (mode == 1) {
                    table[i * 4 + 0] = sin_t;
                    table[i * 4 + 3] = cos_t;
                }
            }
            s += w * x * sin_t;
            c += w * x * cos_t;
        }
        if (i == n)
            break;
        double s1, sm, s4;
        if (mode == 2) {
            s1 = table[i * 4 + 0];
            sm = table[i * 4 + 1];
            s4 = table[i * 4 + 2];
        } else {
            const double t = (double)i * dt;
            s1 = sin(omega * t);
            sm = sin(omega * (t + dt / 2.0));
            s4 = sin(omega * (t + dt));
            if (mode == 1) {
                table[i * 4 + 0] = s1;
                table[i * 4 + 1] = sm;
                table[i * 4 + 2] = s4;
            }
        }
        double ask_v, ask_a;
        rk4(&x, &v, amplitude * s1, amplitude * sm, amplitude * s4, dt, kp, kv, vm, am, &ask_v, &ask_a);
        peak_v = py_max(peak_v, ask_v);
        peak_a = py_max(peak_a, ask_a);
    }
    out[0] = s;
    out[1] = c;
    out[2] = peak_v;
    out[3] = peak_a;
}
