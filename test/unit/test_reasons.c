/* SPDX-License-Identifier: Apache-2.0 */
/* Every reason code and segment transition that only rare traffic reaches, each in a
 * closed loop with the outputs around it asserted: give up segment 1 on time and on a
 * deadline, withdraw during the motion before and after half way (return / finish),
 * neither side clear (brake at least comfortably), bad input. */
#include "test_util.h"

#include <string.h>

#include "scenario_run.h"

static lcp_planner_t P;

static void init(double v_set, double max_behaviour_s)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = v_set;
    cfg.max_behaviour_s = max_behaviour_s;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
}

/* Category D all along (a car beside, cars ahead and behind in both lanes at the host's
 * speed): wait, then give up after max_behaviour_s (CANCEL_NO_GAP). */
static void test_behaviour_times_out(void **state)
{
    (void)state;
    init(25.0, 3.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 0.0, 25.0);
    sim_add(&w, 2, 0, 12.0, 25.0);
    sim_add(&w, 3, 0, -12.0, 25.0);
    sim_add(&w, 4, 1, 12.0, 25.0);
    sim_add(&w, 5, 1, -12.0, 25.0);
    w.request.direction = LCP_SIDE_RIGHT;
    run_result_t r;
    run_scenario(&P, &w, 5.0, NULL, NULL, &r);
    assert_true(r.categories_seen[LCP_CAT_D] > 0);
    assert_true(r.reasons_seen[LCP_REASON_CANCEL_NO_GAP] >= 1);
    assert_int_equal(r.segments_seen[LCP_SEG_MOTION], 0);
    assert_int_equal(sim_lane(&w), 1);
    assert_int_equal(lcp_planner_counters(&P)->cancels, 1u); /* not re-armed: the request must go first */
}

/* An exit closer than a lane change takes: the request is cancelled at once. */
static void test_deadline_too_close_cancels(void **state)
{
    (void)state;
    init(25.0, 25.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    w.request.direction = LCP_SIDE_RIGHT;
    w.request.has_end = 1;
    w.request.dist_to_end_m = 50.0; /* < 25 m/s * 3 s + 6 m */
    lcp_inputs_t in;
    lcp_outputs_t out;
    sim_inputs(&w, &in);
    lcp_planner_tick(&P, 20000u, &in, &out);
    assert_int_equal(out.segment, LCP_SEG_CANCELLED);
    assert_int_equal(out.reason, LCP_REASON_CANCEL_NO_GAP);
    /* and by time left: 2 s < lat_t_min */
    init(25.0, 25.0);
    w.request.dist_to_end_m = 2000.0;
    w.request.time_to_end_s = 2.0;
    sim_inputs(&w, &in);
    lcp_planner_tick(&P, 20000u, &in, &out);
    assert_int_equal(out.reason, LCP_REASON_CANCEL_NO_GAP);
}

typedef struct {
    double withdraw_after_s; /* after the motion started */
    double t_motion;
} withdraw_t;

static void withdraw_in_motion(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    withdraw_t *c = ctx;
    if (o->segment == LCP_SEG_MOTION && c->t_motion < 0.0) {
        c->t_motion = w->t;
    }
    if (c->t_motion >= 0.0 && w->t >= c->t_motion + c->withdraw_after_s) {
        w->request.direction = LCP_SIDE_NONE;
    }
}

/* Withdrawn early in the motion: the return is checked and taken (reason
 * CANCEL_WITHDRAWN, segment ABORTING, then ABORT_DONE back in the origin lane). */
static void test_withdraw_early_in_motion_returns(void **state)
{
    (void)state;
    init(25.0, 25.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    w.request.direction = LCP_SIDE_LEFT;
    withdraw_t c = {0.3, -1.0};
    run_result_t r;
    run_scenario(&P, &w, 15.0, withdraw_in_motion, &c, &r);
    assert_true(r.reasons_seen[LCP_REASON_CANCEL_WITHDRAWN] >= 1);
    assert_true(r.segments_seen[LCP_SEG_ABORTING] > 0);
    assert_true(r.reasons_seen[LCP_REASON_ABORT_DONE] >= 1);
    assert_int_equal(sim_lane(&w), 1);
    assert_true(fabs(w.d - 3.5) < 0.3);
}

/* Withdrawn past half way: finishing is the safer move (FINISH_SAFER), it completes. */
static void test_withdraw_late_in_motion_finishes(void **state)
{
    (void)state;
    init(25.0, 25.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    w.request.direction = LCP_SIDE_LEFT;
    withdraw_t c = {3.5, -1.0};
    run_result_t r;
    run_scenario(&P, &w, 15.0, withdraw_in_motion, &c, &r);
    assert_true(r.reasons_seen[LCP_REASON_FINISH_SAFER] >= 1);
    assert_int_equal(r.segments_seen[LCP_SEG_ABORTING], 0);
    assert_int_equal(sim_lane(&w), 2);
}

/* Mid-change, cars appear beside the host in both lanes (a late detection): neither
 * finishing nor returning is clear. NO_SAFE_OPTION: the host brakes at least at the
 * comfortable deceleration and never hits either. */
static void test_no_safe_option_brakes(void **state)
{
    (void)state;
    init(25.0, 25.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    w.request.direction = LCP_SIDE_LEFT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    double t_motion = -1.0;
    int seen = 0;
    double a_after = 0.0;
    for (unsigned k = 0; k < 600u; ++k) {
        if (t_motion >= 0.0 && w.t > t_motion + 1.5 && w.n == 0) {
            sim_obj_t *o1 = sim_add(&w, 1, 2, w.s, w.v); /* beside, target lane */
            sim_obj_t *o2 = sim_add(&w, 2, 1, w.s, w.v); /* beside, origin lane */
            (void)o1;
            (void)o2;
        }
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 20000u * (uint64_t)(k + 1u), &in, &out);
        if (out.segment == LCP_SEG_MOTION && t_motion < 0.0) {
            t_motion = w.t;
        }
        if (out.reason == LCP_REASON_NO_SAFE_OPTION) {
            seen = 1;
        }
        if (seen && out.segment == LCP_SEG_ABORTING) {
            a_after = fmin(a_after, out.accel_mps2);
        }
        sim_step(&w, &out);
        if (w.n > 0) { /* they keep the host's speed of the moment they appeared */
            w.obj[0].v = w.obj[1].v;
        }
    }
    assert_true(seen);
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_true(a_after <= -cfg.input_loss_decel_mps2 + 1e-9);
}

/* Inputs rejected in idle: reason BAD_INPUT with the input error, outputs safe. */
static void test_bad_input_in_idle(void **state)
{
    (void)state;
    init(25.0, 25.0);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    lcp_inputs_t in;
    lcp_outputs_t out;
    sim_inputs(&w, &in);
    in.objects[0].id = 1;
    in.objects[0].rel_s_m = NAN;
    in.object_count = 1;
    assert_int_equal(lcp_planner_tick(&P, 20000u, &in, &out), LCP_ERR_NOT_FINITE);
    assert_int_equal(out.reason, LCP_REASON_BAD_INPUT);
    assert_int_equal(out.input_error, LCP_ERR_NOT_FINITE);
    assert_int_equal(out.segment, LCP_SEG_IDLE);
    assert_true(isfinite(out.accel_mps2));
}

/* The benchmark baseline (full_enumeration: every plan computed, no early stop) makes the
 * same choices tick by tick as the default search, in the paper's two Fig. 12 cases. */
static void test_full_enumeration_chooses_the_same(void **state)
{
    (void)state;
    for (unsigned fig = 0; fig < 2u; ++fig) {
        lcp_segment_t seg[2][900];
        lcp_behaviour_t beh[2][900];
        double acc[2][900];
        for (unsigned full = 0; full < 2u; ++full) {
            lcp_config_t cfg;
            lcp_config_default(&cfg);
            cfg.v_set_mps = 25.0;
            cfg.full_enumeration = full;
            assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
            static sim_t w;
            sim_init(&w, 25.0, 1, 3);
            double v = fig == 0u ? 32.0 : 20.0;
            sim_add(&w, 1, 0, fig == 0u ? -10.0 : 0.0, v);
            sim_add(&w, 2, 0, fig == 0u ? -40.0 : -25.0, v);
            w.request.direction = LCP_SIDE_RIGHT;
            lcp_inputs_t in;
            lcp_outputs_t out;
            for (unsigned k = 0; k < 900u; ++k) {
                sim_inputs(&w, &in);
                lcp_planner_tick(&P, 20000u * (uint64_t)(k + 1u), &in, &out);
                seg[full][k] = out.segment;
                beh[full][k] = out.behaviour;
                acc[full][k] = out.accel_mps2;
                sim_step(&w, &out);
            }
        }
        for (unsigned k = 0; k < 900u; ++k) {
            assert_int_equal(seg[0][k], seg[1][k]);
            assert_int_equal(beh[0][k], beh[1][k]);
            ASSERT_NEAR(acc[0][k], acc[1][k], 0.0);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_behaviour_times_out),
        cmocka_unit_test(test_deadline_too_close_cancels),
        cmocka_unit_test(test_withdraw_early_in_motion_returns),
        cmocka_unit_test(test_withdraw_late_in_motion_finishes),
        cmocka_unit_test(test_no_safe_option_brakes),
        cmocka_unit_test(test_bad_input_in_idle),
        cmocka_unit_test(test_full_enumeration_chooses_the_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
