#include "digest.h"

#include <stdint.h>
#include <stdlib.h>

/* thermal_kernel.modal_peaks: the thermal filters of many models over block means u, in one pass.
 * Each mode j: s_j <- a_j s_j + g_j u_k over a whole block (a = exp(-h / tau), g = 1 - a), and
 * s_j <- s_j + c_j (u_k - s_j) over the last, partial one (c = 1 - exp(-last / tau)); the output of
 * model i is y_i = sum of w_j s_j over its modes (owner[j] = i), summed in mode order; its peak the
 * first largest y_i at a block end, its index counted from offset. s, peak, peak_index in place.
 * Returns 0, or -1 when the scratch of the outputs cannot be allocated. */
int64_t em_modal_peaks(const double *u, int64_t n, const double *a, const double *g, const double *c,
                       const double *w, double *s, int64_t m, const int64_t *owner, int64_t models, int64_t whole,
                       int64_t offset, double *peak, int64_t *peak_index) {
    double *y = malloc((size_t)(models > 0 ? models : 1) * sizeof(double));
    if (y == NULL) return -1;
    for (int64_t k = 0; k < n; k++) {
        for (int64_t i = 0; i < models; i++) y[i] = 0.0;
        double uk = u[k];
        if (k < whole) {
            for (int64_t j = 0; j < m; j++) {
                s[j] = a[j] * s[j] + g[j] * uk;
                y[owner[j]] += w[j] * s[j];
            }
        } else {
            for (int64_t j = 0; j < m; j++) {
                s[j] += c[j] * (uk - s[j]);
                y[owner[j]] += w[j] * s[j];
            }
        }
        for (int64_t i = 0; i < models; i++) {
            if (y[i] > peak[i]) {
                peak[i] = y[i];
                peak_index[i] = offset + k;
            }
        }
    }
    free(y);
    return 0;
}
