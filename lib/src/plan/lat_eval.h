/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 2's evaluation of one candidate (plan/lat_eval.c), shared by lcp_lat_plan and
 * the public lcp_lat_cost / lcp_lat_within_bounds (plan/lateral.h). Private to plan/. */
#ifndef LCP_PLAN_LAT_EVAL_H
#define LCP_PLAN_LAT_EVAL_H

#include "lcp/lcp_config.h"
#include "math/poly.h"
#include "plan/lateral.h"

/* First three derivatives of s(t) and d(t) of a candidate (those of s shared by the end
 * offsets of a duration). */
typedef struct {
    lcp_poly_t s1, s2, s3, d1, d2, d3;
} lcp_lat_derivs_t;

/** The longitudinal derivatives (first to third) of s into o: the same for every end
 *  offset of a duration. O(1). */
void lcp_lat_derivs_lon(const lcp_poly_t *s, lcp_lat_derivs_t *o);
/** The lateral derivatives (first to third) of d into o. O(1). */
void lcp_lat_derivs_lat(const lcp_poly_t *d, lcp_lat_derivs_t *o);

/* The longitudinal derivatives at the Simpson samples of one duration: the same for every
 * end offset of it (the quartic depends on T alone), evaluated by the first candidate
 * that reaches a sample (samples are visited in order) and read by the others. */
typedef struct {
    unsigned filled; /* samples 0 .. filled - 1 are set */
    lcp_real_t x1[LCP_LAT_SIMPSON_N + 1], x2[LCP_LAT_SIMPSON_N + 1], x3[LCP_LAT_SIMPSON_N + 1];
} lcp_lat_lon_samples_t;

/** The terms of cost eq. (7) that need no sampling - jerk, time, end error - as
 *  lcp_lat_eval sums them before the others (dp: only d3 is read): the same bits as its
 *  partial sum, so its cost is never below it (the terms it adds are >= 0). O(1). */
lcp_real_t lcp_lat_cost_head(const lcp_config_t *cfg, const lcp_lat_derivs_t *dp, const lcp_poly_t *d, lcp_real_t T,
                             lcp_real_t d_target_m);

/**
 * The one evaluation of a candidate: bounds (eq. 8 and |d''| <= a_lat_max) and cost eq.
 * (7) in one pass over the Simpson samples, with dp the derivatives of (s, d) on [0, T]
 * and head its lcp_lat_cost_head (the cost is head plus the sampled terms). Returns 1
 * when within the bounds. stop_early = 1 (the planner's hot path) returns 0 at the first
 * violation without a cost; 0 computes the cost whatever the bounds say. *ls holds the
 * samples of the longitudinal derivatives (filled = 0 for a new duration). Cost
 * O(LCP_LAT_SIMPSON_N).
 */
int lcp_lat_eval(const lcp_config_t *cfg, const lcp_lat_derivs_t *dp, lcp_real_t head, lcp_real_t T,
                 lcp_real_t kappa_road_1pm, int stop_early, lcp_lat_lon_samples_t *ls, lcp_real_t *cost_out);

#endif /* LCP_PLAN_LAT_EVAL_H */
