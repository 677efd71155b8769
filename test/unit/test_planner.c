/* SPDX-License-Identifier: Apache-2.0 */
/* Closed-loop planner scenarios: the paper's Fig. 12 cases, an exit, a cut-in (abort),
 * a withdrawn request (cancel), idle following, and determinism. */
#include "test_util.h"

#include "scenario_run.h"

static lcp_planner_t P;
static run_result_t r_global;

static void init_planner(double v_set)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = v_set;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
}

/* Release the request once the change completes (the driver lets go of the stalk). */
static void release_on_complete(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    (void)ctx;
    if (o->segment == LCP_SEG_COMPLETE) w->request.direction = LCP_SIDE_NONE;
}

static void test_fig12a_fast_target_traffic_waits(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, -10.0, 32.0);
    sim_add(&w, 2, 0, -40.0, 32.0);
    w.request.direction = LCP_SIDE_RIGHT;
    run_result_t r;
    run_scenario(&P, &w, 30.0, release_on_complete, NULL, &r);
    assert_int_equal(r.first_behaviour, LCP_BEH_WAIT);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_false(w.collided);
    /* It changed behind the fast cars: both are ahead of the host at the end. */
    assert_true(w.obj[0].s > w.s && w.obj[1].s > w.s);
    assert_true(r.all_finite);
    assert_true(r.max_abs_accel <= 3.5 + 1e-9);
    assert_true(r.max_abs_jerk <= 2.5 + 1e-6);
}

static void test_fig12b_slow_target_traffic_accelerates(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 0.0, 20.0);
    sim_add(&w, 2, 0, -25.0, 20.0);
    w.request.direction = LCP_SIDE_RIGHT;
    run_result_t r;
    run_scenario(&P, &w, 30.0, release_on_complete, NULL, &r);
    assert_int_equal(r.first_behaviour, LCP_BEH_ACCELERATE);
    assert_true(r.categories_seen[LCP_CAT_C] > 0); /* started with the target side occupied */
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_false(w.collided);
    assert_true(w.obj[0].s < w.s && w.obj[1].s < w.s); /* it went ahead of both */
}

static void exit_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    double end = *(const double *)ctx;
    w->request.dist_to_end_m = end - w->s > 0.0 ? end - w->s : 0.0;
    release_on_complete(w, o, NULL);
}

static void test_tight_exit_decelerates(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 0.0, 25.0);
    sim_add(&w, 2, 0, 20.0, 25.0);
    double end = 300.0;
    w.request = (lcp_request_t){LCP_SIDE_RIGHT, 1, end, 0.0, 1, 0}; /* an exit: mandatory */
    run_result_t r;
    run_scenario(&P, &w, 30.0, exit_hook, &end, &r);
    assert_int_equal(r.first_behaviour, LCP_BEH_DECELERATE);
    assert_true(r.t_complete > 0.0);
    assert_int_equal(sim_lane(&w), 0);
    assert_false(w.collided);
    assert_true(w.obj[0].s > w.s); /* dropped in behind the platoon */
    /* In the exit lane well before the exit. */
    assert_true(r.t_complete * 25.0 < end);
}

/* The driver lets go of the stalk when the planner reports the return done. */
static void release_on_abort_done(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    (void)ctx;
    if (o->reason == LCP_REASON_ABORT_DONE) w->request.direction = LCP_SIDE_NONE;
}

/* The host in the leftmost lane (d = 7) changing right into lane 1; a car from lane 0
 * changes into lane 1 beside it from at_s on (2.5 s). */
static void cut_in_world(sim_t *w, double at_s)
{
    sim_init(w, 25.0, 2, 3);
    sim_obj_t *o = sim_add(w, 7, 0, 2.0, 25.0);
    o->change_at_s = at_s;
    o->change_T = 2.5;
    o->d_start = 0.0;
    o->change_to_d = 3.5;
    w->request.direction = LCP_SIDE_RIGHT;
}

static void test_cut_in_during_motion_aborts(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    cut_in_world(&w, 1.0);
    run_result_t r;
    run_scenario(&P, &w, 12.0, release_on_abort_done, NULL, &r);
    assert_true(r.t_motion >= 0.0 && r.t_motion < 1.0);         /* the change had started */
    assert_true(r.reasons_seen[LCP_REASON_ABORT_GAP_CLOSED] > 0);
    /* abort_confirm_s / tick_s - 1 ticks before the abort; the return is checked every tick too (the
     * cut-in car is still near for a moment) and may be decided again. */
    assert_true(r.reasons_seen[LCP_REASON_UNSAFE_CONFIRMING] >= 2);

    assert_true(r.segments_seen[LCP_SEG_ABORTING] > 0);
    assert_true(r.reasons_seen[LCP_REASON_ABORT_DONE] > 0);
    assert_int_equal(sim_lane(&w), 2);                            /* back in the origin lane */
    assert_false(w.collided);
    assert_true(lcp_planner_counters(&P)->aborts >= 1);
}

/* Lateral extremes of the host over a run. */
typedef struct {
    double d_min, d_max;
} lat_extremes_t;

static void lat_extremes_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    lat_extremes_t *e = ctx;
    if (w->d < e->d_min) e->d_min = w->d;
    if (w->d > e->d_max) e->d_max = w->d;
    release_on_abort_done(w, o, NULL);
}

/* The return of an abort follows its checked plan: the output envelope's lateral jerk
 * bound (j_lat_max_mps3) must not be tighter than the plans' own jerk, or the host lags
 * its return path, goes further out and swings past the origin lane's centre (with
 * 2 m/s^3 this run went out to 5.07 m and swung 0.76 m past 7.0; on the SUMO on-ramp such
 * a swing left the road). The cut-in of the test above, 0.5 s later (the host is then
 * moving out at its peak lateral acceleration); measured with 5 m/s^3: [5.41, 7.08]. */
static void test_abort_return_tracks_its_plan(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    cut_in_world(&w, 1.5);
    lat_extremes_t e = {1e9, -1e9};
    run_result_t r;
    run_scenario(&P, &w, 12.0, lat_extremes_hook, &e, &r);
    print_message("abort: d in [%.3f, %.3f] (origin lane centre 7.0)\n", e.d_min, e.d_max);
    assert_true(r.reasons_seen[LCP_REASON_ABORT_GAP_CLOSED] > 0);
    assert_true(e.d_max < 7.0 + 0.2);   /* no swing past the origin lane's centre */
    assert_true(e.d_min > 7.0 - 1.8);   /* nor far out along a lagging path */
    ASSERT_NEAR(w.d, 7.0, 0.1);
    assert_false(w.collided);
}

/* Once aborting, the host's lateral actuation is stuck with its centre in the target
 * lane (the hook pins d there; the cut-in car is moved away). The return cannot reach the
 * origin; when its time runs out the segment ends where the host is: in the target lane,
 * i.e. a completed change - not "back in the origin lane" with the request re-armed for
 * another change from a lane the host is not in. */
typedef struct {
    int pinned;
    unsigned abort_done, complete;
} stuck_ctx_t;

static void stuck_hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    stuck_ctx_t *c = ctx;
    if (o->segment == LCP_SEG_ABORTING && !c->pinned) {
        c->pinned = 1;
        w->obj[0].s = w->s - 500.0;
        w->obj[0].change_at_s = -1.0;
    }
    if (c->pinned) {
        w->d = 3.6;
        w->psi = 0.0;
    }
    if (o->reason == LCP_REASON_ABORT_DONE) c->abort_done++;
    if (o->reason == LCP_REASON_COMPLETE) {
        c->complete++;
        w->request.direction = LCP_SIDE_NONE;
    }
}

static void test_return_that_ends_in_the_target_lane_completes(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    cut_in_world(&w, 1.0);
    stuck_ctx_t c = {0, 0, 0};
    run_result_t r;
    run_scenario(&P, &w, 12.0, stuck_hook, &c, &r);
    assert_true(c.pinned);
    assert_int_equal(c.abort_done, 0u);
    assert_int_equal(c.complete, 1u);
    assert_int_equal(r.segments_seen[LCP_SEG_CANCELLED], 0);
}

/* F6: a gap in time (lost syncs) during the lateral motion is a fault of that tick: no
 * silent reset to IDLE; the change finishes or returns (reason ABORT_INPUT or
 * FINISH_SAFER on that tick), the host slows, and the change ends in a lane. */
static void test_time_gap_in_motion_is_a_fault_not_a_reset(void **state)
{
    (void)state;
    init_planner(25.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 1, 60.0, 25.0);
    w.request.direction = LCP_SIDE_LEFT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    uint64_t now = 0;
    int in_motion = 0;
    int gap_done = 0;
    int went_idle_during_change = 0;
    unsigned reasons_after_gap = 0;
    for (unsigned k = 0; k < 1500u; ++k) {
        sim_inputs(&w, &in);
        now += 20000u;
        if (in_motion >= 50 && !gap_done) {
            now += 1000000u; /* one second without ticks */
            gap_done = 1;
            lcp_err_t e = lcp_planner_tick(&P, now, &in, &out);
            assert_int_equal(e, LCP_ERR_TIME);
            assert_int_equal(out.input_error, LCP_ERR_TIME);
            assert_true(out.segment == LCP_SEG_MOTION || out.segment == LCP_SEG_ABORTING);
            assert_true(out.reason == LCP_REASON_ABORT_INPUT || out.reason == LCP_REASON_FINISH_SAFER);
            reasons_after_gap = out.reason;
        } else {
            lcp_planner_tick(&P, now, &in, &out);
        }
        if (out.segment == LCP_SEG_MOTION) {
            ++in_motion;
        }
        if (gap_done && out.segment == LCP_SEG_IDLE && (out.reason != LCP_REASON_IDLE)) {
            went_idle_during_change = 1;
        }
        if (out.segment == LCP_SEG_COMPLETE || out.segment == LCP_SEG_CANCELLED) {
            w.request.direction = LCP_SIDE_NONE;
        }
        sim_step(&w, &out);
    }
    assert_true(gap_done);
    assert_true(reasons_after_gap != 0u);
    assert_false(went_idle_during_change);
    assert_int_equal(lcp_planner_counters(&P)->time_errors, 1u);
    assert_false(w.collided);
    /* it ends in a lane centre, whichever it chose */
    double off = w.d - 3.5 * (double)sim_lane(&w);
    assert_true(fabs(off) < 0.3);
}

/* F8: the object list lost in lane keeping: the host slows toward the comfortable
 * deceleration (it cannot see what is ahead), it does not only stop speeding up. */
static void test_object_loss_in_idle_decelerates(void **state)
{
    (void)state;
    init_planner(30.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    lcp_inputs_t in;
    lcp_outputs_t out;
    double a_min = 0.0;
    for (unsigned k = 0; k < 200u; ++k) {
        sim_inputs(&w, &in);
        if (k >= 100u) {
            in.valid = (uint8_t)(in.valid & ~LCP_VALID_OBJECTS);
        }
        lcp_planner_tick(&P, 20000u * (uint64_t)(k + 1u), &in, &out);
        if (k >= 100u && out.accel_mps2 < a_min) {
            a_min = out.accel_mps2;
        }
        sim_step(&w, &out);
    }
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    ASSERT_NEAR(a_min, -cfg.input_loss_decel_mps2, 1e-9); /* reached after the jerk ramp */
}

static void withdraw_at_2s(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    (void)o;
    (void)ctx;
    if (w->t >= 2.0) w->request.direction = LCP_SIDE_NONE;
}

static void test_withdrawn_request_cancels(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, -10.0, 32.0); /* fast traffic: the planner waits */
    sim_add(&w, 2, 0, -40.0, 32.0);
    w.request.direction = LCP_SIDE_RIGHT;
    run_result_t r;
    run_scenario(&P, &w, 8.0, withdraw_at_2s, NULL, &r);
    assert_int_equal(r.segments_seen[LCP_SEG_CANCELLED], 1);
    assert_int_equal(r.reasons_seen[LCP_REASON_CANCEL_WITHDRAWN], 1);
    assert_int_equal(r.segments_seen[LCP_SEG_MOTION], 0);
    assert_int_equal(sim_lane(&w), 1);
    ASSERT_NEAR(w.d, 3.5, 0.05);
}

static void test_idle_follows_leader_and_keeps_lane(void **state)
{
    (void)state;
    init_planner(30.0);
    sim_t w;
    sim_init(&w, 30.0, 0, 2);
    w.d = 0.6; /* start off-centre */
    sim_add(&w, 3, 0, 60.0, 20.0);
    run_result_t r;
    run_scenario(&P, &w, 40.0, NULL, NULL, &r);
    assert_false(w.collided);
    ASSERT_NEAR(w.d, 0.0, 0.05);          /* centred */
    ASSERT_NEAR(w.v, 20.0, 0.3);          /* matched the leader */
    double gap = w.obj[0].s - w.s - 4.6;
    assert_true(gap > 20.0 && gap < 45.0); /* about d_min/2 + 1.5 s * 20 m/s */
    assert_int_equal(r.segments_seen[LCP_SEG_IDLE], 2000);
    assert_true(r.max_abs_jerk <= 2.5 + 1e-6);
}

/* Lane keeping behind a leader that brakes into a queue (the SUMO lane-drop case): host
 * 21 m/s, leader 55 m ahead (bumper to bumper) at 14 m/s braking at 3 m/s^2 to a stop.
 * Kinematics: the leader stops 32.7 m further on, so the room is 87.7 m; the host needs
 * 63 m at the comfort limit 3.5 m/s^2, ~15 m for its 1.4 s jerk ramp and ~4 m for its
 * 0.2 s actuator lag, i.e. ~82 m: it stops in time only if it brakes from the start. A law
 * that assumes the leader keeps its speed eases into the braking and hits it (checked:
 * with the leader's acceleration replaced by 0 this case collides). */
static void test_idle_brakes_for_a_leader_braking_into_a_queue(void **state)
{
    (void)state;
    init_planner(30.0);
    sim_t w;
    sim_init(&w, 21.0, 0, 2);
    sim_obj_t *o = sim_add(&w, 3, 0, 55.0 + 4.6, 14.0);
    o->a = -3.0;
    run_result_t r;
    run_scenario(&P, &w, 15.0, NULL, NULL, &r);
    assert_false(w.collided);
    ASSERT_NEAR(w.obj[0].v, 0.0, 1e-12); /* the leader stood */
    assert_true(w.v < 0.05);             /* and the host stopped behind it */
    assert_true(w.min_gap > 0.5);
    assert_true(r.max_abs_accel <= 3.5 + 1e-9);
}

/* A vehicle standing across the lane line ahead (a SUMO sublane merge into a queue did
 * this): its centre is 1.9 m left of the host's lane centre, i.e. counted in the next
 * lane, but its 1.8 m wide body reaches 1.0 m from the host's centre line, inside the
 * host's 1.85 m corridor. The host must stop behind it, not drive into its side. */
static void test_idle_stops_for_a_body_across_the_lane_line(void **state)
{
    (void)state;
    init_planner(30.0);
    sim_t w;
    sim_init(&w, 10.0, 0, 2);
    sim_obj_t *o = sim_add(&w, 4, 0, 40.0, 0.0);
    o->d = 1.9;
    o->width = 1.8;
    run_result_t r;
    run_scenario(&P, &w, 20.0, NULL, NULL, &r);
    assert_false(w.collided);
    assert_true(w.v < 0.05);
    assert_true(w.s < 40.0 - 0.5 * (4.6 + o->length) + 4.6); /* behind its tail */
}

/* Records the first segment-1 outputs and the follower braking when motion starts. */
typedef struct {
    int have_first;
    lcp_outputs_t first;
    double brake_at_start;
} capture_t;

static void capture(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    capture_t *c = ctx;
    if (o->segment == LCP_SEG_BEHAVIOUR && !c->have_first) {
        c->first = *o;
        c->have_first = 1;
    }
    if (o->reason == LCP_REASON_MOTION_STARTED) {
        c->brake_at_start = o->follower_brake_mps2;
    }
    release_on_complete(w, o, NULL);
}

static void follower_case(double brake_max, capture_t *c, sim_t *w)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = 25.0;
    cfg.follower_brake_max_mps2 = brake_max;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_init(w, 25.0, 1, 3);
    sim_obj_t *o = sim_add(w, 1, 0, -30.0, 28.0); /* closing at 3 m/s from 30 m behind */
    o->idm = 1;                                     /* and it reacts to whoever is ahead */
    w->request.direction = LCP_SIDE_RIGHT;
    memset(c, 0, sizeof *c);
    c->brake_at_start = -1.0;
    run_scenario(&P, w, 25.0, capture, c, &r_global);
}

static void test_follower_braking_bound(void **state)
{
    (void)state;
    capture_t c;
    sim_t w;
    /* A car 30 m behind in the target lane, 3 m/s faster, reacting (IDM) once the host is
     * in its lane. The grid sees a free lane (category B), but changing in front of it at
     * once would make it brake too hard: the planner first accelerates, then changes ahead
     * of it with the braking it imposes within the default bound (2 m/s^2). */
    follower_case(2.0, &c, &w);
    assert_int_equal(c.first.category, LCP_CAT_B);
    assert_int_equal(r_global.first_behaviour, LCP_BEH_ACCELERATE);
    double t_default = r_global.t_motion;
    assert_true(t_default > 0.5);
    assert_true(c.brake_at_start > 0.5 && c.brake_at_start <= 2.0);
    assert_true(r_global.t_complete > 0.0);
    assert_true(w.obj[0].s < w.s); /* ahead of it */
    assert_false(w.collided);
    /* A strict bound (0.1 m/s^2, the smallest allowed): not in front of it, then: the
     * planner waits or adjusts, changes later, and imposes at most 0.1 m/s^2. */
    follower_case(0.1, &c, &w);
    assert_true(r_global.reasons_seen[LCP_REASON_FOLLOWER_BRAKE] > 0);
    assert_true(r_global.t_motion > t_default);
    assert_true(c.brake_at_start >= 0.0 && c.brake_at_start <= 0.1);
    assert_false(w.collided);
}

static void test_gap_and_hysteresis(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 0.0, 20.0);
    sim_add(&w, 2, 0, -25.0, 20.0);
    w.request.direction = LCP_SIDE_RIGHT;
    capture_t c = {0};
    run_scenario(&P, &w, 25.0, capture, &c, &r_global);
    /* Accelerate aims explicitly for the gap ahead of the car beside us. */
    assert_int_equal(c.first.behaviour, LCP_BEH_ACCELERATE);
    assert_int_equal(c.first.gap, LCP_GAP_AHEAD);
    assert_int_equal(c.first.gap_follower_id, 1);
    assert_int_equal(c.first.gap_leader_id, 0xFFFF);
    assert_true(c.first.t_behaviour_s >= 1.0);
    /* The change starts after start_confirm_s (0.06 s, 3 ticks) feasible: 2 confirming. */
    assert_int_equal(r_global.reasons_seen[LCP_REASON_GAP_CONFIRMING], 2);
    assert_int_equal(r_global.reasons_seen[LCP_REASON_MOTION_STARTED], 1);
}

static void test_no_target_lane(void **state)
{
    (void)state;
    init_planner(25.0);
    sim_t w;
    sim_init(&w, 25.0, 0, 2);
    w.request.direction = LCP_SIDE_RIGHT; /* already in the rightmost lane */
    run_result_t r;
    run_scenario(&P, &w, 1.0, NULL, NULL, &r);
    assert_int_equal(r.reasons_seen[LCP_REASON_NO_TARGET_LANE], 50);
    assert_int_equal(r.segments_seen[LCP_SEG_IDLE], 50);
}

/* The same long sequence twice (through several lane changes) gives the same hash. */
static void test_deterministic_repeat(void **state)
{
    (void)state;
    uint64_t h[2];
    for (unsigned k = 0; k < 2; ++k) {
        init_planner(25.0);
        sim_t w;
        sim_init(&w, 25.0, 1, 3);
        sim_add(&w, 1, 0, 0.0, 20.0);
        sim_add(&w, 2, 0, -25.0, 20.0);
        sim_add(&w, 3, 2, 40.0, 27.0);
        w.request.direction = LCP_SIDE_RIGHT;
        run_result_t r;
        run_scenario(&P, &w, 65.0, release_on_complete, NULL, &r);
        h[k] = r.hash;
    }
    assert_true(h[0] == h[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fig12a_fast_target_traffic_waits),
        cmocka_unit_test(test_fig12b_slow_target_traffic_accelerates),
        cmocka_unit_test(test_tight_exit_decelerates),
        cmocka_unit_test(test_cut_in_during_motion_aborts),
        cmocka_unit_test(test_abort_return_tracks_its_plan),
        cmocka_unit_test(test_return_that_ends_in_the_target_lane_completes),
        cmocka_unit_test(test_withdrawn_request_cancels),
        cmocka_unit_test(test_idle_follows_leader_and_keeps_lane),
        cmocka_unit_test(test_idle_brakes_for_a_leader_braking_into_a_queue),
        cmocka_unit_test(test_idle_stops_for_a_body_across_the_lane_line),
        cmocka_unit_test(test_no_target_lane),
        cmocka_unit_test(test_follower_braking_bound),
        cmocka_unit_test(test_gap_and_hysteresis),
        cmocka_unit_test(test_deterministic_repeat),
        cmocka_unit_test(test_time_gap_in_motion_is_a_fault_not_a_reset),
        cmocka_unit_test(test_object_loss_in_idle_decelerates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
