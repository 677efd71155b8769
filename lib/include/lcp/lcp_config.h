/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file lcp_config.h
 * @brief Planner parameters: one table of defaults with units and ranges.
 *
 * | field                     | default | unit   | range        | meaning |
 * |---------------------------|---------|--------|--------------|---------|
 * | tick_s                    | 0.02    | s      | 0.005..0.1   | nominal tick period |
 * | host_length_m             | 4.7     | m      | 2..20        | host length |
 * | host_width_m              | 1.85    | m      | 1..3         | host width |
 * | wheelbase_m               | 2.8     | m      | 1.5..8       | for steering = atan(L * kappa) |
 * | d_min_m                   | 6.0     | m      | 1..50        | eq. (2)/(4): minimum safe distance |
 * | alpha_s                   | 0.8     | s      | 0..3         | eq. (2)/(4): time constant |
 * | beta                      | 1.2     | -      | 1.01..3      | centre cell = beta * host length |
 * | back_factor               | 1.5     | -      | 1..3         | back cells = back_factor * front size |
 * | v_max_mps                 | 36.0    | m/s    | 5..70        | speed bound |
 * | v_set_mps                 | 30.0    | m/s    | 0..v_max     | cruise speed when free |
 * | a_max_mps2                | 2.0     | m/s^2  | 0.1..4       | acceleration bound (output envelope) |
 * | decel_max_mps2            | 3.5     | m/s^2  | 0.1..8       | deceleration bound (output envelope; magnitude) |
 * | jerk_max_mps3             | 2.5     | m/s^3  | 0.1..20      | longitudinal jerk bound |
 * | a_lat_max_mps2            | 2.0     | m/s^2  | 0.1..6       | eq. (8) lateral acceleration bound |
 * | j_lat_max_mps3            | 5.0     | m/s^3  | 0.1..20      | lateral jerk bound (output; UN R79's limit for lane-change systems) |
 * | time_gap_s                | 1.5     | s      | 0.5..4       | following time gap in lane keeping |
 * | lon_t_min_s, lon_t_max_s  | 1, 8    | s      | 0.5..20      | segment-1 operation times sampled |
 * | lon_t_step_s              | 1.0     | s      | 0.1..5       | |
 * | lon_dv_step_mps           | 1.0     | m/s    | 0.1..10      | final-speed grid step |
 * | lon_dv_count              | 7       | -      | 1..(LCP_MAX_LON_V+1)/2 | speeds each side of v0 |
 * | w_dist, w_acc             | 1, 4    | -      | >= 0         | eq. (5) weights |
 * | lat_t_min_s, lat_t_max_s  | 3, 7    | s      | 1..15        | segment-2 durations sampled |
 * | lat_t_step_s              | 0.5     | s      | 0.1..5       | |
 * | lat_end_offset_m          | 0.2     | m      | 0..1         | terminal offsets sampled: -x, 0, +x |
 * | w_jerk,w_time,w_error     | 1,5,10  | -      | >= 0         | eq. (7) weights; w_time fitted to NGSIM lane changes (lcp fit) |
 * | w_heading, w_smooth       | 100, 10 | -      | >= 0         | eq. (7) weights |
 * | horizon_s                 | 8.0     | s      | 2..12        | prediction / collision horizon |
 * | collision_dt_s            | 0.2     | s      | 0.05..1      | collision sampling step |
 * | margin_long_m, margin_lat_m | 1.0, 0.3 | m   | 0..10, 0..2  | footprint margins |
 * | start_margin_m            | 3.0     | m      | 0..20        | extra longitudinal margin to start a manoeuvre |
 * | ics_decel_mps2            | 4.0     | m/s^2  | 1..10        | ICS test: braking manoeuvre (magnitude) |
 * | ics_horizon_s             | 3.0     | s      | 0.5..10      | ICS test: how long after a candidate |
 * | follower_brake_max_mps2   | 2.5     | m/s^2  | 0.1..8       | max braking imposed on new follower (the ACC law's comfortable 1.5 plus 1 of closing; a start takes 80 %) |
 * | leader_brake_max_mps2     | 1.0     | m/s^2  | 0.1..4       | max braking behind the new leader (a mandatory change: raised with urgency toward follower_brake_mandatory_mps2) |
 * | history_dt_s              | 0.1     | s      | tick..1      | prediction history sampling |
 * | track_timeout_s           | 0.5     | s      | 0.05..5      | forget a track not seen this long |
 * | start_confirm_s           | 0.06    | s      | 0..1         | hysteresis to start lateral motion (whole ticks, at least 1) |
 * | abort_confirm_s           | 0.06    | s      | 0..1         | hysteresis to abort (whole ticks, at least 1) |
 * | max_behaviour_s           | 25      | s      | 1..300       | give up segment 1 after this long |
 * | urgency_dist_m            | 1000    | m      | 10..5000     | distance where urgency starts |
 * | urgency_time_s            | 40      | s      | 1..600       | time where urgency starts |
 * | input_loss_decel_mps2     | 1.5     | m/s^2  | 0..4         | comfortable deceleration on input loss (magnitude) |
 * | lane_end_margin_m         | 10.0    | m      | 0..100       | own lane ends: stop this far before the end |
 * | mandatory_urgent_m        | 500.0   | m      | 10..2000     | mandatory change: gap acceptance tightens below this distance |
 * | follower_brake_mandatory_mps2 | 3.0 | m/s^2  | follower_brake_max..8 | new-follower braking accepted at the end of a mandatory change |
 * | behaviour_hysteresis      | 0.05    | -      | 0..10        | score margin a segment-1 behaviour must win by to replace the current one |
 * | behaviour_dwell_s         | 2.0     | s      | 0..10        | minimum time between two segment-1 behaviour switches |
 * | follower_time_gap_s       | 1.0     | s      | 0.3..4       | time gap the new follower is judged to keep (its following law in gap acceptance) |
 * | follower_min_gap_s        | 0.6     | s      | 0..3         | a change starts only with at least this time gap of the new follower at the crossing |
 * | leader_time_gap_s         | 0.7     | s      | 0.3..4       | time gap the host keeps behind its new leader during a change (the check and the lateral motion's following law) |
 * | adjacent_dv_max_mps       | 10.0    | m/s    | 0..40        | lane keeping and segment 1: the host passes a car ahead in a lane beside its own at most this much faster (it brakes to that speed by the time it reaches the car; 0 = no limit) |
 * | wait_patience_s           | 3.0     | s      | 0..60        | a wait that has not started the change after this long gives way to a feasible accelerate / decelerate whatever the scores (0 = never: the classifier alone) |
 * | retry_after_cancel_s      | 3.0     | s      | 0..60        | a request still held after CANCEL_NO_GAP is tried again after this (0 = never) |
 * | preview_dt_s              | 0.5     | s      | 0.05..2      | spacing of the trajectory preview |
 * | lane_hold_s               | 0.3     | s      | 0..2         | a lane field bad while marked valid: the lane state is estimated by odometry this long, then the lane counts as lost (docs/faults.md) |
 * | start_follower_share      | 0.8     | -      | 0.1..1.0 | Schmitt trigger of the follower bound: a change infeasible on the last tick starts only when the new follower needs at most this share of its braking bound |
 * | finish_progress           | 0.5     | -      | 0.0..1.0 | share of the lateral move after which an unsafe change finishes rather than returns |
 * | envelope_v_floor_mps      | 5.0     | m/s    | 0.5..30.0 | below this speed the envelope's curvature bounds are taken at this speed (kappa ~ 1 / v^2) |
 * | change_dv_max_mps         | 3.0     | m/s    | 0.0..20.0 | a change ends at most this much faster or slower than it starts, toward the target lane's flow |
 * | standstill_mps            | 0.5     | m/s    | 0.0..5.0 | below this speed the host is standing: a plan starts from no deceleration |
 * | flow_look_m               | 100.0   | m      | 0.0..1000.0 | a lane's flow is its leader's speed within this distance |
 * | flow_match_gain_per_s     | 0.5     | 1/s    | 0.0..10.0 | waiting for a gap: gain on the speed difference to the target lane's flow |
 * | flow_match_accel_mps2     | 1.0     | m/s^2  | 0.0..4.0 | waiting for a gap: at most this acceleration or braking toward the flow (also the pass-letting's speed-up bound) |
 * | gap_pos_dv_max_mps        | 2.0     | m/s    | 0.0..20.0 | rule GAP_POSITION: gaps within this speed of the host's are moved to |
 * | gap_pos_k_pos_per_s2      | 0.1     | 1/s^2  | 0.0..10.0 | rule GAP_POSITION: gain on the position error in the gap |
 * | gap_pos_k_vel_per_s       | 0.5     | 1/s    | 0.0..10.0 | rule GAP_POSITION: gain on the speed difference to the gap |
 * | gap_pos_accel_mps2        | 0.5     | m/s^2  | 0.0..4.0 | rule GAP_POSITION: at most this acceleration or braking |
 * | gap_pos_room_m            | 80.0    | m      | 0.0..1000.0 | rule GAP_POSITION: a mandatory change moves only in gaps with a leader and at most this room |
 * | corridor_margin_m         | 0.3     | m      | 0.0..2.0 | lateral clearance beyond the half widths within which a body ahead is the host's leader whatever its lane |
 * | yield_decel_mps2          | 1.0     | m/s^2  | 0.0..8.0 | rule YIELD: braking while a car beside that moves into the host's lane is let in |
 * | pace_dv_mps               | 1.5     | m/s    | 0.0..10.0 | pacing: a target-lane follower close behind at the host's speed within this keeps pace |
 * | pace_time_s               | 3.0     | s      | 0.0..60.0 | pacing: ... for this long while adapting to the host |
 * | pace_host_dv_mps          | 1.0     | m/s    | 0.0..20.0 | pacing: once the host's speed changed this much, the car's changed the same way by |
 * | pace_follow_share         | 0.5     | -      | 0.0..1.0 | pacing: ... at least this share of the host's change |
 * | pace_pass_dv_mps          | 2.5     | m/s    | 0.0..20.0 | pacing, mandatory change: the host holds this much below the pacing car's speed to let it pass |
 * | pace_gain_per_s           | 1.0     | 1/s    | 0.0..10.0 | pacing: gain on the speed error of the pass-letting |
 * | pace_decel_mps2           | 2.5     | m/s^2  | 0.0..8.0 | pacing: braking bound of the pass-letting |
 * | pace_v_watch_mps          | 16.7    | m/s    | 0.0..70.0 | pacing: cars are watched only while the host is faster (below, passing on the right is allowed: StVO sec. 7 (2a)) |
 * | pace_v_min_mps            | 10.0    | m/s    | 0.0..70.0 | pacing: the pass-letting does not slow below this |
 * | pace_pass_max_s           | 15.0    | s      | 0.0..300.0 | pacing: the pass-letting lasts at most this long |
 * | pace_min_gap_s            | 0.5     | s      | 0.0..3.0 | start check: a pacing follower, as if it matched the host's speed changes, is still at least this time gap behind at the crossing |
 * | leader_steady_decel_mps2  | 0.5     | m/s^2  | 0.0..8.0 | rule NEW_LEADER_CAP: a new leader braking less than this is not braking |
 * | leaving_time_gap_s        | 0.6     | s      | 0.0..4.0 | rule LEAVING_LEADER: time gap kept to the leader of the lane the host leaves |
 * | gap_relax_s               | 10.0    | s      | 0.0..120.0 | after a completed change the lane law's time gap returns from leader_time_gap_s to time_gap_s linearly over this long (headway relaxation; 0 = at once) |
 * | adj_min_gap_m             | 1.0     | m      | 0.0..50.0 | rule ADJACENT: below this bumper gap a body counts as beside the host |
 * | adj_gain_per_s            | 1.0     | 1/s    | 0.0..10.0 | rule ADJACENT: the excess speed over the bound is taken out at this rate |
 * | continue_ics_factor       | 1.5     | -      | 1.0..5.0 | a committed change's ICS test brakes this much harder than the start's (ics_decel_mps2) |
 * | continue_look_s           | 1.0     | s      | 0.0..10.0 | segment 2 checks a plan this long past the end of its lateral motion |
 * | ics_brake_hardest_mps2    | 8.0     | m/s^2  | 1.0..20.0 | the hardest braking the continuation's ICS test assumes (magnitude; at least ics_decel_mps2) |
 * | abort_t_min_s             | 2.0     | s      | 0.5..15.0 | durations of a return to the origin lane: shortest |
 * | abort_t_max_s             | 4.0     | s      | 0.5..15.0 | ... longest (>= abort_t_min_s) |
 * | hold_drift_s              | 0.5     | s      | 0.0..5.0 | a hold with no checked path stops the lateral drift within this much of its speed |
 * | done_tol_m                | 0.3     | m      | 0.0..2.0 | lateral error at which a change or return counts as done |
 * | done_grace_s              | 2.0     | s      | 0.0..20.0 | how long past its planned end a plan may take to get there |
 * | refresh_dv_mps            | 1.0     | m/s    | 0.0..20.0 | a change in motion plans its speed again when the target lane's flow moved this far from the plan's end speed |
 * | refresh_t_min_s           | 1.0     | s      | 0.0..15.0 | ... with at least this much lateral time left |
 * | pursuit_preview_s         | 1.0     | s      | 0.1..5.0 | preview time of pure pursuit |
 * | cmd_look_s                | 0.1     | s      | 0.0..1.0 | the acceleration command is the planned profile this far ahead (actuator lag) |
 * | behaviour_confirm_s       | 0.2     | s      | 0.0..10.0 | a voluntary segment-1 behaviour switch is made after it was the choice this long in a row (whole ticks, at least 1) |
 * | keep_plan_min_s           | 0.5     | s      | 0.0..10.0 | a kept segment-1 plan needs at least this much of it left |
 * | lane_end_brake_factor     | 1.15    | -      | 1.0..3.0 | the lane-end stop's kinematic deceleration is taken this much harder (actuator lag, jerk bound) |
 * | lane_end_room_min_m       | 0.5     | m      | 0.1..10.0 | ... never over less room than this |
 * | lane_end_motion_decel_mps2 | 1.0     | m/s^2  | 0.0..8.0 | moving out of an ending lane: the host follows the speed of a stop at this deceleration at the end |
 * | lane_end_motion_gain_per_s | 1.0     | 1/s    | 0.0..10.0 | ... with this gain on the speed error |
 * | grid_lane_overlap_m       | 0.3     | m      | 0.0..2.0 | lateral overlap of a body with a lane needed to count as in that lane |
 * | pass_dv_mps               | 1.0     | m/s    | 0.0..20.0 | a target-back vehicle this much faster than the host counts as passing |
 * | pattern_dist_scale_m      | 100.0   | m      | 1.0..1000.0 | pattern P: distance scale of the cell features |
 * | pattern_speed_scale_mps   | 20.0    | m/s    | 1.0..100.0 | pattern P: relative speed scale |
 * | pattern_curv_scale_1pm    | 0.01    | 1/m    | 0.0001..1.0 | pattern P: curvature scale |
 * | pattern_accel_scale_mps2  | 3.0     | m/s^2  | 0.1..20.0 | pattern P: host longitudinal and lateral acceleration scale |
 * | pattern_lat_speed_scale_mps | 2.0     | m/s    | 0.1..20.0 | pattern P: host lateral speed scale |
 * | idm_b_comf_mps2           | 1.5     | m/s^2  | 0.1..8.0 | following law (IDM / ACC model): comfortable deceleration b |
 * | acc_coolness              | 0.99    | -      | 0.0..1.0 | following law: the ACC model's coolness c (blend toward the constant-acceleration heuristic) |
 * | pursuit_min_lookahead_m   | 5.0     | m      | 0.5..50.0 | pure pursuit looks at least this far ahead (a short look-ahead at low speed turns small lateral errors into large curvatures) |
 * | pred_w_now                | 10.0    | -      | 0.01..1000.0 | prediction fit (sec. II-E): weight of the object's position now |
 * | pred_w_history            | 1.0     | -      | 0.0..1000.0 | prediction fit: weight of each history sample |
 * | pred_w_anchor             | 3.0     | -      | 0.01..1000.0 | prediction fit: weight of each lane-centre anchor ahead (where the object's lane, or the one it changes to, has it) |
 * | follower_reaction_s       | 1.0     | s      | 0.0..3.0 | follower response model: the new follower keeps its predicted acceleration this long after the host's body begins to enter its lane, then follows the host by its time-gap law |
 * | follower_response_brake_mps2 | 2.0  | m/s^2  | 0.1..8.0 | a start takes a gap only when the new follower's response needs at most this deceleration less the margin (MOBIL's b_safe; a mandatory change: raised with urgency toward follower_response_mandatory_mps2) |
 * | follower_response_margin_mps2 | 0.25 | m/s^2 | 0.0..2.0 | ... with this margin |
 * | follower_response_mandatory_mps2 | 4.0 | m/s^2 | 0.1..8.0 | the response bound of a mandatory change at full urgency (raised linearly from follower_response_brake_mps2) |
 * | follower_model_accel_mps2 | 1.75    | m/s^2  | 0.1..5.0 | the follower's time-gap law (IDM at its desired speed, time gap follower_time_gap_s): maximum acceleration a, which scales its braking a (s* / s)^2 |
 * | follower_model_decel_mps2 | 3.0     | m/s^2  | 0.1..9.0 | ... comfortable deceleration b (the closing term v dv / (2 sqrt(a b)) of the desired gap s*) |
 * | follower_model_min_gap_m  | 2.5     | m      | 0.0..10.0 | ... standstill gap s0 |
 * | pace_min_samples          | 5       | -      | 2..LCP_HISTORY_LEN | a track's pace (mean speed over its history) needs this many history samples, else its speed now |
 * | full_enumeration          | 0       | -      | 0, 1         | baseline: no gating, no pruning |
 * | pattern_future            | 1       | -      | 0, 1         | 1: P over [-t_p, +t_f] (eq. 9, predicted +1..+3 s columns); 0: over [-t_p, 0] (eq. 10), future columns 0 |
 * | rules_disabled            | 0       | -      | LCP_RULES_DISABLEABLE bits | rules that do not bind (bit LCP_RULE_BIT(r), lcp_rules.h; the SAFETY rules cannot be disabled; docs/rules.md) |
 * | weights                   | see below | -      | finite       | classifier W (eq. 10), defaults in lib/src/decide/behaviour.c |
 */
#ifndef LCP_CONFIG_H
#define LCP_CONFIG_H

#include "lcp/lcp_error.h"
#include "lcp/lcp_limits.h"
#include "lcp/lcp_real.h"
#include "lcp/lcp_rules.h"

#ifdef __cplusplus
extern "C" {
#endif

/** All planner parameters (see the table above). Plain data; copy freely. */
typedef struct {
    lcp_real_t tick_s;
    lcp_real_t host_length_m, host_width_m, wheelbase_m;
    lcp_real_t d_min_m, alpha_s, beta, back_factor;
    lcp_real_t v_max_mps, v_set_mps;
    lcp_real_t a_max_mps2, decel_max_mps2, jerk_max_mps3, a_lat_max_mps2, j_lat_max_mps3;
    lcp_real_t time_gap_s;
    lcp_real_t lon_t_min_s, lon_t_max_s, lon_t_step_s, lon_dv_step_mps;
    unsigned lon_dv_count;
    lcp_real_t w_dist, w_acc;
    lcp_real_t lat_t_min_s, lat_t_max_s, lat_t_step_s, lat_end_offset_m;
    lcp_real_t w_jerk, w_time, w_error, w_heading, w_smooth;
    lcp_real_t horizon_s, collision_dt_s, margin_long_m, margin_lat_m, start_margin_m;
    lcp_real_t ics_decel_mps2, ics_horizon_s, follower_brake_max_mps2, leader_brake_max_mps2;
    lcp_real_t history_dt_s, track_timeout_s;
    lcp_real_t start_confirm_s, abort_confirm_s;
    lcp_real_t max_behaviour_s, urgency_dist_m, urgency_time_s, input_loss_decel_mps2;
    lcp_real_t lane_end_margin_m, mandatory_urgent_m, follower_brake_mandatory_mps2;
    lcp_real_t behaviour_hysteresis, behaviour_dwell_s, follower_time_gap_s, retry_after_cancel_s, follower_min_gap_s;
    lcp_real_t leader_time_gap_s, wait_patience_s, adjacent_dv_max_mps;
    lcp_real_t preview_dt_s;
    lcp_real_t lane_hold_s;
    /* Thresholds of the rules and segments (table above; decelerations as magnitudes). */
    lcp_real_t start_follower_share, finish_progress, envelope_v_floor_mps, change_dv_max_mps;
    lcp_real_t standstill_mps, flow_look_m, flow_match_gain_per_s, flow_match_accel_mps2, gap_pos_dv_max_mps;
    lcp_real_t gap_pos_k_pos_per_s2, gap_pos_k_vel_per_s, gap_pos_accel_mps2, gap_pos_room_m;
    lcp_real_t corridor_margin_m, yield_decel_mps2, pace_dv_mps, pace_time_s, pace_host_dv_mps;
    lcp_real_t pace_follow_share, pace_pass_dv_mps, pace_gain_per_s, pace_decel_mps2, pace_v_watch_mps;
    lcp_real_t pace_v_min_mps, pace_pass_max_s, pace_min_gap_s, leader_steady_decel_mps2, leaving_time_gap_s;
    lcp_real_t gap_relax_s;
    lcp_real_t adj_min_gap_m, adj_gain_per_s, continue_ics_factor, continue_look_s, ics_brake_hardest_mps2;
    lcp_real_t abort_t_min_s, abort_t_max_s, hold_drift_s, done_tol_m, done_grace_s, refresh_dv_mps;
    lcp_real_t refresh_t_min_s, pursuit_preview_s, cmd_look_s, behaviour_confirm_s, keep_plan_min_s;
    lcp_real_t lane_end_brake_factor, lane_end_room_min_m, lane_end_motion_decel_mps2;
    lcp_real_t lane_end_motion_gain_per_s, grid_lane_overlap_m, pass_dv_mps, pattern_dist_scale_m;
    lcp_real_t pattern_speed_scale_mps, pattern_curv_scale_1pm, pattern_accel_scale_mps2;
    lcp_real_t pattern_lat_speed_scale_mps;
    lcp_real_t idm_b_comf_mps2, acc_coolness, pursuit_min_lookahead_m;
    lcp_real_t pred_w_now, pred_w_history, pred_w_anchor;
    /* The new follower's response model of the start check (plan/follower.c). */
    lcp_real_t follower_reaction_s, follower_response_brake_mps2, follower_response_margin_mps2;
    lcp_real_t follower_response_mandatory_mps2;
    lcp_real_t follower_model_accel_mps2, follower_model_decel_mps2, follower_model_min_gap_m;
    /** History samples a track's pace needs (the table above). */
    unsigned pace_min_samples;
    /** 1: benchmark baseline, no category gating and no cost-ordered early stop. */
    unsigned full_enumeration;
    /** 1: the pattern has the predicted columns (eq. 9); 0: history and now only (eq. 10). */
    unsigned pattern_future;
    /** Rules that do not bind (bits LCP_RULE_BIT of lcp_rules.h; only LCP_RULES_DISABLEABLE). */
    unsigned rules_disabled;
    /** Classifier weights W[behaviour][row][column] of eq. (10), y_b = sum W * P. */
    lcp_real_t weights[LCP_BEHAVIOURS][LCP_PATTERN_ROWS][LCP_PATTERN_COLS];
} lcp_config_t;

/**
 * @brief Fill cfg with the documented defaults (the table above; W from lib/src/decide/behaviour.c).
 * Cost: O(size of weights). Memory: none beyond *cfg.
 */
void lcp_config_default(lcp_config_t *cfg);

/** lcp_config_check()'s index when no field is bad. */
#define LCP_CONFIG_FIELD_NONE 0xFFFFu

/**
 * @brief Check every field against its range and the sampling grids against the
 *        compile-time capacities.
 * @param[out] bad_index if not NULL, set to the index of the first bad field (the
 *        real-valued fields in the order of lib/src/config.c's table, then lon_dv_count,
 *        pace_min_samples, full_enumeration, pattern_future, rules_disabled, weights;
 *        lcp_config_field_name() names it), LCP_CONFIG_FIELD_NONE if none is bad.
 * @return LCP_OK, LCP_ERR_NULL or LCP_ERR_CONFIG.
 * Cost: O(size of weights). Memory: none.
 */
lcp_err_t lcp_config_check(const lcp_config_t *cfg, unsigned *bad_index);

/**
 * @brief The name of field `index` of lcp_config_check() (a static string, the field's
 *        name in lcp_config_t and the config file), NULL for an index out of range. An
 *        embedded build (CMake LCP_EMBEDDED=ON, the Cortex-M4F presets) carries no names
 *        and returns NULL for every index; a host build of the same version names it.
 * Cost: O(1). Memory: none.
 */
const char *lcp_config_field_name(unsigned index);

/**
 * @brief lcp_config_check() reporting the bad field by name.
 * @param[out] bad_field if not NULL (and cfg not NULL), set to lcp_config_field_name() of
 *        the first bad field (NULL when all are good, and in an embedded build).
 * @return LCP_OK, LCP_ERR_NULL or LCP_ERR_CONFIG.
 * Cost: O(size of weights). Memory: none.
 */
lcp_err_t lcp_config_validate(const lcp_config_t *cfg, const char **bad_field);

/**
 * @brief The default classifier in factored form: W[b][r][c] = rows[r][b] * cols[c]
 *        (rows: per-feature weights for LC, WAIT, ACC, DEC; cols: the column kernel,
 *        a ramp over the history towards "now" summing to 1/2 and 1/6 per future column).
 * Cost: O(ROWS * BEHAVIOURS + COLS). Memory: none.
 */
void lcp_config_weight_factors_default(lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], lcp_real_t cols[LCP_PATTERN_COLS]);

/**
 * @brief Set cfg->weights from factors: W[b][r][c] = rows[r][b] * cols[c]. Values are not
 *        checked here (lcp_config_validate() does). Cost: O(size of weights). Memory: none.
 */
void lcp_config_set_weight_factors(lcp_config_t *cfg, const lcp_real_t rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS],
                                   const lcp_real_t cols[LCP_PATTERN_COLS]);

/** @brief Static name of pattern row r ("bias", "tgt_side.speed", "host_speed", ... as in
 *  lcp_types.h, LCP_PR_*), "?" out of range and in an embedded build. Cost O(1). */
const char *lcp_pattern_row_name(unsigned r);

/** Sampled segment-1 operation times for cfg (floor((max-min)/step)+1). */
unsigned lcp_config_lon_t_count(const lcp_config_t *cfg);
/** Sampled segment-2 durations for cfg. */
unsigned lcp_config_lat_t_count(const lcp_config_t *cfg);

#ifdef __cplusplus
}
#endif
#endif /* LCP_CONFIG_H */
