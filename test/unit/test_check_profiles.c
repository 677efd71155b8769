/* SPDX-License-Identifier: Apache-2.0 */
/* The check profiles of plan/check.h as data: a start implies its continuation (and a
 * finish, a finish its continuation, a return the hold) by the table's fields, and the
 * parameters the fields resolve to keep that order for every valid configuration. */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "plan/check.h"

static const lcp_check_profile_t *prof(lcp_check_id_t id)
{
    return &lcp_check_profiles[id];
}

static void test_start_implies_continue(void **state)
{
    (void)state;
    assert_true(lcp_check_implies(prof(LCP_CHECK_START), prof(LCP_CHECK_CONTINUE)));
    assert_true(lcp_check_implies(prof(LCP_CHECK_START), prof(LCP_CHECK_FINISH)));
    assert_true(lcp_check_implies(prof(LCP_CHECK_FINISH), prof(LCP_CHECK_CONTINUE)));
    assert_true(lcp_check_implies(prof(LCP_CHECK_START), prof(LCP_CHECK_RETURN)));
    assert_true(lcp_check_implies(prof(LCP_CHECK_RETURN), prof(LCP_CHECK_HOLD)));
    /* and not the other way: the continuation is the laxer check */
    assert_false(lcp_check_implies(prof(LCP_CHECK_CONTINUE), prof(LCP_CHECK_START)));
    assert_false(lcp_check_implies(prof(LCP_CHECK_HOLD), prof(LCP_CHECK_RETURN)));
    /* every profile checks the scene but the hold's unchecked drift */
    for (unsigned i = 0; i < LCP_CHECKS; ++i) {
        assert_int_equal(prof((lcp_check_id_t)i)->scene, i == LCP_CHECK_HOLD ? 0 : 1);
    }
}

static void test_implies_is_an_order(void **state)
{
    (void)state;
    for (unsigned a = 0; a < LCP_CHECKS; ++a) {
        assert_true(lcp_check_implies(prof((lcp_check_id_t)a), prof((lcp_check_id_t)a)));
        for (unsigned b = 0; b < LCP_CHECKS; ++b) {
            for (unsigned c = 0; c < LCP_CHECKS; ++c) {
                if (lcp_check_implies(prof((lcp_check_id_t)a), prof((lcp_check_id_t)b)) &&
                    lcp_check_implies(prof((lcp_check_id_t)b), prof((lcp_check_id_t)c))) {
                    assert_true(lcp_check_implies(prof((lcp_check_id_t)a), prof((lcp_check_id_t)c)));
                }
            }
        }
    }
    /* one field loosened is enough to lose the implication */
    lcp_check_profile_t s = *prof(LCP_CHECK_CONTINUE);
    s.look = 0;
    assert_true(lcp_check_implies(&s, prof(LCP_CHECK_CONTINUE)));
    assert_false(lcp_check_implies(prof(LCP_CHECK_CONTINUE), &s));
}

static double uni(uint32_t *x, double lo, double hi)
{
    *x = *x * 1664525u + 1013904223u;
    return lo + (hi - lo) * (double)(*x >> 8) / (double)(1u << 24);
}

/* a at least as strict as b in the numbers its fields resolve to, for cfg. */
static void assert_stricter(const lcp_config_t *cfg, const lcp_check_profile_t *a, const lcp_check_profile_t *b)
{
    for (int k = 0; k <= 4; ++k) {
        lcp_real_t u = (lcp_real_t)k / (lcp_real_t)4;
        assert_true(lcp_check_margin_m(cfg, a, u) >= lcp_check_margin_m(cfg, b, u));
        /* the start's bound lies between start_follower_share of follower_brake_max_mps2 and
         * follower_brake_mandatory_mps2 (raised with urgency) */
        lcp_real_t fb = cfg->follower_brake_max_mps2 * cfg->start_follower_share +
                        u * (cfg->follower_brake_mandatory_mps2 - cfg->follower_brake_max_mps2 * cfg->start_follower_share);
        assert_true(lcp_check_follower_bound_mps2(cfg, a, fb) <= lcp_check_follower_bound_mps2(cfg, b, fb));
        lcp_real_t T = cfg->lat_t_min_s + u * (cfg->lat_t_max_s - cfg->lat_t_min_s);
        assert_true(lcp_check_horizon_s(cfg, a, T) >= lcp_check_horizon_s(cfg, b, T));
    }
    assert_true(lcp_check_min_gap_s(cfg, a) >= lcp_check_min_gap_s(cfg, b));
    /* the response model: a judges it wherever b does, with the same bound (0: not judged) */
    for (int k = 0; k <= 4; ++k) {
        lcp_real_t rb = cfg->follower_response_brake_mps2 +
                        (lcp_real_t)k / (lcp_real_t)4 * (cfg->follower_response_mandatory_mps2 - cfg->follower_response_brake_mps2);
        lcp_real_t ra = lcp_check_response_bound_mps2(cfg, a, rb);
        lcp_real_t rbb = lcp_check_response_bound_mps2(cfg, b, rb);
        assert_true(rbb <= LCP_R(0.0) || (ra > LCP_R(0.0) && ra <= rbb));
    }
    /* the ICS test of a brakes no harder (a less negative deceleration is the stricter test) */
    assert_true(lcp_check_ics_decel_mps2(cfg, a) <= lcp_check_ics_decel_mps2(cfg, b));
}

static void test_resolved_parameters_keep_the_order(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    /* the default numbers: START's against CONTINUE's, independently written */
    ASSERT_NEAR(lcp_check_margin_m(&cfg, prof(LCP_CHECK_START), 0.0), 3.0, 1e-6);
    ASSERT_NEAR(lcp_check_margin_m(&cfg, prof(LCP_CHECK_CONTINUE), 0.0), 0.0, 0.0);
    ASSERT_NEAR(lcp_check_min_gap_s(&cfg, prof(LCP_CHECK_START)), 0.6, 1e-6);
    ASSERT_NEAR(lcp_check_response_bound_mps2(&cfg, prof(LCP_CHECK_START), 2.0), 2.0, 1e-6);
    ASSERT_NEAR(lcp_check_response_bound_mps2(&cfg, prof(LCP_CHECK_CONTINUE), 2.0), 0.0, 0.0);
    ASSERT_NEAR(lcp_check_follower_bound_mps2(&cfg, prof(LCP_CHECK_CONTINUE), 2.0), 3.0, 1e-6);
    ASSERT_NEAR(lcp_check_horizon_s(&cfg, prof(LCP_CHECK_START), 5.0), 8.0, 1e-6);
    ASSERT_NEAR(lcp_check_horizon_s(&cfg, prof(LCP_CHECK_CONTINUE), 5.0), 6.0, 1e-6);
    ASSERT_NEAR(lcp_check_ics_decel_mps2(&cfg, prof(LCP_CHECK_START)), 4.0, 1e-6);
    ASSERT_NEAR(lcp_check_ics_decel_mps2(&cfg, prof(LCP_CHECK_CONTINUE)), 6.0, 1e-6);
    uint32_t x = 12345u;
    unsigned valid = 0;
    for (unsigned n = 0; n < 2000u; ++n) {
        lcp_config_default(&cfg);
        cfg.ics_decel_mps2 = (lcp_real_t)uni(&x, 1.0, 10.0);
        cfg.ics_brake_hardest_mps2 = (lcp_real_t)uni(&x, 1.0, 20.0);
        cfg.continue_ics_factor = (lcp_real_t)uni(&x, 1.0, 5.0);
        cfg.horizon_s = (lcp_real_t)uni(&x, 2.0, 12.0);
        cfg.collision_dt_s = LCP_R(0.5);
        cfg.continue_look_s = (lcp_real_t)uni(&x, 0.0, 10.0);
        cfg.follower_brake_max_mps2 = (lcp_real_t)uni(&x, 0.1, 8.0);
        cfg.follower_brake_mandatory_mps2 = (lcp_real_t)uni(&x, 0.1, 8.0);
        cfg.start_follower_share = (lcp_real_t)uni(&x, 0.1, 1.0);
        cfg.start_margin_m = (lcp_real_t)uni(&x, 0.0, 20.0);
        cfg.follower_min_gap_s = (lcp_real_t)uni(&x, 0.0, 3.0);
        cfg.follower_response_brake_mps2 = (lcp_real_t)uni(&x, 0.1, 8.0);
        cfg.follower_response_mandatory_mps2 = (lcp_real_t)uni(&x, 0.1, 8.0);
        if (lcp_config_validate(&cfg, NULL) != LCP_OK) {
            continue;
        }
        ++valid;
        for (unsigned a = 0; a < LCP_CHECKS; ++a) {
            for (unsigned b = 0; b < LCP_CHECKS; ++b) {
                if (lcp_check_implies(prof((lcp_check_id_t)a), prof((lcp_check_id_t)b))) {
                    assert_stricter(&cfg, prof((lcp_check_id_t)a), prof((lcp_check_id_t)b));
                }
            }
        }
    }
    assert_true(valid > 200u); /* the sampling found valid configurations */
}

static void test_validate_keeps_the_continuation_laxer(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.ics_brake_hardest_mps2 = LCP_R(2.0); /* softer than the start's 4 m/s^2 */
    const char *bad = NULL;
    assert_int_equal(lcp_config_validate(&cfg, &bad), LCP_ERR_CONFIG);
    assert_string_equal(bad, "ics_brake_hardest_mps2");
    lcp_config_default(&cfg);
    cfg.abort_t_max_s = LCP_R(1.0);
    assert_int_equal(lcp_config_validate(&cfg, &bad), LCP_ERR_CONFIG);
    assert_string_equal(bad, "abort_t_max_s");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_start_implies_continue),
        cmocka_unit_test(test_implies_is_an_order),
        cmocka_unit_test(test_resolved_parameters_keep_the_order),
        cmocka_unit_test(test_validate_keeps_the_continuation_laxer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
