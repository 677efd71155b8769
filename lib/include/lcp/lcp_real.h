/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_real.h
 * @brief lcp_real_t, the core's floating-point type, chosen at build time.
 *
 * LCP_REAL_FLOAT=1 (CMake LCP_REAL=float) makes every real in lib/ and its public
 * structs a float: the Cortex-M4F's FPU (fpv4-sp-d16) computes single precision only
 * and would run double in software. LCP_REAL_FLOAT=0 (LCP_REAL=double, the host
 * default) keeps double. The choice is part of the ABI (struct layouts), so it is a
 * public compile definition of the lcp target, like LCP_MAX_OBJECTS.
 *
 * LCP_R(x) writes a floating literal in the chosen type (LCP_R(0.5) is 0.5f in the
 * float build), so that no expression in lib/ is promoted to double by a constant
 * (-Wdouble-promotion is an error there).
 */
#ifndef LCP_REAL_H
#define LCP_REAL_H

#ifndef LCP_REAL_FLOAT
#define LCP_REAL_FLOAT 0
#endif
#if LCP_REAL_FLOAT != 0 && LCP_REAL_FLOAT != 1
#error "LCP_REAL_FLOAT must be 0 (double) or 1 (float)"
#endif

#if LCP_REAL_FLOAT
/** The core's real type: float in this build. */
typedef float lcp_real_t;
/** A floating literal of type lcp_real_t (float). */
#define LCP_R(x) x##f
/** Largest finite lcp_real_t. */
#define LCP_REAL_MAX 3.402823466e+38f
/** Name of the real type, for build identification. */
#define LCP_REAL_NAME "float"
#else
/** The core's real type: double in this build. */
typedef double lcp_real_t;
/** A floating literal of type lcp_real_t (double). */
#define LCP_R(x) x
/** Largest finite lcp_real_t. */
#define LCP_REAL_MAX 1.7976931348623157e+308
/** Name of the real type, for build identification. */
#define LCP_REAL_NAME "double"
#endif

#endif /* LCP_REAL_H */
