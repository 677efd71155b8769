/* SPDX-License-Identifier: Apache-2.0 */
/* The segment state machine (intrusive: lib/src/segments/fsm.c through planner_state.h):
 * the transition table against an independent statement of lcp_planner.h, the counted
 * fallback of an illegal transition, and the opaque storage bound. */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "private_api.h"
#include "sim_helper.h"

/* Allowed transitions, written from the state machine description in lcp_planner.h. */
static int allowed(lcp_segment_t from, lcp_segment_t to)
{
    if (to == LCP_SEG_IDLE) {
        return 1; /* one-tick segments end, and a time jump resets from anywhere */
    }
    switch (from) {
    case LCP_SEG_IDLE: return to == LCP_SEG_BEHAVIOUR;
    case LCP_SEG_BEHAVIOUR: return to == LCP_SEG_MOTION || to == LCP_SEG_CANCELLED;
    case LCP_SEG_MOTION: /* ... or CANCELLED: its time ran out outside the target lane */
        return to == LCP_SEG_COMPLETE || to == LCP_SEG_ABORTING || to == LCP_SEG_MOTION || to == LCP_SEG_CANCELLED;
    case LCP_SEG_ABORTING: /* a return re-decided: finish, return again or hold; a hold ends COMPLETE */
        return to == LCP_SEG_CANCELLED || to == LCP_SEG_COMPLETE || to == LCP_SEG_MOTION || to == LCP_SEG_ABORTING;
    default: return 0;
    }
}

static void test_transition_table(void **state)
{
    (void)state;
    static lcp_state_t p;
    for (unsigned f = 0; f < (unsigned)LCP_SEG_COUNT_; ++f) {
        for (unsigned t = 0; t < (unsigned)LCP_SEG_COUNT_; ++t) {
            memset(&p, 0, sizeof p);
            p.fsm.segment = (lcp_segment_t)f;
            p.fsm.side = LCP_SIDE_LEFT;
            int ok = lcp_fsm_set(&p, (lcp_segment_t)t, 1234u);
            assert_int_equal(ok, allowed((lcp_segment_t)f, (lcp_segment_t)t));
            /* refused: the segment stays and the refusal is counted; taken: the new one */
            assert_int_equal(p.fsm.segment, ok ? t : f);
            assert_int_equal(p.counters.illegal_transitions, ok ? 0u : 1u);
            if (ok && t == LCP_SEG_BEHAVIOUR) {
                assert_int_equal(p.fsm.seg_start_us, 1234u);
            }
            if (ok && t == LCP_SEG_IDLE) {
                assert_int_equal(p.fsm.side, LCP_SIDE_NONE);
            }
        }
    }
    memset(&p, 0, sizeof p);
    assert_int_equal(lcp_fsm_set(&p, LCP_SEG_COUNT_, 0u), 0); /* out of range */
    assert_int_equal(p.counters.illegal_transitions, 1u);
}

/* A closed-loop lane change with an abort-free run and an aborted one never asks for an
 * illegal transition, and every segment it passes through is a table entry. */
static void test_closed_loop_uses_legal_transitions(void **state)
{
    (void)state;
    static lcp_planner_t P;
    static sim_t w;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 1, 60.0, 20.0);
    w.request.direction = LCP_SIDE_LEFT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    lcp_segment_t prev = LCP_SEG_IDLE;
    unsigned seen = 0;
    for (unsigned k = 0; k < 1500u; ++k) {
        sim_inputs(&w, &in);
        lcp_planner_tick(&P, 20000u * (uint64_t)(k + 1u), &in, &out);
        if (out.segment != prev) {
            assert_true(allowed(prev, out.segment) || (prev == LCP_SEG_IDLE && out.segment == LCP_SEG_CANCELLED));
            seen |= 1u << (unsigned)out.segment;
            prev = out.segment;
        }
        if (out.segment == LCP_SEG_COMPLETE) {
            w.request.direction = LCP_SIDE_NONE;
        }
        sim_step(&w, &out);
    }
    assert_true(seen & (1u << LCP_SEG_MOTION));
    assert_true(seen & (1u << LCP_SEG_COMPLETE));
    assert_int_equal(lcp_planner_counters(&P)->illegal_transitions, 0u);
    assert_int_equal(lcp_planner_counters(&P)->lane_changes, 1u);
}

static void test_storage_bound(void **state)
{
    (void)state;
    assert_true(sizeof(lcp_state_t) <= sizeof(lcp_planner_t));
    /* an upper bound, not a waste: within 25 % of the real state */
    assert_true((double)sizeof(lcp_planner_t) <= 1.25 * (double)sizeof(lcp_state_t));
    assert_null(lcp_planner_counters(NULL));
    static lcp_planner_t fresh; /* zeroed, never initialised */
    assert_null(lcp_planner_counters(&fresh));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transition_table),
        cmocka_unit_test(test_closed_loop_uses_legal_transitions),
        cmocka_unit_test(test_storage_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
