/* SPDX-License-Identifier: Apache-2.0 */
/* Rule bounds on hand-built worlds (intrusive): the adjacent-lane pacing bound (a car
 * beside the own lane passed at most adjacent_dv_max_mps faster: the constant
 * deceleration (closing^2 - dv_max^2) / (2 gap) over the bumper gap; none for a car in the
 * own lane, two lanes away, passed already, slow enough to pass, or in the skipped lane),
 * and segment 2's command: the committed plan's acceleration 0.1 s ahead (0 once it has
 * ended), the free-road law toward v_max, the hold brake (input_loss_decel_mps2), each
 * reported as the rule that set it, and a disabled rule that does not bind; the change's
 * line and which moves stay on its origin side (lcp_change_origin_side). */
#include "test_util.h"

#include <string.h>

#include "private_api.h"
#include "rules/rules.h"

static lcp_state_t S;

static lcp_prediction_t beside(int lane_rel, double s0, double v0)
{
    lcp_prediction_t p;
    memset(&p, 0, sizeof p);
    p.id = 7;
    p.s0_m = (lcp_real_t)s0;
    p.v0_mps = (lcp_real_t)v0;
    p.length_m = LCP_R(4.5);
    p.width_m = LCP_R(1.8);
    p.lane_rel = (int8_t)lane_rel;
    p.lane_rel_end = (int8_t)lane_rel;
    p.d_of_s.n = 1;
    p.d_of_s.c[0] = (lcp_real_t)(3.5 * lane_rel);
    p.d_end_m = p.d_of_s.c[0];
    return p;
}

static void world(double v)
{
    memset(&S, 0, sizeof S);
    lcp_config_default(&S.cfg);
    S.world.cfg = &S.cfg;
    S.world.v_mps = (lcp_real_t)v;
}

static void test_adjacent_bound(void **state)
{
    (void)state;
    world(30);
    S.world.n = 1;
    /* a standing car 100 m ahead in the lane to the right: half lengths 4.6, gap 95.4;
     * closing 30 > 10: -(900 - 100) / (2 * 95.4) */
    S.world.preds[0] = beside(-1, 100, 0);
    ASSERT_NEAR(lcp_rules_adjacent_accel(&S.world, 0), -(900.0 - 100.0) / (2.0 * 95.4), 1e-9);
    S.world.preds[0] = beside(1, 100, 12); /* to the left, closing 18 */
    ASSERT_NEAR(lcp_rules_adjacent_accel(&S.world, 0), -(324.0 - 100.0) / (2.0 * 95.4), 1e-9);
    assert_true(lcp_rules_adjacent_accel(&S.world, 1) >= 1e8);          /* the skipped lane */
    S.world.preds[0] = beside(1, 100, 20);                              /* closing exactly 10: allowed */
    assert_true(lcp_rules_adjacent_accel(&S.world, 0) >= 1e8);
    S.world.preds[0] = beside(0, 100, 0);                               /* own lane: the leader's law */
    assert_true(lcp_rules_adjacent_accel(&S.world, 0) >= 1e8);
    S.world.preds[0] = beside(2, 100, 0);                               /* two lanes away */
    assert_true(lcp_rules_adjacent_accel(&S.world, 0) >= 1e8);
    S.world.preds[0] = beside(-1, -4.6, 0);                             /* its front at the host's rear: passed */
    assert_true(lcp_rules_adjacent_accel(&S.world, 0) >= 1e8);
    /* two cars: the stronger bound */
    S.world.n = 2;
    S.world.preds[0] = beside(-1, 100, 0);
    S.world.preds[1] = beside(1, 50, 0);
    ASSERT_NEAR(lcp_rules_adjacent_accel(&S.world, 0), -(800.0) / (2.0 * 45.4), 1e-9);
    S.cfg.adjacent_dv_max_mps = 0; /* no limit */
    assert_true(lcp_rules_adjacent_accel(&S.world, 0) >= 1e8);
}

static void plan(double v0, double a, double T)
{
    memset(&S.seg2.plan.traj, 0, sizeof S.seg2.plan.traj);
    S.seg2.plan.traj.lon.n = 3;
    S.seg2.plan.traj.lon.c[1] = (lcp_real_t)v0;
    S.seg2.plan.traj.lon.c[2] = (lcp_real_t)(0.5 * a);
    S.seg2.plan.traj.lon_T_s = (lcp_real_t)T;
}

static void test_seg2_command(void **state)
{
    (void)state;
    world(20);
    S.fsm.segment = LCP_SEG_MOTION;
    plan(20, 0.5, 5);
    lcp_seg2_view_t v = {1.0, 1, 0};
    lcp_bound_t cmd;
    lcp_seg2_command(&S, &v, &cmd);
    ASSERT_NEAR(cmd.a_mps2, 0.5, 1e-12);
    assert_int_equal(cmd.rule, LCP_RULE_MOTION_PLAN);
    /* the plan asks for more than the free-road law 2 (1 - (20/36)^4): the law binds */
    plan(20, 1.95, 5);
    lcp_seg2_command(&S, &v, &cmd);
    ASSERT_NEAR(cmd.a_mps2, 2.0 * (1.0 - pow(20.0 / 36.0, 4.0)), 1e-9);
    assert_int_equal(cmd.rule, LCP_RULE_TARGET_LEADER);
    /* the plan ends within the look-ahead (4.95 + 0.1 >= 5): 0 */
    plan(20, 0.5, 5);
    v.t_s = LCP_R(4.95);
    lcp_seg2_command(&S, &v, &cmd);
    ASSERT_NEAR(cmd.a_mps2, 0, 0);
    assert_int_equal(cmd.rule, LCP_RULE_MOTION_PLAN);
    v.t_s = LCP_R(4.85); /* 4.95 < 5: the plan's value */
    lcp_seg2_command(&S, &v, &cmd);
    ASSERT_NEAR(cmd.a_mps2, 0.5, 1e-12);
    /* brake: inputs lost */
    v.brake = 1;
    lcp_seg2_command(&S, &v, &cmd);
    ASSERT_NEAR(cmd.a_mps2, -1.5, 1e-12);
    assert_int_equal(cmd.rule, LCP_RULE_HOLD_BRAKE);
    v.brake = 0;
    S.seg2.hold_brake = 1;
    lcp_seg2_command(&S, &v, &cmd);
    ASSERT_NEAR(cmd.a_mps2, -1.5, 1e-12);
    /* a disabled rule does not bind (HOLD_BRAKE if it may be disabled) */
    if ((LCP_RULES_DISABLEABLE & LCP_RULE_BIT(LCP_RULE_HOLD_BRAKE)) != 0u) {
        S.cfg.rules_disabled = LCP_RULE_BIT(LCP_RULE_HOLD_BRAKE);
        lcp_seg2_command(&S, &v, &cmd);
        ASSERT_NEAR(cmd.a_mps2, 0.5, 1e-12);
    }
    /* back in the own lane (a return): the law with time_gap_s, nothing beside */
    world(20);
    S.fsm.segment = LCP_SEG_ABORTING;
    plan(20, -0.3, 5);
    lcp_seg2_view_t r = {0.5, 0, 0};
    lcp_seg2_command(&S, &r, &cmd);
    ASSERT_NEAR(cmd.a_mps2, -0.3, 1e-12);
    assert_int_equal(cmd.rule, LCP_RULE_MOTION_PLAN);
}

/* The change's line is half way between its origin and target lanes, in the tick frame
 * (road d less the lane the host is in now); a move stays on the origin side only when
 * both its start and its end are there, and the side is the target's (+1 left). */
static void test_origin_side(void **state)
{
    (void)state;
    lcp_real_t line = LCP_R(0.0);
    world(20);
    S.seg2.plan.origin_d_road_m = LCP_R(3.5);
    S.seg2.plan.target_d_road_m = LCP_R(7.0);
    S.world.lane_d_road_m = LCP_R(3.5); /* still in the origin lane */
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(1.0), LCP_R(0.0), &line), 1);
    ASSERT_NEAR(line, 1.75, 1e-12);
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(1.0), LCP_R(1.9), &line), 0); /* its end crosses */
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(1.8), LCP_R(0.0), &line), 0); /* already over */
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(1.75), LCP_R(0.0), &line), 0); /* on the line */
    /* the host's lane is the target's now: the line is on its right, at -1.75 */
    S.world.lane_d_road_m = LCP_R(7.0);
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(-2.5), LCP_R(-3.5), &line), 1);
    ASSERT_NEAR(line, -1.75, 1e-12);
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(-1.0), LCP_R(-3.5), &line), 0);
    /* a change to the right: the target's side is -1 */
    S.seg2.plan.target_d_road_m = LCP_R(0.0);
    S.world.lane_d_road_m = LCP_R(3.5);
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(-1.0), LCP_R(0.0), &line), -1);
    ASSERT_NEAR(line, -1.75, 1e-12);
    assert_int_equal(lcp_change_origin_side(&S, LCP_R(-1.0), LCP_R(-2.0), &line), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_adjacent_bound),
        cmocka_unit_test(test_seg2_command),
        cmocka_unit_test(test_origin_side),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
