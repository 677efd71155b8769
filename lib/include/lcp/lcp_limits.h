/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_limits.h
 * @brief Compile-time capacities. Every array in lcp is sized by one of these, so the
 *        worst-case memory and work per tick are bounded by them (see lcp_planner.h).
 *
 * Override with -D at build time; the #error checks keep values in tested ranges.
 */
#ifndef LCP_LIMITS_H
#define LCP_LIMITS_H

/** Neighbour objects per tick (the object list on the bus carries at most this many). */
#ifndef LCP_MAX_OBJECTS
#define LCP_MAX_OBJECTS 32
#endif
/** History samples kept per neighbour track for the prediction fit. */
#ifndef LCP_HISTORY_LEN
#define LCP_HISTORY_LEN 12
#endif
/** Lane-centre anchor points added to each prediction fit. */
#define LCP_PRED_ANCHORS 3
/** Degree of the lateral prediction polynomial d(s). */
#define LCP_PRED_DEGREE 3
/** Rows of the least-squares system of one prediction fit (current + history + anchors). */
#define LCP_PRED_ROWS (1 + LCP_HISTORY_LEN + LCP_PRED_ANCHORS)

/** Behaviour-segment sampling capacity: operation times x final speeds. */
#ifndef LCP_MAX_LON_T
#define LCP_MAX_LON_T 10
#endif
#ifndef LCP_MAX_LON_V
#define LCP_MAX_LON_V 15
#endif
/** Motion-segment sampling capacity: lateral durations x terminal offsets. */
#ifndef LCP_MAX_LAT_T
#define LCP_MAX_LAT_T 12
#endif
#define LCP_MAX_LAT_END 3

/** Collision-check samples per candidate (horizon / step). */
#ifndef LCP_MAX_COLLISION_SAMPLES
#define LCP_MAX_COLLISION_SAMPLES 64
#endif

/** Driving-scene pattern: feature rows and time columns (history + future). */
#define LCP_PATTERN_ROWS 28
#define LCP_PATTERN_HIST_COLS 11   /* -5 s .. 0 s every 0.5 s */
#define LCP_PATTERN_FUT_COLS 3     /* +1, +2, +3 s from the prediction */
#define LCP_PATTERN_COLS (LCP_PATTERN_HIST_COLS + LCP_PATTERN_FUT_COLS)
/** Behaviours the classifier scores (lane change, wait, accelerate, decelerate). */
#define LCP_BEHAVIOURS 4

/** Planned-trajectory preview points in the outputs. */
#ifndef LCP_PREVIEW_POINTS
#define LCP_PREVIEW_POINTS 8
#endif

/** Largest gap between two ticks taken as continuous time; a longer one is a time fault of
 *  that tick (object list treated as lost, histories forgotten), not a reset. */
#define LCP_MAX_TICK_GAP_US 500000u

#if LCP_MAX_OBJECTS < 1 || LCP_MAX_OBJECTS > 64
#error "LCP_MAX_OBJECTS must be in 1..64"
#endif
#if LCP_HISTORY_LEN < 2 || LCP_HISTORY_LEN > 64
#error "LCP_HISTORY_LEN must be in 2..64"
#endif
#if LCP_MAX_LON_T < 1 || LCP_MAX_LON_T > 32 || LCP_MAX_LON_V < 1 || LCP_MAX_LON_V > 32
#error "LCP_MAX_LON_T and LCP_MAX_LON_V must be in 1..32"
#endif
#if LCP_MAX_LAT_T < 1 || LCP_MAX_LAT_T > 32
#error "LCP_MAX_LAT_T must be in 1..32"
#endif
#if LCP_MAX_COLLISION_SAMPLES < 8 || LCP_MAX_COLLISION_SAMPLES > 256
#error "LCP_MAX_COLLISION_SAMPLES must be in 8..256"
#endif
#if LCP_PREVIEW_POINTS < 2 || LCP_PREVIEW_POINTS > 16
#error "LCP_PREVIEW_POINTS must be in 2..16"
#endif

#endif /* LCP_LIMITS_H */
