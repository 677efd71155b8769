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

#endif
