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

#include <stdint.h>

#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Side of a lane change. */
typedef enum { LCP_SIDE_NONE = 0, LCP_SIDE_LEFT = 1, LCP_SIDE_RIGHT = 2 } lcp_side_t;

/** A neighbour's own behaviour (from perception or V2V, as in the paper's sec. II-D). */
typedef enum {
    LCP_OBJ_KEEP = 0,          /**< keeps its lane */
    LCP_OBJ_CHANGE_LEFT = 1,   /**< changing to the lane on its left */
    LCP_OBJ_CHANGE_RIGHT = 2   /**< changing to the lane on its right */
} lcp_obj_behaviour_t;

/** Behaviours of segment 1, numbered as the paper's eq. (9): y in {0..3}. */
typedef enum {
    LCP_BEH_LANE_CHANGE = 0,   /**< change lane now */
    LCP_BEH_WAIT = 1,          /**< keep speed and wait for the gap */
    LCP_BEH_ACCELERATE = 2,    /**< accelerate, then change */
    LCP_BEH_DECELERATE = 3,    /**< decelerate, then change */
    LCP_BEH_NONE = 4           /**< no lane change in progress */
} lcp_behaviour_t;

/** Bit for behaviour b in an allowed-behaviour mask. */
#define LCP_BEH_BIT(b) ((uint8_t)(1u << (unsigned)(b)))

/** Where the planner is in the lane-change model. */
typedef enum {
    LCP_SEG_IDLE = 0,          /**< no request: lane keeping and following */
    LCP_SEG_BEHAVIOUR = 1,     /**< segment 1: adjusting speed/position for a gap */
    LCP_SEG_MOTION = 2,        /**< segment 2: lateral motion into the target lane */
    LCP_SEG_COMPLETE = 3,      /**< the change finished (shown for one tick) */
    LCP_SEG_CANCELLED = 4,     /**< given up before lateral motion (shown for one tick) */
    LCP_SEG_ABORTING = 5       /**< returning to the origin lane */
} lcp_segment_t;

/** Category of a 5-cell state (paper sec. III-A). */
typedef enum {
    LCP_CAT_NONE = 0, LCP_CAT_A = 1, LCP_CAT_B = 2, LCP_CAT_C = 3, LCP_CAT_D = 4
} lcp_category_t;

/** Which gap in the target lane the planner aims for. */
typedef enum {
    LCP_GAP_NONE = 0, LCP_GAP_AHEAD = 1, LCP_GAP_BESIDE = 2, LCP_GAP_BEHIND = 3
} lcp_gap_t;

/** Why the planner does what it does (one per tick; values go on the bus). */
typedef enum {
    LCP_REASON_IDLE = 0,                /**< no request, lane keeping */
    LCP_REASON_NO_TARGET_LANE = 1,      /**< requested side has no lane */
    LCP_REASON_INPUT_INVALID = 2,       /**< required inputs invalid or stale */
    LCP_REASON_BAD_INPUT = 3,           /**< inputs rejected (see outputs.input_error) */
    LCP_REASON_SELECTED = 4,            /**< behaviour chosen by the classifier, plan found */
    LCP_REASON_FALLBACK = 5,            /**< chosen behaviour infeasible, next best used */
    LCP_REASON_NO_FEASIBLE = 6,         /**< no allowed behaviour has a feasible plan: wait */
    LCP_REASON_GAP_CONFIRMING = 7,      /**< gap feasible, hysteresis counting */
    LCP_REASON_MOTION_STARTED = 8,      /**< lateral motion started */
    LCP_REASON_MOTION = 9,              /**< lateral motion in progress */
    LCP_REASON_UNSAFE_CONFIRMING = 10,  /**< motion plan unsafe, hysteresis counting */
    LCP_REASON_FINISH_SAFER = 11,       /**< unsafe, but finishing is safer than aborting */
    LCP_REASON_ABORT_GAP_CLOSED = 12,   /**< gap closed during motion: returning */
    LCP_REASON_ABORT_INPUT = 13,        /**< inputs lost during motion: returning */
    LCP_REASON_ABORTING = 14,           /**< return in progress */
    LCP_REASON_ABORT_DONE = 15,         /**< back in the origin lane */
    LCP_REASON_COMPLETE = 16,           /**< lane change complete */
    LCP_REASON_CANCEL_WITHDRAWN = 17,   /**< request withdrawn in segment 1 */
    LCP_REASON_CANCEL_NO_GAP = 18,      /**< no gap will open in time (deadline/end) */
    LCP_REASON_CANCEL_INPUT = 19,       /**< inputs lost in segment 1 */
    LCP_REASON_FOLLOWER_BRAKE = 20,     /**< gap rejected: new follower would brake too hard */
    LCP_REASON_NO_SAFE_OPTION = 21,     /**< neither finish nor abort is clear: braking */
    LCP_REASON_COUNT_
} lcp_reason_t;

/** Validity bits set by the bus layer (1 = valid and fresh). */
#define LCP_VALID_HOST    0x01u  /**< host motion (speed, accel, yaw rate, steering) */
#define LCP_VALID_LANE    0x02u  /**< host lane (offset, heading, curvature, width, index) */
#define LCP_VALID_OBJECTS 0x04u  /**< object list */
#define LCP_VALID_REQUEST 0x08u  /**< lane-change request */
#define LCP_VALID_ALL     0x0Fu

/** Host vehicle state. */
typedef struct {
    double speed_mps;          /**< longitudinal speed, [0, 70] */
    double accel_mps2;         /**< longitudinal acceleration, [-15, 15] */
    double yaw_rate_radps;     /**< yaw rate, left +, [-2, 2] */
    double steer_angle_rad;    /**< road-wheel steering angle, left +, [-1, 1] */
    double lat_offset_m;       /**< host centre from own lane centre, left +, |x| <= lane width */
    double heading_err_rad;    /**< host heading minus lane heading, left +, [-0.5, 0.5] */
    double lane_width_m;       /**< width of the host lane, [2.5, 5.5] */
    double curvature_1pm;      /**< road curvature at the host, left turn +, [-0.02, 0.02] */
    uint8_t lane_index;        /**< host lane, 0 = rightmost */
    uint8_t lane_count;        /**< lanes in the host's direction, [1, 8] */
} lcp_host_t;

/** Lane-change request from the driver or the route. */
typedef struct {
    lcp_side_t direction;      /**< NONE withdraws a request */
    uint8_t has_end;           /**< 1: the change must be done before an exit / lane end */
    double dist_to_end_m;      /**< distance left to the exit or lane end, [0, 5000] (has_end) */
    double time_to_end_s;      /**< time left, [0, 600]; 0 = use distance only (has_end) */
} lcp_request_t;

/** One neighbour object, relative to the host. */
typedef struct {
    uint16_t id;               /**< track id, unique per list */
    double rel_s_m;            /**< centre-to-centre distance along the lane, front +, [-250, 250] */
    double rel_d_m;            /**< lateral distance, left +, [-20, 20] */
    double rel_vs_mps;         /**< speed along the lane minus host speed, [-70, 70] */
    double rel_vd_mps;         /**< lateral speed minus host lateral speed, [-10, 10] */
    double accel_mps2;         /**< its longitudinal acceleration, [-15, 15] */
    double length_m;           /**< [0.5, 30] */
    double width_m;            /**< [0.3, 4] */
    lcp_obj_behaviour_t behaviour;
} lcp_object_t;

/** Everything the planner reads in one tick. */
typedef struct {
    lcp_host_t host;
    lcp_request_t request;
    uint8_t object_count;      /**< valid entries in objects[], [0, LCP_MAX_OBJECTS] */
    lcp_object_t objects[LCP_MAX_OBJECTS];
    uint8_t valid;             /**< LCP_VALID_* bits from the bus layer */
} lcp_inputs_t;

/** One point of the planned host trajectory, relative to the host now. */
typedef struct {
    double t_s, s_m, d_m, v_mps;
} lcp_preview_point_t;

/** Everything the planner decides in one tick. Always finite. */
typedef struct {
    double accel_mps2;         /**< target longitudinal acceleration (inside the envelope) */
    double curvature_1pm;      /**< target path curvature, left + */
    double steer_angle_rad;    /**< target road-wheel angle = atan(wheelbase * curvature) */
    uint8_t active;            /**< 1 while a lane change is being executed (segments 1, 2, abort) */
    lcp_behaviour_t behaviour;
    lcp_segment_t segment;
    lcp_side_t side;           /**< side of the change being worked on */
    uint8_t grid8;             /**< occupancy of the 8 cells, bit LCP_CELL_* (lcp_grid.h) */
    uint8_t state5;            /**< 5-cell state for side (lcp_grid.h), 0..31 */
    lcp_category_t category;
    uint8_t allowed;           /**< LCP_BEH_BIT mask the category allows */
    lcp_gap_t gap;             /**< gap aimed for */
    uint16_t gap_leader_id;    /**< 0xFFFF = none */
    uint16_t gap_follower_id;  /**< 0xFFFF = none */
    double t_behaviour_s;      /**< chosen operation time of segment 1 (0 when none) */
    double t_lateral_s;        /**< chosen lateral duration of segment 2 (0 when none) */
    double follower_brake_mps2; /**< braking the new follower would need (>= 0) */
    double scores[LCP_BEHAVIOURS]; /**< classifier scores y = W.P per behaviour */
    double pattern_now[LCP_PATTERN_ROWS]; /**< current column of the driving-scene pattern */
    lcp_reason_t reason;
    lcp_err_t input_error;     /**< why inputs were rejected this tick, LCP_OK if not */
    uint32_t tick;             /**< ticks since init */
    uint16_t candidates;       /**< candidate trajectories evaluated this tick */
    uint16_t feasible;         /**< of which feasible */
    uint8_t preview_count;
    lcp_preview_point_t preview[LCP_PREVIEW_POINTS];
} lcp_outputs_t;

#ifdef __cplusplus
}
#endif
#endif /* LCP_TYPES_H */
