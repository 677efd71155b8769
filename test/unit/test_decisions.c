/* SPDX-License-Identifier: Apache-2.0 */
/* Decisions that hold up in traffic: the lane-end stop, the urgency of a mandatory
 * change, the stable behaviour choice, start implies continue, and the paper's Fig. 7
 * case B (decelerate to let the target-lane vehicle pass). Values are computed here
 * independently: the IDM stopping point, the urgency formula, the table re-derived from
 * the written rules. */
#include "test_util.h"

#include <stdlib.h>

#include "decide/grid.h"
#include "planner_state.h"
#include "pred_helper.h"
#include "util.h"
#include "scenario_run.h"

/* The default configuration (the thresholds the scenes below are built around). */
static const lcp_config_t *dflt(void)
{
    static lcp_config_t c;
    static int init;
    if (!init) {
        lcp_config_default(&c);
        init = 1;
    }
    return &c;
}

static lcp_planner_t P;

static lcp_config_t cfg_with(double v_set)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = v_set;
    return cfg;
}

/* ---- the own lane ends ------------------------------------------------------------ */

typedef struct {
    double end_m;
    double max_front_m;   /* furthest front bumper seen */
    unsigned cancels_seen;
    unsigned behaviour_ticks;
} lane_end_ctx_t;

static void lane_end_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    lane_end_ctx_t *c = (lane_end_ctx_t *)ctx;
    double front = w->s + 0.5 * 4.7;
    if (front > c->max_front_m) c->max_front_m = front;
    if (o->segment == LCP_SEG_CANCELLED) c->cancels_seen++;
    if (o->segment == LCP_SEG_BEHAVIOUR) c->behaviour_ticks++;
    w->request.dist_to_end_m = c->end_m - w->s > 0.0 ? c->end_m - w->s : 0.0;
}

/* A standing queue of trucks (14 m, 2 m apart) beside the host from 20 m behind it to
 * past the lane end: LCP_MAX_OBJECTS of them at most (8 in the objects8 build). */
static void add_truck_queue(sim_t *w, int lane)
{
    int n = LCP_MAX_OBJECTS < 8 ? LCP_MAX_OBJECTS : 8;
    for (int i = 0; i < n; ++i) {
        sim_obj_t *o = sim_add(w, (uint16_t)(i + 1), lane, -20.0 + 16.0 * i, 0.0);
        o->length = 14.0;
    }
}

/* The host's lane ends at 100 m; the lane beside it is a standing queue with no gap.
 * The host must stop before the end, lane_end_margin_m plus IDM's jam distance s0
 * (= d_min / 2) short of it, within the output envelope, without giving up the request. */
static void test_lane_end_stops_before_the_end(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(15.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 15.0, 0, 2);
    add_truck_queue(&w, 1);
    lane_end_ctx_t c = {100.0, 0.0, 0, 0};
    w.request = (lcp_request_t){LCP_SIDE_LEFT, 1, c.end_m, 0.0, 1, 1};
    run_result_t r;
    run_scenario(&P, &w, 60.0, lane_end_hook, &c, &r);
    double expect_front = c.end_m - cfg.lane_end_margin_m - 0.5 * cfg.d_min_m;
    print_message("lane end: front bumper at most %.2f m, final %.2f m (expected %.2f), v %.3f\n", c.max_front_m,
                  w.s + 0.5 * 4.7, expect_front, w.v);
    assert_true(c.max_front_m <= c.end_m - cfg.lane_end_margin_m + 0.5);
    assert_true(fabs(c.max_front_m - expect_front) < 1.0);
    assert_true(w.v < 0.2);
    assert_int_equal(sim_lane(&w), 0);
    assert_false(w.collided);
    assert_true(r.max_abs_accel <= cfg.decel_max_mps2 + 1e-9);
    assert_int_equal(c.cancels_seen, 0u); /* mandatory: still looking for a gap */
    assert_true(c.behaviour_ticks > 2000u);
}

/* The scene above until the host has stopped before the end; then the queue beside
 * drives off (it is moved out of range: an empty lane). The change starts from a
 * standstill and must be able to finish: in the lateral motion the stop law lets the
 * host creep on towards the end itself (to IDM's jam distance d_min / 2 before it) until
 * its centre has left the ending lane, where before it held the host at its segment-1
 * stop point, so a change started standing never moved (SUMO's on-ramp, seed 10 at 2000
 * veh/h/lane: 10 s standing in segment 2). Checked: the host ends in the lane beside, its
 * front never past end - d_min / 2, within the envelope, no contact. */
typedef struct {
    lane_end_ctx_t e;
    double t_stopped, t_motion;
    double max_front_in_lane_m; /* furthest front bumper while the centre is in the ending lane */
} standstill_ctx_t;

static void standstill_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    standstill_ctx_t *c = ctx;
    lane_end_hook(w, o, &c->e);
    if (c->t_stopped < 0.0 && w->v < 1e-3 && w->t > 5.0) {
        c->t_stopped = w->t;
        for (int i = 0; i < w->n; ++i) {
            w->obj[i].s += 1000.0; /* the queue has gone */
        }
    }
    if (o->segment == LCP_SEG_MOTION && c->t_motion < 0.0) {
        c->t_motion = w->t;
    }
    if (w->d < 0.5 * w->lane_width) {
        c->max_front_in_lane_m = fmax(c->max_front_in_lane_m, w->s + 0.5 * 4.7);
    }
    if (o->segment == LCP_SEG_COMPLETE) {
        w->request = (lcp_request_t){LCP_SIDE_NONE, 0, 0.0, 0.0, 0, 0}; /* on the through lane now */
    }
}

static void test_lane_end_change_from_a_standstill(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(15.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 15.0, 0, 2);
    add_truck_queue(&w, 1);
    standstill_ctx_t c = {{100.0, 0.0, 0, 0}, -1.0, -1.0, 0.0};
    w.request = (lcp_request_t){LCP_SIDE_LEFT, 1, c.e.end_m, 0.0, 1, 1};
    run_result_t r;
    run_scenario(&P, &w, 60.0, standstill_hook, &c, &r);
    print_message("standstill start: stopped at %.2f s, motion at %.2f s, complete at %.2f s, front at most %.2f m in "
                  "the ending lane (end %.0f), lane %d, %.1f m/s at the end\n",
                  c.t_stopped, c.t_motion, r.t_complete, c.max_front_in_lane_m, c.e.end_m, sim_lane(&w), w.v);
    assert_true(c.t_stopped > 0.0);
    assert_true(c.t_motion > c.t_stopped);
    assert_true(r.t_complete > c.t_motion);
    assert_int_equal(sim_lane(&w), 1);
    assert_true(c.max_front_in_lane_m <= c.e.end_m - 0.5 * cfg.d_min_m + 0.5);
    assert_true(w.v > 10.0); /* on its way in the lane beside */
    assert_true(r.max_abs_accel <= cfg.decel_max_mps2 + 1e-9);
    assert_false(w.collided);
}

/* A lateral motion whose time runs out with the host's centre still in its own lane
 * (held there: the hook puts it back on the lane centre every tick, as a stuck steering
 * would) is no completed change: it ends cancelled (ABORT_DONE, the host is in the
 * origin lane) and the request, still held, is tried again - it reported COMPLETE before
 * (a host standing at a lane end, SUMO's on-ramp). */
typedef struct {
    unsigned complete, abort_done, motions_started;
} stuck_ctx_t;

static void stuck_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    stuck_ctx_t *c = ctx;
    w->d = w->lane_width; /* the centre of lane 1 */
    w->psi = 0.0;
    w->kappa = 0.0;
    c->complete += o->segment == LCP_SEG_COMPLETE;
    c->abort_done += o->reason == LCP_REASON_ABORT_DONE;
    c->motions_started += o->reason == LCP_REASON_MOTION_STARTED;
}

static void test_motion_that_never_moves_is_no_change(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    w.request.direction = LCP_SIDE_RIGHT;
    stuck_ctx_t c = {0, 0, 0};
    run_result_t r;
    run_scenario(&P, &w, 30.0, stuck_hook, &c, &r);
    print_message("stuck steering: %u motions started, %u ended cancelled, %u complete\n", c.motions_started,
                  c.abort_done, c.complete);
    assert_int_equal(c.complete, 0u);
    assert_true(c.abort_done >= 1u);
    assert_true(c.motions_started >= 2u); /* tried again */
}

/* Without lane_ends (an exit), nothing stops the host: it passes the point. */
static void test_exit_does_not_stop(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(15.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 15.0, 1, 2);
    add_truck_queue(&w, 0);
    lane_end_ctx_t c = {100.0, 0.0, 0, 0};
    w.request = (lcp_request_t){LCP_SIDE_RIGHT, 1, c.end_m, 0.0, 1, 0};
    run_result_t r;
    run_scenario(&P, &w, 20.0, lane_end_hook, &c, &r);
    assert_true(c.max_front_m > c.end_m);
}

/* Waiting for a gap of a mandatory change (an exit 2 km on) beside a dense target lane
 * that is 7 m/s slower (a platoon 9 m apart: no room for the 4.7 m host at all, so no
 * place in a gap to move to either; the host drifts ~27 m back along it): the host
 * slows to that lane's flow - cfg.flow_match_gain_per_s on the speed
 * difference, at most cfg.flow_match_accel_mps2 - so gaps stop passing by at 7 m/s. Closed
 * form of v' = max(-1, 0.5 (23 - v)) from 30 m/s: -1 m/s^2 down to 25 m/s (5 s), then
 * 23 + 2 e^{-t/2}: 23.08 m/s at 11.5 s after the request. A discretionary request keeps
 * the paper's wait (keep speed). */
static double flow_case(int mandatory, double *max_decel)
{
    lcp_config_t cfg = cfg_with(30.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 30.0, 1, 2);
    int n = LCP_MAX_OBJECTS < 8 ? LCP_MAX_OBJECTS : 8;
    for (int i = 0; i < n; ++i) {
        (void)sim_add(&w, (uint16_t)(i + 1), 0, -12.0 + 9.0 * i, 23.0);
    }
    w.request = (lcp_request_t){LCP_SIDE_RIGHT, (uint8_t)mandatory, 2000.0, 0.0, (uint8_t)mandatory, 0};
    run_result_t r;
    run_scenario(&P, &w, 11.5, NULL, NULL, &r);
    *max_decel = r.max_abs_accel;
    assert_false(w.collided);
    if (mandatory) {
        assert_int_equal(r.segments_seen[LCP_SEG_MOTION], 0); /* no gap was taken */
    } else {
        assert_int_equal(r.segments_seen[LCP_SEG_BEHAVIOUR] > 0, 1);
    }
    return w.v;
}

static void test_mandatory_wait_slows_to_the_target_flow(void **state)
{
    (void)state;
    double dec = 0.0;
    double v = flow_case(1, &dec);
    print_message("mandatory: %.2f m/s after 11.5 s (closed form 23.08), peak |a| %.2f\n", v, dec);
    assert_true(fabs(v - 23.08) < 0.3); /* the actuator lag and the jerk ramp shift it a little */
    assert_true(dec <= dflt()->flow_match_accel_mps2 + 0.05);
    v = flow_case(0, &dec);
    assert_true(v > 29.0); /* discretionary: keeps its speed (it passes the platoon and changes behind it) */
}

/* A mandatory accelerate toward a gap whose leader is slower than the host (SUMO, exit
 * seed 125 at 1500 veh/h/lane, 5 s after the request): host 31.8 m/s in the middle lane
 * having just passed a right-lane car (6 m behind, 28.6 m/s), the right lane at 25 m/s
 * ahead (47 m, 107 m). The accelerate stayed in effect for 14 s (the change rejected for
 * the follower's braking) and held the host at 33 m/s past every gap of a lane 8 m/s
 * slower: the exit was missed. Now the gap's leader caps it as if the host were in the
 * target lane (the following law at leader_time_gap_s), braking at most
 * cfg.flow_match_accel_mps2: the host slows (it kept 33.9 m/s before), no harder than
 * 1 m/s^2, so no slower than 31.8 - 4 = 27.8 m/s at 4 s. A discretionary accelerate is
 * the paper's and is not held to the slower lane. */
typedef struct {
    unsigned acc_ticks;    /* segment-1 ticks with the accelerate in effect */
    double min_accel;      /* hardest braking commanded in segment 1 */
} flow_acc_ctx_t;

static void flow_acc_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    (void)w;
    flow_acc_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_BEHAVIOUR) {
        if (o->behaviour == LCP_BEH_ACCELERATE) c->acc_ticks++;
        if (o->accel_mps2 < c->min_accel) c->min_accel = o->accel_mps2;
    }
}

static double flow_acc_case(int mandatory, flow_acc_ctx_t *c)
{
    lcp_config_t cfg = cfg_with(33.33);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 31.8, 1, 3);
    (void)sim_add(&w, 1, 0, -6.0, 28.6);
    (void)sim_add(&w, 2, 0, 47.0, 25.0);
    (void)sim_add(&w, 3, 0, 107.0, 25.0);
    w.request = (lcp_request_t){LCP_SIDE_RIGHT, (uint8_t)mandatory, 645.0, 0.0, (uint8_t)mandatory, 0};
    memset(c, 0, sizeof *c);
    run_result_t r;
    run_scenario(&P, &w, 4.0, flow_acc_hook, c, &r);
    assert_false(w.collided);
    assert_int_equal(r.segments_seen[LCP_SEG_MOTION], 0); /* no change started: the accelerate is judged alone */
    return w.v;
}

static void test_mandatory_accelerate_follows_its_gaps_leader(void **state)
{
    (void)state;
    flow_acc_ctx_t c;
    double v = flow_acc_case(1, &c);
    print_message("mandatory: %.2f m/s after 4 s (33.9 without the cap), %u accelerate ticks, hardest %.2f m/s^2\n", v,
                  c.acc_ticks, c.min_accel);
    assert_true(c.acc_ticks >= 190u); /* the accelerate is the behaviour in effect throughout */
    assert_true(v < 31.0);
    assert_true(v >= 31.8 - 4.0 * dflt()->flow_match_accel_mps2 - 0.05);
    assert_true(c.min_accel >= -dflt()->flow_match_accel_mps2 - 1e-9);
    v = flow_acc_case(0, &c);
    print_message("discretionary: %.2f m/s after 4 s\n", v);
    assert_true(v > 33.0); /* discretionary: the paper's accelerate toward its gap */
}

/* Waiting beside a gap that moves with the host (all at 25 m/s): the follower 5.4 m
 * behind the host's rear (0.21 s: the start check rejects it), the leader 35.4 m ahead
 * of its front. The room (40.7 m) holds the 0.6 s the follower needs at the crossing
 * and the ~0.7 s behind the leader only if the host moves ~13 m forward in it (to
 * follower : leader = 0.6 : 0.7 of the room); the paper's wait (keep speed) would keep it
 * where it is until the request times out. The host moves to its place, at most
 * cfg.gap_pos_accel_mps2 either way, and changes into the gap. */
typedef struct {
    double t_start, follower_gap_at_start_m, max_abs_accel_seg1;
    double t_cross, follower_gap_s_at_cross; /* the host's centre over the line to lane 0 */
} gap_pos_ctx_t;

static void gap_pos_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    gap_pos_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_BEHAVIOUR && fabs(o->accel_mps2) > c->max_abs_accel_seg1) {
        c->max_abs_accel_seg1 = fabs(o->accel_mps2);

    }
    if (o->reason == LCP_REASON_MOTION_STARTED && c->t_start < 0.0) {
        c->t_start = w->t;
        c->follower_gap_at_start_m = w->s - w->obj[0].s - 0.5 * (4.7 + w->obj[0].length);
        w->obj[0].idm = 1; /* from now on the follower reacts (to the host once it is ahead in its lane) */
        w->obj[0].v_desired = 25.0;
    }
    if (c->t_start >= 0.0 && c->t_cross <= 0.0 && w->d < 0.5 * w->lane_width) {
        c->t_cross = w->t;
        c->follower_gap_s_at_cross = (w->s - w->obj[0].s - 0.5 * (4.7 + w->obj[0].length)) / w->obj[0].v;
    }
    if (o->segment == LCP_SEG_COMPLETE) w->request.direction = LCP_SIDE_NONE;
}

static void test_wait_moves_to_its_place_in_the_gap(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    (void)sim_add(&w, 1, 0, -10.0, 25.0);
    (void)sim_add(&w, 2, 0, 52.0, 25.0);
    w.request.direction = LCP_SIDE_RIGHT;
    gap_pos_ctx_t c = {-1.0, 0.0, 0.0, 0.0, 0.0};
    run_result_t r;
    run_scenario(&P, &w, 25.0, gap_pos_hook, &c, &r);
    print_message("gap place: change started at %.2f s with the follower %.1f m behind, segment 1 |a| <= %.2f\n",
                  c.t_start, c.follower_gap_at_start_m, c.max_abs_accel_seg1);
    assert_true(c.t_start > 0.0 && c.t_start < 15.0);
    /* it moved forward in the gap (from 5.4 m; the 0.6 s = 15 m are judged at the crossing,
     * which comes ~2 s later while the host is still ~1 m/s faster) */
    assert_true(c.follower_gap_at_start_m > 12.0);
    /* gently: the placement at most gap_pos_accel_mps2, the lane law back to v_set once the
     * host is in its place at most 1 m/s^2 */
    assert_true(c.max_abs_accel_seg1 <= 1.0);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_true(w.obj[0].s < w.s && w.obj[1].s > w.s); /* in the gap */
    assert_false(w.collided);
}

/* Classifier weights that rank lane change > wait > decelerate > accelerate whatever the
 * scene (bias only), so a rule of segment 1 is seen apart from the hand-set weights. */
static void rank_by_bias(lcp_config_t *cfg)
{
    static const double bias[LCP_BEHAVIOURS] = {2.0, 1.0, 0.0, 0.5}; /* LC, WAIT, ACC, DEC */
    memset(cfg->weights, 0, sizeof cfg->weights);
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned col = 0; col < LCP_PATTERN_COLS; ++col) {
            cfg->weights[b][LCP_PR_BIAS][col] = (lcp_real_t)bias[b];
        }
    }
}

/* The planner with the wait alone in segment 1 (bias-only classifier, no patience) and a
 * host at v_host_mps in the middle of three lanes asking to change right; the new
 * follower's braking bound follower_brake_max_mps2 (< 0: the default). */
static void init_wait_alone_fb(double v_set_mps, double v_host_mps, double follower_brake_max_mps2, sim_t *w)
{
    lcp_config_t cfg = cfg_with(v_set_mps);
    if (follower_brake_max_mps2 >= 0.0) {
        cfg.follower_brake_max_mps2 = follower_brake_max_mps2;
    }
    cfg.wait_patience_s = 0.0;
    rank_by_bias(&cfg);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_init(w, v_host_mps, 1, 3);
    w->request.direction = LCP_SIDE_RIGHT;
}

static void init_wait_alone(double v_set_mps, double v_host_mps, sim_t *w)
{
    init_wait_alone_fb(v_set_mps, v_host_mps, -1.0, w);
}

/* A wide gap beside, with a car 3 m behind the host's rear at the host's 25 m/s and no
 * target-lane leader in range; the own-lane leader 45 m ahead (bumper to bumper, 1.8 s)
 * at 25 m/s. The host waits (bias-only classifier, no patience: only the wait's own
 * positioning can help). It moves forward to the follower's share - its 0.6 s at the
 * crossing plus d_min, 21 m, not the middle of an endless gap - closing on its own leader
 * to no less than the change's leader time gap (the cruise gap of 1.5 s would hold it
 * where it is), and changes in front of the car. A mandatory change in the same scene
 * does not chase the car (it drops back behind one that keeps pace: see
 * gap_position_accel). */
static void wide_gap_case(int mandatory, gap_pos_ctx_t *c, sim_t *w, run_result_t *r)
{
    init_wait_alone(25.0, 25.0, w);
    (void)sim_add(w, 1, 0, -(3.0 + 4.7), 25.0); /* obj[0]: the follower; equal lengths 4.7 m */
    (void)sim_add(w, 2, 1, 55.0 + 4.7, 25.0);
    if (mandatory) {
        w->request.mandatory = 1;
        w->request.has_end = 1;
        w->request.dist_to_end_m = 3000.0; /* an exit far ahead */
    }
    *c = (gap_pos_ctx_t){-1.0, 0.0, 0.0, 0.0, 0.0};
    run_scenario(&P, w, mandatory ? 10.0 : 24.0, gap_pos_hook, c, r);
}

static void test_wait_moves_forward_in_a_wide_gap(void **state)
{
    (void)state;
    gap_pos_ctx_t c;
    sim_t w;
    run_result_t r;
    wide_gap_case(0, &c, &w, &r);
    print_message("wide gap: change started at %.2f s with the follower %.1f m behind, %.2f s at the crossing, "
                  "segment 1 |a| <= %.2f\n",
                  c.t_start, c.follower_gap_at_start_m, c.follower_gap_s_at_cross, c.max_abs_accel_seg1);
    assert_true(c.t_start > 0.0 && c.t_start < 20.0);
    /* It started on its way to about 0.6 s * 25 m/s + 6 m = 21 m (the start check takes
     * the gap once it is >= 0.6 s at the crossing, with the host still faster): not at
     * the 3 m it had, not past its place. */
    assert_true(c.follower_gap_at_start_m > 6.0 && c.follower_gap_at_start_m < 21.0);
    assert_true(c.follower_gap_s_at_cross >= 0.6 - 0.05);
    /* gently: the placement at most gap_pos_accel_mps2, the lane law back to v_set once the
     * host is in its place at most 1 m/s^2 */
    assert_true(c.max_abs_accel_seg1 <= 1.0);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_true(w.obj[0].s < w.s); /* ahead of the car */
    assert_false(w.collided);
    wide_gap_case(1, &c, &w, &r);
    print_message("wide gap, mandatory: start %.2f s, segment 1 |a| <= %.2f, host %.2f m/s after 10 s\n", c.t_start,
                  c.max_abs_accel_seg1, w.v);
    assert_true(c.t_start < 0.0);      /* no place taken in front of the car */
    assert_true(w.v <= 25.0 + 0.05);   /* and no chase */
}

/* A wide gap whose leader is beside the host: the target-lane car 2 m ahead (centre to
 * centre) at 26 m/s, the next one behind 70 m back at 24 m/s, the host at 25 m/s wanting
 * 30 (no own-lane leader). The place is anywhere between the follower's and the leader's
 * share; the host is short of the leader's, so it drops back behind that car (relative to
 * it, at most 0.5 m/s^2) instead of following its cruise law alongside it, and changes
 * behind it (bias-only classifier, no patience: the wait alone): start at 4.5 s. With
 * only the follower's share placed, the host changed at 8.1 s ahead of that car,
 * checked. */
static void test_wait_drops_behind_the_leader_of_a_wide_gap(void **state)
{
    (void)state;
    sim_t w;
    init_wait_alone(30.0, 25.0, &w);
    (void)sim_add(&w, 1, 0, -70.0, 24.0); /* obj[0]: the follower */
    (void)sim_add(&w, 2, 0, 2.0, 26.0);   /* obj[1]: the leader, beside */
    gap_pos_ctx_t c = {-1.0, 0.0, 0.0, 0.0, 0.0};
    run_result_t r;
    run_scenario(&P, &w, 20.0, gap_pos_hook, &c, &r);
    print_message("leader beside: change started at %.2f s, completed at %.2f s, segment 1 |a| <= %.2f\n", c.t_start,
                  r.t_complete, c.max_abs_accel_seg1);
    assert_true(c.t_start > 0.0);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_true(w.obj[1].s > w.s && w.obj[0].s < w.s); /* in the gap, behind the car that was beside */
    assert_false(w.collided);
}

/* The place in front of the car beside is out of reach: the host (26.8 m/s) is held by
 * its own leader 25 m ahead (bumper to bumper, 0.93 s) at 26.8 m/s, the target-lane car
 * is 1 m behind the host's rear at 27.8 m/s, the next one 70 m ahead at 27.8 m/s. To
 * take the gap in front of the car the host would have to close on its leader to less
 * than leader_time_gap_s; it does not try, keeps its lane's law, lets the faster car
 * pass and changes behind it (bias-only classifier, no patience: the wait alone). */
typedef struct {
    gap_pos_ctx_t g;
    double max_own_time_gap_s; /* to the own-lane leader (obj[2]) in segment 1 */
} reach_ctx_t;

static void reach_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    reach_ctx_t *c = ctx;
    gap_pos_hook(w, o, &c->g);
    if (o->segment == LCP_SEG_BEHAVIOUR) {
        double tg = (w->obj[2].s - w->s - 4.7) / w->v;
        c->max_own_time_gap_s = fmax(c->max_own_time_gap_s, tg);
    }
}

static void test_wait_lets_the_car_pass_when_its_place_is_out_of_reach(void **state)
{
    (void)state;
    sim_t w;
    init_wait_alone(30.0, 26.8, &w);
    (void)sim_add(&w, 1, 0, -(1.0 + 4.7), 27.8);
    (void)sim_add(&w, 2, 0, 70.0, 27.8);
    (void)sim_add(&w, 3, 1, 25.0 + 4.7, 26.8);
    reach_ctx_t c = {{-1.0, 0.0, 0.0, 0.0, 0.0}, 0.0};
    run_result_t r;
    run_scenario(&P, &w, 30.0, reach_hook, &c, &r);
    print_message("out of reach: change started at %.2f s, completed at %.2f s; own leader up to %.2f s in segment 1\n",
                  c.g.t_start, r.t_complete, c.max_own_time_gap_s);
    /* It kept its lane's law and fell back to the cruise gap (1.5 s: up to 1.55 s), so the
     * car passed and the change started at 7.2 s; pursuing the place it kept closer
     * (up to 1.22 s) and started at 8.5 s, checked with the rule disabled. */
    assert_true(c.max_own_time_gap_s > 1.4);
    assert_true(c.g.t_start > 0.0 && c.g.t_start < 8.0);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_true(w.obj[0].s > w.s); /* behind the car that passed */
    assert_false(w.collided);
}

/* A wait that leads nowhere: the target-lane car 14 m behind (centre) keeps the host's
 * 25 m/s, as does the one 20 m ahead, so the gap beside never grows (9.3 m behind + 15.3 m
 * ahead = 24.6 m, less than the 0.6 s + 0.7 s = 32.5 m both time gaps need, so no place in
 * it either); an own-lane leader 80 m ahead at 25 m/s. The classifier is set to rank lane
 * change > wait > decelerate > accelerate whatever the scene (bias weights only), so the
 * rule is seen apart from the hand-set weights. With wait_patience_s = 0 (the classifier
 * alone) the host waits until the test ends (24 s); with the default 3 s the wait gives
 * way to decelerate - not before 3 s - which drops back behind the car and changes there. */
typedef struct {
    double t_seg1, t_first_move, t_motion;
    lcp_behaviour_t first_move;
    double wait_score_minus_move;
} patience_ctx_t;

static void patience_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    patience_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_BEHAVIOUR && c->t_seg1 < 0.0) {
        c->t_seg1 = w->t;
    }
    if (o->segment == LCP_SEG_BEHAVIOUR && c->t_first_move < 0.0 &&
        (o->behaviour == LCP_BEH_ACCELERATE || o->behaviour == LCP_BEH_DECELERATE)) {
        c->t_first_move = w->t;
        c->first_move = o->behaviour;
        c->wait_score_minus_move = o->scores[LCP_BEH_WAIT] - o->scores[o->behaviour];
    }
    if (o->segment == LCP_SEG_MOTION && c->t_motion < 0.0) {
        c->t_motion = w->t;
    }
    if (o->segment == LCP_SEG_COMPLETE) w->request.direction = LCP_SIDE_NONE;
}

static void patience_case(double patience_s, patience_ctx_t *c, sim_t *w, run_result_t *r)
{
    lcp_config_t cfg = cfg_with(25.0);
    cfg.wait_patience_s = patience_s;
    rank_by_bias(&cfg);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_init(w, 25.0, 1, 3);
    (void)sim_add(w, 1, 0, -14.0, 25.0);
    (void)sim_add(w, 2, 0, 20.0, 25.0);
    (void)sim_add(w, 3, 1, 80.0, 25.0);
    w->request.direction = LCP_SIDE_RIGHT;
    *c = (patience_ctx_t){-1.0, -1.0, -1.0, LCP_BEH_NONE, 0.0};
    run_scenario(&P, w, 24.0, patience_hook, c, r);
}

static void test_wait_gives_way_after_its_patience(void **state)
{
    (void)state;
    patience_ctx_t c;
    sim_t w;
    run_result_t r;
    patience_case(0.0, &c, &w, &r);
    assert_true(c.t_seg1 >= 0.0);
    assert_true(c.t_first_move < 0.0); /* the classifier alone: wait throughout */
    assert_true(c.t_motion < 0.0);
    assert_int_equal(sim_lane(&w), 1);
    patience_case(3.0, &c, &w, &r);
    print_message("patience: segment 1 at %.2f s, %s at %.2f s (wait scored %.2f above it), motion at %.2f s, peak |a| %.2f\n",
                  c.t_seg1, c.first_move == LCP_BEH_DECELERATE ? "decelerate" : "accelerate", c.t_first_move,
                  c.wait_score_minus_move, c.t_motion, r.max_abs_accel);
    assert_int_equal(c.first_move, LCP_BEH_DECELERATE);
    assert_true(c.wait_score_minus_move > 0.0);             /* not the classifier's choice */
    assert_true(c.t_first_move - c.t_seg1 >= 3.0 - 1e-9);    /* not before the patience is over */
    assert_true(c.t_motion > c.t_first_move);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_true(w.obj[0].s > w.s); /* behind the car that kept pace */
    assert_false(w.collided);
}

/* The target lane speeds up while the host changes into it: its leader, 35 m ahead at the
 * host's 25 m/s when the change starts, accelerates at 1.5 m/s^2 to 29 m/s, and the new
 * follower 35 m behind (IDM, desired 30 m/s) follows it. The start fixed the plan's end
 * speed to the flow as it was (25 m/s); in motion the speed profile is planned again as
 * the flow moves away from it (more than 1 m/s), so the host enters at the lane's speed
 * instead of holding the old one while the follower closes in (an abort in SUMO's
 * highway traffic, 1000 veh/h/lane). Checked independently: the host's speed when the
 * change completes against the leader's, the envelope, no abort. */
typedef struct {
    double v_complete, v_leader_complete, v_at_start;
    int started;
} refresh_ctx_t;

static void refresh_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    refresh_ctx_t *c = ctx;
    sim_obj_t *lead = &w->obj[0];
    if (o->reason == LCP_REASON_MOTION_STARTED && !c->started) {
        c->started = 1;
        c->v_at_start = w->v;
    }
    lead->a = c->started && lead->v < 29.0 ? 1.5 : 0.0;
    if (o->segment == LCP_SEG_COMPLETE && c->v_complete <= 0.0) {
        c->v_complete = w->v;
        c->v_leader_complete = lead->v;
        w->request.direction = LCP_SIDE_NONE;
    }
}

static void test_change_adapts_its_speed_to_the_target_lane(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(30.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    (void)sim_add(&w, 1, 0, 35.0, 25.0);                 /* obj[0]: the new leader */
    sim_obj_t *fol = sim_add(&w, 2, 0, -45.0, 25.0);     /* the new follower */
    fol->idm = 1;
    fol->v_desired = 30.0;
    (void)sim_add(&w, 3, 1, 60.0, 25.0);                 /* holds the host at 25 m/s before */
    w.request.direction = LCP_SIDE_RIGHT;
    refresh_ctx_t c = {0.0, 0.0, 0.0, 0};
    run_result_t r;
    run_scenario(&P, &w, 15.0, refresh_hook, &c, &r);
    const lcp_counters_t *k = lcp_planner_counters(&P);
    print_message("speed refresh: start at %.2f m/s, complete at %.2f m/s with the leader at %.2f m/s, %u aborts, "
                  "peak |a| %.2f\n",
                  c.v_at_start, c.v_complete, c.v_leader_complete, k->aborts, r.max_abs_accel);
    assert_true(c.started);
    assert_true(fabs(c.v_at_start - 25.0) < 0.3);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(k->aborts, 0u);
    assert_int_equal(sim_lane(&w), 0);
    /* Moved with the lane: 27.1 m/s at the end of the lateral motion (the profile follows
     * the flow a step behind it, each step planned over the time left); the start's plan
     * alone ended at 25.0 m/s, checked with the refresh disabled. */
    assert_true(c.v_complete > c.v_at_start + 1.5);
    assert_true(r.max_abs_accel <= cfg.a_max_mps2 + 1e-6);
    assert_false(w.collided);
}

/* A planner state with only what the urgency needs: the configuration and a request in
 * *in (the caller sets in->request). One static state: the tests run one at a time. */
static lcp_state_t *request_state(const lcp_config_t *cfg, lcp_inputs_t *in)
{
    static lcp_state_t s;
    memset(&s, 0, sizeof s);
    s.cfg = *cfg;
    memset(in, 0, sizeof *in);
    s.world.in = in;
    s.world.request_ok = 1;
    return &s;
}

/* The urgency a mandatory change dist_m from its end has, written out: 1 - dist /
 * mandatory_urgent_m, 0 beyond it. */
static double urgency_at(const lcp_config_t *cfg, double dist_m)
{
    return dist_m >= cfg->mandatory_urgent_m ? 0.0 : 1.0 - dist_m / cfg->mandatory_urgent_m;
}

/* lcp_change_urgency = 1 - dist / mandatory_urgent_m, clamped, mandatory only. */
static void test_urgency_formula(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    lcp_inputs_t in;
    const lcp_state_t *s = request_state(&cfg, &in);
    const double dist[] = {0.0, 125.0, 250.0, 375.0, 500.0, 900.0};
    for (unsigned i = 0; i < sizeof dist / sizeof dist[0]; ++i) {
        in.request = (lcp_request_t){LCP_SIDE_LEFT, 1, dist[i], 0.0, 1, 1};
        assert_true(fabs(lcp_change_urgency(s) - urgency_at(&cfg, dist[i])) < 1e-12);
        in.request.mandatory = 0;
        assert_true(lcp_change_urgency(s) == 0.0);
    }
}

/* ---- stable behaviour choice ------------------------------------------------------- */

/* The Fig. 12b geometry with the target-lane cars at 26 m/s (the flip-flop case): the
 * segment-1 behaviour changes at most once in any 2 s (behaviour_dwell_s). */
static void test_behaviour_switches_at_most_once_per_dwell(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 0.0, 26.0);
    sim_add(&w, 2, 0, -25.0, 26.0);
    sim_add(&w, 3, 0, 25.0, 26.0);
    w.request.direction = LCP_SIDE_RIGHT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    double switches[256];
    unsigned ns = 0;
    lcp_behaviour_t prev = LCP_BEH_NONE;
    lcp_segment_t prev_seg = LCP_SEG_IDLE;
    for (unsigned i = 0; i < 1000u; ++i) {
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 1000000u + (uint64_t)i * 20000u, &in, &out);
        if (out.segment == LCP_SEG_BEHAVIOUR && prev_seg == LCP_SEG_BEHAVIOUR && out.behaviour != prev &&
            out.behaviour != LCP_BEH_LANE_CHANGE && prev != LCP_BEH_LANE_CHANGE && ns < 256u) {
            switches[ns++] = w.t;
        }
        prev = out.behaviour;
        prev_seg = out.segment;
        if (out.segment == LCP_SEG_COMPLETE) w.request.direction = LCP_SIDE_NONE;
        sim_step(&w, &out);
    }
    for (unsigned i = 1; i < ns; ++i) {
        assert_true(switches[i] - switches[i - 1] >= cfg.behaviour_dwell_s - 1e-9);
    }
    assert_false(w.collided);
}

/* A gap that flickers: the new follower's position alternates each tick between one
 * that passes the start check and one that does not (20 m / 12 m behind, same speed),
 * so a change-now is feasible for two ticks and then not. Counted as lcp sumo / lcp run
 * count (every change of the segment-1 behaviour except to lane_change), the behaviour
 * switches at most once per behaviour_dwell_s and never out of lane_change: confirming a
 * change-now keeps the behaviour in effect until the change starts (it used to report
 * lane_change and back on every flicker, ~20 switches a second). */
static unsigned flicker_switches(unsigned period, double *min_dt_s, unsigned *from_lc, int *started)
{
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_obj_t *f = sim_add(&w, 1, 0, -20.0, 25.0);
    w.request.direction = LCP_SIDE_RIGHT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    unsigned ns = 0;
    double last = -1e9;
    lcp_behaviour_t prev = LCP_BEH_NONE;
    lcp_segment_t prev_seg = LCP_SEG_IDLE;
    *started = 0;
    *from_lc = 0;
    *min_dt_s = 1e9;
    for (unsigned i = 0; i < 500u && !*started; ++i) {
        f->s = w.s + ((i % period) == period - 1u ? -12.0 : -20.0);
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 1000000u + (uint64_t)i * 20000u, &in, &out);
        if (out.segment == LCP_SEG_BEHAVIOUR && prev_seg == LCP_SEG_BEHAVIOUR && out.behaviour != prev &&
            out.behaviour != LCP_BEH_LANE_CHANGE) {
            ns++;
            *from_lc += prev == LCP_BEH_LANE_CHANGE;
            *min_dt_s = fmin(*min_dt_s, w.t - last);
            last = w.t;
        }
        *started = out.segment == LCP_SEG_MOTION;
        prev = out.behaviour;
        prev_seg = out.segment;
        sim_step(&w, &out);
    }
    return ns;
}

static void test_flickering_gap_is_no_behaviour_switch(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    int started = 0;
    unsigned from_lc = 0;
    double min_dt = 0.0;
    unsigned ns = flicker_switches(3u, &min_dt, &from_lc, &started);
    print_message("flickering gap: %u switches, closest %.2f s apart, %u out of lane_change\n", ns, min_dt, from_lc);
    assert_int_equal(from_lc, 0u);
    assert_true(min_dt >= cfg.behaviour_dwell_s - 1e-9);
    (void)flicker_switches(100000u, &min_dt, &from_lc, &started); /* steady at 20 m: the change starts */
    assert_true(started);
}

/* ---- start implies continue ------------------------------------------------------- */

/* Worlds where everybody keeps a constant speed and lane (nothing changes that the
 * prediction did not see): a change that starts is never aborted. 60 random worlds. */
static void test_start_implies_continue_in_a_steady_world(void **state)
{
    (void)state;
    srand(12345);
    unsigned starts = 0;
    for (unsigned k = 0; k < 60u; ++k) {
        lcp_config_t cfg = cfg_with(25.0);
        assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
        sim_t w;
        sim_init(&w, 25.0, 1, 3);
        int n = 3 + rand() % 6;
        for (int i = 0; i < n; ++i) {
            int lane = rand() % 3;
            double s = -80.0 + 160.0 * (double)rand() / RAND_MAX;
            double v = 20.0 + 10.0 * (double)rand() / RAND_MAX;
            if (lane == 1) {
                /* Non-reactive traffic in the host's own lane: nobody faster behind it (they
                 * would run into the host whatever it does), nobody slower ahead of it (the
                 * host would slow down and leave its plan): the world is steady. */
                if (fabs(s) < 15.0) s += s < 0 ? -15.0 : 15.0;
                v = s < 0 ? fmin(v, 25.0) : fmax(v, 25.0);
            }
            sim_add(&w, (uint16_t)(i + 1), lane, s, v);
        }
        w.request.direction = (k % 2u) ? LCP_SIDE_LEFT : LCP_SIDE_RIGHT;
        run_result_t r;
        run_scenario(&P, &w, 15.0, NULL, NULL, &r);
        if (r.t_motion >= 0.0) starts++;
        const lcp_counters_t *c = lcp_planner_counters(&P);
        if (c->aborts != 0u) {
            print_message("world %u: %u aborts after %u starts (gap_closed %u, no_safe %u, withdrawn %u, unsafe %u)\n", k,
                          c->aborts, c->lane_changes, r.reasons_seen[LCP_REASON_ABORT_GAP_CLOSED],
                          r.reasons_seen[LCP_REASON_NO_SAFE_OPTION], r.reasons_seen[LCP_REASON_CANCEL_WITHDRAWN],
                          r.reasons_seen[LCP_REASON_UNSAFE_CONFIRMING]);
            for (int i = 0; i < w.n; ++i) {
                print_message("  obj %d lane %d s %.1f v %.1f (host s %.1f v %.1f)\n", i, (int)lround(w.obj[i].d / 3.5),
                              w.obj[i].s, w.obj[i].v, w.s, w.v);
            }
        }
        assert_int_equal(c->aborts, 0u);
    }
    assert_true(starts >= 20u); /* the property was exercised */
}

/* The shared conflict check is monotone in what segment 1 adds: a longer horizon and a
 * larger margin never find fewer conflicts (so segment 1 rejects what segment 2 would). */
static void test_conflict_check_monotone(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    srand(777);
    unsigned conflicts = 0;
    for (unsigned k = 0; k < 300u; ++k) {
        sim_t w;
        sim_init(&w, 25.0, 1, 3);
        int n = 2 + rand() % 6;
        for (int i = 0; i < n; ++i) {
            sim_add(&w, (uint16_t)(i + 1), rand() % 3, -60.0 + 120.0 * (double)rand() / RAND_MAX,
                    18.0 + 14.0 * (double)rand() / RAND_MAX);
        }
        lcp_inputs_t in;
        lcp_outputs_t out;
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 1000000u + (uint64_t)k * 20000u, &in, &out);
        lcp_state_t *s = (lcp_state_t *)(void *)&P;
        lcp_host_traj_t h;
        memset(&h, 0, sizeof h);
        double T = 3.0 + 4.0 * (double)rand() / RAND_MAX;
        double side = (k % 2u) ? 3.5 : -3.5;
        assert_int_equal(lcp_quintic(0.0, 0.0, 0.0, side, 0.0, 0.0, T, &h.lat), LCP_OK);
        assert_int_equal(lcp_quartic_lon(25.0, 0.0, 25.0, 0.0, T, &h.lon), LCP_OK);
        h.lat_T_s = T;
        h.lon_T_s = T;
        int cont = lcp_lat_conflict(&s->cfg, &s->world.scene, s->world.preds, s->world.n, ~(uint64_t)0, &h, T, 0.0,
                                    T + dflt()->continue_look_s, dflt()->continue_ics_factor * s->cfg.ics_decel_mps2);
        int start = lcp_lat_conflict(&s->cfg, &s->world.scene, s->world.preds, s->world.n, ~(uint64_t)0, &h, T,
                                     s->cfg.start_margin_m, s->cfg.horizon_s, s->cfg.ics_decel_mps2);
        if (cont) {
            assert_true(start);
            conflicts++;
        }
    }
    assert_true(conflicts > 10u);
}

/* ---- Fig. 7 case B ---------------------------------------------------------------- */

/* The table re-derived from the rules written at the top of state_table.c. */
static uint8_t rules_allowed(uint8_t st, int passes)
{
    int F = (st >> 4) & 1, B = (st >> 3) & 1, f = (st >> 2) & 1, s = (st >> 1) & 1, b = st & 1;
    uint8_t a = LCP_BEH_BIT(LCP_BEH_WAIT);
    if (!s) a |= LCP_BEH_BIT(LCP_BEH_LANE_CHANGE);
    if (!F && !f) a |= LCP_BEH_BIT(LCP_BEH_ACCELERATE);
    if (!B && (!b || passes)) a |= LCP_BEH_BIT(LCP_BEH_DECELERATE);
    return a;
}

static lcp_category_t rules_category(uint8_t a)
{
    int lc = (a & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) != 0;
    int mv = (a & (LCP_BEH_BIT(LCP_BEH_ACCELERATE) | LCP_BEH_BIT(LCP_BEH_DECELERATE))) != 0;
    return lc ? (mv ? LCP_CAT_B : LCP_CAT_A) : (mv ? LCP_CAT_C : LCP_CAT_D);
}

static void test_case_b_table_rows(void **state)
{
    (void)state;
    for (uint8_t st = 0; st < 32u; ++st) {
        for (int passes = 0; passes < 2; ++passes) {
            uint8_t a = 0;
            lcp_category_t c = lcp_state_category_passing(st, passes, &a);
            assert_int_equal(a, rules_allowed(st, passes));
            assert_int_equal(c, rules_category(a));
        }
    }
    /* The paper's example: target back occupied (....b), all else free: decelerate joins. */
    uint8_t a = 0;
    assert_int_equal(lcp_state_category_passing(0x01u, 1, &a), LCP_CAT_B);
    assert_true(a & LCP_BEH_BIT(LCP_BEH_DECELERATE));
    assert_int_equal(lcp_state_category_passing(0x01u, 0, &a), LCP_CAT_B);
    assert_false(a & LCP_BEH_BIT(LCP_BEH_DECELERATE));
    /* ..f.b: A without, B with a passing back vehicle; .B..b: own back occupied, never. */
    assert_int_equal(lcp_state_category_passing(0x05u, 1, &a), LCP_CAT_B);
    assert_int_equal(lcp_state_category_passing(0x09u, 1, &a), LCP_CAT_B);
    assert_false(a & LCP_BEH_BIT(LCP_BEH_DECELERATE));
}

static void test_back_passes(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    /* Both in the left back cell (eq. 2 sizes it from each one's closing speed). */
    lcp_body_t b[2] = {{-15.0, 3.5, 5.0, 4.5, 1.8}, {-10.0, 3.5, 3.0, 4.5, 1.8}};
    assert_int_equal(lcp_grid_back_passes(&cfg, 3.5, b, 2, LCP_SIDE_LEFT, dflt()->pass_dv_mps), 1);
    assert_int_equal(lcp_grid_back_passes(&cfg, 3.5, b, 2, LCP_SIDE_RIGHT, dflt()->pass_dv_mps), 0); /* empty */
    b[1].vs_rel_mps = 0.5; /* one that does not pass */
    assert_int_equal(lcp_grid_back_passes(&cfg, 3.5, b, 2, LCP_SIDE_LEFT, dflt()->pass_dv_mps), 0);
}

/* Closed loop, Fig. 1 / Fig. 7 case B: a faster car closes in from behind in the
 * target lane; the planner may decelerate, lets it pass and enters behind it. */
static void test_case_b_lets_the_fast_car_pass(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 2, -12.0, 31.0);
    w.request.direction = LCP_SIDE_LEFT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    int dec_allowed = 0;
    int complete = 0;
    for (unsigned i = 0; i < 1200u && !complete; ++i) {
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 1000000u + (uint64_t)i * 20000u, &in, &out);
        if (out.segment == LCP_SEG_BEHAVIOUR && (out.grid8 & LCP_CELL_LB) && (out.allowed & LCP_BEH_BIT(LCP_BEH_DECELERATE))) {
            dec_allowed = 1;
        }
        complete = out.segment == LCP_SEG_COMPLETE;
        sim_step(&w, &out);
    }
    assert_true(dec_allowed);
    assert_true(complete);
    assert_int_equal(sim_lane(&w), 2);
    assert_true(w.obj[0].s > w.s); /* it passed; the host is behind it */
    assert_false(w.collided);
}

/* A change of 3.5 m in 4 s at a constant 25 m/s (the host of the crossing tests). */
static lcp_host_traj_t change_at_25(void)
{
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    assert_int_equal(lcp_quintic(0.0, 0.0, 0.0, 3.5, 0.0, 0.0, 4.0, &h.lat), LCP_OK);
    assert_int_equal(lcp_quartic_lon(25.0, 0.0, 25.0, 0.0, 4.0, &h.lon), LCP_OK);
    h.lat_T_s = h.lon_T_s = 4.0;
    return h;
}

/* When change_at_25() crosses a line 1.7 m over: the root of 3.5 (10 u^3 - 15 u^4 + 6 u^5)
 * = 1.7, u = t / 4, by bisection (just before T/2 = 2 s, where d = 1.75). */
static double crossing_of_1p7(void)
{
    double lo = 0.0, hi = 4.0;
    for (int it = 0; it < 60; ++it) {
        double t = 0.5 * (lo + hi), u = t / 4.0;
        if (3.5 * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u) < 1.7) {
            lo = t;
        } else {
            hi = t;
        }
    }
    return 0.5 * (lo + hi);
}

/* lcp_lat_follower_brake for change_at_25() and one target-lane follower f: a start
 * (min gap cfg->follower_min_gap_s, the host held to host_brake_mps2) or, committed = 1, a
 * committed change (min gap 0, no braking held). *fi: the follower's index at T. */
static double judge_follower(const lcp_config_t *cfg, const lcp_host_traj_t *h, lcp_prediction_t f, int committed,
                             double host_brake_mps2, int *fi)
{
    f.lane_rel = f.lane_rel_end = 1;
    lcp_fb_out_t fo = {-2, -2, LCP_VETO_NONE};
    double b = lcp_lat_follower_brake(cfg, h, 4.0, &f, 1, 1u, 1, 1.7, committed, committed ? 0.0 : cfg->follower_min_gap_s,
                                      committed ? 0.0 : host_brake_mps2, cfg->leader_brake_max_mps2, &fo);
    *fi = fo.follower;
    return b;
}

/* A start needs the new follower's time gap at the crossing: the host at 25 m/s crosses
 * a line 1.7 m over at t_c (just before 2 s); a follower at 20 m/s, constant speed, is then
 * gap = 25 t_c - (s0 + 20 t_c) - 4.6 m behind. It needs no braking (slower than the host), so
 * only the time gap decides: gap / 20 m/s against follower_min_gap_s (1.0 s here, so
 * that every follower is also at least d_min = 6 m behind at t = 0: 5 t_c ~ 9.9 m closer). */
static void test_follower_min_gap_at_the_crossing(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.follower_min_gap_s = 1.0;
    lcp_host_traj_t h = change_at_25();
    const double gaps[] = {16.0, 19.9, 20.1, 24.0}; /* time gaps 0.80, 0.995, 1.005, 1.20 s */
    const double t_c = crossing_of_1p7();
    assert_true(t_c > 1.96 && t_c < 2.0);
    for (unsigned k = 0; k < 4; ++k) {
        /* host 25 m/s, follower 20 m/s: bumper gap gaps[k] at t_c */
        lcp_prediction_t f = test_straight_prediction(25.0 * t_c - 20.0 * t_c - 4.6 - gaps[k], 3.5, 20.0, 0.0);
        int fi;
        double b = judge_follower(&cfg, &h, f, 0, 0.0, &fi);
        if (gaps[k] / 20.0 < cfg.follower_min_gap_s) {
            assert_true(b >= LCP_BRAKE_INFEASIBLE_MPS2);
        } else {
            assert_true(b < cfg.follower_brake_max_mps2);
            assert_int_equal(fi, 0);
        }
        /* a committed change (min gap 0) is judged by the braking alone */
        double b0 = judge_follower(&cfg, &h, f, 1, 0.0, &fi);
        assert_true(b0 < cfg.follower_brake_max_mps2);
    }
}

/* ... and the follower at d_min (6 m) already at the start: the same host (25 m/s, the line
 * crossed at t_c ~ 1.98 s) and a follower at 20 m/s, g0 = 5.9 / 6.1 m behind now. Both are
 * g0 + 5 t_c ~ 15.8 / 16.0 m = 0.79 / 0.80 s behind at the crossing (enough for 0.6 s) and
 * need no braking, so only the gap now decides: 5.9 m < d_min is no start, 6.1 m is. A
 * committed change (min gap 0) is judged by the braking alone and goes on with 5.9 m. */
static void test_follower_at_the_minimum_distance_now(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_true(fabs(cfg.d_min_m - 6.0) < 1e-12);
    lcp_host_traj_t h = change_at_25();
    const double g0[] = {5.9, 6.1};
    for (unsigned k = 0; k < 2; ++k) {
        lcp_prediction_t f = test_straight_prediction(-4.6 - g0[k], 3.5, 20.0, 0.0);
        int fi;
        double b = judge_follower(&cfg, &h, f, 0, 0.0, &fi);
        if (g0[k] < cfg.d_min_m) {
            assert_true(b >= LCP_BRAKE_INFEASIBLE_MPS2);
        } else {
            assert_true(b < cfg.follower_brake_max_mps2);
            assert_int_equal(fi, 0);
        }
        double b0 = judge_follower(&cfg, &h, f, 1, 0.0, &fi);
        assert_true(b0 < cfg.follower_brake_max_mps2);
    }
}

/* ... and a follower that keeps pace with the host now (at its speed within 1.5 m/s,
 * closer than the start's room follower_min_gap_s * v + d_min = 18 m): it is also judged
 * as if it matched the host's acceleration, and must then still be cfg.pace_min_gap_s
 * (0.5 s) behind. The host goes from 20 to 25 m/s over the 4 s change (quartic, v = 20 +
 * 5 (3 u^2 - 2 u^3), u = t / 4) and crosses the line at t_c (just before 2 s), 20 (u^3 -
 * u^4 / 2) = 1.80 m further than at 20 m/s, at 22.44 m/s. A follower at 20 m/s 10.5 m
 * behind is 12.30 m = 0.615 s behind at the crossing at its own speed, enough for 0.6 s;
 * keeping pace it is still 10.5 m behind at 22.44 m/s: 0.47 s, no start. 11.5 m behind
 * (0.67 s, and 0.51 s keeping pace) starts, as do the 10.5 m behind a follower at 18 m/s
 * (2 m/s slower: it does not keep pace) and 18.5 m behind a pacing one (beyond the
 * room). A committed change is judged by the braking alone. */
static void test_follower_that_keeps_pace_gains_nothing_from_the_host_acceleration(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_true(fabs(cfg.follower_min_gap_s - 0.6) < 1e-12 && fabs(cfg.d_min_m - 6.0) < 1e-12);
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    assert_int_equal(lcp_quintic(0.0, 0.0, 0.0, 3.5, 0.0, 0.0, 4.0, &h.lat), LCP_OK);
    assert_int_equal(lcp_quartic_lon(20.0, 0.0, 25.0, 0.0, 4.0, &h.lon), LCP_OK);
    h.lat_T_s = h.lon_T_s = 4.0;
    const double t_c = crossing_of_1p7(), u = t_c / 4.0;
    const double gain = 20.0 * (u * u * u - 0.5 * u * u * u * u);
    const double v_c = 20.0 + 5.0 * (3.0 * u * u - 2.0 * u * u * u);
    assert_true(gain > 1.75 && gain < 1.85 && v_c > 22.4 && v_c < 22.5);
    const double v_f[] = {20.0, 20.0, 18.0, 20.0};
    const double g0[] = {10.5, 11.5, 10.5, 18.5};
    for (unsigned k = 0; k < 4; ++k) {
        lcp_prediction_t f = test_straight_prediction(-4.6 - g0[k], 3.5, v_f[k], 0.0);
        int fi;
        double b = judge_follower(&cfg, &h, f, 0, 0.0, &fi);
        /* its own motion: the gap of now, the speed difference and the host's gain */
        assert_true((g0[k] + (20.0 - v_f[k]) * t_c + gain) / v_f[k] >= cfg.follower_min_gap_s);
        if (k == 0u) {
            assert_true(g0[k] / v_c < 0.5); /* keeping pace */
            assert_true(b >= LCP_BRAKE_INFEASIBLE_MPS2);
        } else {
            assert_true(k != 1u || g0[k] / v_c >= 0.5);
            assert_true(b < cfg.follower_brake_max_mps2);
            assert_int_equal(fi, 0);
        }
        double b0 = judge_follower(&cfg, &h, f, 1, 0.0, &fi);
        assert_true(b0 < cfg.follower_brake_max_mps2);
    }
}

/* ... and against a host that brakes as its lane end's stop asks (host_brake_mps2) until
 * it crosses: the same host and a follower at 20 m/s 22 m (1.1 s) behind at the crossing,
 * 12.1 m behind now. Held to 1.5 m/s^2 until t_c the host is 0.5 * 1.5 * t_c^2 = 2.94 m
 * further back there: 19.06 m = 0.953 s, below a 1.0 s minimum gap - no start; without
 * the braking, 1.1 s - a start. */
static void test_follower_judged_against_the_lane_end_braking(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.follower_min_gap_s = 1.0;
    lcp_host_traj_t h = change_at_25();
    const double t_c = crossing_of_1p7();
    lcp_prediction_t f = test_straight_prediction(25.0 * t_c - 20.0 * t_c - 4.6 - 22.0, 3.5, 20.0, 0.0);
    int fi;
    assert_true(22.0 - 5.0 * t_c >= cfg.d_min_m); /* not the d_min rule that decides */
    double b0 = judge_follower(&cfg, &h, f, 0, 0.0, &fi);
    assert_true(b0 < cfg.follower_brake_max_mps2);
    assert_true((22.0 - 0.5 * 1.5 * t_c * t_c) / 20.0 < cfg.follower_min_gap_s);
    double b1 = judge_follower(&cfg, &h, f, 0, 1.5, &fi);
    assert_true(b1 >= LCP_BRAKE_INFEASIBLE_MPS2);
    /* a little braking that still leaves 1.0 s: a start */
    assert_true((22.0 - 0.5 * 0.5 * t_c * t_c) / 20.0 > cfg.follower_min_gap_s);
    double b2 = judge_follower(&cfg, &h, f, 0, 0.5, &fi);
    assert_true(b2 < cfg.follower_brake_max_mps2);
}

/* lcp_lat_reacting_mask: in the goal lane, behind the host (followers) and entirely ahead
 * of it (rear bumper ahead of the host's front: s0 > (L_obj + L_host) / 2) are judged by
 * braking; alongside, other lanes and the host's own lane (goal 0) are not. */
static void test_reacting_mask(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    const double half = 0.5 * (4.5 + cfg.host_length_m);
    lcp_prediction_t p[5];
    p[0] = test_straight_prediction(-20.0, 3.5, 25.0, 0.0);        /* follower */
    p[1] = test_straight_prediction(half + 0.1, 3.5, 25.0, 0.0);   /* just ahead */
    p[2] = test_straight_prediction(half - 0.1, 3.5, 25.0, 0.0);   /* alongside */
    p[3] = test_straight_prediction(30.0, 7.0, 25.0, 0.0);         /* another lane */
    p[4] = test_straight_prediction(40.0, 0.0, 25.0, 0.0);         /* another lane, ending in the goal lane */
    for (unsigned i = 0; i < 5; ++i) p[i].lane_rel = p[i].lane_rel_end = 1;
    p[3].lane_rel = p[3].lane_rel_end = 2;
    p[4].lane_rel = 0;
    assert_int_equal(lcp_lat_reacting_mask(&cfg, p, 5, 1, LCP_REACT_FOLLOWERS), 0x01u);
    assert_int_equal(lcp_lat_reacting_mask(&cfg, p, 5, 1, LCP_REACT_LEADERS), 0x12u);
    assert_int_equal(lcp_lat_reacting_mask(&cfg, p, 5, 1, LCP_REACT_BOTH), 0x13u);
    /* The host lane (a change past its crossing): only its leaders - p[4], in lane 0 now. */
    assert_int_equal(lcp_lat_reacting_mask(&cfg, p, 5, 0, LCP_REACT_BOTH), 0x10u);
    assert_int_equal(lcp_lat_reacting_mask(&cfg, p, 5, 0, LCP_REACT_FOLLOWERS), 0u);
}

/* Finishing a committed change is judged as segment 2 judges its plan: a target-lane
 * leader 15 m ahead whose acceleration reads -3 m/s^2 makes the constant-speed plan
 * collide on paper (its prediction brakes for 2 s), so a start is refused; a committed
 * change finishes behind it (the host follows it). A car alongside at the host's speed
 * (not entirely ahead: still an obstacle of the scene check) is refused either way. */
static void test_committed_finish_follows_the_leader(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    for (int alongside = 0; alongside < 2; ++alongside) {
        lcp_prediction_t lead = test_straight_prediction(alongside ? 3.0 : 15.0, 3.5, 25.0, alongside ? 0.0 : -3.0);
        lead.lane_rel = lead.lane_rel_end = 1;
        lcp_scene_t sc;
        lcp_scene_build(&cfg, &lead, 1, &sc);
        for (int committed = 0; committed < 2; ++committed) {
            lcp_lat_problem_t pb;
            memset(&pb, 0, sizeof pb);
            pb.d_target_m = 3.5;
            pb.v0_mps = 25.0;
            pb.vT_mps = 25.0;
            pb.t_min_s = 3.0;
            pb.t_max_s = 6.0;
            pb.scene = &sc;
            pb.preds = &lead;
            pb.mask = ~(uint64_t)0;
            pb.target_lane_rel = 1;
            pb.follower_brake_max_mps2 = cfg.follower_brake_mandatory_mps2;
            pb.leader_brake_max_mps2 = cfg.leader_brake_max_mps2;
            pb.committed = committed;
            lcp_lat_result_t res;
            assert_int_equal(lcp_lat_plan(&cfg, &pb, 0, &res), LCP_OK);
            assert_int_equal(res.found, committed && !alongside);
        }
    }
}

/* leader_time_gap_s is the gap the start check keeps behind the new leader: a leader at
 * the host's speed 0.8 s ahead (bumper to bumper, 20 m at 25 m/s) through the whole
 * change needs no braking worth the name at 0.7 s, but more than leader_brake_max at
 * the 1.5 s cruise gap (the IDM's desired gap s0 + 1.5 s x 25 m/s = 40.5 m is twice it). */
static void test_leader_time_gap_decides_the_leader_bound(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_true(fabs(cfg.leader_time_gap_s - 0.7) < 1e-12);
    lcp_host_traj_t h = change_at_25();
    lcp_prediction_t l = test_straight_prediction(20.0 + 0.5 * (4.5 + cfg.host_length_m), 3.5, 25.0, 0.0);
    l.lane_rel = l.lane_rel_end = 1;
    lcp_fb_out_t fo = {-2, -2, LCP_VETO_NONE};
    double b = lcp_lat_follower_brake(&cfg, &h, 4.0, &l, 1, 1u, 1, 1.7, 0, 0.0, 0.0, cfg.leader_brake_max_mps2, &fo);
    assert_true(b < cfg.follower_brake_max_mps2);
    assert_int_equal(fo.leader, 0);
    assert_int_equal(fo.veto, LCP_VETO_NONE);
    cfg.leader_time_gap_s = cfg.time_gap_s;
    b = lcp_lat_follower_brake(&cfg, &h, 4.0, &l, 1, 1u, 1, 1.7, 0, 0.0, 0.0, cfg.leader_brake_max_mps2, &fo);
    assert_true(b >= LCP_BRAKE_INFEASIBLE_MPS2);
    assert_int_equal(fo.veto, LCP_VETO_LEADER_BRAKE);
}

/* The braking a change may ask of the host behind its new leader rises with the urgency
 * of a mandatory change: leader_brake_max_mps2 (1 m/s^2) far from the end, toward
 * follower_brake_mandatory_mps2 (3 m/s^2) at it - the formula checked at six distances,
 * a discretionary change keeping 1 m/s^2. Then the start check of change_at_25() behind
 * a leader at the host's speed (its gap constant through the change): the gap is chosen
 * where the following law at leader_time_gap_s (computed here) brakes between 1.2 and
 * 2.5 m/s^2. Far from the end that leader rules the start out; 50 m before it (bound
 * 2.8 m/s^2) it does not. Found on held-out exit seed 21, 1500 veh/h/lane: a gap 35.5 m
 * long between two slower right-lane cars beside the host, its leader closing in, was
 * never taken and the exit was missed. */
static void test_leader_bound_rises_with_urgency(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_inputs_t in;
    const lcp_state_t *s = request_state(&cfg, &in);
    const double dist[] = {0.0, 125.0, 250.0, 375.0, 500.0, 900.0};
    for (unsigned i = 0; i < sizeof dist / sizeof dist[0]; ++i) {
        in.request = (lcp_request_t){LCP_SIDE_LEFT, 1, dist[i], 0.0, 1, 0};
        double want = 1.0 + urgency_at(&cfg, dist[i]) * (3.0 - 1.0);
        assert_true(fabs(lcp_change_leader_brake_max(s) - want) < 1e-12);
        in.request.mandatory = 0;
        assert_true(fabs(lcp_change_leader_brake_max(s) - 1.0) < 1e-12);
    }
    lcp_host_traj_t h = change_at_25();
    double gap = 0.0;
    double b_ref = 0.0;
    for (double g = 20.0; g >= 0.5 * cfg.d_min_m; g -= 0.5) {
        b_ref = -lcp_ctrl_follow_accel_tg(&cfg, cfg.leader_time_gap_s, 25.0, g, 25.0, 0.0, cfg.v_max_mps);
        if (b_ref > 1.2 && b_ref < 2.5) {
            gap = g;
            break;
        }
    }
    print_message("leader at the host's speed %.1f m ahead (bumper to bumper): the law brakes %.2f m/s^2\n", gap, b_ref);
    assert_true(gap > 0.0);
    lcp_prediction_t l = test_straight_prediction(gap + 0.5 * (4.5 + cfg.host_length_m), 3.5, 25.0, 0.0);
    l.lane_rel = l.lane_rel_end = 1;
    lcp_fb_out_t fo = {-2, -2, LCP_VETO_NONE};
    in.request = (lcp_request_t){LCP_SIDE_LEFT, 1, 900.0, 0.0, 1, 0};
    double far = lcp_lat_follower_brake(&cfg, &h, 4.0, &l, 1, 1u, 1, 1.7, 0, 0.0, 0.0, lcp_change_leader_brake_max(s),
                                        &fo);
    in.request.dist_to_end_m = 50.0;
    double bound_near = lcp_change_leader_brake_max(s);
    double near = lcp_lat_follower_brake(&cfg, &h, 4.0, &l, 1, 1u, 1, 1.7, 0, 0.0, 0.0, bound_near, &fo);
    assert_true(fabs(bound_near - 2.8) < 1e-12);
    assert_true(far >= LCP_BRAKE_INFEASIBLE_MPS2);
    assert_true(near < LCP_BRAKE_INFEASIBLE_MPS2);
    assert_int_equal(fo.leader, 0);
}

/* A start judges a vehicle behind at its pace when a dip hides it: the host of
 * change_at_25() crosses at t_c ~ 1.98 s; a follower 13.6 m behind now at 24 m/s whose
 * history says 25 m/s (a dawdling driver's dip) is 13.6 + 1.0 t_c ~ 15.6 m = 0.65 s behind
 * at the crossing at 24 m/s, but 13.6 m = 0.54 s at its pace (as fast as the host): below
 * follower_min_gap_s (0.6 s), no start. A pace below its speed now changes nothing, and a
 * committed change keeps the speed now. */
static void test_start_takes_the_follower_at_its_pace(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_true(fabs(cfg.follower_min_gap_s - 0.6) < 1e-12);
    lcp_host_traj_t h = change_at_25();
    const double t_c = crossing_of_1p7();
    assert_true(t_c > 1.96 && t_c < 2.0);
    lcp_prediction_t f = test_straight_prediction(-13.6 - 4.6, 3.5, 24.0, 0.0);
    int fi;
    f.v_pace_mps = 24.0;
    assert_true(judge_follower(&cfg, &h, f, 0, 0.0, &fi) < cfg.follower_brake_max_mps2);
    f.v_pace_mps = 23.0; /* slower over its history than now: now counts */
    assert_true(judge_follower(&cfg, &h, f, 0, 0.0, &fi) < cfg.follower_brake_max_mps2);
    f.v_pace_mps = 25.0;
    assert_true(judge_follower(&cfg, &h, f, 0, 0.0, &fi) >= LCP_BRAKE_INFEASIBLE_MPS2);
    assert_true(judge_follower(&cfg, &h, f, 1, 0.0, &fi) < cfg.follower_brake_max_mps2);
}

/* The pace is the mean speed over the track's history: a car behind that alternates
 * 26.2 / 28.2 m/s every 0.3 s is predicted at its speed now (v0) and at its pace, the
 * distance between the newest and the oldest of its 12 samples over their 1.1 s. Its
 * samples fall on every 5th tick from its first (history_dt_s = 0.1 s, track slot 0: no
 * phase), so after 150 ticks they are those of ticks 90 and 145, and the pace is the mean
 * of the speeds it drove with on ticks 90..144, summed here. A constant speed is its own pace. */
static void test_track_pace_is_the_mean_speed_of_the_history(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 0, 2);
    sim_add(&w, 1, 1, -40.0, 26.2);
    sim_add(&w, 2, 1, 40.0, 24.0);
    lcp_inputs_t in;
    lcp_outputs_t out;
    double dist = 0.0;
    for (unsigned k = 0; k < 150u; ++k) {
        w.obj[0].v = (k / 15u) % 2u ? 28.2 : 26.2;
        dist += k >= 90u && k < 145u ? w.obj[0].v * 0.02 : 0.0;
        sim_inputs(&w, &in);
        assert_int_equal(lcp_planner_tick(&P, 1000000u + (uint64_t)k * 20000u, &in, &out), LCP_OK);
        sim_step(&w, &out);
    }
    const lcp_state_t *st = (const lcp_state_t *)(const void *)&P;
    int seen = 0;
    for (unsigned i = 0; i < st->world.n; ++i) {
        const lcp_prediction_t *pr = &st->world.preds[i];
        if (pr->id == 1u) {
            assert_true(fabs(pr->v0_mps - 28.2) < 0.05); /* the last 0.3 s were at 28.2 */
            assert_true(fabs(pr->v_pace_mps - dist / 1.1) < 0.01);
            assert_true(fabs(pr->v_pace_mps - pr->v0_mps) > 1.0);
            seen |= 1;
        } else if (pr->id == 2u) {
            assert_true(fabs(pr->v_pace_mps - 24.0) < 0.02);
            seen |= 2;
        }
    }
    assert_int_equal(seen, 3);
}

/* Before the crossing the following law behind the new leader brakes at most as the start
 * check bounded it, while that leader is not braking: the host (28.3 m/s, lane change
 * first in the bias-only classifier) starts behind a target-lane car 17.6 m ahead at
 * 27.1 m/s whose +1.1 m/s^2 the check extrapolates; once the motion runs the car stops
 * accelerating. Without the bound the law asked -1.55 m/s^2 before the crossing (checked
 * with it disabled) - in SUMO that braked the host in front of its new follower. When the
 * car brakes (-3 m/s^2), the host brakes with it, bound or not. */
typedef struct {
    double a_leader_in_motion;
    double min_cmd_before_cross, min_cmd_braking;
    int started;
} lead_bound_ctx_t;

static void lead_bound_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    lead_bound_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_MOTION) {
        c->started = 1;
        w->obj[0].a = c->a_leader_in_motion;
        if (w->d > 1.75) { /* the host starts in lane 1 (d = 3.5) and goes to lane 0 */
            c->min_cmd_before_cross = fmin(c->min_cmd_before_cross, o->accel_mps2);
        }
    }
}

static void lead_bound_case(double a_leader_in_motion, lead_bound_ctx_t *c)
{
    sim_t w;
    init_wait_alone(33.33, 28.3, &w);
    sim_obj_t *l = sim_add(&w, 1, 0, 17.6 + 4.7, 27.1);
    l->a = 1.1;
    *c = (lead_bound_ctx_t){a_leader_in_motion, 0.0, 0.0, 0};
    run_result_t r;
    run_scenario(&P, &w, 3.0, lead_bound_hook, c, &r);
}

static void test_motion_brakes_behind_a_steady_new_leader_as_checked(void **state)
{
    (void)state;
    lead_bound_ctx_t c;
    lead_bound_case(0.0, &c);
    print_message("steady leader: started %d, min command before the crossing %.2f m/s^2\n", c.started,
                  c.min_cmd_before_cross);
    assert_true(c.started);
    assert_true(c.min_cmd_before_cross >= -1.0 - 1e-6);
    lead_bound_case(-3.0, &c);
    print_message("braking leader: min command before the crossing %.2f m/s^2\n", c.min_cmd_before_cross);
    assert_true(c.min_cmd_before_cross < -1.5);
}

/* The lane the host leaves is led by the body in it now: a car in the far lane (lane 2)
 * 13 m ahead of the host's bumper at 26 m/s, moving over into the lane the host leaves
 * (its prediction ends there; it is still in lane 2 while the host crosses into lane 0),
 * is no leader of that lane - the host (28.3 m/s, free road ahead) does not brake for it
 * before its crossing; the law behind it at the 0.6 s leaving gap asked -1.81 m/s^2
 * (checked with the leader counted by its predicted lane). The same car in lane 1 now is
 * that lane's leader: the host brakes for it. */
typedef struct {
    double min_cmd_before_cross;
    int started;
    int far_car_lane_at_cross; /* the car's lane when the host's centre crossed */
} leaving_ctx_t;

static void leaving_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    leaving_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_MOTION) {
        c->started = 1;
        if (w->d > 1.75) {
            c->min_cmd_before_cross = fmin(c->min_cmd_before_cross, o->accel_mps2);
            c->far_car_lane_at_cross = (int)floor(w->obj[0].d / 3.5 + 0.5);
        }
    }
}

static void leaving_case(double car_d_m, double drift_to_d_m, leaving_ctx_t *c)
{
    sim_t w;
    init_wait_alone(33.33, 28.3, &w);
    sim_obj_t *o = sim_add(&w, 1, 2, 13.0 + 4.7, 26.0);
    o->d = car_d_m;
    o->d_start = car_d_m;
    if (drift_to_d_m != car_d_m) {
        o->change_at_s = 0.0; /* a slow change over 12 s: in lane 2 for the first 6 s */
        o->change_to_d = drift_to_d_m;
        o->change_T = 12.0;
    }
    *c = (leaving_ctx_t){0.0, 0, -1};
    run_result_t r;
    run_scenario(&P, &w, 4.0, leaving_hook, c, &r);
    assert_false(w.collided);
}

static void test_leaving_lane_is_led_by_the_car_in_it_now(void **state)
{
    (void)state;
    leaving_ctx_t c;
    leaving_case(7.0, 3.5, &c);
    print_message("car moving over into the lane left: started %d, min command before the crossing %.2f m/s^2, "
                  "its lane then %d\n", c.started, c.min_cmd_before_cross, c.far_car_lane_at_cross);
    assert_true(c.started);
    assert_int_equal(c.far_car_lane_at_cross, 2);
    assert_true(c.min_cmd_before_cross >= -0.3);
    leaving_case(3.5, 3.5, &c);
    print_message("car in the lane left: started %d, min command before the crossing %.2f m/s^2\n", c.started,
                  c.min_cmd_before_cross);
    assert_true(c.started);
    assert_true(c.min_cmd_before_cross < -1.0);
}

/* ---- the own lane's leaders ------------------------------------------------------------ */

/* No request; the host at 15 m/s (v_set 30) behind a car 30 m ahead (centres) at 10 m/s.
 * A faster car (21 m/s) 14 m ahead in the left lane drifts toward the host's lane, so its
 * prediction ends there: it is the nearest body counted in the lane by prediction. The
 * host brakes for the slow car beyond it: the command after 2 s is the following law
 * behind that car alone (lcp_ctrl_follow_accel at the gap and speeds of that tick:
 * -1.65 m/s^2). With the faster car followed alone the command was +0.28 m/s^2 there
 * (the law behind the slow car by then -3.61; in SUMO, held-out exit seed 19, a
 * rear-end collision followed). */
typedef struct {
    double cmd, law;
} leaders_ctx_t;

static void leaders_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    leaders_ctx_t *c = ctx;
    lcp_config_t cfg = cfg_with(30.0);
    double gap = w->obj[0].s - w->s - 0.5 * (cfg.host_length_m + w->obj[0].length);
    c->cmd = o->accel_mps2;
    c->law = lcp_ctrl_follow_accel(&cfg, w->v, gap, w->obj[0].v, 0.0, cfg.v_set_mps);
}

static void test_cut_in_does_not_hide_the_slower_leader(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(30.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 15.0, 1, 3);
    sim_add(&w, 1, 1, 30.0, 10.0);
    sim_obj_t *o = sim_add(&w, 2, 2, 14.0, 21.0);
    o->change_at_s = 0.0;
    o->change_to_d = 3.5;
    o->change_T = 8.0;
    leaders_ctx_t c = {0.0, 0.0};
    run_result_t r;
    run_scenario(&P, &w, 2.0, leaders_hook, &c, &r);
    print_message("cut-in ahead of a slower leader: command %.2f m/s^2, the law behind the slow car %.2f\n", c.cmd,
                  c.law);
    assert_true(c.law < -1.0);
    assert_true(c.cmd < -1.0);
    ASSERT_NEAR(c.cmd, c.law, 0.1);
    assert_false(w.collided);
}

/* No request; the host at 10 m/s (v_set 25) in lane 1. A car stands 40 m ahead (centres)
 * 1.2 m right of the host's line, inside the host's lane; a car 20 m ahead, 0.9 m left of
 * that line, drives at 12 m/s and passes it (the lane is wide enough: SUMO's sublane
 * traffic). The standing car is in the host's corridor (its half width + the host's +
 * 0.3 m), so the host brakes for it although the nearer car leads the lane: it stops
 * behind it, within the envelope. Following the nearest alone it ran into it (blind
 * lane-drop seed 77, 1000 veh/h/lane). */
static void test_standing_car_beyond_the_leader_in_the_corridor(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 10.0, 1, 3);
    sim_obj_t *stand = sim_add(&w, 1, 1, 40.0, 0.0);
    stand->d -= 1.2;
    sim_obj_t *pass = sim_add(&w, 2, 1, 20.0, 12.0);
    pass->d += 0.9;
    run_result_t r;
    run_scenario(&P, &w, 15.0, NULL, NULL, &r);
    double gap = stand->s - w.s - 0.5 * (4.7 + stand->length);
    print_message("standing car in the corridor: host %.2f m/s, %.2f m behind it, collided %d, peak |a| %.2f\n", w.v,
                  gap, w.collided, r.max_abs_accel);
    assert_false(w.collided);
    assert_true(w.v < 0.2);
    assert_true(gap > 0.0 && gap < 0.5 * cfg.d_min_m + 2.0); /* stopped behind it, near the jam distance */
    assert_true(r.max_abs_accel <= cfg.decel_max_mps2 + 1e-9);
}

/* No request; the host at 25 m/s (v_set 25) with a car beside it in the left lane (its
 * centre 2 m ahead, its rear behind the host's front) at 24 m/s whose turn signal says
 * it changes right, into the host's lane, but which stays in its lane. Beside the host
 * it cannot move in, so its prediction alone does not make it the host's leader; the
 * host lets it in, slowing at cfg.yield_decel_mps2 (1 m/s^2) and never harder (as a
 * leader at a gap of 0 it had the host brake at the envelope's 3.5 m/s^2: 17.7 m/s after
 * 3 s; SUMO, blind highway seed 89). The same car 12 m ahead (its rear 7.4 m ahead of
 * the host's front) can move in: the host follows it, braking below -1 m/s^2 (the
 * following law at that gap and 1 m/s closing). */
static double signalling_case(double s_m, double *v_end)
{
    lcp_config_t cfg = cfg_with(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 2, s_m, 24.0)->signal = LCP_OBJ_CHANGE_RIGHT;
    double min_cmd = 0.0;
    lcp_inputs_t in;
    lcp_outputs_t out;
    for (unsigned i = 0; i < 150u; ++i) { /* 3 s */
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 1000000u + (uint64_t)i * 20000u, &in, &out);
        min_cmd = fmin(min_cmd, out.accel_mps2);
        sim_step(&w, &out);
    }
    *v_end = w.v;
    assert_false(w.collided);
    return min_cmd;
}

static void test_signalling_car_beside_is_no_leader(void **state)
{
    (void)state;
    double v_end;
    double beside = signalling_case(2.0, &v_end);
    print_message("signalling car beside: min command %.2f m/s^2, host %.2f m/s after 3 s\n", beside, v_end);
    assert_true(fabs(beside + dflt()->yield_decel_mps2) < 1e-9); /* it yields, at exactly that */
    assert_true(v_end > 25.0 - 3.0 * dflt()->yield_decel_mps2 && v_end < 24.0);
    double ahead = signalling_case(12.0, &v_end);
    print_message("signalling car 12 m ahead: min command %.2f m/s^2, host %.2f m/s after 3 s\n", ahead, v_end);
    assert_true(ahead < -1.0);
}

/* ---- waiting for a faster target lane ------------------------------------------------ */

/* The host at 24 m/s in lane 1 of 3 (v_set 30), its own leader 50 m ahead (bumper to
 * bumper) at 26 m/s, asks to change left. The target lane's only car is 60 m behind
 * the host's rear at 31 m/s: far enough back for the start (0.6 s at 31 m/s + d_min =
 * 24.6 m), but closing at 7 m/s, so the follower check (follower_brake_max_mps2 set to
 * 2 m/s^2 here: the default 2.5 takes that start at once) rejects a start at 24 m/s. The
 * wait alone runs (bias-only classifier, no patience). The wait matches that car's
 * speed (at most cfg.flow_match_accel_mps2, 1 m/s^2), the check passes once the closing speed
 * is down, and the host changes in front of it with at least follower_min_gap_s at the
 * crossing (1.12 s). Keeping its lane's law (24-26 m/s; checked with the rule
 * disabled) it let the car pass and changed behind it at 12.3 s. */
typedef struct {
    double max_cmd_seg1, t_start, t_cross, follower_gap_s_at_cross, min_own_gap_m;
} flow_up_ctx_t;

static void flow_up_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    flow_up_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_BEHAVIOUR) {
        c->max_cmd_seg1 = fmax(c->max_cmd_seg1, o->accel_mps2);
        c->min_own_gap_m = fmin(c->min_own_gap_m, w->obj[0].s - w->s - 0.5 * (4.7 + w->obj[0].length));
    }
    if (o->segment == LCP_SEG_MOTION && c->t_start < 0.0) {
        c->t_start = w->t;
    }
    if (c->t_start >= 0.0 && c->t_cross < 0.0 && w->d > 1.5 * w->lane_width) {
        c->t_cross = w->t;
        c->follower_gap_s_at_cross = (w->s - w->obj[1].s - 0.5 * (4.7 + w->obj[1].length)) / w->obj[1].v;
    }
    if (o->segment == LCP_SEG_COMPLETE) w->request.direction = LCP_SIDE_NONE;
}

static void test_wait_matches_a_faster_target_lane(void **state)
{
    (void)state;
    sim_t w;
    init_wait_alone_fb(30.0, 24.0, 2.0, &w);
    w.request.direction = LCP_SIDE_LEFT;
    (void)sim_add(&w, 1, 1, 50.0 + 0.5 * (4.7 + 4.5), 26.0);
    (void)sim_add(&w, 2, 2, -(80.0 + 0.5 * (4.7 + 4.5)), 31.0);
    flow_up_ctx_t c = {-1e9, -1.0, -1.0, 0.0, 1e9};
    run_result_t r;
    run_scenario(&P, &w, 25.0, flow_up_hook, &c, &r);
    lcp_config_t cfg = cfg_with(30.0);
    print_message("faster target lane: segment 1 max command %.2f m/s^2, start %.2f s, crossing %.2f s with the "
                  "follower %.2f s behind, own leader at least %.1f m ahead\n", c.max_cmd_seg1, c.t_start, c.t_cross,
                  c.follower_gap_s_at_cross, c.min_own_gap_m);
    assert_true(c.max_cmd_seg1 > 0.5);
    assert_true(c.max_cmd_seg1 <= dflt()->flow_match_accel_mps2 + 1e-9);
    assert_true(c.t_start > 0.0);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 2);
    assert_true(w.obj[1].s < w.s); /* in front of the car it matched */
    assert_true(c.follower_gap_s_at_cross >= cfg.follower_min_gap_s - 0.05);
    assert_true(c.min_own_gap_m > cfg.d_min_m + cfg.leader_time_gap_s * 26.0 - 1.0);
    assert_false(w.collided);
}

/* The same faster lane, but the gap's leader is still beside the host: a car 1 m ahead
 * (centre to centre) at 27 m/s, the gap's follower 26 m behind the host's rear at
 * 28 m/s (beyond its 22.8 m share; the room, 22.4 m, too small for the wait's place),
 * the own leader 40 m ahead at 26 m/s (host 26 m/s). The host is not inside the gap
 * (the leader's rear is not ahead of its front), so it keeps its lane's law and lets
 * that car pass rather than match the follower: while the car overlaps it the host
 * does not speed up. Matching the follower here (the rule without the leader
 * condition, checked) drove +0.86 m/s^2 beside it; in SUMO that kept the leader beside
 * the host for the rest of the episode (seed 6, left, 1500 veh/h/lane). */
typedef struct {
    double max_cmd_beside;
} beside_ctx_t;

static void beside_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    beside_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_BEHAVIOUR && fabs(w->obj[1].s - w->s) < 0.5 * (4.7 + w->obj[1].length)) {
        c->max_cmd_beside = fmax(c->max_cmd_beside, o->accel_mps2);
    }
}

static void test_wait_lets_the_gap_leader_beside_pass(void **state)
{
    (void)state;
    sim_t w;
    init_wait_alone(30.0, 26.0, &w);
    w.request.direction = LCP_SIDE_LEFT;
    (void)sim_add(&w, 1, 1, 40.0 + 0.5 * (4.7 + 4.5), 26.0);
    (void)sim_add(&w, 2, 2, 1.0, 27.0);
    (void)sim_add(&w, 3, 2, -30.6, 28.0);
    beside_ctx_t c = {-1e9};
    run_result_t r;
    run_scenario(&P, &w, 6.0, beside_hook, &c, &r);
    print_message("gap leader beside: max command while it overlaps the host %.3f m/s^2, it is %.1f m ahead after 6 s\n",
                  c.max_cmd_beside, w.obj[1].s - w.s);
    assert_true(c.max_cmd_beside > -1e8); /* it was beside during segment 1 */
    assert_true(c.max_cmd_beside <= 0.1);
    assert_true(w.obj[1].s - w.s > 0.5 * (4.7 + w.obj[1].length)); /* it passed */
    assert_false(w.collided);
}

/* ---- a slow car beside the own lane ---------------------------------------------------- */

/* No request; the host at 30 m/s (v_set 30) in lane 1 of 2. A car stands in lane 0, its
 * centre 150 m ahead. The host passes it at most adjacent_dv_max_mps (10 m/s) faster: it
 * brakes at the constant deceleration that takes the closing speed from 30 to 10 m/s over
 * the bumper gap (closed form at the start (30^2 - 10^2) / (2 * 145.4) = 2.75 m/s^2; the
 * envelope's jerk bound delays the onset, made up later within its -3.5 m/s^2) and
 * reaches the car's rear at about 10 m/s. SUMO, held-out
 * lane-drop seed 23, 1000 veh/h/lane: a car standing at the end of the lane that ends
 * squeezed in 36 m ahead of the host passing at 27 m/s, and the host rear-ended it at
 * the envelope's -3.5 m/s^2. A car 5 m/s slower (within the bound), 40 m ahead: the host
 * keeps its speed and passes it. */
typedef struct {
    double v_at_car, min_v;
    int reached;
} adj_ctx_t;

static void adj_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    (void)o;
    adj_ctx_t *c = ctx;
    const sim_obj_t *car = &w->obj[0];
    if (!c->reached && car->s - w->s - 0.5 * (4.7 + car->length) <= 0.0) {
        c->reached = 1;
        c->v_at_car = w->v;
    }
    c->min_v = fmin(c->min_v, w->v);
}

static void adj_case(double car_s, double car_v, adj_ctx_t *c, sim_t *w, run_result_t *r)
{
    lcp_config_t cfg = cfg_with(30.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_init(w, 30.0, 1, 2);
    (void)sim_add(w, 1, 0, car_s, car_v);
    *c = (adj_ctx_t){0.0, 1e9, 0};
    run_scenario(&P, w, 20.0, adj_hook, c, r);
}

static void test_slow_car_beside_is_passed_at_the_bound(void **state)
{
    (void)state;
    adj_ctx_t c;
    sim_t w;
    run_result_t r;
    adj_case(150.0, 0.0, &c, &w, &r);
    print_message("standing car beside: the host reaches it at %.2f m/s (bound 10), peak |a| %.2f m/s^2\n", c.v_at_car,
                  r.max_abs_accel);
    assert_true(c.reached);
    ASSERT_NEAR(c.v_at_car, 10.0, 1.0);
    assert_true(r.max_abs_accel <= 3.5 + 1e-9);
    assert_int_equal(sim_lane(&w), 1);
    assert_false(w.collided);
    adj_case(40.0, 25.0, &c, &w, &r);
    print_message("car 5 m/s slower beside: the host's lowest speed %.3f m/s\n", c.min_v);
    assert_true(c.min_v > 29.9); /* within the bound: not limited */
    assert_true(w.s > w.obj[0].s);  /* passed it */
}

/* ---- a car standing angled across a lane line (the object's heading) --------------- */

/* A car standing 60 m ahead with its centre in the next lane (d = 2.8 m) and turned
 * 45 degrees: its corner reaches 0.57 m from the host lane's centre, into the host's
 * path (its half width is 0.93 m). Told the heading, the planner counts the box's extent
 * across the lane ((4.5 + 1.8) / sqrt 2 = 4.45 m), so the car is in the host's corridor
 * and the host stops behind it; with the heading hidden (a sensor without yaw) the
 * planner sees a 1.8 m wide car beside its lane, passes it, and the sim's separating-axis
 * check finds the contact. */
static void angled_case(int hide_heading, sim_t *w, run_result_t *r)
{
    lcp_config_t cfg = cfg_with(15.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_init(w, 15.0, 0, 2);
    w->hide_heading = hide_heading;
    sim_obj_t *o = sim_add(w, 1, 1, 60.0, 0.0);
    o->d = 2.8;
    o->heading = 0.7853981633974483;
    run_scenario(&P, w, 15.0, NULL, NULL, r);
}

static void test_angled_standing_car_is_an_obstacle(void **state)
{
    (void)state;
    sim_t w;
    run_result_t r;
    angled_case(0, &w, &r);
    print_message("angled car, heading told: host stops at s = %.2f m (car centre 60), %.3f m/s, collided %d\n", w.s, w.v,
                  w.collided);
    assert_false(w.collided);
    assert_true(w.v < 0.5);
    assert_true(w.s < 60.0 - 0.5 * 4.45 - 0.5 * 4.7); /* its front before the car's nearest point */
    assert_true(r.max_abs_accel <= 3.5 + 1e-9);
    angled_case(1, &w, &r);
    print_message("angled car, heading hidden: host at s = %.2f m, %.2f m/s, collided %d\n", w.s, w.v, w.collided);
    assert_true(w.collided);
}

/* Past its crossing a change follows its new leader; it does not judge it as an
 * obstacle of its committed speed profile (lcp_lat_reacting_mask for the host lane,
 * which the target lane is in the tick frame once the centre has crossed). The scene of
 * the test above (the new leader 17.6 m ahead); when the host's centre has crossed, the
 * leader brakes at 4 m/s^2 for 2 s. The host brakes behind it (the envelope's 3.5) and
 * finishes: no return, no contact. Judged as an obstacle, the leader turned the change
 * back across the line (200 ticks of return, checked with the mask of before; SUMO,
 * held-out highway seed 19, right, 2000 veh/h/lane: a leader braking at 2.5 m/s^2). */
typedef struct {
    double a_brake;
    double t_brake;  /* when the leader began braking, < 0 not yet */
    double min_cmd;
} braking_leader_ctx_t;

static void braking_leader_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    braking_leader_ctx_t *c = ctx;
    if (c->t_brake < 0.0 && o->segment == LCP_SEG_MOTION && w->d < 1.75) {
        c->t_brake = w->t;
    }
    if (o->segment == LCP_SEG_MOTION || c->t_brake >= 0.0) {
        w->obj[0].a = c->t_brake >= 0.0 && w->t < c->t_brake + 2.0 ? c->a_brake : 0.0;
    }
    c->min_cmd = fmin(c->min_cmd, o->accel_mps2);
}

static void test_change_past_its_crossing_follows_a_braking_leader(void **state)
{
    (void)state;
    sim_t w;
    init_wait_alone(33.33, 28.3, &w);
    sim_add(&w, 1, 0, 17.6 + 4.7, 27.1)->a = 1.1;
    braking_leader_ctx_t c = {-4.0, -1.0, 0.0};
    run_result_t r;
    run_scenario(&P, &w, 12.0, braking_leader_hook, &c, &r);
    print_message("leader braking at %.1f m/s^2 from t = %.2f s (the crossing): min command %.2f m/s^2, aborting "
                  "ticks %u, complete at %.2f s, collided %d\n",
                  c.a_brake, c.t_brake, c.min_cmd, r.segments_seen[LCP_SEG_ABORTING], r.t_complete, w.collided);
    assert_true(c.t_brake > 0.0);
    assert_int_equal(r.segments_seen[LCP_SEG_ABORTING], 0);
    assert_true(r.t_complete > c.t_brake);
    assert_int_equal(sim_lane(&w), 0);
    assert_false(w.collided);
    assert_true(c.min_cmd < -1.5); /* it braked behind the leader */
}

/* An exit 600 m on, to the right; the car in the target lane 10 m behind the host
 * (centre to centre: 5.3 m bumper to bumper) keeps 31 m/s, the host's speed, and the
 * next one there is 128 m ahead; the own lane's leader 95 m ahead at 33.3 m/s. The
 * change needs that car further back (its 0.6 s at the crossing plus d_min: 24.6 m) and
 * the gap beside has room for it, so accelerate aims for the gap beside - ahead of that
 * car (LCP_GAP_BESIDE, its follower car 1) - not for the gap beyond the car 128 m on,
 * which no plan reaches: the host waited beside the car at its own law's ~32 m/s and
 * missed the exit in SUMO's traffic (seed 34, 1000 veh/h/lane). Checked independently:
 * the bumper gap behind at the crossing against the car's 0.6 s there. */
typedef struct {
    double exit_m;
    int acc_seen;
    lcp_gap_t acc_gap;
    uint16_t acc_follower;
    double t_acc, t_motion, gap_at_crossing_s, s_complete;
} beside_acc_ctx_t;

static void beside_acc_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    beside_acc_ctx_t *c = ctx;
    w->request.dist_to_end_m = c->exit_m - w->s > 0.0 ? c->exit_m - w->s : 0.0;
    if (o->segment == LCP_SEG_BEHAVIOUR && o->behaviour == LCP_BEH_ACCELERATE && !c->acc_seen) {
        c->acc_seen = 1;
        c->acc_gap = o->gap;
        c->acc_follower = o->gap_follower_id;
        c->t_acc = w->t;
    }
    if (o->segment == LCP_SEG_MOTION && c->t_motion < 0.0) {
        c->t_motion = w->t;
    }
    if (c->gap_at_crossing_s < 0.0 && w->d < 1.75) {
        const sim_obj_t *f = &w->obj[0];
        c->gap_at_crossing_s = (w->s - 0.5 * 4.7 - (f->s + 0.5 * f->length)) / f->v;
    }
    if (o->segment == LCP_SEG_COMPLETE && c->s_complete < 0.0) {
        c->s_complete = w->s;
        w->request.direction = LCP_SIDE_NONE;
    }
}

static void test_accelerate_gets_ahead_of_the_car_just_behind(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(33.33);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 31.0, 1, 3);
    (void)sim_add(&w, 1, 0, -10.0, 31.0);
    (void)sim_add(&w, 2, 0, 128.0, 31.0);
    (void)sim_add(&w, 3, 1, 95.0, 33.3);
    beside_acc_ctx_t c = {600.0, 0, LCP_GAP_NONE, 0, -1.0, -1.0, -1.0, -1.0};
    w.request = (lcp_request_t){LCP_SIDE_RIGHT, 1, c.exit_m, 0.0, 1, 0};
    run_result_t r;
    run_scenario(&P, &w, 20.0, beside_acc_hook, &c, &r);
    print_message("car just behind: accelerate at %.2f s (gap %d, follower %u), motion at %.2f s, complete at %.2f s "
                  "(host at %.1f m, exit 600), time gap behind at the crossing %.2f s\n",
                  c.t_acc, (int)c.acc_gap, (unsigned)c.acc_follower, c.t_motion, r.t_complete,
                  c.s_complete, c.gap_at_crossing_s);
    assert_true(c.acc_seen);
    assert_int_equal(c.acc_gap, LCP_GAP_BESIDE);
    assert_int_equal(c.acc_follower, 1);
    assert_true(c.t_motion > c.t_acc);
    assert_true(r.t_complete > 0.0);
    assert_true(c.s_complete > 0.0 && c.s_complete < c.exit_m);
    assert_int_equal(sim_lane(&w), 0);
    assert_true(w.obj[0].s < w.s); /* ahead of the car */
    assert_true(c.gap_at_crossing_s >= cfg.follower_min_gap_s);
    assert_true(r.max_abs_accel <= cfg.a_max_mps2 + 1e-9);
    assert_false(w.collided);
}


/* ---- a target-lane car that keeps pace just behind the host ----------------------- */

typedef struct {
    double exit_m;
    int mirror;           /* 1: car 1 does not pass on the right while the host is faster than 60 km/h */
    unsigned paced_ticks;
    double t_paced_first, t_paced_last;
    double v_paced_last, v_paced_min; /* host speed on the last tick that let the car pass, lowest */
    double a_paced_min;   /* lowest commanded accel over those ticks */
    int paced_behaviour_ok; /* every such tick reported decelerate, gap behind, car 1 its leader */
    double s_complete;
    lcp_behaviour_t last_behaviour; /* segment 1's, to count its switches */
    double t_last_switch;
    double min_switch_gap_s;        /* shortest time between two switches (not into lane_change) */
} paced_ctx_t;

static void paced_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    paced_ctx_t *c = ctx;
    sim_obj_t *f = &w->obj[0];
    w->request.dist_to_end_m = c->exit_m - w->s > 0.0 ? c->exit_m - w->s : 0.0;
    /* SUMO's (and StVO sec. 7's) right-lane driver: behind the host, it does not pass it on
     * the right at more than 60 km/h - it takes the host's speed. */
    if (c->mirror && f->s < w->s && w->v > 16.67 && fabs(f->d - w->d) > 1.75) {
        f->v = w->v;
    }
    if (o->segment == LCP_SEG_BEHAVIOUR && o->behaviour != c->last_behaviour) {
        if (c->last_behaviour != LCP_BEH_NONE && o->behaviour != LCP_BEH_LANE_CHANGE) {
            if (c->t_last_switch >= 0.0) {
                c->min_switch_gap_s = fmin(c->min_switch_gap_s, w->t - c->t_last_switch);
            }
            c->t_last_switch = w->t;
        }
        c->last_behaviour = o->behaviour;
    }
    if (o->reason == LCP_REASON_PACED_FOLLOWER) {
        if (c->paced_ticks == 0u) {
            c->t_paced_first = w->t;
        }
        c->paced_ticks++;
        c->t_paced_last = w->t;
        c->v_paced_last = w->v;
        c->v_paced_min = fmin(c->v_paced_min, w->v);
        c->a_paced_min = fmin(c->a_paced_min, o->accel_mps2);
        if (o->behaviour != LCP_BEH_DECELERATE || o->gap != LCP_GAP_BEHIND || o->gap_leader_id != 1u) {
            c->paced_behaviour_ok = 0;
        }
    }
    if (o->segment == LCP_SEG_COMPLETE && c->s_complete < 0.0) {
        c->s_complete = w->s;
        w->request.direction = LCP_SIDE_NONE;
    }
}

/* The host at 25 m/s in the middle lane must reach the right lane before an exit 900 m
 * on; the only car there is 8 m behind it (3.4 m bumper to bumper, short of d_min) - or
 * alongside it, 2 m behind (centre to centre) - and,
 * like a driver who does not pass on the right, takes the host's speed whatever it does
 * above 60 km/h. Accelerating ahead of it (the host speeds up toward v_set) or waiting
 * never opens the gap. After cfg.pace_time_s (3 s) of it keeping pace while the host's
 * speed changed, the host lets it pass, a decelerate for the gap behind it: it holds
 * cfg.pace_pass_dv_mps (2.5 m/s) below the car, which slows with it - braking at about
 * cfg.pace_decel_mps2 - until the car stops keeping pace at 60 km/h and passes; the host
 * changes in behind it before the exit. */
static void test_car_that_keeps_pace_is_let_pass(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(33.33);
    /* 8 m behind (centre to centre), and 2 m behind: alongside the host */
    const double start_s[2] = {-8.0, -2.0};
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
        sim_t w;
        sim_init(&w, 25.0, 1, 3);
        (void)sim_add(&w, 1, 0, start_s[k], 25.0);
        paced_ctx_t c = {900.0, 1, 0u, -1.0, -1.0, -1.0, 1e9, 1e9, 1, -1.0, LCP_BEH_NONE, -1.0, 1e9};
        w.request = (lcp_request_t){LCP_SIDE_RIGHT, 1, c.exit_m, 0.0, 1, 0};
        run_result_t r;
        run_scenario(&P, &w, 40.0, paced_hook, &c, &r);
        print_message("car keeping pace %.0f m behind: letting it pass %.2f-%.2f s (%u ticks, down to %.2f m/s, lowest "
                      "accel %.3f), complete at %.2f s at %.1f m (exit %.0f), switches >= %.2f s apart\n",
                      -start_s[k], c.t_paced_first, c.t_paced_last, c.paced_ticks, c.v_paced_last, c.a_paced_min,
                      r.t_complete, c.s_complete, c.exit_m, c.min_switch_gap_s);
        assert_true(c.paced_ticks > 0u);
        /* segment 1 starts on the first tick (t = 0); the car keeps pace from then on */
        assert_true(c.t_paced_first >= 3.0 - 1e-9 && c.t_paced_first <= 3.0 + 2.0 * w.tick_s + 1e-9);
        assert_true(c.paced_behaviour_ok);
        /* It holds 2.5 m/s below the car (gain 1/s) while the car slows with it: about -2.5
         * (the car's speed is a tick old), never below it; the car keeps 16.67 m/s once it
         * no longer keeps pace (below 60 km/h), so the host settles at 16.67 - 2.5 =
         * 14.17 m/s and the car passes at 2.5 m/s. */
        assert_true(c.a_paced_min >= -2.5 - 1e-9 && c.a_paced_min < -2.3);
        assert_true(c.v_paced_min >= 16.67 - 2.5 - 0.1);
        assert_true(fabs(c.v_paced_last - (16.67 - 2.5)) < 0.1);
        assert_true(r.t_complete > c.t_paced_last);
        assert_true(c.s_complete > 0.0 && c.s_complete < c.exit_m);
        assert_int_equal(sim_lane(&w), 0);
        assert_true(w.obj[0].s > w.s); /* behind the car */
        assert_false(w.collided);
        assert_true(r.max_abs_accel <= cfg.decel_max_mps2 + 1e-9); /* within the envelope */
        assert_true(c.min_switch_gap_s >= cfg.behaviour_dwell_s - 1e-9); /* no two switches within the dwell */
    }
}

/* The same car at a constant 25 m/s: it does not keep pace once the host accelerates
 * ahead of it, nothing brakes for it, and the change goes in ahead of it. A
 * discretionary change beside the pacing car never brakes for it either (a comfort
 * manoeuvre does not slow to 15 m/s). */
static void test_car_that_does_not_keep_pace_is_no_reason_to_brake(void **state)
{
    (void)state;
    lcp_config_t cfg = cfg_with(33.33);
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
        sim_t w;
        sim_init(&w, 25.0, 1, 3);
        (void)sim_add(&w, 1, 0, -8.0, 25.0);
        paced_ctx_t c = {900.0, k, 0u, -1.0, -1.0, -1.0, 1e9, 1e9, 1, -1.0, LCP_BEH_NONE, -1.0, 1e9};
        w.request = k == 0 ? (lcp_request_t){LCP_SIDE_RIGHT, 1, c.exit_m, 0.0, 1, 0}
                           : (lcp_request_t){LCP_SIDE_RIGHT, 0, 0.0, 0.0, 0, 0};
        run_result_t r;
        run_scenario(&P, &w, 30.0, paced_hook, &c, &r);
        print_message("%s: ticks letting it pass %u, complete at %.2f s\n", k == 0 ? "constant-speed car, exit" : "pacing car, discretionary",
                      c.paced_ticks, r.t_complete);
        assert_int_equal(c.paced_ticks, 0u);
        assert_int_equal(r.reasons_seen[LCP_REASON_PACED_FOLLOWER], 0u);
        if (k == 0) {
            assert_true(r.t_complete > 0.0);
            assert_true(w.obj[0].s < w.s); /* ahead of the car */
        }
        assert_false(w.collided);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lane_end_stops_before_the_end),
        cmocka_unit_test(test_lane_end_change_from_a_standstill),
        cmocka_unit_test(test_motion_that_never_moves_is_no_change),
        cmocka_unit_test(test_exit_does_not_stop),
        cmocka_unit_test(test_urgency_formula),
        cmocka_unit_test(test_mandatory_wait_slows_to_the_target_flow),
        cmocka_unit_test(test_mandatory_accelerate_follows_its_gaps_leader),
        cmocka_unit_test(test_wait_moves_to_its_place_in_the_gap),
        cmocka_unit_test(test_wait_moves_forward_in_a_wide_gap),
        cmocka_unit_test(test_wait_lets_the_car_pass_when_its_place_is_out_of_reach),
        cmocka_unit_test(test_wait_drops_behind_the_leader_of_a_wide_gap),
        cmocka_unit_test(test_wait_gives_way_after_its_patience),
        cmocka_unit_test(test_behaviour_switches_at_most_once_per_dwell),
        cmocka_unit_test(test_flickering_gap_is_no_behaviour_switch),
        cmocka_unit_test(test_start_implies_continue_in_a_steady_world),
        cmocka_unit_test(test_conflict_check_monotone),
        cmocka_unit_test(test_case_b_table_rows),
        cmocka_unit_test(test_back_passes),
        cmocka_unit_test(test_case_b_lets_the_fast_car_pass),
        cmocka_unit_test(test_follower_min_gap_at_the_crossing),
        cmocka_unit_test(test_follower_at_the_minimum_distance_now),
        cmocka_unit_test(test_follower_that_keeps_pace_gains_nothing_from_the_host_acceleration),
        cmocka_unit_test(test_follower_judged_against_the_lane_end_braking),
        cmocka_unit_test(test_reacting_mask),
        cmocka_unit_test(test_leader_time_gap_decides_the_leader_bound),
        cmocka_unit_test(test_leader_bound_rises_with_urgency),
        cmocka_unit_test(test_start_takes_the_follower_at_its_pace),
        cmocka_unit_test(test_motion_brakes_behind_a_steady_new_leader_as_checked),
        cmocka_unit_test(test_leaving_lane_is_led_by_the_car_in_it_now),
        cmocka_unit_test(test_cut_in_does_not_hide_the_slower_leader),
        cmocka_unit_test(test_signalling_car_beside_is_no_leader),
        cmocka_unit_test(test_standing_car_beyond_the_leader_in_the_corridor),
        cmocka_unit_test(test_track_pace_is_the_mean_speed_of_the_history),
        cmocka_unit_test(test_committed_finish_follows_the_leader),
        cmocka_unit_test(test_change_adapts_its_speed_to_the_target_lane),
        cmocka_unit_test(test_wait_matches_a_faster_target_lane),
        cmocka_unit_test(test_wait_lets_the_gap_leader_beside_pass),
        cmocka_unit_test(test_slow_car_beside_is_passed_at_the_bound),
        cmocka_unit_test(test_angled_standing_car_is_an_obstacle),
        cmocka_unit_test(test_change_past_its_crossing_follows_a_braking_leader),
        cmocka_unit_test(test_accelerate_gets_ahead_of_the_car_just_behind),
        cmocka_unit_test(test_car_that_keeps_pace_is_let_pass),
        cmocka_unit_test(test_car_that_does_not_keep_pace_is_no_reason_to_brake),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
