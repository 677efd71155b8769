/* SPDX-License-Identifier: Apache-2.0 */
/* The planner's private state and the interfaces between its rooms (not installed). */
#ifndef LCP_PLANNER_STATE_H
#define LCP_PLANNER_STATE_H

#include "lcp/lcp_real.h"

#include <stddef.h>
#include <stdint.h>

#include "decide/pattern.h"
#include "input_hold.h"
#include "lcp/lcp_planner.h"
#include "math/poly.h"
#include "plan/lateral.h"
#include "rules/bound.h"
#include "world/collision.h"
#include "world/world.h"

#define LCP_PLANNER_MAGIC 0x4C435031u /* "LCP1" */
#define LCP_NO_ID 0xFFFFu

/** The state machine's state: written only in segments/fsm.c (lcp_fsm_set, lcp_fsm_begin for the
 *  side, lcp_fsm_safe) and set to IDLE by lcp_planner_init. */
typedef struct {
    lcp_segment_t segment;
    lcp_side_t side;           /* side of the change being worked on */
    uint64_t seg_start_us;     /* when the current segment began */
} lcp_fsm_t;

/** The committed lateral plan of segment 2 / abort, in the road frame (d from lane 0). */
typedef struct {
    lcp_host_traj_t traj;
    uint64_t t0_us;            /* plan time 0 */
    lcp_real_t T_s;                /* lateral duration chosen */
    lcp_real_t target_d_road_m, origin_d_road_m;
    /* Where the lane the change left ends, on the host's odometry (world.host_s_road_m),
     * and that lane's centre (road frame); LCP_FAR_M when it does not end. The request
     * describes the lane the host's centre is in: a return whose centre is in the other
     * lane would not know the end is there. */
    lcp_real_t origin_end_s_road_m, origin_end_d_road_m;
} lcp_commit_t;

/** Segment 1's memory: the behaviour and gap, their confirmation, the longitudinal plan.
 *  The hysteresis counters and the plan flag are reset by lcp_seg1_reset() (behaviour_step.c). */
typedef struct {
    lcp_behaviour_t behaviour;
    uint64_t behaviour_since_us; /* when the segment-1 behaviour last changed */
    lcp_behaviour_t pending_behaviour; /* a better behaviour waiting for its confirmation */
    unsigned pending_count;
    lcp_gap_t gap;
    unsigned confirm_count;
    uint8_t lc_feasible_prev;  /* the change-now plan was feasible on the last tick */
    lcp_real_t t_behaviour_s;
    lcp_poly_t lon_plan;       /* segment-1 plan of this tick (s relative to the host at lon_t0_us) */
    lcp_real_t lon_T_s;
    uint64_t lon_t0_us;
    uint8_t have_lon_plan;
    lcp_real_t follower_brake_mps2;
    uint16_t gap_leader_id, gap_follower_id;
} lcp_seg1_state_t;

/** Segment 2's memory: the committed plan and the hysteresis of its check. The counters
 *  are reset by lcp_seg2_reset() (segments/lateral_step.c); the plan is replaced by each commit. */
typedef struct {
    lcp_commit_t plan;
    unsigned unsafe_count;     /* ticks in a row the committed plan was unsafe (abort_confirm_s) */
    uint8_t hold_brake;        /* no safe option: holding the lane and braking until the segment ends */
} lcp_seg2_state_t;

/** The pacing watch of segment 1 (segments/paced.c): one target-lane follower watched for
 *  keeping pace with the host, and the pass-letting. Reset by lcp_pacing_reset(). */
typedef struct {
    uint16_t id;               /* the follower watched (LCP_NO_ID: none) */
    uint64_t since_us;         /* since when it keeps pace */
    lcp_real_t v_host0_mps, v0_mps; /* the host's and its speed when the watch began */
    uint8_t adapted;           /* its speed has followed the host's since the watch began */
    uint64_t pass_since_us;    /* since when the host lets it pass (0: it does not) */
    uint16_t paced_id;         /* a follower found keeping pace: no gap to get ahead of ... */
    uint8_t has_paced;         /* ... while set (cleared when the segment ends) */
} lcp_pacing_t;

/** Everything the planner keeps across ticks. */
typedef struct {
    lcp_config_t cfg;
    uint32_t magic;
    uint64_t last_us;
    uint8_t have_last;
    lcp_world_t world;
    lcp_pattern_t pattern;
    lcp_fsm_t fsm;
    /* memory of the segments */
    lcp_seg1_state_t seg1;     /* segment 1: behaviour, gap, confirmation, plan */
    uint64_t cancel_us;        /* when segment 1 last ended in CANCEL_NO_GAP (retry of a held request) */
    uint8_t retry_pending;     /* a held request may start again once retry_after_cancel_s has passed */
    uint8_t armed;             /* a new request may start a change */
    lcp_seg2_state_t seg2;     /* segment 2: the committed plan and its checks */
    lcp_pacing_t pace;         /* the pacing watch of segment 1 (segments/paced.c) */
    lcp_real_t prev_accel_mps2, prev_curv_1pm;
    uint64_t relax_from_us;    /* when the last completed change ended (the lane law's time gap relaxes
                                  from there over cfg.gap_relax_s); relaxing only while relax_on */
    uint8_t relax_on;
    lcp_counters_t counters;
    lcp_inputs_t work_inputs;  /* sanitised inputs (kept here to bound the stack) */
    lcp_input_hold_t input_hold; /* last good host record, bridging bad fields */
} lcp_state_t;

/** What a segment step decides in one tick (planner.c applies it). */
typedef struct {
    lcp_bound_t cmd;           /* longitudinal command before guards and envelope, and its rule */
    lcp_real_t d_ref_preview_m;    /* lateral reference at the pursuit preview, tick frame */
    lcp_reason_t reason;       /* the reason of this tick, decided once */
    lcp_veto_t check;         /* the check that vetoed the start or the continuation */
    uint16_t candidates, feasible;
} lcp_step_t;

/* ---- inputs.c ------------------------------------------------------------------ */

/** One input field's physical range (a row of the tables in inputs.c). */
typedef struct {
    size_t offset;             /* in lcp_host_t (motion, lane) or lcp_object_t (objects) */
    const char *name;          /* the field name */
    lcp_real_t lo, hi;
} lcp_input_range_t;

typedef enum { LCP_INPUT_MOTION, LCP_INPUT_LANE, LCP_INPUT_OBJECT } lcp_input_group_t;

/** The range table of one input group (tests compare it with the DBC). Cost O(1). */
const lcp_input_range_t *lcp_input_ranges(lcp_input_group_t group, unsigned *count);

/** Validate and copy inputs; bad objects are dropped and counted in *dropped; *bad gets
 *  the LCP_VALID_HOST / LCP_VALID_LANE bit of a group whose values failed their checks
 *  (its fields are then placeholders: lcp_input_hold_apply replaces them).
 *  @return the first error found (LCP_OK if none). Cost O(LCP_MAX_OBJECTS^2). */
lcp_err_t lcp_inputs_sanitize(const lcp_inputs_t *in, lcp_inputs_t *out, uint32_t *dropped, uint8_t *bad);

/* ---- segments/fsm.c ------------------------------------------------------------ */

/** Move to segment `to` if the transition table allows it (1); else count it in
 *  counters.illegal_transitions, keep the segment (0) and, in builds with
 *  LCP_FSM_TRAP, trap. Entering BEHAVIOUR stamps seg_start_us. Cost O(1). */
int lcp_fsm_set(lcp_state_t *p, lcp_segment_t to, uint64_t now_us);

/** The safe state after a refused transition: IDLE (lane keeping), the segment's memory
 *  cleared. Cost O(1). */
void lcp_fsm_safe(lcp_state_t *p, uint64_t now_us);

/** lcp_fsm_set() for a transition the caller's segment allows: a refused one (a bug,
 *  counted in illegal_transitions) ends in the safe state (lcp_fsm_safe). Cost O(1). */
void lcp_fsm_go(lcp_state_t *p, lcp_segment_t to, uint64_t now_us);

/** Enter segment 1 for a change to `side` (the one writer of fsm.side besides IDLE).
 *  @return 1 when entered, 0 when the table refuses it (counted). Cost O(1). */
int lcp_fsm_begin(lcp_state_t *p, lcp_side_t side, uint64_t now_us);

/** Clear what a segment leaves behind (plans, hysteresis counters) when one ends. */
void lcp_fsm_end_segment(lcp_state_t *p);

/* ---- segments/behaviour_step.c, segments/lateral_step.c ------------------------ */

/** Segment 1 (behaviour): cancel, choose, command, maybe start the motion. */
void lcp_behaviour_step(lcp_state_t *p, uint8_t allowed, const lcp_real_t scores[LCP_BEHAVIOURS], lcp_step_t *st);

/** Segment 1 ends this tick with reason `cancel` (a CANCEL_* reason): counted, the
 *  segment CANCELLED, a retry armed as the reason allows; command rule SEGMENT_END. */
void lcp_seg1_end(lcp_state_t *p, lcp_reason_t cancel, lcp_step_t *st);

/** Why segment 1 must end now (a CANCEL_* reason: request withdrawn, inputs lost, no
 *  target lane, too late or timed out), or LCP_REASON_IDLE when it goes on
 *  (segments/seg1_edges.c). Cost O(1). */
lcp_reason_t lcp_seg1_cancel_reason(const lcp_state_t *p);

/** The reason of a segment-1 tick that goes on (before the start decision): the
 *  classifier's first choice `first`, the behaviour in effect b, the change-now plan of
 *  this tick (NULL when none was computed). Cost O(1). */
lcp_reason_t lcp_seg1_choice_reason(lcp_behaviour_t first, lcp_behaviour_t b, const lcp_lat_result_t *lat);

/** Commit segment 1's change-now plan `lat` into lane tgt and enter segment 2 (a refused
 *  transition ends in the safe state). Cost O(1). */
void lcp_seg1_start_motion(lcp_state_t *p, int tgt, const lcp_lat_result_t *lat);

/** Segment 2 and abort: check, finish or return, track the committed plan. */
void lcp_lateral_step(lcp_state_t *p, lcp_step_t *st);

/* ---- segments/paced.c: a target-lane follower that keeps pace ------------------- */

/** Segment 1 of a mandatory change (call once per tick): watch the follower of the gap
 *  beside the host in lane tgt for keeping pace just behind it (the pace_* fields of lcp_config_t);
 *  once it has for cfg.pace_time_s while adapting to the host (and the behaviour in effect
 *  has lasted behaviour_dwell_s), the host lets it pass, for at least behaviour_dwell_s -
 *  *a_mps2, the acceleration that holds the host below the car's speed (not below
 *  cfg.pace_v_min_mps), until the car's rear is ahead of the host's front - and that car
 *  is no gap to accelerate ahead of (paced_id) until the segment ends.
 *  @return 1 while the host lets it pass (*follower: that car), else 0 (*a_mps2 =
 *  LCP_NO_LIMIT_MPS2). Cost O(objects). */
int lcp_paced_step(lcp_state_t *p, int tgt, const lcp_prediction_t **follower, lcp_real_t *a_mps2);

/** Segment 1's reset when a segment ends: no plan kept, no confirmation counted. Cost O(1). */
void lcp_seg1_reset(lcp_seg1_state_t *s);

/** Segment 2's reset when a segment ends: no unsafe ticks counted, no hold braking. Cost O(1). */
void lcp_seg2_reset(lcp_seg2_state_t *s);

/** The pacing watch's reset (at init and when a segment ends): no car watched, no
 *  pass-letting, no paced follower. Cost O(1). */
void lcp_pacing_reset(lcp_pacing_t *pace);

/** The host lets the car `paced` pass (lcp_paced_step returned 1 with a_pass): the gap
 *  behind it is reported, the command is rule PACED_PASS with the lane's law. */
void lcp_paced_command(lcp_state_t *p, int tgt, lcp_behaviour_t act, const lcp_prediction_t *paced,
                       lcp_real_t a_pass, lcp_bound_t *cmd);

/* ---- segments/change.c: the lateral plan of a change and its commitment --------- */

/** Plan a lateral move from (d0, vd0, ad0) to d_target (tick frame) into lane target_rel,
 *  durations t_min..t_max, its candidates judged by the check profile `check` (plan/check.h:
 *  START, FINISH, RETURN or HOLD; CONTINUE is segment 2's check of the committed plan).
 *  Plan errors are counted (counters.plan_errors) and leave res->found = 0. */
void lcp_change_plan(lcp_state_t *p, lcp_real_t d0, lcp_real_t vd0, lcp_real_t ad0, lcp_real_t d_target, int target_rel,
                     lcp_real_t t_min, lcp_real_t t_max, lcp_check_id_t check, lcp_lat_result_t *res);

/** The speed a change into lane target_rel ends at: that lane's flow (its leader within
 *  cfg.flow_look_m, else v_set), at most cfg.change_dv_max_mps from the present speed,
 *  within [0, v_max]. Cost O(objects). */
lcp_real_t lcp_change_end_speed(const lcp_state_t *p, int target_rel);

/** Urgency of a mandatory change, 0 (far, or not mandatory) .. 1 (at the end): 1 -
 *  dist_to_end / mandatory_urgent_m, clamped. Gap acceptance tightens with it. Cost O(1). */
lcp_real_t lcp_change_urgency(const lcp_state_t *p);

/** The acceleration a plan of this tick starts from: the last command within the
 *  envelope, and not below 0 below cfg.standstill_mps (the braking that holds a standing
 *  host is no deceleration; a profile from it starts backwards and fails its bounds, so
 *  a host stopped at a lane end never planned a change again). Cost O(1). */
lcp_real_t lcp_change_plan_a0(const lcp_state_t *p);

/** The braking a change may ask of the host behind its new leader (the start check, the
 *  motion's check and its following law before the crossing): leader_brake_max_mps2,
 *  raised with the urgency of a mandatory change toward follower_brake_mandatory_mps2 as
 *  the end nears - the bound the new follower is held to there (never lower than
 *  leader_brake_max_mps2). Cost O(1). */
lcp_real_t lcp_change_leader_brake_max(const lcp_state_t *p);

/** The own lane ends (request lane_ends): the one following law towards a standing
 *  obstacle lane_end_margin_m before the end, so the host stops there comfortably when
 *  no gap is taken - in the lateral motion towards the end itself (the margin is room
 *  to move over in); LCP_NO_LIMIT_MPS2 when the lane does not end or the host's centre
 *  has left it in a lateral motion. A return toward a lane that ends is held to the end
 *  the change left (plan.origin_end_*) while its centre is still in the other lane (a
 *  hold in that other lane is not). Cost O(1). */
lcp_real_t lcp_change_lane_end_accel(const lcp_state_t *p);

/** The line between the committed plan's origin and target lanes, in the tick frame
 *  (*line_d_m), and the side of the target: +1 when it lies to the left of the origin,
 *  -1 to the right. Returns that side when both d_m and d_to_m are still on the origin
 *  side of the line (a move from d_m toward d_to_m that must not cross it), else 0.
 *  Cost O(1). */
int lcp_change_origin_side(const lcp_state_t *p, lcp_real_t d_m, lcp_real_t d_to_m, lcp_real_t *line_d_m);

/** Commit a tick-frame lateral plan (stored in the road frame) starting now. */
void lcp_change_commit(lcp_state_t *p, const lcp_host_traj_t *traj, lcp_real_t T_s);

/** Seconds since the committed plan began. */
lcp_real_t lcp_change_t(const lcp_state_t *p);

/** Tick-frame view of the committed plan from its time t onwards. */
void lcp_change_from(const lcp_state_t *p, lcp_real_t t, lcp_host_traj_t *h);

/** Lateral state (road frame) of the committed plan at its time t. */
void lcp_change_lat_state(const lcp_state_t *p, lcp_real_t t, lcp_real_t *d, lcp_real_t *vd, lcp_real_t *ad);

/* ---- outputs.c ----------------------------------------------------------------- */

/** The trajectory preview points of the outputs. Cost O(LCP_PREVIEW_POINTS). */
void lcp_outputs_preview(const lcp_state_t *p, lcp_outputs_t *out);

/** Copy the state's view (segment, side, gap, ids, times) into the outputs. */
void lcp_outputs_state(const lcp_state_t *p, lcp_outputs_t *out);

#endif /* LCP_PLANNER_STATE_H */
