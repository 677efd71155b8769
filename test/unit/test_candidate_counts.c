/* SPDX-License-Identifier: Apache-2.0 */
/* The per-tick work figures of the outputs (lcp_types.h: candidates evaluated this tick,
 * of which feasible) stay consistent through every segment of a change that aborts: the
 * feasible ones are a subset, segment 1 evaluates at most 4 x LCP_MAX_LON_T x
 * LCP_MAX_LON_V plus one change-now search, and a tick that decides an abort counts both
 * of its searches (finish and return: each at least one candidate). */
#include "test_util.h"

#include <string.h>

#include "sim_helper.h"

static lcp_planner_t P;

static void test_counts_through_an_abort(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = LCP_R(25.0);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    /* the host in the leftmost lane changing right; a car from lane 0 cuts into lane 1
     * beside it 1 s in */
    sim_t w;
    sim_init(&w, 25.0, 2, 3);
    sim_obj_t *o = sim_add(&w, 7, 0, 2.0, 25.0);
    o->change_at_s = 1.0;
    o->change_T = 2.5;
    o->d_start = 0.0;
    o->change_to_d = 3.5;
    w.request.direction = LCP_SIDE_RIGHT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    const unsigned seg1_max = 4u * LCP_MAX_LON_T * LCP_MAX_LON_V + 3u * LCP_MAX_LAT_T * LCP_MAX_LAT_END;
    int abort_ticks = 0, motion_ticks = 0;
    for (unsigned i = 0; i < 600; ++i) {
        sim_inputs(&w, &in);
        assert_int_equal(lcp_planner_tick(&P, 1000000u + (uint64_t)i * 20000u, &in, &out), LCP_OK);
        assert_true(out.feasible <= out.candidates);
        assert_true(out.candidates <= seg1_max);
        if (out.segment == LCP_SEG_IDLE) {
            assert_int_equal(out.candidates, 0);
        }
        if (out.reason == LCP_REASON_ABORT_GAP_CLOSED) {
            abort_ticks++;
            assert_true(out.candidates >= 2u); /* the finish and the return were searched */
        }
        if (out.segment == LCP_SEG_MOTION) {
            motion_ticks++;
        }
        if (out.reason == LCP_REASON_ABORT_DONE) {
            w.request.direction = LCP_SIDE_NONE;
        }
        sim_step(&w, &out);
    }
    assert_true(motion_ticks > 0);
    assert_true(abort_ticks > 0);
    assert_false(w.collided);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counts_through_an_abort),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
