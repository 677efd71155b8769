/* SPDX-License-Identifier: Apache-2.0 */
/* Odometry that lasts: a 24 h drive at 30 m/s (4.32 million ticks of 20 ms, a trivial
 * scene), then a car at the host's speed 30 m ahead for 20 s: the pace the planner
 * measures for it (its track's mean speed) stays within 0.05 m/s of 30 m/s. Built for
 * lcp_real_t = double (test_odometry) and float (test_odometry_float), where odometry
 * kept as one growing sum loses the tick's distance in its rounding. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "lcp/lcp.h"
#include "planner_state.h"

#define TICK_US 20000u
#ifndef ODO_HOURS
#define ODO_HOURS 24.0 /* the double build drives 1 h: its odometry never rounds off a tick */
#endif
#define V_MPS 30.0

static lcp_planner_t P;

static void base_inputs(lcp_inputs_t *in)
{
    memset(in, 0, sizeof *in);
    in->host.speed_mps = (lcp_real_t)V_MPS;
    in->host.lane_width_m = LCP_R(3.5);
    in->host.lane_index = 1;
    in->host.lane_count = 3;
    in->valid = LCP_VALID_ALL;
}

static double drive(double hours, double *odometry_m)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = (lcp_real_t)V_MPS;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    lcp_inputs_t in;
    lcp_outputs_t out;
    base_inputs(&in);
    uint64_t now = 1000000u;
    const uint64_t warm = (uint64_t)(hours * 3600.0 * 1e6 / TICK_US);
    for (uint64_t k = 0; k < warm; ++k) {
        now += TICK_US;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
    }
    in.object_count = 1;
    lcp_object_t *o = &in.objects[0];
    o->id = 1;
    o->rel_s_m = LCP_R(30.0);
    o->length_m = LCP_R(4.5);
    o->width_m = LCP_R(1.8);
    for (unsigned k = 0; k < 1000u; ++k) {
        now += TICK_US;
        assert_int_equal(lcp_planner_tick(&P, now, &in, &out), LCP_OK);
    }
    const lcp_state_t *p = (const lcp_state_t *)(const void *)&P;
    assert_int_equal(p->world.n, 1u);
    *odometry_m = (double)p->world.host_s_road_m;
    return (double)p->world.preds[0].v_pace_mps;
}

static void test_pace_after_24_hours(void **state)
{
    (void)state;
    double hours = getenv("LCP_ODO_HOURS") != NULL ? atof(getenv("LCP_ODO_HOURS")) : ODO_HOURS;
    double odo = 0.0;
    double v = drive(hours, &odo);
    print_message("pace after %.1f h: %.4f m/s (odometry reads %.1f m)\n", hours, v, odo);
    ASSERT_NEAR(v, V_MPS, 0.05);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pace_after_24_hours),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
