/* SPDX-License-Identifier: Apache-2.0 */
/* The zero polynomial, defined apart from the polynomial routines (math/poly.c): where
 * its value is visible the compiler clears a polynomial with a memset call (dozens of
 * instructions on the target, once per derivative, product and profile); an assignment
 * from an object whose words it cannot see is a few block loads and stores. */
#include "math/poly.h"

const lcp_poly_t lcp_poly_zero = {{LCP_R(0.0)}, 0u};
