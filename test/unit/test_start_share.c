/* SPDX-License-Identifier: Apache-2.0 */
/* The start's share of the follower bound (lcp_config.h, follower_brake_max_mps2: "a start
 * takes 80 %") is a Schmitt trigger: a change-now plan that was not feasible on the last
 * tick becomes feasible only when the new follower needs at most 0.8 x the bound; once
 * feasible it is judged at the full bound, so it does not flicker while the start is
 * confirmed (start_confirm_ticks). A car 30 m behind in the target lane, 3 m/s faster and
 * reacting (IDM), closes in during the confirmation: the host starts in front of it with
 * the need above the 80 % at which the plan became feasible and within the full bound. */
#include "test_util.h"

#include <string.h>

#include "scenario_run.h"

static lcp_planner_t P;

typedef struct {
    double brake_at_start;
    int starts;
} start_t;

static void hook(sim_t *w, const lcp_outputs_t *o, void *ctx)
{
    start_t *c = ctx;
    if (o->reason == LCP_REASON_MOTION_STARTED) {
        if (c->starts == 0) {
            c->brake_at_start = o->follower_brake_mps2;
        }
        c->starts++;
    }
    if (o->segment == LCP_SEG_COMPLETE) {
        w->request.direction = LCP_SIDE_NONE;
    }
}

static void test_start_takes_its_share(void **state)
{
    (void)state;
    static const double bounds[] = {1.5, 2.0, 2.5};
    for (unsigned k = 0; k < 3; ++k) {
        lcp_config_t cfg;
        lcp_config_default(&cfg);
        cfg.v_set_mps = LCP_R(25.0);
        cfg.follower_brake_max_mps2 = (lcp_real_t)bounds[k];
        /* the Schmitt share of this bound alone: the response model's bound out of reach */
        cfg.follower_response_brake_mps2 = LCP_R(8.0);
        assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
        sim_t w;
        sim_init(&w, 25.0, 1, 3);
        sim_obj_t *o = sim_add(&w, 1, 0, -30.0, 28.0);
        o->idm = 1;
        w.request.direction = LCP_SIDE_RIGHT;
        start_t c = {-1.0, 0};
        run_result_t r;
        run_scenario(&P, &w, 25.0, hook, &c, &r);
        print_message("bound %.1f: the start imposed %.3f m/s^2 (share %.3f)\n", bounds[k], c.brake_at_start,
                      c.brake_at_start / bounds[k]);
        assert_int_equal(c.starts, 1);
        assert_true(c.brake_at_start <= bounds[k] + 1e-6);
        if (bounds[k] >= 2.0) {
            /* the follower closed in during the confirmation: above the start share */
            assert_true(c.brake_at_start > 0.8 * bounds[k]);
        }
        assert_false(w.collided);
        assert_true(r.t_complete > 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_start_takes_its_share),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
