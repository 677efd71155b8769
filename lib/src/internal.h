/* Private helpers shared by lib/src files (not installed). */
#ifndef LCP_INTERNAL_H
#define LCP_INTERNAL_H

#include <math.h>

static inline double lcp_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* isfinite() without relying on the -ffinite-math assumptions of any caller. */
static inline int lcp_finite(double x)
{
    return isfinite(x) ? 1 : 0;
}

/* Map x in [0, scale] (clamped) to [-1, 1]. */
static inline double lcp_norm01(double x, double scale)
{
    return 2.0 * lcp_clamp(x / scale, 0.0, 1.0) - 1.0;
}

/* Map x in [-scale, scale] (clamped) to [-1, 1]. */
static inline double lcp_norm_sym(double x, double scale)
{
    return lcp_clamp(x / scale, -1.0, 1.0);
}

/* A sampled candidate kept compact: two grid indices and its cost. Segment 1 uses
 * (time index, speed step), segment 2 (time index, end-offset index). */
typedef struct {
    unsigned char i0;
    signed char i1;
    double cost;
} lcp_cand_t;

/* Index of the cheapest candidate not yet done (and mark it done); n if none is left.
 * Selection instead of a sort: the search usually stops after the first one. */
static inline unsigned lcp_cand_next(const lcp_cand_t *c, unsigned char *done, unsigned n)
{
    unsigned best = n;
    for (unsigned i = 0; i < n; ++i) {
        if (!done[i] && (best == n || c[i].cost < c[best].cost)) {
            best = i;
        }
    }
    if (best < n) {
        done[best] = 1;
    }
    return best;
}

#endif
