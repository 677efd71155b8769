/* SPDX-License-Identifier: Apache-2.0 */
/* Configuration defaults and validation. */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"

static void test_defaults_valid(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    const char *bad = "x";
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_OK);
    assert_null(bad);
    ASSERT_NEAR(c.tick_s, 0.02, 0);
    ASSERT_NEAR(c.a_max_mps2, 2.0, 0);
    ASSERT_NEAR(c.decel_max_mps2, 3.5, 0);
    assert_int_equal(lcp_config_lon_t_count(&c), 8);
    assert_int_equal(lcp_config_lat_t_count(&c), 9);
}

static void expect_bad(void (*mutate)(lcp_config_t *), const char *field)
{
    lcp_config_t c;
    lcp_config_default(&c);
    mutate(&c);
    const char *bad = NULL;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    assert_non_null(bad);
    assert_string_equal(bad, field);
    static lcp_planner_t p;
    assert_int_equal(lcp_planner_init(&p, &c), LCP_ERR_CONFIG);
    lcp_inputs_t in;
    lcp_outputs_t out;
    memset(&in, 0, sizeof in);
    assert_int_equal(lcp_planner_tick(&p, 1, &in, &out), LCP_ERR_NOT_INIT);
}

static void m_beta(lcp_config_t *c) { c->beta = 1.0; }
static void m_nan(lcp_config_t *c) { c->d_min_m = NAN; }
static void m_vset(lcp_config_t *c) { c->v_set_mps = c->v_max_mps + 1.0; }
static void m_lon(lcp_config_t *c) { c->lon_t_step_s = 0.5; c->lon_t_max_s = 8.0; } /* 15 > LCP_MAX_LON_T */
static void m_dv(lcp_config_t *c) { c->lon_dv_count = 9; }                          /* 19 > LCP_MAX_LON_V */
static void m_w(lcp_config_t *c) { c->weights[2][5][3] = INFINITY; }
static void m_amax(lcp_config_t *c) { c->a_max_mps2 = 5.0; }
static void m_hist(lcp_config_t *c) { c->history_dt_s = 0.01; }
static void m_enum(lcp_config_t *c) { c->full_enumeration = 2; }

static void test_bad_fields_named(void **state)
{
    (void)state;
    expect_bad(m_beta, "beta");
    expect_bad(m_nan, "d_min_m");
    expect_bad(m_vset, "v_set_mps");
    expect_bad(m_lon, "lon_t_max_s");
    expect_bad(m_dv, "lon_dv_count");
    expect_bad(m_w, "weights");
    expect_bad(m_amax, "a_max_mps2");
    expect_bad(m_hist, "history_dt_s");
    expect_bad(m_enum, "full_enumeration");
    assert_int_equal(lcp_config_validate(NULL, NULL), LCP_ERR_NULL);
    assert_int_equal(lcp_planner_init(NULL, NULL), LCP_ERR_NULL);
}

static void test_error_strings(void **state)
{
    (void)state;
    for (int e = 0; e < LCP_ERR_COUNT_; ++e) {
        assert_non_null(lcp_err_str((lcp_err_t)e));
        assert_true(strlen(lcp_err_str((lcp_err_t)e)) > 1);
    }
    assert_string_equal(lcp_err_str((lcp_err_t)99), "unknown error");
    assert_string_equal(lcp_reason_name(LCP_REASON_ABORT_GAP_CLOSED), "abort_gap_closed");
    assert_string_equal(lcp_reason_name(LCP_REASON_NO_SAFE_OPTION), "no_safe_option");
    assert_string_equal(lcp_behaviour_name(LCP_BEH_DECELERATE), "decelerate");
}

/* The out-parameters are optional: NULL is no answer, not an error; a NULL config is
 * LCP_ERR_NULL and leaves the name untouched. */
static void test_check_without_out_pointers(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    assert_int_equal(lcp_config_check(&c, NULL), LCP_OK);
    c.gap_relax_s = -1.0; /* below its range 0..120 */
    assert_int_equal(lcp_config_check(&c, NULL), LCP_ERR_CONFIG);
    assert_int_equal(lcp_config_validate(&c, NULL), LCP_ERR_CONFIG);
    const char *bad = NULL;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    assert_string_equal(bad, "gap_relax_s");
    const char *untouched = "untouched";
    assert_int_equal(lcp_config_validate(NULL, &untouched), LCP_ERR_NULL);
    assert_string_equal(untouched, "untouched");
    /* a count above its range's upper end (the history it is taken from) */
    lcp_config_default(&c);
    c.pace_min_samples = LCP_HISTORY_LEN + 1u;
    assert_int_equal(lcp_config_validate(&c, &bad), LCP_ERR_CONFIG);
    assert_string_equal(bad, "pace_min_samples");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_bad_fields_named),
        cmocka_unit_test(test_error_strings),
        cmocka_unit_test(test_check_without_out_pointers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
