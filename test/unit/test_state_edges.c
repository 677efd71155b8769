/* SPDX-License-Identifier: Apache-2.0 */
/* Edges of the state keepers (intrusive, through private_api.h): the state machine's
 * safe fallback from a corrupted segment, refused begin / go; the behaviour table's
 * category rule with and without the "back passes" case of Fig. 7 and without an
 * output pointer; the input hold's dead reckoning (closed form: offset += v sin(psi) dt,
 * heading += (yaw rate - v kappa) dt, the lane index following a crossed line) and its
 * time bound lane_hold_s. */
#include "test_util.h"

#include <string.h>

#include "input_hold.h"
#include "private_api.h"

static lcp_state_t S;

static void test_fsm_fallbacks(void **state)
{
    (void)state;
    memset(&S, 0, sizeof S);
    S.fsm.segment = (lcp_segment_t)(LCP_SEG_COUNT_ + 3); /* corrupted */
    S.fsm.side = LCP_SIDE_LEFT;
    S.seg1.behaviour = LCP_BEH_WAIT;
    S.seg1.have_lon_plan = 1;
    S.seg1.confirm_count = 2;
    lcp_fsm_safe(&S, 10u);
    assert_int_equal(S.fsm.segment, LCP_SEG_IDLE);
    assert_int_equal(S.fsm.side, LCP_SIDE_NONE);
    assert_int_equal(S.seg1.behaviour, LCP_BEH_NONE);
    assert_int_equal(S.seg1.gap, LCP_GAP_NONE);
    assert_int_equal(S.seg1.have_lon_plan, 0);
    assert_int_equal(S.seg1.confirm_count, 0);
    assert_int_equal(S.pace.id, LCP_NO_ID);
    assert_int_equal(S.counters.illegal_transitions, 1u);
    /* begin from MOTION is refused and leaves the side alone */
    memset(&S, 0, sizeof S);
    S.fsm.segment = LCP_SEG_MOTION;
    S.fsm.side = LCP_SIDE_RIGHT;
    assert_int_equal(lcp_fsm_begin(&S, LCP_SIDE_LEFT, 5u), 0);
    assert_int_equal(S.fsm.side, LCP_SIDE_RIGHT);
    assert_int_equal(S.fsm.segment, LCP_SEG_MOTION);
    /* begin from IDLE: BEHAVIOUR, side and start time set */
    memset(&S, 0, sizeof S);
    assert_int_equal(lcp_fsm_begin(&S, LCP_SIDE_LEFT, 77u), 1);
    assert_int_equal(S.fsm.segment, LCP_SEG_BEHAVIOUR);
    assert_int_equal(S.fsm.side, LCP_SIDE_LEFT);
    assert_int_equal(S.fsm.seg_start_us, 77u);
    /* go: a legal change is taken, a refused one ends in IDLE and is counted */
    lcp_fsm_go(&S, LCP_SEG_MOTION, 80u);
    assert_int_equal(S.fsm.segment, LCP_SEG_MOTION);
    assert_int_equal(S.counters.illegal_transitions, 0u);
    S.fsm.segment = LCP_SEG_COMPLETE;
    lcp_fsm_go(&S, LCP_SEG_MOTION, 90u);
    assert_int_equal(S.fsm.segment, LCP_SEG_IDLE);
    assert_int_equal(S.fsm.side, LCP_SIDE_NONE);
    assert_int_equal(S.counters.illegal_transitions, 1u);
}

/* The table's category rule from the allowed set: LC with a speed change B, LC alone A,
 * a speed change without LC C, nothing but WAIT D. */
static lcp_category_t rule(uint8_t allowed)
{
    int lc = (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) != 0;
    int mv = (allowed & (LCP_BEH_BIT(LCP_BEH_ACCELERATE) | LCP_BEH_BIT(LCP_BEH_DECELERATE))) != 0;
    return lc ? (mv ? LCP_CAT_B : LCP_CAT_A) : (mv ? LCP_CAT_C : LCP_CAT_D);
}

static void test_state_table_rule(void **state)
{
    (void)state;
    int seen[LCP_CAT_COUNT_] = {0};
    for (unsigned s = 0; s < 32u; ++s) {
        uint8_t a = 0;
        lcp_category_t c = lcp_state_category((uint8_t)s, &a);
        assert_int_equal(c, rule(a));
        assert_int_equal(lcp_state_category((uint8_t)s, NULL), c);
        assert_int_equal(lcp_state_category((uint8_t)(s | 0xE0u), NULL), c); /* only 5 bits count */
        assert_true(a & LCP_BEH_BIT(LCP_BEH_WAIT));                         /* waiting is always allowed */
        uint8_t b = 0;
        lcp_category_t cp = lcp_state_category_passing((uint8_t)s, 1, &b);
        assert_int_equal(lcp_state_category_passing((uint8_t)s, 1, NULL), cp);
        if ((s & 0x01u) && !(s & 0x08u)) { /* target back occupied, own back free: decelerate added */
            assert_int_equal(b, (uint8_t)(a | LCP_BEH_BIT(LCP_BEH_DECELERATE)));
        } else {
            assert_int_equal(b, a);
        }
        assert_int_equal(cp, rule(b));
        seen[cp]++;
        seen[c]++;
        uint8_t z = 0;
        assert_int_equal(lcp_state_category_passing((uint8_t)s, 0, &z), c);
        assert_int_equal(z, a);
    }
    assert_int_equal(seen[LCP_CAT_NONE], 0);
    for (unsigned c = LCP_CAT_A; c < (unsigned)LCP_CAT_COUNT_; ++c) {
        assert_true(seen[c] > 0); /* every category A..D occurs */
    }
}

static void host_good(lcp_inputs_t *in)
{
    memset(in, 0, sizeof *in);
    in->host.speed_mps = LCP_R(20.0);
    in->host.yaw_rate_radps = LCP_R(0.0);
    in->host.lat_offset_m = LCP_R(1.5);
    in->host.heading_err_rad = LCP_R(0.1);
    in->host.lane_width_m = LCP_R(3.5);
    in->host.curvature_1pm = LCP_R(0.001);
    in->host.lane_index = 1;
    in->host.lane_count = 3;
    in->valid = LCP_VALID_ALL;
}

static void test_input_hold(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_input_hold_t h;
    memset(&h, 0, sizeof h);
    lcp_inputs_t in;
    /* bad motion and a bad lane before any good one: nothing to hold, substitutes stay */
    host_good(&in);
    in.host.speed_mps = LCP_R(0.0);
    in.host.lat_offset_m = LCP_R(0.0);
    in.valid = (uint8_t)(LCP_VALID_ALL & ~(LCP_VALID_LANE | LCP_VALID_HOST));
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_LANE | LCP_VALID_HOST, LCP_R(0.02), &in);
    assert_int_equal(h.have_lane, 0);
    assert_int_equal(h.have_motion, 0);
    assert_int_equal(in.valid & LCP_VALID_LANE, 0);
    ASSERT_NEAR(in.host.lat_offset_m, 0, 0);
    ASSERT_NEAR(in.host.speed_mps, 0, 0);
    /* one good tick, then bad lane fields marked valid */
    host_good(&in);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.02), &in);
    assert_int_equal(h.have_motion, 1);
    double d = 1.5, psi = 0.1;
    const double v = 20, dt = 0.02, k = 0.001, yaw = 0.05, w = 3.5;
    int index = 1;
    double held = 0;
    int crossed = 0;
    for (int tick = 0; tick < 40; ++tick) {
        lcp_inputs_t bad;
        host_good(&bad);
        bad.host.yaw_rate_radps = (lcp_real_t)yaw;
        bad.host.lat_offset_m = LCP_R(0.0); /* sanitiser's substitutes */
        bad.host.lane_index = 0;
        bad.host.lane_count = 1;
        bad.valid = (uint8_t)(LCP_VALID_ALL & ~LCP_VALID_LANE);
        lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_LANE, (lcp_real_t)dt, &bad);
        d += v * sin(psi) * dt;
        psi = fmin(fmax(psi + (yaw - v * k) * dt, -0.5), 0.5);
        if (d > 0.5 * w && index + 1 < 3) {
            index++;
            d -= w;
            crossed = 1;
        }
        d = fmin(fmax(d, -w), w);
        held += dt;
        ASSERT_NEAR(bad.host.lat_offset_m, d, 1e-9);
        ASSERT_NEAR(bad.host.heading_err_rad, psi, 1e-9);
        assert_int_equal(bad.host.lane_index, index);
        assert_int_equal(bad.host.lane_count, 3);
        ASSERT_NEAR(bad.host.lane_width_m, 3.5, 0);
        ASSERT_NEAR(bad.host.curvature_1pm, 0.001, 0);
        /* valid while held no longer than lane_hold_s (0.3 s by default) */
        int want_valid = held <= (double)cfg.lane_hold_s + 1e-9;
        if (fabs(held - (double)cfg.lane_hold_s) > 1e-6) {
            assert_int_equal((bad.valid & LCP_VALID_LANE) != 0, want_valid);
        }
    }
    assert_true(crossed);
    assert_int_equal(index, 2);
    /* the sender marked the lane invalid: the estimate replaces the substitutes only */
    lcp_inputs_t off;
    host_good(&off);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.02), &off); /* good again: hold refreshed */
    ASSERT_NEAR(h.lane_held_s, 0, 0);
    host_good(&off);
    off.host.lane_index = 0;
    off.valid = (uint8_t)(LCP_VALID_ALL & ~LCP_VALID_LANE);
    lcp_input_hold_apply(&h, &cfg, (uint8_t)(LCP_VALID_ALL & ~LCP_VALID_LANE), LCP_VALID_LANE, LCP_R(0.02), &off);
    assert_int_equal(off.host.lane_index, 1);
    assert_int_equal(off.valid & LCP_VALID_LANE, 0);
    /* right-hand crossing: the index goes down, not below 0 */
    memset(&h, 0, sizeof h);
    host_good(&in);
    in.host.lane_index = 0;
    in.host.lat_offset_m = LCP_R(-1.7);
    in.host.heading_err_rad = LCP_R(-0.2);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.02), &in);
    for (int tick = 0; tick < 10; ++tick) {
        host_good(&in);
        lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_LANE, LCP_R(0.02), &in);
        assert_int_equal(in.host.lane_index, 0);
        assert_true(in.host.lat_offset_m >= -3.5);
    }
    memset(&h, 0, sizeof h);
    host_good(&in);
    in.host.lane_index = 2;
    in.host.lat_offset_m = LCP_R(-1.7);
    in.host.heading_err_rad = LCP_R(-0.2);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.02), &in);
    host_good(&in);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_LANE, LCP_R(0.02), &in);
    /* -1.7 + 20 sin(-0.2) 0.02 = -1.7795 < -1.75: lane 1, offset + 3.5 */
    assert_int_equal(in.host.lane_index, 1);
    ASSERT_NEAR(in.host.lat_offset_m, -1.7 + 20 * sin(-0.2) * 0.02 + 3.5, 1e-9);
    /* held motion replaces the substitutes of a bad motion group */
    host_good(&in);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, 0, LCP_R(0.02), &in);
    host_good(&in);
    in.host.speed_mps = LCP_R(0.0);
    in.host.accel_mps2 = LCP_R(0.0);
    lcp_input_hold_apply(&h, &cfg, LCP_VALID_ALL, LCP_VALID_HOST, LCP_R(0.02), &in);
    ASSERT_NEAR(in.host.speed_mps, 20, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fsm_fallbacks),
        cmocka_unit_test(test_state_table_rule),
        cmocka_unit_test(test_input_hold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
