/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_types.h
 * @brief Inputs, outputs and the enums they use.
 *
 * Frames: the planner works in the Frenet frame of the road. s runs along the lane
 * centre line (forward +), d across it (left +). Relative object values are
 * object minus host. Lanes are numbered from the rightmost lane (index 0) to the
 * left, whatever the traffic side. SI units throughout.
 */
#ifndef LCP_TYPES_H
#define LCP_TYPES_H

#include <stddef.h>
#include <stdint.h>

#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"
#include "lcp/lcp_real.h"
#include "lcp/lcp_rules.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Every enum that goes on the bus is an X-macro list X(NAME, value, "name"): the enum,
 * its lcp_*_name() table and the DBC's VAL_ table (checked by test/py/test_dbc_facts.py)
 * describe the same values. */

/** Side of a lane change. */
#define LCP_SIDE_LIST(X) X(NONE, 0, "none") X(LEFT, 1, "left") X(RIGHT, 2, "right")

/** A neighbour's own behaviour (from perception or V2V, as in the paper's sec. II-D). */
#define LCP_OBJ_BEHAVIOUR_LIST(X) \
    X(KEEP, 0, "keep")                 /* keeps its lane */ \
    X(CHANGE_LEFT, 1, "change_left")   /* changing to the lane on its left */ \
    X(CHANGE_RIGHT, 2, "change_right") /* changing to the lane on its right */

/** Behaviours of segment 1, numbered as the paper's eq. (9): y in {0..3}. */
#define LCP_BEHAVIOUR_LIST(X) \
    X(LANE_CHANGE, 0, "lane_change") /* change lane now */ \
    X(WAIT, 1, "wait")               /* keep speed and wait for the gap */ \
    X(ACCELERATE, 2, "accelerate")   /* accelerate, then change */ \
    X(DECELERATE, 3, "decelerate")   /* decelerate, then change */ \
    X(NONE, 4, "none")               /* no lane change in progress */

#define LCP_ENUM_ITEM_(prefix, name, value) prefix##name = value,
#define LCP_ENUM_SIDE_(name, value, text) LCP_ENUM_ITEM_(LCP_SIDE_, name, value)
#define LCP_ENUM_OBJ_(name, value, text) LCP_ENUM_ITEM_(LCP_OBJ_, name, value)
#define LCP_ENUM_BEH_(name, value, text) LCP_ENUM_ITEM_(LCP_BEH_, name, value)
/** See LCP_SIDE_LIST. */
typedef enum { LCP_SIDE_LIST(LCP_ENUM_SIDE_) LCP_SIDE_COUNT_ } lcp_side_t;
/** See LCP_OBJ_BEHAVIOUR_LIST. */
typedef enum { LCP_OBJ_BEHAVIOUR_LIST(LCP_ENUM_OBJ_) LCP_OBJ_COUNT_ } lcp_obj_behaviour_t;
/** See LCP_BEHAVIOUR_LIST. */
typedef enum { LCP_BEHAVIOUR_LIST(LCP_ENUM_BEH_) LCP_BEH_COUNT_ } lcp_behaviour_t;

/** Bit for behaviour b in an allowed-behaviour mask. */
#define LCP_BEH_BIT(b) ((uint8_t)(1u << (unsigned)(b)))

/**
 * Where the planner is in the lane-change model. X-macro list (NAME, value, "name"):
 * the enum and lcp_segment_name() are generated from it, and the DBC's VAL_ table of
 * LCP_STATUS.Segment is checked against it by a test.
 */
#define LCP_SEGMENT_LIST(X) \
    X(IDLE, 0, "idle")           /* no request: lane keeping and following */ \
    X(BEHAVIOUR, 1, "behaviour") /* segment 1: adjusting speed/position for a gap */ \
    X(MOTION, 2, "motion")       /* segment 2: lateral motion into the target lane */ \
    X(COMPLETE, 3, "complete")   /* the change finished (shown for one tick) */ \
    X(CANCELLED, 4, "cancelled") /* given up: before lateral motion, or ended outside the target lane (shown for one tick) */ \
    X(ABORTING, 5, "aborting")   /* returning to the origin lane */

/** Category of a 5-cell state (paper sec. III-A). */
#define LCP_CATEGORY_LIST(X) X(NONE, 0, "-") X(A, 1, "A") X(B, 2, "B") X(C, 3, "C") X(D, 4, "D")

/** Which gap in the target lane the planner aims for. */
#define LCP_GAP_LIST(X) X(NONE, 0, "none") X(AHEAD, 1, "ahead") X(BESIDE, 2, "beside") X(BEHIND, 3, "behind")

#define LCP_ENUM_SEG_(name, value, text) LCP_ENUM_ITEM_(LCP_SEG_, name, value)
#define LCP_ENUM_CAT_(name, value, text) LCP_ENUM_ITEM_(LCP_CAT_, name, value)
#define LCP_ENUM_GAP_(name, value, text) LCP_ENUM_ITEM_(LCP_GAP_, name, value)
/** See LCP_SEGMENT_LIST. */
typedef enum { LCP_SEGMENT_LIST(LCP_ENUM_SEG_) LCP_SEG_COUNT_ } lcp_segment_t;
/** See LCP_CATEGORY_LIST. */
typedef enum { LCP_CATEGORY_LIST(LCP_ENUM_CAT_) LCP_CAT_COUNT_ } lcp_category_t;
/** See LCP_GAP_LIST. */
typedef enum { LCP_GAP_LIST(LCP_ENUM_GAP_) LCP_GAP_COUNT_ } lcp_gap_t;

/**
 * Why the planner does what it does (one per tick; values go on the bus). X-macro list
 * (NAME, value, "name"): the enum and lcp_reason_name() come from it; the DBC's VAL_
 * table of LCP_STATUS.Reason is checked against it by a test.
 */
#define LCP_REASON_LIST(X) \
    X(IDLE, 0, "idle") /* no request, lane keeping */ \
    X(NO_TARGET_LANE, 1, "no_target_lane") /* requested side has no lane */ \
    X(INPUT_INVALID, 2, "input_invalid") /* required inputs invalid or stale */ \
    X(BAD_INPUT, 3, "bad_input") /* inputs rejected (see outputs.input_error) */ \
    X(SELECTED, 4, "selected") /* behaviour chosen by the classifier, plan found */ \
    X(FALLBACK, 5, "fallback") /* chosen behaviour infeasible, next best used */ \
    X(NO_FEASIBLE, 6, "no_feasible") /* no allowed behaviour has a feasible plan: wait */ \
    X(GAP_CONFIRMING, 7, "gap_confirming") /* gap feasible, hysteresis counting */ \
    X(MOTION_STARTED, 8, "motion_started") /* lateral motion started */ \
    X(MOTION, 9, "motion") /* lateral motion in progress */ \
    X(UNSAFE_CONFIRMING, 10, "unsafe_confirming") /* motion plan unsafe, hysteresis counting */ \
    X(FINISH_SAFER, 11, "finish_safer") /* unsafe, but finishing is safer than aborting */ \
    X(ABORT_GAP_CLOSED, 12, "abort_gap_closed") /* gap closed during motion: returning */ \
    X(ABORT_INPUT, 13, "abort_input") /* inputs lost during motion: returning */ \
    X(ABORTING, 14, "aborting") /* return in progress */ \
    X(ABORT_DONE, 15, "abort_done") /* back in the origin lane */ \
    X(COMPLETE, 16, "complete") /* lane change complete */ \
    X(CANCEL_WITHDRAWN, 17, "cancel_withdrawn") /* request withdrawn in segment 1 */ \
    X(CANCEL_NO_GAP, 18, "cancel_no_gap") /* no gap will open in time (deadline/end) */ \
    X(CANCEL_INPUT, 19, "cancel_input") /* inputs lost in segment 1 */ \
    X(FOLLOWER_BRAKE, 20, "follower_brake") /* gap rejected: new follower would brake too hard */ \
    X(NO_SAFE_OPTION, 21, "no_safe_option") /* neither finish nor abort is clear: braking */ \
    X(PACED_FOLLOWER, 22, "paced_follower") /* a target-lane car keeps pace just behind: braking to let it pass */

#define LCP_ENUM_REASON_(name, value, text) LCP_ENUM_ITEM_(LCP_REASON_, name, value)
/** See LCP_REASON_LIST. */
typedef enum { LCP_REASON_LIST(LCP_ENUM_REASON_) LCP_REASON_COUNT_ } lcp_reason_t;

/** Validity bits set by the bus layer (1 = valid and fresh). */
#define LCP_VALID_HOST    0x01u  /**< host motion (speed, accel, yaw rate, steering) */
#define LCP_VALID_LANE    0x02u  /**< host lane (offset, heading, curvature, width, index) */
#define LCP_VALID_OBJECTS 0x04u  /**< object list */
#define LCP_VALID_REQUEST 0x08u  /**< lane-change request */
#define LCP_VALID_ALL     0x0Fu

/** Host vehicle state. */
typedef struct {
    lcp_real_t speed_mps;          /**< longitudinal speed, [0, 70] */
    lcp_real_t accel_mps2;         /**< longitudinal acceleration, [-15, 15] */
    lcp_real_t yaw_rate_radps;     /**< yaw rate, left +, [-2, 2] */
    lcp_real_t steer_angle_rad;    /**< road-wheel steering angle, left +, [-1, 1] */
    lcp_real_t lat_offset_m;       /**< host centre from own lane centre, left +, |x| <= lane width */
    lcp_real_t heading_err_rad;    /**< host heading minus lane heading, left +, [-0.5, 0.5] */
    lcp_real_t lane_width_m;       /**< width of the host lane, [2.5, 5.5] */
    lcp_real_t curvature_1pm;      /**< road curvature at the host, left turn +, [-0.02, 0.02] */
    uint8_t lane_index;        /**< host lane, 0 = rightmost */
    uint8_t lane_count;        /**< lanes in the host's direction, [1, 8] */
} lcp_host_t;

/** Lane-change request from the driver or the route. */
typedef struct {
    uint8_t direction;         /**< an lcp_side_t; LCP_SIDE_NONE withdraws a request */
    uint8_t has_end;           /**< 1: the change must be done before an exit / lane end */
    lcp_real_t dist_to_end_m;      /**< distance left to the exit or lane end, [0, 5000] (has_end) */
    lcp_real_t time_to_end_s;      /**< time left, [0, 600]; 0 = use distance only (has_end) */
    uint8_t mandatory;         /**< 1: the change must be made (lane end, on-ramp, exit): the request
                                    stays armed after a cancel, no segment-1 time-out, gap acceptance
                                    tightens towards the safety bounds as the end nears */
    uint8_t lane_ends;         /**< 1: the end is the end of the host's own lane (has_end): the host
                                    stops before it when no gap is taken */
} lcp_request_t;

/** One neighbour object, relative to the host. */
typedef struct {
    uint16_t id;               /**< track id, unique per list */
    lcp_real_t rel_s_m;            /**< centre-to-centre distance along the lane, front +, [-250, 250] */
    lcp_real_t rel_d_m;            /**< lateral distance, left +, [-20, 20] */
    lcp_real_t rel_vs_mps;         /**< speed along the lane minus host speed, [-70, 70] */
    lcp_real_t rel_vd_mps;         /**< lateral speed minus host lateral speed, [-10, 10] */
    lcp_real_t accel_mps2;         /**< its longitudinal acceleration, [-15, 15] */
    lcp_real_t length_m;           /**< [0.5, 30] */
    lcp_real_t width_m;            /**< [0.3, 4] */
    lcp_real_t heading_rad;        /**< its heading relative to the lane direction, left +, [-2, 2]; 0 when
                                        the sensor gives none. The planner takes the box's extent along
                                        and across the lane (lcp_object_extent): a car standing angled
                                        across a lane line occupies both lanes */
    uint8_t behaviour;         /**< an lcp_obj_behaviour_t */
} lcp_object_t;

/** Everything the planner reads in one tick. */
typedef struct {
    lcp_host_t host;
    lcp_request_t request;
    uint8_t object_count;      /**< valid entries in objects[], [0, LCP_MAX_OBJECTS] */
    lcp_object_t objects[LCP_MAX_OBJECTS];
    uint8_t valid;             /**< LCP_VALID_* bits from the bus layer */
} lcp_inputs_t;

/** Cell bits of outputs.grid8 (L = left lane, R = right lane; the host's cell has none). */
#define LCP_CELL_LF 0x01u  /**< left front */
#define LCP_CELL_F  0x02u  /**< own lane front */
#define LCP_CELL_RF 0x04u  /**< right front */
#define LCP_CELL_L  0x08u  /**< left side (centre) */
#define LCP_CELL_R  0x10u  /**< right side (centre) */
#define LCP_CELL_LB 0x20u  /**< left back */
#define LCP_CELL_B  0x40u  /**< own lane back */
#define LCP_CELL_RB 0x80u  /**< right back */

/** Bits of outputs.state5 (paper Fig. 6): own front, own back, target front/side/back. */
#define LCP_S5_OWN_FRONT 0x10u
#define LCP_S5_OWN_BACK  0x08u
#define LCP_S5_TGT_FRONT 0x04u
#define LCP_S5_TGT_SIDE  0x02u
#define LCP_S5_TGT_BACK  0x01u

/**
 * Rows of the driving-scene pattern (outputs.pattern_now, the LCP_PATTERN frames), each
 * normalised to [-1, 1]:
 *   0            bias (always 1)
 *   1 + 3k + 0   cell k occupied: +1, free: -1
 *   1 + 3k + 1   distance to its nearest body: -1 touching .. +1 at >= 100 m (free: +1)
 *   1 + 3k + 2   its speed relative to the host, opening +: front cells v_obj - v_host,
 *                back cells v_host - v_obj, target side v_obj - v_host; / 20 m/s (free: 0)
 *                for k = own front, own back, target front, target side, target back
 *   16           road curvature / 0.01 1/m
 *   17           host speed: -1 at 0 .. +1 at v_max
 *   18           host longitudinal acceleration / 3 m/s^2
 *   19           host lateral speed in its lane / 2 m/s
 *   20           host lateral acceleration (yaw rate * speed) / 3 m/s^2
 *   21           distance urgency: -1 no constraint or >= urgency_dist .. +1 at the end
 *   22           time urgency: -1 no constraint or >= urgency_time .. +1 at the end
 *   23 + k       lateral distance of cell k's nearest body (eq. (9) "distances (lateral and
 *                longitudinal)"): its centre from the host lane centre, towards the target
 *                side + (left + without a side), / (2 lane widths); free: own cells 0,
 *                target cells +0.5 (a body at the target lane centre)
 */
#define LCP_PR_BIAS 0
#define LCP_PR_CELL0 1 /* + 3 * cell + {0 occ, 1 dist, 2 speed} */
#define LCP_PR_CURVATURE 16
#define LCP_PR_HOST_SPEED 17
#define LCP_PR_HOST_ACCEL 18
#define LCP_PR_HOST_LAT_SPEED 19
#define LCP_PR_HOST_LAT_ACCEL 20
#define LCP_PR_URGENCY_DIST 21
#define LCP_PR_URGENCY_TIME 22
/** Cells of the pattern, in row order. */
enum { LCP_PC_OWN_FRONT = 0, LCP_PC_OWN_BACK, LCP_PC_TGT_FRONT, LCP_PC_TGT_SIDE, LCP_PC_TGT_BACK, LCP_PC_COUNT };
#define LCP_PR_OCC(cell) (LCP_PR_CELL0 + 3 * (cell))
#define LCP_PR_DIST(cell) (LCP_PR_CELL0 + 3 * (cell) + 1)
#define LCP_PR_SPEED(cell) (LCP_PR_CELL0 + 3 * (cell) + 2)
#define LCP_PR_LAT0 23
#define LCP_PR_LAT(cell) (LCP_PR_LAT0 + (cell))
#if LCP_PR_URGENCY_TIME + 1 != LCP_PR_LAT0 || LCP_PR_LAT0 + 5 /* LCP_PC_COUNT */ != LCP_PATTERN_ROWS
#error "pattern rows and LCP_PATTERN_ROWS disagree"
#endif

/** One point of the planned host trajectory, relative to the host now. */
typedef struct {
    lcp_real_t t_s, s_m, d_m, v_mps;
} lcp_preview_point_t;

/** Everything the planner decides in one tick. Always finite. */
typedef struct {
    lcp_real_t accel_mps2;         /**< target longitudinal acceleration (inside the envelope) */
    lcp_real_t curvature_1pm;      /**< target path curvature, left + */
    lcp_real_t steer_angle_rad;    /**< target road-wheel angle = atan(wheelbase * curvature) */
    uint8_t active;            /**< 1 while a lane change is being executed (segments 1, 2, abort) */
    uint8_t behaviour;         /**< an lcp_behaviour_t */
    uint8_t segment;           /**< an lcp_segment_t */
    uint8_t side;              /**< an lcp_side_t: side of the change being worked on */
    uint8_t grid8;             /**< occupancy of the 8 cells, bits LCP_CELL_* */
    uint8_t state5;            /**< 5-cell state for side, bits LCP_S5_*, 0..31 */
    uint8_t category;          /**< an lcp_category_t */
    uint8_t allowed;           /**< LCP_BEH_BIT mask the category allows */
    uint8_t gap;               /**< an lcp_gap_t: gap aimed for */
    uint16_t gap_leader_id;    /**< 0xFFFF = none */
    uint16_t gap_follower_id;  /**< 0xFFFF = none */
    lcp_real_t t_behaviour_s;      /**< chosen operation time of segment 1 (0 when none) */
    lcp_real_t t_lateral_s;        /**< chosen lateral duration of segment 2 (0 when none) */
    lcp_real_t follower_brake_mps2; /**< braking the new follower would need (>= 0) */
    lcp_real_t scores[LCP_BEHAVIOURS]; /**< classifier scores y = W.P per behaviour */
    lcp_real_t pattern_now[LCP_PATTERN_ROWS]; /**< current pattern column, rows LCP_PR_* */
    uint8_t reason;            /**< an lcp_reason_t */
    uint8_t limiting_rule;     /**< an lcp_rule_t: the rule whose bound set accel_mps2 this tick (lcp_rules.h) */
    uint8_t check_rule;        /**< an lcp_veto_t: the check that vetoed the start or the continuation this tick */
    uint8_t input_error;       /**< an lcp_err_t: why inputs were rejected this tick, LCP_OK if not */
    uint32_t tick;             /**< ticks since init */
    uint16_t candidates;       /**< candidate trajectories evaluated this tick */
    uint16_t feasible;         /**< of which feasible */
    uint8_t preview_count;
    lcp_preview_point_t preview[LCP_PREVIEW_POINTS];
} lcp_outputs_t;

/* Fixed layout: enums are stored in uint8_t fields, so a record is the same bytes with
 * and without short enums (arm-none-eabi) for a given lcp_real_t and LCP_MAX_OBJECTS:
 * inputs logged on a target replay on a host. test/py/test_abi_layout.py compares every
 * public struct across compilers and flags. */
#ifndef __cplusplus
_Static_assert(sizeof(lcp_host_t) == 9u * sizeof(lcp_real_t), "lcp_host_t layout");
_Static_assert(sizeof(lcp_request_t) == 4u * sizeof(lcp_real_t), "lcp_request_t layout");
_Static_assert(sizeof(lcp_object_t) == 10u * sizeof(lcp_real_t), "lcp_object_t layout");
_Static_assert(offsetof(lcp_inputs_t, request) == 9u * sizeof(lcp_real_t), "lcp_inputs_t.request");
_Static_assert(offsetof(lcp_inputs_t, object_count) == 13u * sizeof(lcp_real_t), "lcp_inputs_t.object_count");
_Static_assert(offsetof(lcp_inputs_t, objects) == 14u * sizeof(lcp_real_t), "lcp_inputs_t.objects");
_Static_assert(offsetof(lcp_inputs_t, valid) == (14u + 10u * LCP_MAX_OBJECTS) * sizeof(lcp_real_t), "lcp_inputs_t.valid");
_Static_assert(sizeof(lcp_inputs_t) == (15u + 10u * LCP_MAX_OBJECTS) * sizeof(lcp_real_t), "lcp_inputs_t layout");
_Static_assert(offsetof(lcp_outputs_t, active) == 3u * sizeof(lcp_real_t), "lcp_outputs_t.active");
_Static_assert(offsetof(lcp_outputs_t, gap_leader_id) == 3u * sizeof(lcp_real_t) + 10u, "lcp_outputs_t.gap_leader_id");
_Static_assert(sizeof((lcp_outputs_t){0}.reason) == 1u && sizeof((lcp_outputs_t){0}.input_error) == 1u,
               "lcp_outputs_t enums are bytes");
#endif

#ifdef __cplusplus
}
#endif
#endif /* LCP_TYPES_H */
